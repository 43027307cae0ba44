// Energy bookkeeping: kinetic, strain, slip, dashpot, damping and boundary work.
#include "dem/simulation.hpp"

#include <cmath>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::closest_on_segment;

Energy Simulation::energy() const {
  Energy e;
  // Leapfrog velocities lag the positions by half a step; advance them by dt/2 with the
  // current (undamped) forces so kinetic and strain energy refer to the same instant.
  const double h = 0.5 * dt_;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double vx = p_.vx[i] + h * (p_.fx[i] + p_.ext_fx[i]) * p_.inv_mass[i];
    const double vy = p_.vy[i] + h * (p_.fy[i] + p_.ext_fy[i]) * p_.inv_mass[i];
    const double w = p_.w[i] + h * (p_.torque[i] + p_.ext_torque[i]) * p_.inv_inertia[i];
    e.kinetic += 0.5 * p_.mass[i] * (vx * vx + vy * vy) + 0.5 * p_.inertia[i] * w * w;
    e.damping += p_.damping_work[i];
  }
  // Order: forming contacts, wall contacts, bonds (as body_stiffness).
  auto strain = [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::int32_t i = set.first[k], j = set.second[k];
      const double gap = std::hypot(branch_x(i, j), p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
      e.strain += M::strain_energy(set.state[k], gap, set.fn_out[k]);
    }
  };
  strain(neighbour_set());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    if (wc_fn_out_[k] == 0.0) continue;
    const Wall& wl = walls_[wc_wall_[k]];
    double qx, qy;
    closest_on_segment(wl, p_.x[wc_ball_[k]], p_.y[wc_ball_[k]], qx, qy);
    const double gap = std::hypot(qx - p_.x[wc_ball_[k]], qy - p_.y[wc_ball_[k]]) - p_.r[wc_ball_[k]];
    const double fns = gap < 0.0 ? -wc_kn_[k] * gap : 0.0;
    e.strain += 0.5 * fns * fns / wc_kn_[k] + 0.5 * wc_fs_[k] * wc_fs_[k] / wc_ks_[k];
  }
  each_bond_set(strain);
  e.slip = dropped_slip_work_;
  auto slip = [&](const auto& set) {
    for (const auto& st : set.state) e.slip += std::decay_t<decltype(set)>::Model::slip_work(st);
  };
  slip(neighbour_set());
  for (double v : wc_slip_work_) e.slip += v;
  each_bond_set(slip);
  e.dashpot = dashpot_work_;
  for (const auto& wl : walls_) e.boundary_work += wl.work;
  return e;
}

void Simulation::restart_clock_and_work() {
  for (auto& c : cracks_) c.time -= time_;
  time_ = 0.0;
  for (auto* v : {&p_.damping_work, &wc_slip_work_}) std::fill(v->begin(), v->end(), 0.0);
  each_set([](auto& set) {
    for (auto& st : set.state) std::decay_t<decltype(set)>::Model::reset_work(st);
  });
  dropped_slip_work_ = dashpot_work_ = 0.0;
  for (auto& wl : walls_) wl.work = 0.0;
}

}  // namespace creepdem::dem
