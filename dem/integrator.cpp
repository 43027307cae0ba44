// Integrator (the ball update, the clock, the stable step and density scaling) and
// Simulation::step, the cycle in PFC's order over the parts.
#include "dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "dem/simulation.hpp"
#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::kMaxPad;
using detail::num;

void Simulation::ensure_ready() {
  if (!nl_.valid()) rebuild_neighbors();
  if (!(integ_.dt() > 0.0)) integ_.set_automatic_value(stable_timestep());
  // A refresh after the state was edited (install, radii, walls, restore) must not advance any
  // history: there was no motion since the last cycle, so increments use dt = 0.
  if (!forces_valid_) compute_forces(0.0);
}

void Simulation::step(std::int64_t nsteps) {
  if (p_.size() == 0) throw InputError("step: the simulation has no particles");
  ensure_ready();
  for (std::int64_t s = 0; s < nsteps; ++s) {
    // A rebuild may change the automatic step: the cycle's increments use the step it moved
    // with, the servo and the circles the new one.
    const double dt = integ_.dt();
    const Integrator::Motion m =
        integ_.advance(p_, nl_, settings_.local_damping, settings_.track_energy);
    const double max_wall = walls_.move(dt, settings_.track_energy);
    if (nl_.due(m.max_displacement, m.max_radius_growth, max_wall)) rebuild_neighbors();
    integ_.tick(dt);
    compute_forces(dt);
    walls_.update_servos(integ_.dt());
    circles_.update(p_, nl_, sets_, integ_.dt());
    each_set([](auto& set) { set.split.rebalance(); });
    nl_.rebalance();
    integ_.rebalance();
  }
}

Integrator::Motion Integrator::advance(Particles& p, const NeighbourList& nl, double local_damping,
                                       bool track_energy) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const double dt = dt_;
  const double alpha = local_damping;
  const bool energy = track_energy;
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict w = p.w.data();
  double* __restrict th = p.theta.data();
  double* __restrict dw = p.damping_work.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict tq = p.torque.data();
  const double* __restrict efx = p.ext_fx.data();
  const double* __restrict efy = p.ext_fy.data();
  const double* __restrict etq = p.ext_torque.data();
  const double* __restrict im = p.inv_mass.data();
  const double* __restrict ii = p.inv_inertia.data();
  const double* __restrict xr = nl.reference_x().data();
  const double* __restrict yr = nl.reference_y().data();
  const double* __restrict r = p.r.data();
  const double* __restrict rr = nl.reference_r().data();
  const std::size_t nt = static_cast<std::size_t>(omp_get_max_threads());
  step_max_.assign(nt * kMaxPad, 0.0);  // a serial run (few balls) writes only slot 0
  double* part = step_max_.data();
  split_.run(n, n <= kParallelMin, [&](std::int64_t lo, std::int64_t hi, int t) {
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
        Fx += Dx;
        Fy += Dy;
        T += Dt;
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
  return {std::sqrt(max_d2), max_dr};
}

// Translational and rotational stiffness each body sees from its contacts (the forming model's
// pairs in the Verlet list, walls, bonds with bending and the shear spring on the lever arm):
// the single-body oscillator bound of docs/physics.md 3.1, used by the timestep and density
// scaling. Order: forming contacts, wall contacts, bonds (fixed, so the sums are reproducible).
void Simulation::body_stiffness(std::vector<double>& kt, std::vector<double>& kr) const {
  const std::size_t n = p_.size();
  kt.assign(n, 0.0);
  kr.assign(n, 0.0);
  auto add = [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const BodyStiffness st = M::stiffness(set.state[k]);
      const std::int32_t i = set.first[k], j = set.second[k];
      kt[i] += st.translational;
      kt[j] += st.translational;
      kr[i] += st.rotational + st.shear * p_.r[i] * p_.r[i];
      kr[j] += st.rotational + st.shear * p_.r[j] * p_.r[j];
    }
  };
  add(neighbour_set());
  walls_.add_stiffness(p_, kt, kr);
  each_bond_set(add);
}

// Density scaling (PFC "scaled" mode, docs/physics.md 3.3): inertia raised so that the requested dt
// is stable for each body. Destroys physical time; for quasi-static stages only.
void Integrator::scale_inertias(Particles& p, const std::vector<double>& kt,
                                const std::vector<double>& kr, double density_scaling_dt,
                                double safety) {
  const double f = density_scaling_dt / safety;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.inv_mass[i] = (p.fixity[i] & 1) ? 0.0 : 1.0 / std::max(p.mass[i], kt[i] * f * f);
    p.inv_inertia[i] = (p.fixity[i] & 2) ? 0.0 : 1.0 / std::max(p.inertia[i], kr[i] * f * f);
  }
}

double Integrator::stable_step(const Particles& p, const std::vector<double>& kt,
                               const std::vector<double>& kr, const LinearParams& forming,
                               double safety) {
  const std::size_t n = p.size();
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (kt[i] > 0.0 && p.inv_mass[i] > 0.0)
      best = std::min(best, std::sqrt(1.0 / (p.inv_mass[i] * kt[i])));
    if (kr[i] > 0.0 && p.inv_inertia[i] > 0.0)
      best = std::min(best, std::sqrt(1.0 / (p.inv_inertia[i] * kr[i])));
  }
  if (best == std::numeric_limits<double>::max()) {
    // No contact within the skin yet: assume six neighbours of the ball-ball stiffness (the
    // densest 2D arrangement of equal disks).
    double mmin = std::numeric_limits<double>::max(), rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      mmin = std::min(mmin, p.mass[i]);
      rmax = std::max(rmax, p.r[i]);
    }
    const double kn = forming.kn_ball_ball(rmax, rmax);
    best = std::sqrt(mmin / (6.0 * (kn + forming.ks_from_kn(kn))));
  }
  return safety * best;
}

void Integrator::set_fixed(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("timestep = " + num(dt) + ": must be > 0");
  dt_ = dt;
  fixed_ = true;
}

void Integrator::save(Archive& a) const {
  a.reals["clock/time"] = {time_};
  a.reals["clock/dt"] = {dt_};
  a.ints["clock/steps"] = {steps_};
  a.units["clock/time"] = "s";
  a.units["clock/dt"] = "s";
}

void Integrator::load(const Archive& a, bool fixed) {
  time_ = a.real("clock/time").at(0);
  dt_ = a.real("clock/dt").at(0);
  steps_ = a.integer("clock/steps").at(0);
  fixed_ = fixed;
}

// ------------------------------------------------------------------------------------------
// Simulation: the per-body stiffness over the parts

void Simulation::recompute_inertias() {
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  Integrator::scale_inertias(p_, kt, kr, settings_.density_scaling_dt, settings_.timestep_safety);
}

double Simulation::stable_timestep() {
  if (!nl_.valid()) rebuild_neighbors();
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  return Integrator::stable_step(p_, kt, kr, neighbour_set().params, settings_.timestep_safety);
}

}  // namespace creepdem::dem
