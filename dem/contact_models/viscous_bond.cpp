#include "dem/contact_models/viscous_bond.hpp"

#include <algorithm>

namespace creepdem::dem {

std::vector<std::string> ViscousBondParams::validate() const {
  std::vector<std::string> v = validate_parallel_bond(*this, "viscous_bond");
  auto bad = [&](const char* key, double value, const char* rule) {
    v.push_back(std::string("viscous_bond.") + key + " = " + format_value(value) + ": must be " +
                rule);
  };
  auto rate = [&](const char* key, double value) {
    if (!(std::isfinite(value) && value >= 0.0)) bad(key, value, "finite and >= 0");
  };
  auto stress = [&](const char* key, double value) {
    if (!(std::isfinite(value) && value > 0.0)) bad(key, value, "finite and > 0");
  };
  // n >= 1 keeps the implicit step's function convex (norton_maxwell_step); Norton exponents
  // of rock and salt lie in [1, 10].
  auto exponent = [&](const char* key, double value) {
    if (!(value >= 1.0 && value <= 20.0)) bad(key, value, "in [1, 20]");
  };
  rate("normal_creep_rate", normal_creep_rate);
  stress("normal_reference_stress", normal_reference_stress);
  exponent("normal_creep_exponent", normal_creep_exponent);
  rate("shear_creep_rate", shear_creep_rate);
  stress("shear_reference_stress", shear_reference_stress);
  exponent("shear_creep_exponent", shear_creep_exponent);
  return v;
}

double norton_maxwell_step(double b, double c, double n) noexcept {
  if (b == 0.0 || c == 0.0) return b;
  if (n == 1.0) return b / (1.0 + c);
  const double ab = std::fabs(b);
  const double q = c * std::pow(ab, n - 1.0);
  if (!(q <= 1e300))
    return std::copysign(ab * std::pow(q, -1.0 / n), b);  // y = q^(-1/n) to < 1e-100
  double y = q > 1.0 ? std::pow(q, -1.0 / n) : 1.0;
  for (int k = 0; k < 200; ++k) {
    const double yn1 = std::pow(y, n - 1.0);
    const double step = (y + q * yn1 * y - 1.0) / (1.0 + n * q * yn1);
    if (!(step > 0.0)) break;  // at the root to rounding
    y -= step;
    if (step <= 4.0 * 2.220446049250313e-16 * y) break;
  }
  return std::copysign(ab * y, b);
}

ViscousBondState ViscousBondContact::install(const Params& p, double r1, double r2, double gap,
                                             double u01) {
  throw_if_invalid("viscous-bond parameters", p.validate());
  const ParallelBondState e = ParallelBondContact::install(p, r1, r2, gap, u01);
  State s;
  s.reference_gap = e.reference_gap;
  s.bend_rotation = e.bend_rotation;
  s.radius = e.radius;
  s.kn = e.kn;
  s.ks = e.ks;
  s.bond_kn = e.bond_kn;
  s.bond_ks = e.bond_ks;
  s.tensile_strength = e.tensile_strength;
  s.cohesion = e.cohesion;
  s.tan_friction_angle = e.tan_friction_angle;
  s.bonded = e.bonded;
  s.normal_creep_rate = p.normal_creep_rate;
  s.normal_reference_stress = p.normal_reference_stress;
  s.normal_creep_exponent = p.normal_creep_exponent;
  s.shear_creep_rate = p.shear_creep_rate;
  s.shear_reference_stress = p.shear_reference_stress;
  s.shear_creep_exponent = p.shear_creep_exponent;
  return s;
}

}  // namespace creepdem::dem
