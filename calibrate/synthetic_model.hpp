#pragma once
// A cheap stand-in for the DEM compression test with the same structure, for tests, docs and
// dry runs of a study: E ~ E* f(ratio), sigma_peak ~ c^a sigma_t^(1-a) (so sigma_peak alone
// cannot separate c and sigma_t), LM-to-FJ ratio a monotone function of g_c only, and ~1 %
// deterministic noise that changes with the specimen seed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "calibrate/objective.hpp"

namespace creepdem::calibrate {

struct SyntheticRockSettings {
  double modulus_factor = 0.8;  // E = k E* (1 - softening * ratio)
  double softening = 0.6;
  double strength_factor =
      5.0;  // sigma_peak = b c^a sigma_t^(1-a) (1 - 0.8 ratio) (E*/30 GPa)^0.05
  double cohesion_exponent = 0.6;   // a
  double ratio_max = 0.4;           // ratio = ratio_max (1 - exp(-g_c / gap_scale))
  double gap_scale = 2e-5;          // m
  double tensile_factor = 0.7;      // tensile_strength_macro = k sigma_t (1 - 0.5 ratio)
  double noise = 0.01;              // total relative noise (standard deviation) per response
  double ratio_noise = 0.002;       // absolute noise of the ratio (fraction)
  double collapse_above_gap = 1.0;  // m; g_c above this: too few bonds, the specimen collapses
};

class SyntheticRockModel final : public Model {
 public:
  explicit SyntheticRockModel(SyntheticRockSettings s = {}) : s_(s) {}
  Evaluation evaluate(const std::map<std::string, double>& params, std::uint64_t seed) override;
  [[nodiscard]] std::string cache_identity() const override;
  [[nodiscard]] std::vector<ParameterInfo> parameters() const override;
  [[nodiscard]] std::vector<ResponseInfo> responses() const override;
  // The noise-free responses, for checks.
  [[nodiscard]] std::map<std::string, double> smooth(
      const std::map<std::string, double>& params) const;

 private:
  SyntheticRockSettings s_;
};

}  // namespace creepdem::calibrate
