#include "dem/contact_models/parallel_bond.hpp"

#include <algorithm>
#include <numbers>

namespace creepdem::dem {

namespace {
bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

std::vector<std::string> ParallelBondParams::validate() const {
  return validate_parallel_bond(*this, "parallel_bond");
}

std::vector<std::string> validate_parallel_bond(const ParallelBondParams& p, const char* model) {
  const auto& [effective_modulus, stiffness_ratio, bond_effective_modulus, bond_stiffness_ratio,
               tensile_strength, cohesion, friction_angle, radius_multiplier] = p;
  std::vector<std::string> v;
  auto bad = [&](const char* key, double value, const char* rule) {
    v.push_back(std::string(model) + "." + key + " = " + format_value(value) + ": must be " + rule);
  };
  if (!finite_positive(effective_modulus))
    bad("effective_modulus", effective_modulus, "finite and > 0");
  if (!finite_positive(stiffness_ratio)) bad("stiffness_ratio", stiffness_ratio, "finite and > 0");
  if (!finite_positive(bond_effective_modulus))
    bad("bond_effective_modulus", bond_effective_modulus, "finite and > 0");
  if (!finite_positive(bond_stiffness_ratio))
    bad("bond_stiffness_ratio", bond_stiffness_ratio, "finite and > 0");
  if (!finite_non_negative(tensile_strength))
    bad("tensile_strength", tensile_strength, "finite and >= 0");
  if (!finite_non_negative(cohesion)) bad("cohesion", cohesion, "finite and >= 0");
  if (!(friction_angle >= 0.0 && friction_angle < 0.5 * std::numbers::pi))
    bad("friction_angle", friction_angle, "in [0, pi/2) rad");
  if (!finite_positive(radius_multiplier))
    bad("radius_multiplier", radius_multiplier, "finite and > 0");
  return v;
}

ParallelBondState ParallelBondContact::install(const Params& p, double r1, double r2, double gap,
                                               double) {
  throw_if_invalid("parallel-bond parameters", p.validate());
  if (!finite_positive(r1) || !finite_positive(r2))
    throw InputError("parallel_bond install: radii " + format_value(r1) + ", " + format_value(r2) +
                     ": must be finite and > 0");
  if (!std::isfinite(gap))
    throw InputError("parallel_bond install: gap = " + format_value(gap) + ": must be finite");
  State s;
  s.reference_gap = gap;  // the present geometry is stress-free
  const double rmin = std::min(r1, r2), l = r1 + r2;
  s.radius = p.radius_multiplier * rmin;
  s.kn =
      p.effective_modulus * 2.0 * rmin * kThickness / l;  // deformability method, as LinearParams
  s.ks = s.kn / p.stiffness_ratio;
  s.bond_kn = p.bond_effective_modulus / l;
  s.bond_ks = s.bond_kn / p.bond_stiffness_ratio;
  s.tensile_strength = p.tensile_strength;
  s.cohesion = p.cohesion;
  s.tan_friction_angle = std::tan(p.friction_angle);
  s.bonded = 1;
  return s;
}

}  // namespace creepdem::dem
