#include "calibrate/evaluator.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace creepdem::calibrate {

namespace {

bool same_request(const EvaluationRequest& a, const EvaluationRequest& b) {
  if (a.specimen_seed != b.specimen_seed || a.parameters.size() != b.parameters.size()) return false;
  for (auto p = a.parameters.begin(), q = b.parameters.begin(); p != a.parameters.end(); ++p, ++q)
    if (p->first != q->first ||
        std::bit_cast<std::uint64_t>(p->second) != std::bit_cast<std::uint64_t>(q->second))
      return false;
  return true;
}

}  // namespace

Evaluator::Evaluator(const CalibrationProblem& problem, const ParameterSpace& space, Model& model,
                     BatchExecutor& executor, EvaluationCache* cache, std::size_t budget,
                     ProgressCallback progress)
    : problem_(problem),
      space_(space),
      model_(model),
      executor_(executor),
      cache_(cache),
      budget_(budget),
      progress_(std::move(progress)),
      identity_(model.cache_identity()),
      start_(std::chrono::steady_clock::now()) {}

std::size_t Evaluator::remaining() const {
  return trace_.size() >= budget_ ? 0 : budget_ - trace_.size();
}

long Evaluator::best(std::uint64_t seed) const {
  long b = -1;
  for (const auto& e : trace_)
    if (e.usable && e.specimen_seed == seed && (b < 0 || e.misfit < trace_[static_cast<std::size_t>(b)].misfit))
      b = static_cast<long>(e.index);
  return b;
}

std::vector<TraceEntry> Evaluator::evaluate(const std::vector<std::vector<double>>& points,
                                            std::uint64_t seed, const std::string& stage) {
  return evaluate(points, std::vector<std::uint64_t>(points.size(), seed), stage);
}

std::vector<TraceEntry> Evaluator::evaluate(const std::vector<std::vector<double>>& points,
                                            const std::vector<std::uint64_t>& seeds,
                                            const std::string& stage) {
  // Resolve each point to an existing trace entry, a disk-cache hit, or a new model run.
  std::vector<long> slot(points.size(), -1);  // trace index per point
  std::vector<EvaluationRequest> to_run;
  std::vector<std::size_t> run_slot;          // trace index of each request to run
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::vector<double> u = points[i];
    for (double& x : u) x = std::clamp(x, 0.0, 1.0);
    const std::uint64_t seed = seeds.at(i);
    EvaluationRequest req{space_.full_parameters(u), seed};
    const std::uint64_t k = cache_key(identity_, req);
    const auto [b, e] = seen_.equal_range(k);
    for (auto it = b; it != e; ++it) {
      const TraceEntry& t = trace_[it->second];
      if (same_request(EvaluationRequest{t.parameters, t.specimen_seed}, req)) {
        slot[i] = static_cast<long>(it->second);
        break;
      }
    }
    if (slot[i] >= 0) continue;
    if (remaining() == 0) continue;  // over budget (trace_ already holds this batch's new points)
    TraceEntry t;
    t.index = trace_.size();
    t.stage = stage;
    t.specimen_seed = seed;
    t.unit = u;
    t.parameters = req.parameters;
    if (cache_ != nullptr) {
      if (auto hit = cache_->find(identity_, req)) {
        t.evaluation = std::move(*hit);
        t.from_cache = true;
      }
    }
    if (!t.from_cache) {
      to_run.push_back(std::move(req));
      run_slot.push_back(t.index);
    }
    slot[i] = static_cast<long>(t.index);
    seen_.emplace(k, t.index);
    trace_.push_back(std::move(t));
  }

  if (!to_run.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t finished = 0;
    // Each result goes to the disk cache the moment it exists (a kill loses only the runs still
    // going), and a long batch reports its progress. The cache file is therefore in completion
    // order; lookups do not depend on it, and the trace keeps batch order.
    auto done = [&](std::size_t j, const Evaluation& e) {
      if (cache_ != nullptr) cache_->store(identity_, to_run[j], e);
      ++finished;
      if (finished < to_run.size()) {
        const double batch_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report_progress(stage, trace_.size() - (to_run.size() - finished), model_runs_ + finished,
                        model_seconds_ + batch_s);
      }
    };
    std::vector<Evaluation> results = executor_.evaluate(model_, to_run, done);
    model_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t j = 0; j < results.size(); ++j) trace_[run_slot[j]].evaluation = std::move(results[j]);
    model_runs_ += to_run.size();
  }

  std::vector<TraceEntry> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (slot[i] < 0) {
      TraceEntry t;
      t.index = std::numeric_limits<std::size_t>::max();
      t.stage = stage;
      t.specimen_seed = seeds[i];
      t.unit = points[i];
      t.evaluation.feasible = false;
      t.evaluation.note = "budget exhausted";
      t.misfit = std::numeric_limits<double>::infinity();
      out.push_back(std::move(t));
      continue;
    }
    TraceEntry& t = trace_[static_cast<std::size_t>(slot[i])];
    if (t.residuals.empty()) {
      t.usable = normalised_residuals(problem_, t.evaluation, t.residuals);
      t.misfit = t.usable ? weighted_misfit(problem_, t.residuals)
                          : std::numeric_limits<double>::infinity();
    }
    out.push_back(t);
  }

  report_progress(stage, trace_.size(), model_runs_, model_seconds_);
  return out;
}

void Evaluator::report_progress(const std::string& stage, std::size_t evaluations, std::size_t runs,
                                double run_seconds) const {
  if (!progress_) return;
  ProgressReport p;
  p.evaluations = evaluations;
  p.model_runs = runs;
  p.budget = budget_;
  p.best_misfit = std::numeric_limits<double>::infinity();
  for (const auto& t : trace_)
    if (t.usable) p.best_misfit = std::min(p.best_misfit, t.misfit);
  p.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Batch wall time per run already has the workers' concurrency in it (a full batch of 2 on 2
  // workers takes one run's time for two runs); dividing by the worker count again would halve
  // the ETA on two workers. An estimate, exact while batches keep their size:
  // lone runs (Newton steps) after full batches take longer, full batches after lone runs less.
  const double per_run = runs > 0 ? run_seconds / static_cast<double>(runs) : 0.0;
  const std::size_t left = evaluations >= budget_ ? 0 : budget_ - evaluations;
  p.eta_seconds = per_run * static_cast<double>(left);
  p.stage = stage;
  progress_(p);
}

TraceEntry Evaluator::evaluate_one(const std::vector<double>& u, std::uint64_t seed,
                                   const std::string& stage) {
  return evaluate({u}, seed, stage).front();
}

}  // namespace creepdem::calibrate
