#pragma once
// Linear parallel-bond model (Potyondy & Cundall 2004, Int J Rock Mech Min Sci 41:1329-1364,
// section 2.2; PFC "linearpbond"), 2D, unit thickness t.
//
// Two parts act in parallel at the contact point x_c:
// - a linear part: no-tension normal spring kn and shear spring ks [N/m] (deformability method:
//   kn = E* 2 min(R1,R2) t / (R1+R2), ks = kn/kappa*), the shear force capped by the friction
//   law (rpt/friction_laws.hpp, so rate-process friction reaches it);
// - the bond: a cemented interface of radius R_bar = lambda_bar min(R1,R2), area A = 2 R_bar t
//   and moment of inertia I = (2/3) R_bar^3 t, with stiffnesses per area kn_bar = E_bar/(R1+R2)
//   and ks_bar = kn_bar/kappa_bar [Pa/m]. It carries
//     F_n_bar = -kn_bar A g_s        (compression positive, g_s the gap change since bonding)
//     dF_s_bar = -ks_bar A dU_s      (incremental, as the linear shear spring)
//     M_bar = -kn_bar I theta_b      (on ball 2; theta_b = rotation of ball 2 minus ball 1)
//   and breaks (for good) when (P&C 2004 eq. 10 and 11; PFC 5 pb shear strength)
//     sigma_max = -F_n_bar/A + |M_bar| R_bar/I  >  sigma_c_bar           (tension)
//     tau_max   = |F_s_bar|/A  >  c_bar + (F_n_bar/A) tan(phi_bar)       (shear)
// Both parts start stress-free at installation: the geometry then is the reference (g_r), as
// for the flat joint. Stress corrosion (dem/stress_corrosion.hpp, Potyondy 2007's model for
// parallel bonds) lowers sigma_c_bar under sigma_max and c_bar in proportion.
// Sign conventions: dem/conventions.hpp. Verified in tests/dem/parallel_bond_test.cpp.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/contact_models/contact_model.hpp"
#include "dem/conventions.hpp"

