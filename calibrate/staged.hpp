#pragma once
// Staged calibration: Gauss-Seidel sweeps over 1-D root finds, one free parameter per target,
// following the structure of the seed (g_c <-> LM ratio, E* <-> E, c (and a tied sigma_t) <->
// sigma_peak). Each response is monotone in its parameter, so a safeguarded secant finds the
// root in a few evaluations and the slope is reused by the next sweep.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/evaluator.hpp"
#include "calibrate/problem.hpp"

namespace creepdem::calibrate {

struct Stage {
  std::string parameter;  // a free parameter (tied partners move with it)
  std::string target;
};

struct StagedOptions {
  std::vector<Stage> stages;  // empty = default_stages(problem)
  std::size_t max_sweeps = 4;
  std::size_t max_evaluations_per_stage = 8;
  double probe_step = 0.05;  // unit-cube step of the first slope probe
  double max_step = 0.35;    // largest unit-cube move per secant step
  std::size_t probes = 1;    // points per round (>1 uses a worker pool; changes the path)

  [[nodiscard]] std::vector<std::string> validate(const CalibrationProblem& problem,
                                                  const ParameterSpace& space) const;
};

// Name-based pairing for the seed's parameters and targets; pairs with a missing side are left out.
std::vector<Stage> default_stages(const CalibrationProblem& problem, const ParameterSpace& space);

struct StagedOutcome {
  bool converged = false;
  std::size_t sweeps = 0;
  std::vector<std::string> notes;  // e.g. a target out of reach within the bounds
};

// `tolerance[i]`: accepted |residual| of target i (normalised units).
StagedOutcome run_staged(Evaluator& evaluator, std::vector<double>& u, std::uint64_t seed,
                         const StagedOptions& options, const std::vector<double>& tolerance);

}  // namespace creepdem::calibrate
