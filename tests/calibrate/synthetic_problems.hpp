#pragma once
// Shared fixtures: the two synthetic calibration problems (other targets, other starts) and a
// model wrapper that counts calls.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "calibrate/synthetic_model.hpp"

namespace creepdem::calibrate::testing {

struct TargetValues {
  double youngs_modulus, peak_stress, lm_to_fj_ratio;
};

// A: a soft rock with a large LM share; B: a stiff, strong rock with few LM contacts.
inline constexpr TargetValues kProblemA{18e9, 35e6, 0.175};
inline constexpr TargetValues kProblemB{42e9, 110e6, 0.05};

// E*, c and g_c free, sigma_t tied to c (the seed's way of fixing the c/sigma_t trade-off).
inline CalibrationProblem tied_problem(const TargetValues& t) {
  CalibrationProblem p;
  p.parameters = {
      {"effective_modulus", 30e9, 1e9, 2e11, true, true},
      {"cohesion", 10e6, 1e5, 1e9, true, true},
      {"tensile_strength", 3e6, 1e5, 5e8, false, true},
      {"control_gap", 2e-5, 0.0, 1e-4, true, false},
  };
  p.ties = {{"tensile_strength", "cohesion", 0.3}};
  p.targets = {
      {"youngs_modulus", t.youngs_modulus, 1.0, 0.0, 0.0},
      {"peak_stress", t.peak_stress, 1.0, 0.0, 0.0},
      // Absolute 0.5-point tolerance; scale 0.1 so a 1-point miss weighs like a 10 % one.
      {"lm_to_fj_ratio", t.lm_to_fj_ratio, 1.0, 0.005, 0.1},
  };
  p.required_targets = {"youngs_modulus", "peak_stress", "lm_to_fj_ratio"};
  return p;
}

// All four free: sigma_peak alone cannot separate c and sigma_t.
inline CalibrationProblem untied_problem(const TargetValues& t) {
  CalibrationProblem p = tied_problem(t);
  p.ties.clear();
  p.parameters[2].free = true;
  return p;
}

// All four free plus the macroscopic tensile strength as the extra target.
inline CalibrationProblem extra_target_problem(const TargetValues& t, double tensile_macro) {
  CalibrationProblem p = untied_problem(t);
  p.targets.push_back({"tensile_strength_macro", tensile_macro, 1.0, 0.0, 0.0});
  return p;
}

class CountingModel final : public Model {
 public:
  explicit CountingModel(Model& inner) : inner_(inner) {}
  Evaluation evaluate(const std::map<std::string, double>& p, std::uint64_t seed) override {
    ++calls;
    return inner_.evaluate(p, seed);
  }
  std::string cache_identity() const override { return inner_.cache_identity(); }
  std::vector<ParameterInfo> parameters() const override { return inner_.parameters(); }
  std::vector<ResponseInfo> responses() const override { return inner_.responses(); }
  std::atomic<std::size_t> calls{0};

 private:
  Model& inner_;
};

inline CalibrationOptions quiet_options(const std::string& strategy) {
  CalibrationOptions o;
  o.strategy = strategy;
  o.specimen_seed = 7;
  o.max_evaluations = 60;
  return o;
}

}  // namespace creepdem::calibrate::testing
