#include "models/fit/goodness.hpp"

#include <cmath>
#include <limits>

#include "models/errors.hpp"

namespace creepdem::models {

namespace {
StageFitError error_over(std::span<const double> d, std::span<const double> p, std::size_t b,
                         std::size_t e) {
  StageFitError s;
  double sum = 0.0;
  for (std::size_t i = b; i < e; ++i)
    if (std::isfinite(p[i])) {
      sum += d[i];
      ++s.points;
    }
  if (s.points == 0) {
    s.rmse = s.r2 = s.bias = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  const double mean = sum / static_cast<double>(s.points);
  double ss_res = 0.0, ss_tot = 0.0, bias = 0.0;
  for (std::size_t i = b; i < e; ++i) {
    if (!std::isfinite(p[i])) continue;
    const double r = p[i] - d[i];
    ss_res += r * r;
    bias += r;
    ss_tot += (d[i] - mean) * (d[i] - mean);
  }
  const double n = static_cast<double>(s.points);
  s.rmse = std::sqrt(ss_res / n);
  s.bias = bias / n;
  s.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
  return s;
}
}  // namespace

std::vector<StageFitError> stage_errors(const std::vector<Stage>& stages,
                                        std::span<const double> data,
                                        std::span<const double> prediction) {
  if (data.size() != prediction.size())
    throw InputError("stage_errors: data and prediction sizes differ");
  std::vector<StageFitError> out;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    if (stages[k].end > data.size()) throw InputError("stage_errors: stage beyond data");
    StageFitError s = error_over(data, prediction, stages[k].begin, stages[k].end);
    s.stage = k + 1;
    s.kind = stages[k].kind;
    out.push_back(s);
  }
  return out;
}

StageFitError overall_error(std::span<const double> data, std::span<const double> prediction) {
  if (data.size() != prediction.size())
    throw InputError("overall_error: data and prediction sizes differ");
  return error_over(data, prediction, 0, data.size());
}

}  // namespace creepdem::models
