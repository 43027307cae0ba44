#pragma once
// A reconstructed stress schedule of a multistage creep test (studies/lab/*_schedule.toml):
// constant-rate ramps between creep holds. Converts to a PiecewiseLinear stress history.
#include <string>
#include <vector>

#include "models/piecewise_linear.hpp"

namespace creepdem::models {

struct ScheduleStep {
  double stress = 0.0;           // [Pa] hold level reached by a ramp at ramp_rate
  double hold = 0.0;             // [s] hold duration after the ramp (0 = no hold)
  bool ends_in_failure = false;  // the source reports failure in this step
};

struct StressSchedule {
  std::string name;
  std::string description;
  std::string source_file;
  double ramp_rate = 0.0;       // [Pa/s]
  double initial_stress = 0.0;  // [Pa] at t = 0
  std::vector<ScheduleStep> steps;

  [[nodiscard]] std::vector<std::string> validate() const;
  [[nodiscard]] PiecewiseLinear to_history() const;
  [[nodiscard]] double total_duration() const;  // [s] ramps + holds
};

// TOML reader (toml_input.cpp). Unknown keys are errors naming file and key.
[[nodiscard]] StressSchedule read_schedule(const std::string& toml_path);

}  // namespace creepdem::models
