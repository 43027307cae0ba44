#pragma once
// The black-box objective every calibration talks to. The DEM evaluation (build a specimen, run
// the compression test, measure E, sigma_peak and the LM-to-FJ ratio) implements Model; the
// optimisers only ever see normalised parameters and normalised residuals.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace creepdem::calibrate {

// One calibrated or fixed parameter of a study. SI units; `unit` only labels CSV headers.
struct ParameterSpec {
  std::string name;  // e.g. "effective_modulus", "cohesion", "tensile_strength", "control_gap"
  double initial = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  bool free = true;        // false: held at `initial`
  bool log_scale = false;  // optimise ln(x): right for moduli and strengths spanning decades
};

// One lab quantity to match. Residual r = (response - value) / scale, scale = |value| unless
// given (a target of 0, e.g. an LM ratio of 0 %, needs an explicit scale).
struct TargetSpec {
  std::string name;  // e.g. "youngs_modulus", "peak_stress", "lm_to_fj_ratio"
  double value = 0.0;
  double weight = 1.0;     // misfit = sum_i weight_i * r_i^2
  double tolerance = 0.0;  // accepted |response - value| in response units; 0 = 1 % of scale
  double scale = 0.0;      // 0 = |value|
};

// What one model run returns. An infeasible point (collapsed specimen, no failure reached) is a
// normal outcome, not an exception: optimisers step away from it.
struct Evaluation {
  std::map<std::string, double> responses;
  bool feasible = true;
  std::string note;
};

// Declared by the model so that a problem can be validated before any run.
struct ParameterInfo {
  std::string name;
  std::string unit;  // "Pa", "m", "" for dimensionless
  double physical_lower = -std::numeric_limits<double>::infinity();  // e.g. 0 for a strength
  double physical_upper = std::numeric_limits<double>::infinity();
};

struct ResponseInfo {
  std::string name;
  std::string unit;
};

class Model {
 public:
  virtual ~Model() = default;
  // Must be deterministic in (params, specimen_seed) and safe to call from several threads at
  // once (the worker pool does); each call builds its own specimen.
  virtual Evaluation evaluate(const std::map<std::string, double>& params,
                              std::uint64_t specimen_seed) = 0;
  // Everything besides params and seed that changes a result: model kind, code version, the
  // study's fixed parameters. Part of every cache key.
  [[nodiscard]] virtual std::string cache_identity() const = 0;
  [[nodiscard]] virtual std::vector<ParameterInfo> parameters() const = 0;
  [[nodiscard]] virtual std::vector<ResponseInfo> responses() const = 0;
  // Hint from a local executor before a batch: this many evaluations run at once on this
  // machine, so a model that parallelises inside an evaluation can share the cores out.
  // Results must not depend on it.
  virtual void set_concurrent_evaluations(std::size_t /*n*/) {}
};

struct EvaluationRequest {
  std::map<std::string, double> parameters;
  std::uint64_t specimen_seed = 0;
};

}  // namespace creepdem::calibrate
