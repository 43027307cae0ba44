#include "calibrate/calibration.hpp"
#include "calibrate/newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <utility>

#include "calibrate/cache.hpp"
#include "calibrate/csv.hpp"
#include "calibrate/errors.hpp"
#include "calibrate/finite_difference.hpp"
#include "calibrate/splitmix.hpp"

namespace creepdem::calibrate {

std::vector<std::string> CalibrationOptions::validate(const CalibrationProblem& problem,
                                                      const ParameterSpace& space) const {
  std::vector<std::string> e;
  if (strategy != "staged" && strategy != "newton" && strategy != "joint" && strategy != "nlopt")
    e.push_back("calibration.strategy = '" + strategy +
                "' is unknown (known: staged, newton, joint, nlopt)");
  if (max_evaluations == 0) e.push_back("calibration.max_evaluations = 0 violates > 0");
  if (noise_seeds >= max_evaluations)
    e.push_back("calibration.noise_seeds = " + std::to_string(noise_seeds) +
                " violates noise_seeds < max_evaluations = " + std::to_string(max_evaluations));
  if (!(noise_stop_fraction >= 0.0))
    e.push_back("calibration.noise_stop_fraction = " + format_number(noise_stop_fraction) +
                " violates >= 0");
  if (!(noise_tolerance_factor >= 0.0))
    e.push_back("calibration.noise_tolerance_factor = " + format_number(noise_tolerance_factor) +
                " violates >= 0");
  if (roughness_probes == 1)
    e.push_back(
        "calibration.roughness_probes = 1 violates 0 (no probe) or >= 2 (a scatter needs two "
        "points besides the start)");
  if (roughness_probes > 0 &&
      roughness_probes + std::max<std::size_t>(noise_seeds, 1) >= max_evaluations)
    e.push_back("calibration.roughness_probes = " + std::to_string(roughness_probes) +
                " violates roughness_probes + max(noise_seeds, 1) < max_evaluations = " +
                std::to_string(max_evaluations));
  if (!(roughness_step > 0.0 && roughness_step <= 0.01))
    e.push_back(
        "calibration.roughness_step = " + format_number(roughness_step) +
        " violates 0 < step <= 0.01 (a larger step measures the smooth trend, not roughness)");
  if (!(roughness_tolerance_factor >= 0.0) || !std::isfinite(roughness_tolerance_factor))
    e.push_back("calibration.roughness_tolerance_factor = " +
                format_number(roughness_tolerance_factor) + " violates >= 0");
  if (!(identifiability_step > 0.0 && identifiability_step <= 0.25))
    e.push_back("calibration.identifiability_step = " + format_number(identifiability_step) +
                " violates 0 < step <= 0.25");
  if (strategy == "staged" || strategy == "newton") {  // newton solves the staged pairs jointly
    for (auto& x : staged.validate(problem, space)) e.push_back(x);
    const auto stages = staged.stages.empty() ? default_stages(problem, space) : staged.stages;
    std::set<std::string> covered;
    for (const auto& s : stages) covered.insert(s.target);
    for (const auto& t : problem.targets)
      if (!covered.count(t.name))
        e.push_back("staged: target '" + t.name +
                    "' has no stage (pair it with a free parameter in staged.stages or use "
                    "strategy = joint)");
  }
  if (strategy == "nlopt")
    for (auto& x : nlopt.validate()) e.push_back(x);
  if (strategy == "joint")
    for (auto& x : ceres.validate()) e.push_back(x);
  return e;
}

namespace {

// Mean and sample standard deviation (n - 1) of at least two values.
std::pair<double, double> mean_and_std_dev(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

// The start and n points within `step` of it (unit cube, each free coordinate moved by
// step * d, d uniform in [-1, 1], reflected at a bound), on the calibration specimen, in one
// batch. So close that the smooth response cannot change: their scatter is the roughness the
// optimiser meets on this packing (on sample2, 0.03 % in E* moved sigma_peak by 1.2 %,
// docs/calibrate.md "Roughness probe").
RoughnessEstimate estimate_roughness(Evaluator& ev, const std::vector<double>& u,
                                     std::uint64_t seed, std::size_t n, double step) {
  RoughnessEstimate re;
  re.step = step;
  if (n < 2) return re;
  std::vector<std::vector<double>> pts{u};
  for (std::size_t k = 1; k <= n; ++k) {
    std::vector<double> p = u;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double d = 2.0 * unit_uniform(splitmix64(k * 0x10001ull + j)) - 1.0;
      double x = p[j] + step * d;
      if (x < 0.0 || x > 1.0) x = p[j] - step * d;
      p[j] = std::clamp(x, 0.0, 1.0);
    }
    pts.push_back(std::move(p));
  }
  const auto res = ev.evaluate(pts, seed, "roughness");
  std::map<std::string, std::vector<double>> values;
  for (const auto& e : res) {
    if (!e.usable) continue;
    ++re.points;
    for (const auto& [name, v] : e.evaluation.responses)
      if (std::isfinite(v)) values[name].push_back(v);
  }
  for (const auto& [name, v] : values)
    if (v.size() >= 3) re.std_dev[name] = mean_and_std_dev(v).second;
  const auto& problem = ev.problem();
  for (std::size_t i = 0; i < problem.targets.size(); ++i) {
    const auto it = re.std_dev.find(problem.targets[i].name);
    if (it != re.std_dev.end())
      re.relative[problem.targets[i].name] = it->second / problem.scale(i);
  }
  re.estimated = !re.relative.empty();
  return re;
}

NoiseEstimate estimate_noise(Evaluator& ev, const std::vector<double>& u, std::uint64_t seed,
                             std::size_t n_seeds) {
  NoiseEstimate ne;
  if (n_seeds < 2) return ne;
  // The same parameters on n specimens, one parallel batch; the calibration specimen comes
  // first and is reused by the strategies.
  std::vector<std::uint64_t> seeds;
  for (std::size_t k = 0; k < n_seeds; ++k) seeds.push_back(seed + k);
  const std::vector<TraceEntry> res =
      ev.evaluate(std::vector<std::vector<double>>(n_seeds, u), seeds, "noise");
  std::map<std::string, std::vector<double>> values;
  for (std::size_t k = 0; k < res.size(); ++k) {
    if (!res[k].evaluation.feasible) continue;
    ne.seeds.push_back(seeds[k]);
    for (const auto& [name, v] : res[k].evaluation.responses)
      if (std::isfinite(v)) values[name].push_back(v);
  }
  const auto& problem = ev.problem();
  for (const auto& [name, v] : values) {
    if (v.size() < 2) continue;
    const auto [mean, sd] = mean_and_std_dev(v);
    ne.mean[name] = mean;
    ne.std_dev[name] = sd;
  }
  for (std::size_t i = 0; i < problem.targets.size(); ++i) {
    const auto it = ne.std_dev.find(problem.targets[i].name);
    if (it == ne.std_dev.end()) continue;
    const double rel = it->second / problem.scale(i);
    ne.relative[problem.targets[i].name] = rel;
    ne.misfit_resolution += problem.targets[i].weight * rel * rel;
  }
  ne.estimated = ne.seeds.size() >= 2 && !ne.relative.empty();
  return ne;
}

long pick_best(const Evaluator& ev, std::uint64_t seed, const std::vector<double>& tol,
               std::size_t end) {
  long best = -1;
  bool best_within = false;
  for (std::size_t k = 0; k < std::min(end, ev.evaluations()); ++k) {
    const auto& e = ev.entry(k);
    if (!e.usable || e.specimen_seed != seed) continue;
    const bool w = entry_within(tol, e);
    if (best < 0 || (w && !best_within) ||
        (w == best_within && e.misfit < ev.entry(static_cast<std::size_t>(best)).misfit)) {
      best = static_cast<long>(k);
      best_within = w;
    }
  }
  return best;
}

}  // namespace

CalibrationResult run_calibration(const CalibrationProblem& problem, Model& model,
                                  const CalibrationOptions& options,
                                  const ProgressCallback& progress) {
  // Everything is checked before the first evaluation.
  problem.check(model);
  const ParameterSpace space(problem);
  const auto option_errors = options.validate(problem, space);
  if (!option_errors.empty()) {
    std::string msg = "invalid calibration options:";
    for (const auto& x : option_errors) msg += "\n  " + x;
    throw InputError(msg);
  }

  std::unique_ptr<BatchExecutor> local;
  BatchExecutor* exec = options.executor;
  if (exec == nullptr) {
    local = std::make_unique<ThreadPoolExecutor>(options.workers);
    exec = local.get();
  }
  std::unique_ptr<EvaluationCache> cache;
  if (!options.cache_path.empty()) cache = std::make_unique<EvaluationCache>(options.cache_path);

  Evaluator ev(problem, space, model, *exec, cache.get(), options.max_evaluations, progress);
  const std::uint64_t seed = options.specimen_seed;
  std::vector<double> u = space.initial_unit();

  CalibrationResult res;
  res.strategy = options.strategy;
  for (const auto& p : model.parameters()) res.parameter_units[p.name] = p.unit;
  for (const auto& r : model.responses()) res.response_units[r.name] = r.unit;

  // What each phase expects to cost after it (calibrate/eta.hpp): the strategy's prior until it
  // says more, and the identifiability stencil at the end (a budget of its own).
  const std::size_t w = exec->concurrency();
  const std::size_t pairs =
      (options.strategy == "staged" || options.strategy == "newton")
          ? (options.staged.stages.empty() ? default_stages(problem, space).size()
                                           : options.staged.stages.size())
          : 0;
  const std::size_t roughness_points =
      options.roughness_probes >= 2 ? options.roughness_probes + 1 : 0;
  auto strategy_prior = [&] {
    const double left = static_cast<double>(ev.remaining());
    if (options.strategy == "newton")  // Jacobian batch, then 1-5 steps (newton.cpp)
      return batch_work(pairs, w) + lone_work(1.0, 2.0, 5.0);
    if (options.strategy ==
        "staged") {  // 2-3 rounds per stage, one more sweep at most (staged.cpp)
      const auto p =
          static_cast<double>(pairs) * static_cast<double>(rounds(options.staged.probes, w));
      return lone_work(p, 2.5 * p, 5.0 * p);
    }
    WorkEstimate b = lone_work(1.0, left, left);  // joint, nlopt: bounded by the budget only
    b.budget_bound = true;
    return b;
  };
  if (options.identifiability) ev.expect_later(batch_work(2 * space.size(), w));
  ev.expect(batch_work(roughness_points, w) + strategy_prior());
  res.noise = estimate_noise(ev, u, seed, options.noise_seeds);
  res.noise_evaluations = ev.evaluations();
  ev.expect(strategy_prior());
  res.roughness = estimate_roughness(ev, u, seed, options.roughness_probes, options.roughness_step);
  res.roughness_evaluations = ev.evaluations() - res.noise_evaluations;

  // Effective tolerance per target in normalised units: the study's, but never below a
  // fraction of the seed-to-seed noise nor a multiple of the roughness on the calibration
  // specimen (tighter is not resolvable).
  const std::size_t m = problem.targets.size();
  std::vector<double> tol(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::string& name = problem.targets[i].name;
    double t = problem.tolerance(i) / problem.scale(i);
    auto raise = [&](const std::map<std::string, double>& relative, double factor,
                     const std::string& why) {
      const auto it = relative.find(name);
      if (it == relative.end() || !(factor * it->second > t)) return;
      t = factor * it->second;
      res.notes.push_back("target " + name + ": tolerance raised to " +
                          format_number(t * problem.scale(i)) + " (" + why + ")");
    };
    raise(res.noise.relative, options.noise_tolerance_factor, "seed-to-seed noise");
    raise(res.roughness.relative, options.roughness_tolerance_factor,
          format_number(options.roughness_tolerance_factor) +
              " x its roughness on the calibration specimen");
    tol[i] = t;
  }
  auto best_within = [&] {
    const long b = ev.best(seed);
    if (b < 0) return false;
    for (std::size_t k = 0; k < ev.evaluations(); ++k)
      if (ev.entry(k).specimen_seed == seed && entry_within(tol, ev.entry(k))) return true;
    return false;
  };
  const double resolution = res.noise.estimated ? res.noise.misfit_resolution : 0.0;

  if (options.strategy == "staged") {
    const StagedOutcome so = run_staged(ev, u, seed, options.staged, tol);
    res.termination = so.converged ? "all targets within tolerance after " +
                                         std::to_string(so.sweeps) + " sweep(s)"
                                   : "stopped after " + std::to_string(so.sweeps) +
                                         " sweep(s) without meeting every target";
    for (const auto& n : so.notes) res.notes.push_back(n);
  } else if (options.strategy == "newton") {
    const NewtonOutcome no = run_newton(ev, u, seed, options.staged, tol);
    res.termination = no.converged ? "all targets within tolerance after " +
                                         std::to_string(no.iterations) + " quasi-Newton step(s)"
                                   : "stopped after " + std::to_string(no.iterations) +
                                         " quasi-Newton step(s) without meeting every target";
    for (const auto& n : no.notes) res.notes.push_back(n);
    if (no.stalled && ev.remaining() > 0) {
      const StagedOutcome so = run_staged(ev, u, seed, options.staged, tol);
      res.termination +=
          "; staged fallback: " +
          std::string(so.converged ? "all targets within tolerance" : "targets not met") +
          " after " + std::to_string(so.sweeps) + " sweep(s)";
      for (const auto& n : so.notes) res.notes.push_back(n);
    }
  } else if (options.strategy == "joint") {
    std::vector<double> sqrt_w(m);
    for (std::size_t i = 0; i < m; ++i) sqrt_w[i] = std::sqrt(problem.targets[i].weight);
    BatchResiduals f = [&](const std::vector<std::vector<double>>& pts) {
      const auto es = ev.evaluate(pts, seed, "ceres");
      std::vector<std::optional<std::vector<double>>> out(es.size());
      for (std::size_t k = 0; k < es.size(); ++k) {
        if (!es[k].usable) continue;
        std::vector<double> r = es[k].residuals;
        for (std::size_t i = 0; i < m; ++i) r[i] *= sqrt_w[i];
        out[k] = std::move(r);
      }
      return out;
    };
    CeresOptions co = options.ceres;
    co.cost_resolution =
        std::max(co.cost_resolution, 0.5 * options.noise_stop_fraction * resolution);
    co.evaluation_reserve = 2 * space.size() + 2;
    CeresHooks hooks{best_within, [&] { return ev.remaining(); }};
    const CeresOutcome out = minimize_ceres(f, m, u, co, hooks);
    res.termination = "ceres: " + out.termination;
  } else {
    double worst = 1.0;
    ScalarObjective f = [&](const std::vector<double>& x, bool& stop) {
      const TraceEntry e = ev.evaluate_one(x, seed, "nlopt:" + options.nlopt.algorithm);
      stop = entry_within(tol, e) || ev.remaining() == 0;
      if (!e.usable) return 10.0 * worst;  // a finite penalty keeps BOBYQA's model sane
      worst = std::max(worst, e.misfit);
      return e.misfit;
    };
    NloptOptions no = options.nlopt;
    no.max_evaluations = std::max<std::size_t>(1, ev.remaining());
    no.ftol_abs = std::max(no.ftol_abs, options.noise_stop_fraction * resolution);
    const NloptOutcome out = minimize_nlopt(f, u, no);
    res.termination = "nlopt " + options.nlopt.algorithm + ": " + out.status_text;
  }
  res.evaluations_to_converge = ev.evaluations();

  const long b = pick_best(ev, seed, tol, res.evaluations_to_converge);
  if (b < 0) {
    res.notes.push_back("no feasible evaluation at the calibration specimen");
    res.evaluations = ev.evaluations();
    res.model_runs = ev.model_runs();
    res.trace = ev.trace();
    return res;
  }
  const TraceEntry best = ev.entry(static_cast<std::size_t>(b));
  res.parameters = best.parameters;
  res.responses = best.evaluation.responses;
  res.misfit = best.misfit;
  res.converged = entry_within(tol, best);
  for (std::size_t i = 0; i < m; ++i)
    res.fits.push_back({problem.targets[i].name, problem.targets[i].value,
                        best.evaluation.responses.at(problem.targets[i].name), best.residuals[i],
                        tol[i] * problem.scale(i), std::abs(best.residuals[i]) <= tol[i]});

  if (options.identifiability) {
    const double h = options.identifiability_step;
    const auto pts = central_stencil(best.unit, h);
    ev.set_budget(ev.evaluations() + pts.size());
    ev.expect({});
    ev.expect_later({});
    const std::size_t before = ev.evaluations();
    const auto es = ev.evaluate(pts, seed, "identifiability");
    res.identifiability_evaluations = ev.evaluations() - before;
    const std::size_t n = space.size();
    std::vector<std::vector<double>> J(m, std::vector<double>(n, 0.0));
    for (std::size_t j = 0; j < n; ++j) {
      const TraceEntry* lo = es[2 * j].usable ? &es[2 * j] : &best;
      const TraceEntry* hi = es[2 * j + 1].usable ? &es[2 * j + 1] : &best;
      const double du = hi->unit[j] - lo->unit[j];
      if (du <= 0.0) continue;
      for (std::size_t i = 0; i < m; ++i)
        J[i][j] = std::sqrt(problem.targets[i].weight) * (hi->residuals[i] - lo->residuals[i]) / du;
    }
    // Noise of one Jacobian entry: difference of two noisy residuals over 2h.
    double sigma = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const auto it = res.noise.relative.find(problem.targets[i].name);
      if (it != res.noise.relative.end())
        sigma = std::max(sigma, std::sqrt(problem.targets[i].weight) * it->second);
      // On one specimen the Jacobian's noise is the roughness, where it was measured.
      const auto ir = res.roughness.relative.find(problem.targets[i].name);
      if (ir != res.roughness.relative.end())
        sigma = std::max(sigma, std::sqrt(problem.targets[i].weight) * ir->second);
    }
    std::vector<std::string> tnames;
    for (const auto& t : problem.targets) tnames.push_back(t.name);
    res.identifiability =
        analyse_identifiability(space.free_names(), tnames, J, std::sqrt(2.0) * sigma / (2.0 * h),
                                options.identifiability_options);
  }
  res.evaluations = ev.evaluations();
  res.model_runs = ev.model_runs();
  res.trace = ev.trace();
  return res;
}

