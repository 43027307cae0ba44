// Energy bookkeeping: kinetic, strain, slip, dashpot, damping and boundary work.
#include "dem/simulation.hpp"

#include <cmath>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

Energy Simulation::energy() const {
  Energy e;
  // Leapfrog velocities lag the positions by half a step; advance them by dt/2 with the
  // current (undamped) forces so kinetic and strain energy refer to the same instant.
  const double h = 0.5 * integ_.dt();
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
  walls_.add_strain_energy(p_, e.strain);
  each_bond_set(strain);
  e.slip = dropped_slip_work_;
  auto slip = [&](const auto& set) {
    for (const auto& st : set.state) e.slip += std::decay_t<decltype(set)>::Model::slip_work(st);
  };
  slip(neighbour_set());
  walls_.add_slip_work(e.slip);
  each_bond_set(slip);
  e.dashpot = dashpot_work_;
  walls_.add_boundary_work(e.boundary_work);
  return e;
}

void Simulation::restart_clock_and_work() {
  for (auto& c : cracks_) c.time -= integ_.time();
  integ_.restart_clock();
  std::fill(p_.damping_work.begin(), p_.damping_work.end(), 0.0);
  walls_.reset_work();
  each_set([](auto& set) {
    for (auto& st : set.state) std::decay_t<decltype(set)>::Model::reset_work(st);
  });
  dropped_slip_work_ = dashpot_work_ = 0.0;
}

}  // namespace creepdem::dem
