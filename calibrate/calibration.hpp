#pragma once
// run_calibration: the CLI-independent entry point. The study/TOML layer fills
// CalibrationProblem and CalibrationOptions; the DEM evaluation is the Model.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "calibrate/ceres_adapter.hpp"
#include "calibrate/evaluator.hpp"
#include "calibrate/executor.hpp"
#include "calibrate/identifiability.hpp"
#include "calibrate/nlopt_adapter.hpp"
#include "calibrate/objective.hpp"
#include "calibrate/problem.hpp"
#include "calibrate/staged.hpp"

namespace creepdem::calibrate {

struct CalibrationOptions {
  std::string strategy =
      "staged";  // "staged" | "newton" (staged pairs, quasi-Newton) | "joint" (Ceres) | "nlopt"
  std::uint64_t specimen_seed = 1;
  std::size_t max_evaluations = 60;  // includes the noise estimate; identifiability comes on top
  std::size_t noise_seeds =
      4;  // specimens for the noise estimate (incl. the calibration one); < 2 = none
  std::size_t workers = 1;            // local thread pool when `executor` is null
  BatchExecutor* executor = nullptr;  // e.g. an MpiFarm (not owned)
  std::string cache_path;             // empty = no disk cache
  // NLopt ftol_abs and the Ceres cost resolution as this fraction of the noise misfit
  // sum_i w_i (sigma_i / scale_i)^2: improvements below it are below the seed-to-seed resolution.
  double noise_stop_fraction = 0.1;
  // Never aim a target tighter than this many noise standard deviations.
  double noise_tolerance_factor = 0.5;
  // Roughness probe (docs/calibrate.md): this many points within roughness_step (unit cube,
  // per free parameter) of the start, on the calibration specimen. Their scatter is the
  // response's roughness on one packing; no target is aimed tighter than
  // roughness_tolerance_factor times it. 0 = no probe; otherwise >= 2.
  std::size_t roughness_probes = 0;
  double roughness_step = 1e-4;
  double roughness_tolerance_factor = 2.0;
  bool identifiability = true;
  double identifiability_step =
      0.05;  // unit-cube central-difference step (same as Ceres: reuses its points)
  StagedOptions staged;
  NloptOptions nlopt;
  CeresOptions ceres;
  IdentifiabilityOptions identifiability_options;

  [[nodiscard]] std::vector<std::string> validate(const CalibrationProblem& problem,
                                                  const ParameterSpace& space) const;
};

struct NoiseEstimate {
  std::vector<std::uint64_t> seeds;        // usable specimens
  std::map<std::string, double> mean;      // per response
  std::map<std::string, double> std_dev;   // sample standard deviation, response units
  std::map<std::string, double> relative;  // std_dev / target scale (targets only)
  double misfit_resolution = 0.0;          // sum_i w_i (sigma_i / scale_i)^2
  bool estimated = false;
};

// Scatter of the responses among points too close to differ smoothly (one specimen).
struct RoughnessEstimate {
  std::size_t points = 0;                  // usable points, the start included
  double step = 0.0;                       // unit-cube step of the probes
  std::map<std::string, double> std_dev;   // sample standard deviation, response units
  std::map<std::string, double> relative;  // std_dev / target scale (targets only)
  bool estimated = false;
};

struct TargetFit {
  std::string name;
  double target = 0.0;
  double response = 0.0;
  double residual = 0.0;   // (response - target) / scale
  double tolerance = 0.0;  // accepted |response - target|, response units (effective)
  bool within = false;
};

struct CalibrationResult {
  bool converged = false;  // every target within its tolerance
  std::string strategy;
  std::string termination;                   // optimiser's own words
  std::map<std::string, double> parameters;  // all problem parameters, physical
  std::map<std::string, double> responses;   // at the best point, calibration specimen
  std::vector<TargetFit> fits;
  double misfit = 0.0;
  std::size_t evaluations = 0;              // unique evaluations, all phases
  std::size_t evaluations_to_converge = 0;  // noise estimate + roughness probe + strategy
  std::size_t noise_evaluations = 0;
  std::size_t identifiability_evaluations = 0;
  std::size_t model_runs = 0;  // evaluations not served by the disk cache
  NoiseEstimate noise;
  RoughnessEstimate roughness;
  std::size_t roughness_evaluations = 0;
  IdentifiabilityReport identifiability;
  std::vector<TraceEntry> trace;
  std::map<std::string, std::string> parameter_units, response_units;
  std::vector<std::string> notes;
};

CalibrationResult run_calibration(const CalibrationProblem& problem, Model& model,
                                  const CalibrationOptions& options,
                                  const ProgressCallback& progress = {});

// Every evaluation (parameters, responses, misfit) as CSV, written atomically.
void write_trace_csv(const std::string& path, const CalibrationResult& result);

}  // namespace creepdem::calibrate
