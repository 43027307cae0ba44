// Integration in PFC's cycle order, the stable time step and density scaling.
#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::kMaxPad;
using detail::num;

void Simulation::ensure_ready() {
  if (!neighbors_valid_) rebuild_neighbors();
  if (!(dt_ > 0.0)) dt_ = stable_timestep();
  // A refresh after the state was edited (install, radii, walls, restore) must not advance any
  // history: there was no motion since the last cycle, so increments use dt = 0.
  if (!forces_valid_) compute_forces(0.0);
}

void Simulation::step(std::int64_t nsteps) {
  if (p_.size() == 0) throw InputError("step: the simulation has no particles");
  ensure_ready();
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  for (std::int64_t s = 0; s < nsteps; ++s) {
    const double dt = dt_;
    const double alpha = settings_.local_damping;
    const bool energy = settings_.track_energy;
    double* __restrict x = p_.x.data();
    double* __restrict y = p_.y.data();
    double* __restrict vx = p_.vx.data();
    double* __restrict vy = p_.vy.data();
    double* __restrict w = p_.w.data();
    double* __restrict th = p_.theta.data();
    double* __restrict dw = p_.damping_work.data();
    const double* __restrict fx = p_.fx.data();
    const double* __restrict fy = p_.fy.data();
    const double* __restrict tq = p_.torque.data();
    const double* __restrict efx = p_.ext_fx.data();
    const double* __restrict efy = p_.ext_fy.data();
    const double* __restrict etq = p_.ext_torque.data();
    const double* __restrict im = p_.inv_mass.data();
    const double* __restrict ii = p_.inv_inertia.data();
    const double* __restrict xr = x_ref_.data();
    const double* __restrict yr = y_ref_.data();
    const double* __restrict r = p_.r.data();
    const double* __restrict rr = r_ref_.data();
    const std::size_t nt = static_cast<std::size_t>(omp_get_max_threads());
    step_max_.assign(nt * kMaxPad, 0.0);  // a serial run (few balls) writes only slot 0
    double* part = step_max_.data();
    split_step_.run(n, n <= kParallelMin, [&](std::int64_t lo, std::int64_t hi, int t) {
    double max_d2 = 0.0, max_dr = 0.0;
    for (std::int64_t i = lo; i < hi; ++i) {
      double Fx = fx[i] + efx[i], Fy = fy[i] + efy[i], T = tq[i] + etq[i];
      const double vx0 = vx[i], vy0 = vy[i], w0 = w[i];
      double Dx = 0.0, Dy = 0.0, Dt = 0.0;
      if (alpha > 0.0) {
        // Local damping (docs/physics.md 3.2): F - alpha |F| sign(v), per degree of freedom.
        Dx = -alpha * std::fabs(Fx) * ((vx0 > 0) - (vx0 < 0));
        Dy = -alpha * std::fabs(Fy) * ((vy0 > 0) - (vy0 < 0));
        Dt = -alpha * std::fabs(T) * ((w0 > 0) - (w0 < 0));
        Fx += Dx; Fy += Dy; T += Dt;
      }
      vx[i] += Fx * im[i] * dt;
      vy[i] += Fy * im[i] * dt;
      w[i] += T * ii[i] * dt;
      // Damping work at the mid-step velocity (the one consistent with leapfrog).
      if (energy && alpha > 0.0)
        dw[i] -= 0.5 * (Dx * (vx0 + vx[i]) + Dy * (vy0 + vy[i]) + Dt * (w0 + w[i])) * dt;
      x[i] += vx[i] * dt;
      y[i] += vy[i] * dt;
      th[i] += w[i] * dt;
      const double ddx = x[i] - xr[i], ddy = y[i] - yr[i];
      max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
      max_dr = std::max(max_dr, r[i] - rr[i]);
    }
    part[t * kMaxPad] = max_d2;
    part[t * kMaxPad + 1] = max_dr;
    });
    double max_d2 = 0.0, max_dr = 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      max_d2 = std::max(max_d2, part[t * kMaxPad]);
      max_dr = std::max(max_dr, part[t * kMaxPad + 1]);
    }
    double max_wall = 0.0;
    for (auto& wl : walls_) {
      const double ddx = wl.vx * dt, ddy = wl.vy * dt;
      wl.x0 += ddx; wl.y0 += ddy; wl.x1 += ddx; wl.y1 += ddy;
      // Work done by the wall on the balls: -(force of the balls on the wall) . displacement.
      if (energy) wl.work += -(wl.force_x * ddx + wl.force_y * ddy);
      max_wall = std::max(max_wall, std::hypot(wl.x0 - wl.ref_x0, wl.y0 - wl.ref_y0));
    }
    const double max_d = std::sqrt(max_d2);
    if (2.0 * (max_d + max_dr) >= skin_ || max_d + max_dr + max_wall >= skin_) rebuild_neighbors();
    time_ += dt;
    ++steps_;
    compute_forces(dt);
    update_servos();
    update_circles();
    each_set([](auto& set) { set.split.rebalance(); });
    split_gather_.rebalance();
    split_step_.rebalance();
  }
}

