#include "models/lab/schedule.hpp"

#include <cmath>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

std::vector<std::string> StressSchedule::validate() const {
  std::vector<std::string> e;
  if (!(ramp_rate > 0.0) || !std::isfinite(ramp_rate))
    e.push_back("schedule.ramp_rate = " + std::to_string(ramp_rate) + " Pa/s must be > 0");
  if (!std::isfinite(initial_stress)) e.push_back("schedule.initial_stress must be finite");
  if (steps.empty()) e.push_back("schedule.stage: at least one stage is required");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (!std::isfinite(steps[i].stress))
      e.push_back("schedule.stage[" + std::to_string(i) + "].stress must be finite");
    if (!(steps[i].hold >= 0.0) || !std::isfinite(steps[i].hold))
      e.push_back("schedule.stage[" + std::to_string(i) + "].hold must be >= 0");
  }
  return e;
}

PiecewiseLinear StressSchedule::to_history() const {
  const auto errors = validate();
  if (!errors.empty()) {
    std::string m = "invalid schedule '" + name + "':";
    for (const auto& x : errors) m += "\n  " + x;
    throw InputError(m);
  }
  std::vector<double> t{0.0}, v{initial_stress};
  for (const auto& s : steps) {
    const double ramp = std::abs(s.stress - v.back()) / ramp_rate;
    if (ramp > 0.0) {
      t.push_back(t.back() + ramp);
      v.push_back(s.stress);
    }
    if (s.hold > 0.0) {
      t.push_back(t.back() + s.hold);
      v.push_back(s.stress);
    }
  }
  return {t, v};
}

double StressSchedule::total_duration() const { return to_history().end_time(); }

}  // namespace creepdem::models