void write_trace_csv(const std::string& path, const CalibrationResult& r) {
  std::set<std::string> pnames, rnames;
  for (const auto& t : r.trace) {
    for (const auto& [k, v] : t.parameters) pnames.insert(k);
    for (const auto& [k, v] : t.evaluation.responses) rnames.insert(k);
  }
  auto unit = [](const std::map<std::string, std::string>& u, const std::string& n) {
    const auto it = u.find(n);
    return it == u.end() ? std::string() : it->second;
  };
  std::string s = "index,stage,specimen_seed,from_cache,feasible";
  for (const auto& p : pnames)
    s += "," + csv_field(header_with_unit(p, unit(r.parameter_units, p)));
  for (const auto& x : rnames) s += "," + csv_field(header_with_unit(x, unit(r.response_units, x)));
  s += ",misfit,note\n";
  for (const auto& t : r.trace) {
    s += std::to_string(t.index) + "," + csv_field(t.stage) + "," +
         std::to_string(t.specimen_seed) + "," + (t.from_cache ? "1" : "0") + "," +
         (t.evaluation.feasible ? "1" : "0");
    for (const auto& p : pnames) {
      const auto it = t.parameters.find(p);
      s += "," + (it == t.parameters.end() ? std::string() : csv_number(it->second));
    }
    for (const auto& x : rnames) {
      const auto it = t.evaluation.responses.find(x);
      s += "," + (it == t.evaluation.responses.end() ? std::string() : csv_number(it->second));
    }
    s += "," + (t.usable ? csv_number(t.misfit) : std::string()) + "," +
         csv_field(t.evaluation.note) + "\n";
  }
  write_text_atomically(path, s);
}

}  // namespace creepdem::calibrate
