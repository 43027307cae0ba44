#include "dem/contact_models/flat_joint.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace creepdem::dem {
namespace {

std::string describe(const char* key, double value, const char* constraint) {
  std::ostringstream os;
  os.precision(9);
  os << "flat_joint." << key << " = " << value << ": must be " << constraint;
  return os.str();
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

// Energy of the normal springs on the segment [c - l/2, c + l/2]: (kn t / 2) * integral g^2,
// with g linear, integral g^2 = l*(g(c)^2 + theta^2 l^2/12) (docs/flat_joint.md eq. FJ-6).
double segment_energy(double kn, double theta, double g0, double c, double l) {
  const double gc = g0 - theta * c;
  return 0.5 * kn * kFlatJointThickness * l * (gc * gc + theta * theta * l * l / 12.0);
}

}  // namespace

std::vector<std::string> FlatJointParams::validate() const {
  std::vector<std::string> v;
  if (!finite_positive(effective_modulus))
    v.push_back(describe("effective_modulus", effective_modulus, "finite and > 0"));
  if (!finite_positive(stiffness_ratio))
    v.push_back(describe("stiffness_ratio", stiffness_ratio, "finite and > 0"));
  if (!finite_non_negative(tensile_strength))
    v.push_back(describe("tensile_strength", tensile_strength, "finite and >= 0"));
  if (!finite_non_negative(cohesion))
    v.push_back(describe("cohesion", cohesion, "finite and >= 0"));
  if (!(friction_angle >= 0.0 && friction_angle < 0.5 * std::numbers::pi))
    v.push_back(describe("friction_angle", friction_angle, "in [0, pi/2) rad"));
  if (!finite_positive(radius_multiplier))
    v.push_back(describe("radius_multiplier", radius_multiplier, "finite and > 0"));
  if (num_elements < 1 || num_elements > kMaxFlatJointElements)
    v.push_back(describe("num_elements", num_elements, "an integer in [1, 4]"));
  const bool b_ok = bonded_fraction >= 0.0 && bonded_fraction <= 1.0;
  const bool g_ok = gapped_fraction >= 0.0 && gapped_fraction <= 1.0;
  if (!b_ok) v.push_back(describe("bonded_fraction", bonded_fraction, "in [0, 1]"));
  if (!g_ok) v.push_back(describe("gapped_fraction", gapped_fraction, "in [0, 1]"));
  // The slit fraction is 1 - phi_B - phi_G (section 2.6); allow round-off of decimal inputs.
  if (b_ok && g_ok && bonded_fraction + gapped_fraction > 1.0 + 1e-12)
    v.push_back(describe("bonded_fraction + gapped_fraction", bonded_fraction + gapped_fraction,
                         "<= 1 (the slit fraction is the remainder)"));
  if (!finite_non_negative(initial_gap))
    v.push_back(describe("initial_gap", initial_gap, "finite and >= 0"));
  else if (g_ok && gapped_fraction > 0.0 && !(initial_gap > 0.0))
    v.push_back(describe("initial_gap", initial_gap,
                         "> 0 when gapped_fraction > 0 (a zero-gap gapped contact is a slit)"));
  return v;
}

FlatJointState install_flat_joint(const FlatJointParams& p, double r1, double r2, double gap,
                                  bool against_wall, double uniform01) {
  if (const auto errors = p.validate(); !errors.empty()) {
    std::string msg = "install_flat_joint: invalid parameters:";
    for (const auto& e : errors) msg += "\n  " + e;
    throw std::invalid_argument(msg);
  }
  if (!finite_positive(r1) || (!against_wall && !finite_positive(r2)))
    throw std::invalid_argument(
        describe("radius", finite_positive(r1) ? r2 : r1, "finite and > 0 (install_flat_joint)"));
  if (!std::isfinite(gap)) throw std::invalid_argument(describe("gap", gap, "finite"));
  if (!(uniform01 >= 0.0 && uniform01 < 1.0))
    throw std::invalid_argument(describe("uniform01", uniform01, "in [0, 1)"));

  FlatJointState s;
  s.reference_gap = gap;  // current geometry is stress-free (section 2.6)
  s.bend_rotation = 0.0;
  // Deformability method (section 2.2): kn = E*/L_c; R_fj = lambda*min(R1,R2) (section 2.1).
  const double lc = against_wall ? r1 : r1 + r2;
  const double rmin = against_wall ? r1 : std::min(r1, r2);
  s.half_length = p.radius_multiplier * rmin;
  s.kn = p.effective_modulus / lc;
  s.ks = s.kn / p.stiffness_ratio;
  s.tensile_strength = p.tensile_strength;
  s.cohesion = p.cohesion;
  s.tan_friction_angle = std::tan(p.friction_angle);
  s.num_elements = static_cast<std::uint8_t>(p.num_elements);

  if (uniform01 < p.bonded_fraction)
    s.type = FlatJointType::bonded;
  else if (uniform01 < p.bonded_fraction + p.gapped_fraction)
    s.type = FlatJointType::gapped;
  else
    s.type = FlatJointType::slit;
  for (int e = 0; e < s.num_elements; ++e) {
    s.bonded[e] = s.type == FlatJointType::bonded ? 1 : 0;
    s.element_gap[e] = s.type == FlatJointType::gapped ? p.initial_gap : 0.0;
    s.shear_force[e] = 0.0;
  }
  return s;
}

double element_centre(const FlatJointState& s, int e) noexcept {
  return -s.half_length + (e + 0.5) * element_length(s);
}

int count_bonded_elements(const FlatJointState& s) noexcept {
  int n = 0;
  for (int e = 0; e < s.num_elements; ++e) n += s.bonded[e] != 0 ? 1 : 0;
  return n;
}

FlatJointElementLoad element_load(const FlatJointState& s, int e, double gap) noexcept {
  const double g0 = gap - s.reference_gap + s.element_gap[e];
  const double xe = element_centre(s, e);
  const double le = element_length(s);
  return s.bonded[e] != 0 ? detail::segment_load(s.kn, s.bend_rotation, g0, xe, le)
                          : detail::unbonded_load(s.kn, s.bend_rotation, g0, xe, le);
}

double flat_joint_strain_energy(const FlatJointState& s, double gap) noexcept {
  const double le = element_length(s);
  const double kse = s.ks * le * kFlatJointThickness;
  const double theta = s.bend_rotation;
  double w = 0.0;
  for (int e = 0; e < s.num_elements; ++e) {
    const double g0 = gap - s.reference_gap + s.element_gap[e];
    const double xe = element_centre(s, e);
    if (s.bonded[e] != 0) {
      w += segment_energy(s.kn, theta, g0, xe, le);
    } else {
      double lo = 0.0, hi = 0.0;
      if (detail::closed_part(theta, g0, xe, le, lo, hi))
        w += segment_energy(s.kn, theta, g0, 0.5 * (lo + hi), hi - lo);
    }
    if (kse > 0.0) w += 0.5 * s.shear_force[e] * s.shear_force[e] / kse;
  }
  return w;
}

FlatJointStiffness flat_joint_stiffness(const FlatJointState& s) noexcept {
  // Upper bound: every element closed (bonded interface), section 2.2.
  const double a = 2.0 * s.half_length * kFlatJointThickness;
  const double l = 2.0 * s.half_length;
  const double i = kFlatJointThickness * l * l * l / 12.0;
  const double normal = s.kn * a;
  const double shear = s.ks * a;
  return {normal + shear, s.kn * i, normal, shear};
}

}  // namespace creepdem::dem