namespace creepdem::dem {

struct ParallelBondParams {           // [contacts.parallel_bond]
  double effective_modulus = 0;       // E* of the linear part [Pa]
  double stiffness_ratio = 1;         // kappa* = kn/ks of the linear part
  double bond_effective_modulus = 0;  // E_bar [Pa]: kn_bar = E_bar/(R1+R2)
  double bond_stiffness_ratio = 1;    // kappa_bar = kn_bar/ks_bar
  double tensile_strength = 0;        // sigma_c_bar [Pa]
  double cohesion = 0;                // c_bar [Pa]
  double friction_angle = 0;          // phi_bar [rad]; 0 = P&C 2004's constant shear strength
  double radius_multiplier = 1;       // lambda_bar: R_bar = lambda_bar min(R1,R2)
  [[nodiscard]] std::vector<std::string> validate() const;
};

struct ParallelBondState {          // per contact; small members last (contact_model.hpp)
  double reference_gap = 0;         // g_r: gap at installation [m]
  double bend_rotation = 0;         // theta_b since installation [rad]
  double radius = 0;                // R_bar [m]
  double kn = 0, ks = 0;            // linear part [N/m]
  double bond_kn = 0, bond_ks = 0;  // kn_bar, ks_bar [Pa/m]
  double tensile_strength = 0, cohesion = 0, tan_friction_angle = 0;
  double shear_force = 0;       // linear part's shear spring [N]
  double bond_shear_force = 0;  // F_s_bar [N]
  double slip_work = 0;         // sliding work of the linear part [J]
  std::uint8_t bonded = 0;
};

// Section properties of the bond (2D, unit thickness), for every state with a bond radius
// (the parallel bond's and the viscous bond's).
template <class S>
[[nodiscard]] inline double bond_area(const S& s) noexcept {
  return 2.0 * s.radius * kThickness;  // A = 2 R_bar t
}
template <class S>
[[nodiscard]] inline double bond_inertia(const S& s) noexcept {
  return 2.0 / 3.0 * s.radius * s.radius * s.radius * kThickness;  // I = (2/3) R_bar^3 t
}

// The parallel-bond parameter checks, with messages naming `<model>.<key>` (the viscous bond
// shares these parameters).
[[nodiscard]] std::vector<std::string> validate_parallel_bond(const ParallelBondParams& p,
                                                              const char* model);

// The linear part of a bonded contact (parallel and viscous bond): a no-tension normal spring
// and a shear spring that slides through the friction law. Writes the normal and shear force.
template <class S, class Law>
inline void bond_linear_part(S& s, const Law& law, const PairFrame& f, double gs, double d_shear,
                             const ContactStepContext& c, PairResult& r) noexcept {
  const double dt = c.dt;
  if (gs < 0.0) {
    const double fn = -s.kn * gs;
    const double trial = s.shear_force - s.ks * d_shear;
    const auto u = law.update(trial, fn, std::fabs(f.ds_dot), s.ks, dt);
    if (c.track_energy && s.ks > 0.0)
      s.slip_work +=
          std::fabs(0.5 * (u.shear_force + s.shear_force) * (trial - u.shear_force) / s.ks);
    s.shear_force = u.shear_force;
    r.normal_force = fn;
    r.shear_force = u.shear_force;
  } else {
    s.shear_force = 0.0;  // open: no shear history survives separation
  }
}

// Bond failure (P&C 2004 eq. 10 and 11; PFC 5 pb shear strength) of the bond forces fn_b
// (compression positive), fs_b and m_b: the break bits of PairResult (0 = intact). sigma gets
// sigma_max, the largest tensile stress on the section.
template <class S>
[[nodiscard]] inline std::uint8_t bond_failure(const S& s, double fn_b, double fs_b, double m_b,
                                               double a, double i, double& sigma) noexcept {
  sigma = -fn_b / a + std::fabs(m_b) * s.radius / i;  // tension positive
  if (sigma > s.tensile_strength) return 1;
  if (std::fabs(fs_b) / a > s.cohesion + fn_b / a * s.tan_friction_angle) return 1 << 4;
  return 0;
}

// Stress corrosion of an intact bond (Potyondy 2007): sigma_c_bar falls under sigma_max, c_bar
// in proportion.
template <class S>
inline void bond_corrosion(S& s, const ContactStepContext& c, double sigma) noexcept {
  if (!c.corrosion.enabled) return;
  const double s_new = corroded_strength(c.corrosion, s.tensile_strength, sigma, c.dt);
  if (s_new != s.tensile_strength) {
    s.cohesion *= s.tensile_strength > 0.0 ? s_new / s.tensile_strength : 0.0;
    s.tensile_strength = s_new;
  }
}

// The bond's elastic forces into r, unless they exceed its strength: then the bond breaks
// (r.breaks; no bond force this step). Corrosion acts on a bond that holds.
template <class S>
inline void apply_bond_forces(S& s, const ContactStepContext& c, double fn_b, double fs_b,
                              double m_b, double a, double i, PairResult& r) noexcept {
  double sigma = 0.0;
  if (const std::uint8_t b = bond_failure(s, fn_b, fs_b, m_b, a, i, sigma)) {
    s.bonded = 0;
    s.bond_shear_force = 0.0;
    r.breaks = b;
    return;
  }
  s.bond_shear_force = fs_b;
  r.normal_force += fn_b;
  r.shear_force += fs_b;
  r.moment = m_b;
  bond_corrosion(s, c, sigma);
}

// Strain energy of a bonded contact: the linear part, and the bond springs at elastic opening
// en, rotation th (the parallel bond: en = g_s, th = theta_b).
template <class S>
[[nodiscard]] inline double bond_strain_energy(const S& s, double gs, double en,
                                               double th) noexcept {
  double w = gs < 0.0 ? 0.5 * s.kn * gs * gs : 0.0;
  if (s.ks > 0.0) w += 0.5 * s.shear_force * s.shear_force / s.ks;
  if (s.bonded != 0) {
    const double a = bond_area(s), i = bond_inertia(s);
    w += 0.5 * s.bond_kn * a * en * en + 0.5 * s.bond_kn * i * th * th;
    if (s.bond_ks > 0.0) w += 0.5 * s.bond_shear_force * s.bond_shear_force / (s.bond_ks * a);
  }
  return w;
}

// Time-step stiffness of a bonded contact (linear part plus the bond's elastic stiffness).
template <class S>
[[nodiscard]] inline BodyStiffness bond_stiffness(const S& s) noexcept {
  if (s.bonded == 0) return {s.kn + s.ks, 0.0, s.ks};
  const double a = bond_area(s);
  return {s.kn + s.ks + (s.bond_kn + s.bond_ks) * a, s.bond_kn * bond_inertia(s),
          s.ks + s.bond_ks * a};
}

struct ParallelBondContact {
  static constexpr std::string_view kName = "parallel_bond";
  static constexpr std::string_view kArchiveKey = "parallel_bonds";
  using Params = ParallelBondParams;
  using State = ParallelBondState;
  static constexpr bool kFormsOnContact = false, kActiveAtAnyGap = true;
  static constexpr bool kHasMoment = true, kHasDashpots = false;
  static constexpr int kMaxParts = 1;
  static constexpr auto kStateFields =
      std::tuple{field("reference_gap", &State::reference_gap, "m"),
                 field("bend_rotation", &State::bend_rotation, "rad"),
                 field("radius", &State::radius, "m"),
                 field("kn", &State::kn, "N/m"),
                 field("ks", &State::ks, "N/m"),
                 field("bond_kn", &State::bond_kn, "Pa/m"),
                 field("bond_ks", &State::bond_ks, "Pa/m"),
                 field("tensile_strength", &State::tensile_strength, "Pa"),
                 field("cohesion", &State::cohesion, "Pa"),
                 field("tan_friction_angle", &State::tan_friction_angle),
                 field("shear_force", &State::shear_force, "N"),
                 field("bond_shear_force", &State::bond_shear_force, "N"),
                 field("slip_work", &State::slip_work, "J"),
                 field("bonded", &State::bonded)};
  static constexpr auto kParamFields =
      std::tuple{field("effective_modulus", &Params::effective_modulus, "Pa"),
                 field("stiffness_ratio", &Params::stiffness_ratio),
                 field("bond_effective_modulus", &Params::bond_effective_modulus, "Pa"),
                 field("bond_stiffness_ratio", &Params::bond_stiffness_ratio),
                 field("tensile_strength", &Params::tensile_strength, "Pa"),
                 field("cohesion", &Params::cohesion, "Pa"),
                 field("friction_angle", &Params::friction_angle, "rad"),
                 field("radius_multiplier", &Params::radius_multiplier)};

