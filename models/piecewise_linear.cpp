#include "models/piecewise_linear.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "models/errors.hpp"

namespace creepdem::models {

PiecewiseLinear::PiecewiseLinear(std::vector<double> times, std::vector<double> values)
    : times_(std::move(times)), values_(std::move(values)) {
  if (times_.size() != values_.size())
    throw InputError("piecewise-linear history: " + std::to_string(times_.size()) + " times but " +
                     std::to_string(values_.size()) + " values");
  if (times_.empty()) throw InputError("piecewise-linear history: no breakpoints");
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]) || !std::isfinite(values_[i]))
      throw InputError("piecewise-linear history: breakpoint " + std::to_string(i) +
                       " is not finite");
    if (i > 0 && times_[i] < times_[i - 1])
      throw InputError("piecewise-linear history: time decreases at breakpoint " +
                       std::to_string(i));
    if (i > 1 && times_[i] == times_[i - 1] && times_[i] == times_[i - 2])
      throw InputError("piecewise-linear history: three breakpoints share time at index " +
                       std::to_string(i));
  }
}

PiecewiseLinear PiecewiseLinear::constant(double value) { return {{0.0}, {value}}; }

double PiecewiseLinear::start_time() const {
  if (times_.empty()) throw InputError("piecewise-linear history is empty");
  return times_.front();
}
double PiecewiseLinear::end_time() const {
  if (times_.empty()) throw InputError("piecewise-linear history is empty");
  return times_.back();
}

double PiecewiseLinear::value(double t) const {
  if (times_.empty()) throw InputError("piecewise-linear history is empty");
  if (t < times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  // First breakpoint strictly after t; the segment is [k-1, k].
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  const double t0 = times_[k - 1], t1 = times_[k];
  const double v0 = values_[k - 1], v1 = values_[k];
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

double PiecewiseLinear::slope(double t) const {
  if (times_.empty()) throw InputError("piecewise-linear history is empty");
  if (t < times_.front() || t >= times_.back()) return 0.0;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  return (values_[k] - values_[k - 1]) / (times_[k] - times_[k - 1]);
}

}  // namespace creepdem::models
