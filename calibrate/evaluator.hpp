#pragma once
// The single gate between strategies and the model: turns unit-cube points into requests,
// deduplicates them (in memory and through the disk cache), enforces the evaluation budget,
// keeps the trace and reports progress.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "calibrate/cache.hpp"
#include "calibrate/eta.hpp"
#include "calibrate/executor.hpp"
#include "calibrate/problem.hpp"

namespace creepdem::calibrate {

struct TraceEntry {
  std::size_t index = 0;  // position in the run's evaluation sequence
  std::string
      stage;  // "noise", "staged:control_gap", "ceres", "nlopt:bobyqa", "identifiability", ...
  std::uint64_t specimen_seed = 0;
  std::vector<double> unit;                  // free parameters in [0,1]
  std::map<std::string, double> parameters;  // physical, all problem parameters
  Evaluation evaluation;
  std::vector<double> residuals;  // normalised, target order (0 if unusable)
  bool usable = false;            // feasible and every target response present
  double misfit = 0.0;            // sum w r^2; +inf if not usable
  bool from_cache = false;        // served by the disk cache (no model run)
};

struct ProgressReport {
  std::size_t evaluations = 0;  // unique evaluations of this run so far
  std::size_t model_runs = 0;   // of which actually run (not from the disk cache)
  std::size_t budget = 0;
  double best_misfit = 0.0;  // +inf while none is usable
  double elapsed_seconds = 0.0;
  // Wall time left, from the work the strategy still expects (Evaluator::expect) times the
  // measured round times (calibrate/eta.hpp): expected, shortest and longest; < 0 unknown.
  double eta_seconds = 0.0;
  double eta_low_seconds = 0.0, eta_high_seconds = 0.0;
  bool eta_budget_bound = false;  // the strategy has no model of its path: the budget bounds it
  double evaluations_left = 0.0;  // expected, this phase and the later ones
  std::string eta_text;           // format_eta: "~12m30s (9m10s-15m40s)"
  std::string stage;
};
using ProgressCallback = std::function<void(const ProgressReport&)>;

// Every target of a usable entry within its tolerance (normalised units, target order).
[[nodiscard]] inline bool entry_within(const std::vector<double>& tolerance, const TraceEntry& e) {
  if (!e.usable) return false;
  for (std::size_t i = 0; i < tolerance.size(); ++i)
    if (!(e.residuals[i] <= tolerance[i] && e.residuals[i] >= -tolerance[i])) return false;
  return true;
}

class Evaluator {
 public:
  Evaluator(const CalibrationProblem& problem, const ParameterSpace& space, Model& model,
            BatchExecutor& executor, EvaluationCache* cache, std::size_t budget,
            ProgressCallback progress);

  // Evaluates the points (one batch, in parallel) at `seed`, in order. Points beyond the
  // remaining budget come back unusable with note "budget exhausted" and are not run.
  std::vector<TraceEntry> evaluate(const std::vector<std::vector<double>>& unit_points,
                                   std::uint64_t seed, const std::string& stage);
  // Same, with one specimen seed per point (noise estimates, sweeps over seeds).
  std::vector<TraceEntry> evaluate(const std::vector<std::vector<double>>& unit_points,
                                   const std::vector<std::uint64_t>& seeds,
                                   const std::string& stage);
  TraceEntry evaluate_one(const std::vector<double>& unit_point, std::uint64_t seed,
                          const std::string& stage);

  [[nodiscard]] const TraceEntry& entry(std::size_t i) const { return trace_.at(i); }
  [[nodiscard]] const std::vector<TraceEntry>& trace() const { return trace_; }
  [[nodiscard]] std::size_t evaluations() const { return trace_.size(); }
  [[nodiscard]] std::size_t model_runs() const { return model_runs_; }
  [[nodiscard]] std::size_t remaining() const;
  void set_budget(std::size_t budget) { budget_ = budget; }
  [[nodiscard]] std::size_t budget() const { return budget_; }
  // Best usable entry at `seed` (lowest misfit, earliest on ties); -1 if none.
  [[nodiscard]] long best(std::uint64_t seed) const;
  [[nodiscard]] const CalibrationProblem& problem() const { return problem_; }
  [[nodiscard]] const ParameterSpace& space() const { return space_; }
  [[nodiscard]] std::size_t concurrency() const { return executor_.concurrency(); }
  // The work expected after the next batch in the current phase (a strategy says this before
  // each evaluate call), and after the current phase (the identifiability stencil, set by
  // run_calibration). Their sum, capped by the budget where the budget applies, and the round
  // times measured so far make the ETA of each progress report.
  void expect(const WorkEstimate& after_next_batch) { expected_ = after_next_batch; }
  void expect_later(const WorkEstimate& after_this_phase) { later_ = after_this_phase; }
  [[nodiscard]] const RoundTimes& round_times() const { return round_times_; }

 private:
  // A batch running: its rounds, evaluations finished and wall seconds so far.
  struct Running {
    std::size_t rounds = 0, total = 0, finished = 0;
    double seconds = 0.0;
  };
  // One progress line: `evaluations` of the budget done, `runs` of them model runs.
  void report_progress(const std::string& stage, std::size_t evaluations, std::size_t runs,
                       const Running* running) const;

  const CalibrationProblem& problem_;
  const ParameterSpace& space_;
  Model& model_;
  BatchExecutor& executor_;
  EvaluationCache* cache_;
  std::size_t budget_;
  ProgressCallback progress_;
  std::string identity_;
  std::vector<TraceEntry> trace_;
  std::unordered_multimap<std::uint64_t, std::size_t> seen_;  // cache_key -> trace index
  std::size_t model_runs_ = 0;
  std::chrono::steady_clock::time_point start_;
  WorkEstimate expected_, later_;
  RoundTimes round_times_;
};

}  // namespace creepdem::calibrate