  // Every pair the hybrid assignment gives a bond is bonded (uniform01 is not needed).
  [[nodiscard]] static State install(const Params& p, double r1, double r2, double gap,
                                     double uniform01);
  [[nodiscard]] static bool keep(const State& s, double gap, double skin) noexcept {
    return s.bonded != 0 || !(gap - s.reference_gap > skin);
  }

  template <class Law>
  [[nodiscard]] static PairResult update(State& s, const Params&, const Law& law,
                                         const PairMotion& m,
                                         const ContactStepContext& c) noexcept {
    const PairFrame& f = m.frame;
    const double dt = c.dt;
    const double gs = f.gap - s.reference_gap;
    const double d_shear = f.ds_dot * dt;
    s.bend_rotation += (m.w2 - m.w1) * dt;
    PairResult r{0.0, 0.0, 0.0, 0.0, 0};
    bond_linear_part(s, law, f, gs, d_shear, c, r);
    if (s.bonded == 0) return r;
    const double a = bond_area(s), i = bond_inertia(s);
    const double fn_b = -s.bond_kn * a * gs;
    const double fs_b = s.bond_shear_force - s.bond_ks * a * d_shear;
    const double m_b = -s.bond_kn * i * s.bend_rotation;
    apply_bond_forces(s, c, fn_b, fs_b, m_b, a, i, r);
    return r;
  }

  [[nodiscard]] static BodyStiffness stiffness(const State& s) noexcept {
    return bond_stiffness(s);
  }
  [[nodiscard]] static double strain_energy(const State& s, double gap, double) noexcept {
    const double gs = gap - s.reference_gap;
    return bond_strain_energy(s, gs, gs, s.bend_rotation);
  }
  [[nodiscard]] static bool carries_load(const State& s, double fn) noexcept {
    return fn != 0.0 || s.bonded != 0;
  }
  [[nodiscard]] static int bonded_parts(const State& s) noexcept { return s.bonded != 0 ? 1 : 0; }
  [[nodiscard]] static double slip_work(const State& s) noexcept { return s.slip_work; }
  static void reset_work(State& s) noexcept { s.slip_work = 0.0; }
  [[nodiscard]] static int parts(const State&) noexcept { return 1; }
  [[nodiscard]] static PartGeometry part_geometry(const State& s, int) noexcept {
    return {0.0, 2.0 * s.radius};
  }
};

}  // namespace creepdem::dem
