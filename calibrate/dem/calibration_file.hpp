#pragma once
// The [calibration] table of a study file (read here; the study reader ignores it):
//
//   [calibration]
//   strategy = "staged"            # staged | newton (staged pairs solved jointly) | joint (Ceres)
//   | nlopt nlopt_algorithm = "bobyqa"     # with strategy = "nlopt" max_evaluations = 60
//   noise_seeds = 3                # specimens for the seed-to-seed noise estimate
//   workers = 2                    # evaluations in parallel on this machine
//   specimen_seed = 1
//   run_ucmct = true               # afterwards, the full creep test with the result
//   noise_tolerance_factor = 0.5   # tolerance >= factor x seed-to-seed noise (0: the targets' own)
//   [calibration.targets]          # lab values (seed Table 5)
//   youngs_modulus_GPa = 37.23
//   peak_stress_MPa = 36.30
//   lm_to_fj_ratio = 0.175
//   [calibration.parameters.effective_modulus_GPa]   # also cohesion_MPa, tensile_strength_MPa,
//   control_gap_mm initial = 34.15 lower = 10 upper = 80 free = true                    # false:
//   held at `initial` [calibration.ties] tensile_strength_per_cohesion = 0.5426   # sigma_t = ratio
//   * c: resolves the c/sigma_t trade-off
//
// Everything is converted to SI; every key is validated, unknown keys are rejected, and all
// violations are reported at once with file:line.
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"

namespace creepdem::calibrate::dem {

struct CalibrationFile {
  CalibrationProblem problem;
  CalibrationOptions options;  // strategy, budgets, seeds, workers
  bool run_ucmct = true;
  std::string nlopt_algorithm;
};

// Throws CalibrationFileError (all violations) when the table is missing or invalid.
[[nodiscard]] CalibrationFile read_calibration(const std::string& study_text,
                                               const std::string& source);

class CalibrationFileError : public std::runtime_error {
 public:
  CalibrationFileError(const std::string& source, std::vector<std::string> errors);
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

}  // namespace creepdem::calibrate::dem
