#pragma once
// Generic sweep: one parameter over a list of values (times a list of specimens), every other
// parameter at its base value; batch-parallel and cached like a calibration. The LM-ratio
// sensitivity (the seed's Fig. 8) is such a sweep with a creep-test model.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "calibrate/cache.hpp"
#include "calibrate/evaluator.hpp"
#include "calibrate/executor.hpp"
#include "calibrate/objective.hpp"

namespace creepdem::calibrate {

struct SweepSpec {
  std::string parameter;
  std::vector<double> values;
  std::map<std::string, double> base_parameters;
  std::vector<std::uint64_t> specimen_seeds{1};

  [[nodiscard]] std::vector<std::string> validate(const Model& model) const;
};

struct SweepRow {
  double value = 0.0;
  std::uint64_t specimen_seed = 0;
  Evaluation evaluation;
  bool from_cache = false;
};

struct SweepResult {
  SweepSpec spec;
  std::vector<SweepRow> rows;  // value-major, then seed, in the order given
  std::size_t model_runs = 0;
  std::map<std::string, std::string> parameter_units, response_units;
};

// Throws InputError (all violations) before any evaluation. cache may be null.
SweepResult run_sweep(const SweepSpec& spec, Model& model, BatchExecutor& executor,
                      EvaluationCache* cache, const ProgressCallback& progress = {});

// Columns: parameter (with unit), specimen_seed, feasible, every response (with unit), note.
void write_sweep_csv(const std::string& path, const SweepResult& result);

}  // namespace creepdem::calibrate
