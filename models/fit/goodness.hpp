#pragma once
// Goodness of fit per stage: RMSE and coefficient of determination
// R^2 = 1 - SS_res/SS_tot with SS_tot about the stage's own mean strain (so R^2 measures how
// well the model follows the strain change inside the stage, not the offset between stages).
#include <span>
#include <string>
#include <vector>

#include "models/lab/segmentation.hpp"

namespace creepdem::models {

struct StageFitError {
  std::size_t stage = 0;
  StageKind kind = StageKind::other_hold;
  std::size_t points = 0;
  double rmse = 0.0;  // [-]
  double r2 = 0.0;
  double bias = 0.0;  // mean(model - data) [-]
};

// prediction[i] corresponds to the record sample i; NaN predictions (after a model failure)
// are skipped and counted out of `points`.
[[nodiscard]] std::vector<StageFitError> stage_errors(const std::vector<Stage>& stages,
                                                      std::span<const double> data,
                                                      std::span<const double> prediction);
[[nodiscard]] StageFitError overall_error(std::span<const double> data,
                                          std::span<const double> prediction);

}  // namespace creepdem::models
