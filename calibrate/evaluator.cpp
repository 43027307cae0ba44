#include "calibrate/evaluator.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace creepdem::calibrate {

namespace {

bool same_request(const EvaluationRequest& a, const EvaluationRequest& b) {
  if (a.specimen_seed != b.specimen_seed || a.parameters.size() != b.parameters.size())
    return false;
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
    if (e.usable && e.specimen_seed == seed &&
        (b < 0 || e.misfit < trace_[static_cast<std::size_t>(b)].misfit))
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
  std::vector<std::size_t> run_slot;  // trace index of each request to run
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
    Running running;
    running.rounds = rounds(to_run.size(), executor_.concurrency());
    running.total = to_run.size();
    // Each result goes to the disk cache the moment it exists (a kill loses only the runs still
    // going), and a long batch reports its progress. The cache file is therefore in completion
    // order; lookups do not depend on it, and the trace keeps batch order.
    auto done = [&](std::size_t j, const Evaluation& e) {
      if (cache_ != nullptr) cache_->store(identity_, to_run[j], e);
      ++finished;
      if (finished < to_run.size()) {
        running.finished = finished;
        running.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report_progress(stage, trace_.size() - (to_run.size() - finished), model_runs_ + finished,
                        &running);
      }
    };
    std::vector<Evaluation> results = executor_.evaluate(model_, to_run, done);
    const double batch_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    round_times_.add(batch_s / static_cast<double>(running.rounds));
    for (std::size_t j = 0; j < results.size(); ++j)
      trace_[run_slot[j]].evaluation = std::move(results[j]);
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

  report_progress(stage, trace_.size(), model_runs_, nullptr);
  return out;
}

void Evaluator::report_progress(const std::string& stage, std::size_t evaluations, std::size_t runs,
                                const Running* running) const {
  if (!progress_) return;
  ProgressReport p;
  p.evaluations = evaluations;
  p.model_runs = runs;
  p.budget = budget_;
  p.best_misfit = std::numeric_limits<double>::infinity();
  for (const auto& t : trace_)
    if (t.usable) p.best_misfit = std::min(p.best_misfit, t.misfit);
  p.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The strategy's own expectation, never more than the budget allows (the identifiability
  // stencil after it has a budget of its own); rounds are the measured waves of concurrent runs.
  const std::size_t w = executor_.concurrency();
  const double budget_left =
      evaluations >= budget_ ? 0.0 : static_cast<double>(budget_ - evaluations);
  const WorkEstimate work = capped(expected_, budget_left) + later_;
  RoundTimes times = round_times_;
  double left_low = 0.0, left_expected = 0.0, left_high = 0.0;
  if (running != nullptr) {
    // The batch in progress: its rounds at the measured round times, less its elapsed time.
    // Before any round was measured, its own finished evaluations time it.
    const double done_rounds =
        std::floor(static_cast<double>(running->finished) / static_cast<double>(w));
    if (times.count == 0) times.add(running->seconds / std::max(1.0, done_rounds));
    const auto r = static_cast<double>(running->rounds);
    left_low = r * times.min - running->seconds;
    left_expected = r * times.mean - running->seconds;
    left_high = r * times.max - running->seconds;
    // Past its estimate (a batch slower than the rounds before it): at least its own pace so
    // far, elapsed x unfinished / max(finished, workers) (the first `workers` ran together).
    const double floor_s = running->finished > 0
                               ? running->seconds *
                                     static_cast<double>(running->total - running->finished) /
                                     static_cast<double>(std::max(running->finished, w))
                               : 0.0;
    left_low = std::max(left_low, floor_s);
    left_expected = std::max(left_expected, floor_s);
    left_high = std::max(left_high, floor_s);
  }
  const EtaRange eta = eta_range(work, times, left_low, left_expected, left_high);
  p.eta_seconds = eta.expected;
  p.eta_low_seconds = eta.low;
  p.eta_high_seconds = eta.high;
  p.eta_budget_bound = eta.budget_bound;
  p.eta_text = format_eta(eta);
  p.evaluations_left =
      work.evaluations +
      (running != nullptr ? static_cast<double>(running->total - running->finished) : 0.0);
  p.stage = stage;
  progress_(p);
}

TraceEntry Evaluator::evaluate_one(const std::vector<double>& u, std::uint64_t seed,
                                   const std::string& stage) {
  return evaluate({u}, seed, stage).front();
}

}  // namespace creepdem::calibrate
