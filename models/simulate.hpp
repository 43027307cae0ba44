#pragma once
// Integrate any CreepModel under a LoadHistory with CVODE, stage by stage: every breakpoint of
// the stress (and temperature) history ends a stage (CVODE stop time) and the next stage starts
// with CVodeReInit, so ramps, holds and jumps are resolved exactly. Failure is a CVODE root:
// damage reaching 1 - damage_margin, or the strain rate exceeding max_strain_rate.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "models/arrhenius.hpp"
#include "models/creep_model.hpp"
#include "models/piecewise_linear.hpp"
#include "models/sundials/cvode_integrator.hpp"

namespace creepdem::models {

struct SimulationSettings {
  double relative_tolerance = 1e-10;
  double strain_absolute_tolerance = 1e-14;  // [-] for strain-like states
  double damage_absolute_tolerance = 1e-12;  // [-] for D
  double damage_margin = 1e-6;               // failure when D >= 1 - damage_margin
  double max_strain_rate = 0.0;              // [1/s]; > 0 enables the rate-runaway event
  long max_steps = 500000;
  std::optional<ArrheniusLaw> arrhenius;  // used only if the history has a temperature

  [[nodiscard]] std::vector<std::string> validate() const;
};

struct SimulationResult {
  std::vector<double> times;                // [s] output times reached (all, or up to failure)
  std::vector<double> strain;               // [-]
  std::vector<double> strain_rate;          // [1/s]
  std::vector<double> stress;               // [Pa]
  std::vector<std::vector<double>> states;  // per output time
  bool failed = false;
  double failure_time = 0.0;   // [s] when failed
  std::string failure_reason;  // "damage" or "strain_rate"
  double failure_strain = 0.0;
};

// output_times must be non-decreasing and >= the first stress breakpoint. Output at a jump
// time is taken after the jump. Throws InputError on bad input, SolverError if CVODE fails.
[[nodiscard]] SimulationResult simulate(const CreepModel& model, std::span<const double> params,
                                        const LoadHistory& history,
                                        std::span<const double> output_times,
                                        const SimulationSettings& settings = {});

}  // namespace creepdem::models
