#pragma once
// Linear contact model (PFC "linear"; physics.md section 1): a no-tension normal spring, an
// incremental shear spring capped by the friction law, optional normal/shear dashpots, no
// moment. Stiffness by the deformability method (Potyondy & Cundall 2004; PFC emod/kratio):
// kn = E* A / L with A = 2 min(R1,R2) t, L = R1 + R2 (ball-wall: A = 2 R1 t, L = R1),
// ks = kn / kappa*; or explicit kn, ks.
#include <cmath>
#include <string>
#include <vector>

#include "dem/conventions.hpp"

namespace creepdem::dem {

struct LinearParams {
  double effective_modulus = 0.0;  // E* [Pa]; used when normal_stiffness == 0
  double stiffness_ratio = 1.0;    // kappa* = kn/ks
  double normal_stiffness = 0.0;   // explicit kn [N/m]; 0 = deformability method
  double shear_stiffness = 0.0;    // explicit ks [N/m]; with explicit kn only
  double normal_damping_ratio = 0.0;  // beta_n, fraction of critical
  double shear_damping_ratio = 0.0;   // beta_s
  // PFC dp_mode 1: the normal dashpot may not make the total normal force tensile.
  bool dashpot_no_tension = true;

  [[nodiscard]] std::vector<std::string> validate(const std::string& prefix = "linear") const;
  [[nodiscard]] bool explicit_stiffness() const { return normal_stiffness > 0.0; }
  [[nodiscard]] double kn_ball_ball(double r1, double r2) const {
    if (explicit_stiffness()) return normal_stiffness;
    return effective_modulus * 2.0 * std::fmin(r1, r2) * kThickness / (r1 + r2);
  }
  [[nodiscard]] double kn_ball_wall(double r) const {
    if (explicit_stiffness()) return normal_stiffness;
    return effective_modulus * 2.0 * r * kThickness / r;
  }
  [[nodiscard]] double ks_from_kn(double kn) const {
    if (explicit_stiffness()) return shear_stiffness;
    return kn / stiffness_ratio;
  }
  [[nodiscard]] bool has_dashpots() const {
    return normal_damping_ratio > 0.0 || shear_damping_ratio > 0.0;
  }
};

// Inputs of one LM update: the geometry and relative motion at the contact point.
struct LinearKinematics {
  double gap;       // [m], negative = overlap
  double dn_dot;    // relative normal velocity, positive opening [m/s]
  double ds_dot;    // relative shear velocity along t [m/s]
  double dt;        // [s]
};

struct LinearResult {
  double normal_force;   // total (spring + dashpot), compression positive [N]
  double shear_force;    // total along t [N]
  double spring_shear;   // new shear spring force (the history) [N]
  double slip_work;      // energy dissipated by sliding in this step [J]
  double dashpot_work;   // energy dissipated by the dashpots in this step [J]
  bool slipping;
};

// One LM update (physics.md 1.3, absolute normal mode). `fs_spring` is the stored shear
// history; `mass` is the contact's effective mass for the dashpots.
// `mass` is only read when dashpots are on; slip work is only computed when `want_work`.
template <class Law>
[[nodiscard]] inline LinearResult update_linear(double fs_spring, double kn, double ks,
                                                const LinearParams& p, const Law& law,
                                                const LinearKinematics& k, double mass,
                                                bool want_work = true) noexcept {
  LinearResult r{0.0, 0.0, 0.0, 0.0, 0.0, false};
  if (k.gap >= 0.0) return r;  // inactive: no force, shear history released
  const double fn = -kn * k.gap;
  const double fs_trial = fs_spring - ks * k.ds_dot * k.dt;
  const auto upd = law.update(fs_trial, fn, std::fabs(k.ds_dot), ks, k.dt);
  r.spring_shear = upd.shear_force;
  r.slipping = upd.slipping;
  r.normal_force = fn;
  r.shear_force = upd.shear_force;
  // Work of the slider: force times the part of the shear increment the spring did not store.
  if (want_work)
    r.slip_work = std::fabs(0.5 * (upd.shear_force + fs_spring) * (fs_trial - upd.shear_force) / ks);
  if (p.normal_damping_ratio <= 0.0 && p.shear_damping_ratio <= 0.0) return r;
  double fn_d = 0.0, fs_d = 0.0;
  if (p.normal_damping_ratio > 0.0) {
    fn_d = -2.0 * p.normal_damping_ratio * std::sqrt(mass * kn) * k.dn_dot;
    if (p.dashpot_no_tension && fn + fn_d < 0.0) fn_d = -fn;
  }
  if (p.shear_damping_ratio > 0.0 && !upd.slipping)
    fs_d = -2.0 * p.shear_damping_ratio * std::sqrt(mass * ks) * k.ds_dot;
  r.dashpot_work = -(fn_d * k.dn_dot + fs_d * k.ds_dot) * k.dt;  // power of F_d on the relative motion
  r.normal_force = fn + fn_d;
  r.shear_force = upd.shear_force + fs_d;
  return r;
}

}  // namespace creepdem::dem
