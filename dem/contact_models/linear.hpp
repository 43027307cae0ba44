#pragma once
// Linear contact model (PFC "linear"; docs/physics.md section 1): a no-tension normal spring, an
// incremental shear spring capped by the friction law, optional normal/shear dashpots, no
// moment. Stiffness by the deformability method (Potyondy & Cundall 2004; PFC emod/kratio):
// kn = E* A / L with A = 2 min(R1,R2) t, L = R1 + R2 (ball-wall: A = 2 R1 t, L = R1),
// ks = kn / kappa*; or explicit kn, ks.
#include <cmath>
#include <string>
#include <vector>

#include "dem/contact_models/contact_model.hpp"
#include "dem/conventions.hpp"

namespace creepdem::dem {

struct LinearParams {
  double effective_modulus = 0.0;     // E* [Pa]; used when normal_stiffness == 0
  double stiffness_ratio = 1.0;       // kappa* = kn/ks
  double normal_stiffness = 0.0;      // explicit kn [N/m]; 0 = deformability method
  double shear_stiffness = 0.0;       // explicit ks [N/m]; with explicit kn only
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
  double gap;     // [m], negative = overlap
  double dn_dot;  // relative normal velocity, positive opening [m/s]
  double ds_dot;  // relative shear velocity along t [m/s]
  double dt;      // [s]
};

struct LinearResult {
  double normal_force;  // total (spring + dashpot), compression positive [N]
  double shear_force;   // total along t [N]
  double spring_shear;  // new shear spring force (the history) [N]
  double slip_work;     // energy dissipated by sliding in this step [J]
  double dashpot_work;  // energy dissipated by the dashpots in this step [J]
  bool slipping;
};

// One LM update (docs/physics.md 1.3, absolute normal mode). `fs_spring` is the stored shear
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
    r.slip_work =
        std::fabs(0.5 * (upd.shear_force + fs_spring) * (fs_trial - upd.shear_force) / ks);
  if (p.normal_damping_ratio <= 0.0 && p.shear_damping_ratio <= 0.0) return r;
  double fn_d = 0.0, fs_d = 0.0;
  if (p.normal_damping_ratio > 0.0) {
    fn_d = -2.0 * p.normal_damping_ratio * std::sqrt(mass * kn) * k.dn_dot;
    if (p.dashpot_no_tension && fn + fn_d < 0.0) fn_d = -fn;
  }
  if (p.shear_damping_ratio > 0.0 && !upd.slipping)
    fs_d = -2.0 * p.shear_damping_ratio * std::sqrt(mass * ks) * k.ds_dot;
  r.dashpot_work =
      -(fn_d * k.dn_dot + fs_d * k.ds_dot) * k.dt;  // power of F_d on the relative motion
  r.normal_force = fn + fn_d;
  r.shear_force = upd.shear_force + fs_d;
  return r;
}

// Per-contact history of a ball-ball linear contact (small members last: contact_model.hpp).
struct LinearState {
  double kn = 0, ks = 0;  // [N/m], from the radii at the last neighbour rebuild
  double fs = 0;          // shear spring force (the history) [N]
  double slip_work = 0;   // accumulated sliding work [J]
  double rgap = 0;        // reference gap g_r <= 0 [m] (PFC rgap); 0 unless made stress-free
};

// The linear model through the contact-model interface: contacts form when balls come within
// the neighbour skin and are released when they separate.
struct LinearContact {
  static constexpr std::string_view kName = "linear";
  static constexpr std::string_view kArchiveKey = "pairs";
  using Params = LinearParams;
  using State = LinearState;
  static constexpr bool kFormsOnContact = true, kActiveAtAnyGap = false;
  static constexpr bool kHasMoment = false, kHasDashpots = true;
  static constexpr int kMaxParts = 0;
  static constexpr auto kStateFields = std::tuple{
      field("kn", &State::kn, "N/m"), field("ks", &State::ks, "N/m"), field("fs", &State::fs, "N"),
      field("slip_work", &State::slip_work, "J"), field("rgap", &State::rgap, "m")};
  static constexpr auto kParamFields =
      std::tuple{field("effective_modulus", &Params::effective_modulus, "Pa"),
                 field("stiffness_ratio", &Params::stiffness_ratio),
                 field("normal_stiffness", &Params::normal_stiffness, "N/m"),
                 field("shear_stiffness", &Params::shear_stiffness, "N/m"),
                 field("normal_damping_ratio", &Params::normal_damping_ratio),
                 field("shear_damping_ratio", &Params::shear_damping_ratio),
                 field("dashpot_no_tension", &Params::dashpot_no_tension)};

  [[nodiscard]] static State form(const Params& p, double r1, double r2) noexcept {
    State s;
    rebuild(s, p, r1, r2);
    return s;
  }
  static void rebuild(State& s, const Params& p, double r1, double r2) noexcept {
    s.kn = p.kn_ball_ball(r1, r2);
    s.ks = p.ks_from_kn(s.kn);
  }
  [[nodiscard]] static bool has_history(const State& s) noexcept {
    return s.fs != 0.0 || s.rgap != 0.0;
  }
  static void release(State& s) noexcept {  // separated: shear history and reference gap go
    s.fs = 0.0;
    s.rgap = 0.0;
  }

  template <class Law>
  [[nodiscard]] static PairResult update(State& s, const Params& p, const Law& law,
                                         const PairMotion& m,
                                         const ContactStepContext& c) noexcept {
    const LinearKinematics kin{m.frame.gap - s.rgap, m.frame.dn_dot, m.frame.ds_dot, c.dt};
    const double mc = p.has_dashpots() ? m.m1 * m.m2 / (m.m1 + m.m2) : 0.0;
    const LinearResult res = update_linear(s.fs, s.kn, s.ks, p, law, kin, mc, c.track_energy);
    s.fs = res.spring_shear;
    if (c.track_energy) s.slip_work += res.slip_work;
    return {res.normal_force, res.shear_force, 0.0, res.dashpot_work, 0};
  }

  [[nodiscard]] static BodyStiffness stiffness(const State& s) noexcept {
    return {s.kn + s.ks, 0.0, s.ks};
  }
  // Spring energy of an active contact (the dashpot part of the normal force is not stored).
  [[nodiscard]] static double strain_energy(const State& s, double gap, double fn) noexcept {
    if (fn == 0.0) return 0.0;
    const double gs = gap - s.rgap;
    const double fns = gs < 0.0 ? -s.kn * gs : 0.0;
    return 0.5 * fns * fns / s.kn + 0.5 * s.fs * s.fs / s.ks;
  }
  [[nodiscard]] static bool carries_load(const State&, double fn) noexcept { return fn != 0.0; }
  [[nodiscard]] static int bonded_parts(const State&) noexcept { return 0; }
  [[nodiscard]] static double slip_work(const State& s) noexcept { return s.slip_work; }
  static void reset_work(State& s) noexcept { s.slip_work = 0.0; }
  [[nodiscard]] static int parts(const State&) noexcept { return 0; }
  [[nodiscard]] static PartGeometry part_geometry(const State&, int) noexcept { return {0.0, 0.0}; }
};

}  // namespace creepdem::dem
