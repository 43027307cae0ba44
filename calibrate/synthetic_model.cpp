#include "calibrate/synthetic_model.hpp"
#include "calibrate/splitmix.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace creepdem::calibrate {

namespace {

// Box-Muller standard normal from one hash.
double normal(std::uint64_t h) {
  const double u1 = unit_uniform(splitmix64(h)), u2 = unit_uniform(splitmix64(h ^ 0x5bd1e995ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double get(const std::map<std::string, double>& p, const char* k, double d) {
  const auto it = p.find(k);
  return it == p.end() ? d : it->second;
}

}  // namespace

std::map<std::string, double> SyntheticRockModel::smooth(
    const std::map<std::string, double>& p) const {
  const double e_star = get(p, "effective_modulus", 30e9);
  const double c = get(p, "cohesion", 10e6);
  const double st = get(p, "tensile_strength", 3e6);
  const double g = get(p, "control_gap", 1e-5);
  const double ratio = s_.ratio_max * (1.0 - std::exp(-std::max(g, 0.0) / s_.gap_scale));
  const double a = s_.cohesion_exponent;
  std::map<std::string, double> r;
  r["lm_to_fj_ratio"] = ratio;
  r["youngs_modulus"] = s_.modulus_factor * e_star * (1.0 - s_.softening * ratio);
  r["peak_stress"] = s_.strength_factor * std::pow(c, a) * std::pow(st, 1.0 - a) *
                     (1.0 - 0.8 * ratio) * std::pow(e_star / 30e9, 0.05);
  r["tensile_strength_macro"] = s_.tensile_factor * st * (1.0 - 0.5 * ratio);
  r["ucs_to_bts_ratio"] = r["peak_stress"] / r["tensile_strength_macro"];
  return r;
}

Evaluation SyntheticRockModel::evaluate(const std::map<std::string, double>& p,
                                        std::uint64_t seed) {
  Evaluation e;
  if (get(p, "control_gap", 1e-5) > s_.collapse_above_gap) {
    e.feasible = false;
    e.note = "specimen collapsed under its confinement";
    return e;
  }
  e.responses = smooth(p);
  // Three parts, like a DEM specimen: a per-specimen offset, a smooth parameter-dependent wobble
  // (which bonds break first), and a rough part that changes with every parameter bit.
  std::uint64_t bits = splitmix64(seed);
  for (const auto& [k, v] : p) bits = splitmix64(bits ^ std::bit_cast<std::uint64_t>(v));
  std::uint64_t k = 0;
  for (auto& [name, v] : e.responses) {
    ++k;
    const std::uint64_t hs = splitmix64(seed * 0x100000001b3ull + k);
    double phase = 2.0 * std::numbers::pi * unit_uniform(hs);
    double arg = phase;
    std::uint64_t j = 0;
    for (const auto& [pk, pv] : p) {
      ++j;
      const double w = 0.5 + unit_uniform(splitmix64(hs + j));  // cycles per decade
      arg += 2.0 * std::numbers::pi * w * std::log10(std::max(std::abs(pv), 1e-12));
    }
    const double z = 0.6 * normal(hs ^ 0xabcdefull) + 0.6 * std::sqrt(2.0) * std::sin(arg) +
                     0.4 * normal(bits + k);
    // Variance 0.36 + 0.36 + 0.16 = 0.88 (sin^2 averages 1/2): scale to unit standard deviation.
    const double zn = z / std::sqrt(0.88);
    if (name == "lm_to_fj_ratio")
      v = std::max(0.0, v + s_.ratio_noise * zn);
    else
      v *= 1.0 + s_.noise * zn;
  }
  e.responses["ucs_to_bts_ratio"] =
      e.responses["peak_stress"] / e.responses["tensile_strength_macro"];
  return e;
}

std::string SyntheticRockModel::cache_identity() const {
  char b[512];
  std::snprintf(b, sizeof b,
                "synthetic-rock-1 k=%.17g s=%.17g b=%.17g a=%.17g rm=%.17g g=%.17g t=%.17g n=%.17g "
                "rn=%.17g cg=%.17g",
                s_.modulus_factor, s_.softening, s_.strength_factor, s_.cohesion_exponent,
                s_.ratio_max, s_.gap_scale, s_.tensile_factor, s_.noise, s_.ratio_noise,
                s_.collapse_above_gap);
  return b;
}

std::vector<ParameterInfo> SyntheticRockModel::parameters() const {
  return {{"effective_modulus", "Pa", 0.0},
          {"cohesion", "Pa", 0.0},
          {"tensile_strength", "Pa", 0.0},
          {"control_gap", "m", 0.0}};
}

std::vector<ResponseInfo> SyntheticRockModel::responses() const {
  return {{"youngs_modulus", "Pa"},
          {"peak_stress", "Pa"},
          {"lm_to_fj_ratio", ""},
          {"tensile_strength_macro", "Pa"},
          {"ucs_to_bts_ratio", ""}};
}

}  // namespace creepdem::calibrate
