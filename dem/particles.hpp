#pragma once
// Structure-of-arrays ball storage. Positions [m], velocities [m/s], spin [rad/s].
#include <cstdint>
#include <vector>

namespace creepdem::dem {

struct Particles {
  std::vector<double> x, y, vx, vy, w, theta, r, mass, inertia;
  std::vector<double> inv_mass, inv_inertia;       // inertial (possibly density-scaled) masses
  std::vector<double> fx, fy, torque;              // unbalanced force/moment of the last cycle
  std::vector<double> damping_work;                // cumulative local-damping dissipation [J]
  std::vector<double> ext_fx, ext_fy, ext_torque;  // applied external loads [N], [N m]
  std::vector<std::uint8_t> fixity;  // bit 0: translation fixed, bit 1: rotation fixed
  [[nodiscard]] std::size_t size() const { return x.size(); }
  // Every per-ball real array with its checkpoint name, in one place (checkpoint, restore,
  // renumbering); `self` is a Particles or a const Particles. fixity is the one non-real array.
  template <class Self, class F>
  static void each_real(Self& self, F&& f) {
    f("x", self.x);
    f("y", self.y);
    f("vx", self.vx);
    f("vy", self.vy);
    f("omega", self.w);
    f("theta", self.theta);
    f("r", self.r);
    f("mass", self.mass);
    f("inertia", self.inertia);
    f("inv_mass", self.inv_mass);
    f("inv_inertia", self.inv_inertia);
    f("fx", self.fx);
    f("fy", self.fy);
    f("torque", self.torque);
    f("damping_work", self.damping_work);
    f("ext_fx", self.ext_fx);
    f("ext_fy", self.ext_fy);
    f("ext_torque", self.ext_torque);
  }
};

}  // namespace creepdem::dem
