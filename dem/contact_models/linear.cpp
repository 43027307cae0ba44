#include "dem/contact_models/linear.hpp"
#include "dem/stress_corrosion.hpp"

#include <sstream>

namespace creepdem::dem {

namespace {
std::string num(double v) { return format_value(v); }
}  // namespace

std::vector<std::string> LinearParams::validate(const std::string& prefix) const {
  std::vector<std::string> e;
  auto bad = [&](const char* key, double v, const char* rule) {
    e.push_back(prefix + "." + key + " = " + num(v) + ": must be " + rule);
  };
  if (explicit_stiffness()) {
    if (!std::isfinite(normal_stiffness)) bad("normal_stiffness", normal_stiffness, "finite");
    if (!(shear_stiffness >= 0.0) || !std::isfinite(shear_stiffness))
      bad("shear_stiffness", shear_stiffness, "finite and >= 0 with an explicit normal_stiffness");
  } else {
    if (!(effective_modulus > 0.0) || !std::isfinite(effective_modulus))
      bad("effective_modulus", effective_modulus, "> 0 (or give normal_stiffness)");
    if (!(stiffness_ratio > 0.0) || !std::isfinite(stiffness_ratio))
      bad("stiffness_ratio", stiffness_ratio, "> 0");
  }
  if (!(normal_damping_ratio >= 0.0 && normal_damping_ratio < 1.0))
    bad("normal_damping_ratio", normal_damping_ratio, "in [0, 1)");
  if (!(shear_damping_ratio >= 0.0 && shear_damping_ratio < 1.0))
    bad("shear_damping_ratio", shear_damping_ratio, "in [0, 1)");
  return e;
}

}  // namespace creepdem::dem

namespace creepdem::dem {

std::vector<std::string> StressCorrosionParams::validate() const {
  std::vector<std::string> e;
  if (!enabled) return e;
  if (!(rate >= 0.0) || !std::isfinite(rate))
    e.push_back("stress_corrosion.rate = " + num(rate) + ": must be finite and >= 0");
  if (!(exponent >= 0.0) || !std::isfinite(exponent))
    e.push_back("stress_corrosion.exponent = " + num(exponent) + ": must be finite and >= 0");
  if (!(activation_ratio >= 0.0 && activation_ratio < 1.0))
    e.push_back("stress_corrosion.activation_ratio = " + num(activation_ratio) +
                ": must be in [0, 1)");
  return e;
}

}  // namespace creepdem::dem