// Translational and rotational stiffness each body sees from its contacts (the forming model's
// pairs in the Verlet list, walls, bonds with bending and the shear spring on the lever arm):
// the single-body oscillator bound of docs/physics.md 3.1, used by the timestep and density scaling.
// Order: forming contacts, wall contacts, bonds (fixed, so the sums are reproducible).
void Simulation::body_stiffness(std::vector<double>& kt, std::vector<double>& kr) const {
  const std::size_t n = p_.size();
  kt.assign(n, 0.0);
  kr.assign(n, 0.0);
  auto add = [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const BodyStiffness st = M::stiffness(set.state[k]);
      const std::int32_t i = set.first[k], j = set.second[k];
      kt[i] += st.translational; kt[j] += st.translational;
      kr[i] += st.rotational + st.shear * p_.r[i] * p_.r[i];
      kr[j] += st.rotational + st.shear * p_.r[j] * p_.r[j];
    }
  };
  add(neighbour_set());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    kt[wc_ball_[k]] += wc_kn_[k] + wc_ks_[k];
    kr[wc_ball_[k]] += wc_ks_[k] * p_.r[wc_ball_[k]] * p_.r[wc_ball_[k]];
  }
  each_bond_set(add);
}

// Density scaling (PFC "scaled" mode, docs/physics.md 3.3): inertia raised so that the requested dt
// is stable for each body. Destroys physical time; for quasi-static stages only.
void Simulation::recompute_inertias() {
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  const double f = settings_.density_scaling_dt / settings_.timestep_safety;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.inv_mass[i] = (p_.fixity[i] & 1) ? 0.0 : 1.0 / std::max(p_.mass[i], kt[i] * f * f);
    p_.inv_inertia[i] = (p_.fixity[i] & 2) ? 0.0 : 1.0 / std::max(p_.inertia[i], kr[i] * f * f);
  }
}

double Simulation::stable_timestep() {
  if (!neighbors_valid_) rebuild_neighbors();
  const std::size_t n = p_.size();
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (kt[i] > 0.0 && p_.inv_mass[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_mass[i] * kt[i])));
    if (kr[i] > 0.0 && p_.inv_inertia[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_inertia[i] * kr[i])));
  }
  if (best == std::numeric_limits<double>::max()) {
    // No contact within the skin yet: assume six neighbours of the ball-ball stiffness (the
    // densest 2D arrangement of equal disks).
    double mmin = std::numeric_limits<double>::max(), rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) { mmin = std::min(mmin, p_.mass[i]); rmax = std::max(rmax, p_.r[i]); }
    const LinearParams& lm = neighbour_set().params;
    const double kn = lm.kn_ball_ball(rmax, rmax);
    best = std::sqrt(mmin / (6.0 * (kn + lm.ks_from_kn(kn))));
  }
  return settings_.timestep_safety * best;
}

void Simulation::set_timestep(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("timestep = " + num(dt) + ": must be > 0");
  dt_ = dt;
  dt_fixed_ = true;
}

}  // namespace creepdem::dem
