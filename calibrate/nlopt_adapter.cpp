// The only file that talks to NLopt 2.7 (C API; the handle is owned by a unique_ptr).
#include "calibrate/nlopt_adapter.hpp"

#include <nlopt.h>

#include <cmath>
#include <exception>
#include <memory>

#include "calibrate/errors.hpp"
#include "calibrate/problem.hpp"

namespace creepdem::calibrate {

namespace {

struct AlgorithmName {
  const char* name;
  nlopt_algorithm algorithm;
  bool global;
};

constexpr AlgorithmName kAlgorithms[] = {
    {"bobyqa", NLOPT_LN_BOBYQA, false},
    {"cobyla", NLOPT_LN_COBYLA, false},
    {"neldermead", NLOPT_LN_NELDERMEAD, false},
    {"sbplx", NLOPT_LN_SBPLX, false},
    {"crs2_lm", NLOPT_GN_CRS2_LM, true},
    {"esch", NLOPT_GN_ESCH, true},
    {"isres", NLOPT_GN_ISRES, true},
};

const AlgorithmName* lookup(const std::string& name) {
  for (const auto& a : kAlgorithms)
    if (name == a.name) return &a;
  return nullptr;
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using OptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

// Context reached through NLopt's void* data pointer (no globals).
struct Context {
  const ScalarObjective* f;
  nlopt_opt opt;
  std::size_t calls = 0;
  std::vector<double> best_u;
  double best = HUGE_VAL;
  std::exception_ptr error;
};

double trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only: NLopt never asks for a gradient
  std::vector<double> u(x, x + n);
  bool stop = false;
  double v = HUGE_VAL;
  try {
    v = (*c->f)(u, stop);
  } catch (...) {
    // Exceptions must not cross NLopt's C frames: keep it, stop, rethrow after nlopt_optimize.
    c->error = std::current_exception();
    stop = true;
  }
  ++c->calls;
  if (!std::isfinite(v)) v = HUGE_VAL;
  if (v < c->best) {
    c->best = v;
    c->best_u = u;
  }
  if (stop) nlopt_force_stop(c->opt);
  return v;
}

const char* result_text(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached (improvement below the noise resolution)";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation budget reached";
    case NLOPT_MAXTIME_REACHED:
      return "time limit reached";
    case NLOPT_FORCED_STOP:
      return "stopped (targets within tolerance or budget)";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_FAILURE:
      return "failure";
    default:
      return "unknown";
  }
}

}  // namespace

std::vector<std::string> NloptOptions::validate() const {
  std::vector<std::string> e;
  if (lookup(algorithm) == nullptr) {
    std::string known;
    for (const auto& a : kAlgorithms) known += std::string(known.empty() ? "" : ", ") + a.name;
    e.push_back("nlopt.algorithm = '" + algorithm + "' is unknown (known: " + known + ")");
  }
  if (max_evaluations == 0) e.push_back("nlopt.max_evaluations = 0 violates > 0");
  if (!(ftol_abs >= 0.0))
    e.push_back("nlopt.ftol_abs = " + format_number(ftol_abs) + " violates >= 0");
  if (!(xtol_rel >= 0.0))
    e.push_back("nlopt.xtol_rel = " + format_number(xtol_rel) + " violates >= 0");
  if (!(initial_step > 0.0 && initial_step <= 0.5))
    e.push_back("nlopt.initial_step = " + format_number(initial_step) +
                " violates 0 < step <= 0.5");
  return e;
}

std::vector<std::string> nlopt_algorithm_names() {
  std::vector<std::string> v;
  for (const auto& a : kAlgorithms) v.emplace_back(a.name);
  return v;
}

bool is_global_nlopt_algorithm(const std::string& name) {
  const auto* a = lookup(name);
  return a != nullptr && a->global;
}

NloptOutcome minimize_nlopt(const ScalarObjective& f, const std::vector<double>& u0,
                            const NloptOptions& o) {
  const auto errors = o.validate();
  if (!errors.empty()) throw InputError(errors.front());
  const auto* a = lookup(o.algorithm);
  const auto n = static_cast<unsigned>(u0.size());
  OptHandle opt(nlopt_create(a->algorithm, n));
  if (!opt) throw EvaluationError("nlopt_create failed for " + o.algorithm);
  // The global methods draw from NLopt's own generator: seed it so a run is repeatable.
  nlopt_srand(static_cast<unsigned long>(o.random_seed));

  Context ctx{&f, opt.get(), 0, {}, HUGE_VAL, nullptr};
  const std::vector<double> lo(n, 0.0), hi(n, 1.0), step(n, o.initial_step);
  nlopt_set_lower_bounds(opt.get(), lo.data());
  nlopt_set_upper_bounds(opt.get(), hi.data());
  nlopt_set_min_objective(opt.get(), trampoline, &ctx);
  nlopt_set_maxeval(opt.get(), static_cast<int>(o.max_evaluations));
  if (o.ftol_abs > 0.0) nlopt_set_ftol_abs(opt.get(), o.ftol_abs);
  if (o.xtol_rel > 0.0) nlopt_set_xtol_rel(opt.get(), o.xtol_rel);
  if (!a->global) nlopt_set_initial_step(opt.get(), step.data());
  if (o.population > 0) nlopt_set_population(opt.get(), o.population);

  std::vector<double> x = u0;
  double fx = HUGE_VAL;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &fx);
  if (ctx.error) std::rethrow_exception(ctx.error);

  NloptOutcome out;
  out.status = static_cast<int>(r);
  out.status_text = result_text(r);
  out.calls = ctx.calls;
  out.u = ctx.best_u.empty() ? x : ctx.best_u;
  out.value = ctx.best;
  return out;
}

}  // namespace creepdem::calibrate
