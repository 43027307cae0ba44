#pragma once
// The DEM as a black box for calibration: one evaluation = genesis (cached) + a UCS test to
// failure at the study's loading rate (study::run_ucs_test). Parameters: effective_modulus
// (E*, LM and FJ), cohesion, tensile_strength, control_gap; responses: youngs_modulus (E from
// the elastic part of the DEM stress-strain curve, as in the lab), peak_stress, lm_to_fj_ratio.
#include <string>

#include "calibrate/objective.hpp"
#include "study/study_file.hpp"

namespace creepdem::calibrate::dem {

class DemUcsModel final : public Model {
 public:
  // `omp_threads` per evaluation (1 when evaluations run in parallel).
  DemUcsModel(study::Study study, std::string cache_dir, int omp_threads);
  Evaluation evaluate(const std::map<std::string, double>& params, std::uint64_t specimen_seed) override;
  [[nodiscard]] std::string cache_identity() const override;
  [[nodiscard]] std::vector<ParameterInfo> parameters() const override;
  [[nodiscard]] std::vector<ResponseInfo> responses() const override;

 private:
  study::Study study_;
  std::string cache_dir_;
  int omp_threads_;
};

}  // namespace creepdem::calibrate::dem
