#include "calibrate/newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace creepdem::calibrate {

namespace {

// Solves A x = b (n small) by Gaussian elimination with partial pivoting; false if singular.
bool solve_dense(std::vector<std::vector<double>> a, std::vector<double> b,
                 std::vector<double>& x) {
  const std::size_t n = b.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    if (!(std::abs(a[p][c]) > 0.0) || !std::isfinite(a[p][c])) return false;
    std::swap(a[p], a[c]);
    std::swap(b[p], b[c]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  x.assign(n, 0.0);
  for (std::size_t c = n; c-- > 0;) {
    double s = b[c];
    for (std::size_t k = c + 1; k < n; ++k) s -= a[c][k] * x[k];
    x[c] = s / a[c][c];
  }
  for (double v : x)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

NewtonOutcome run_newton(Evaluator& ev, std::vector<double>& u, std::uint64_t seed,
                         const StagedOptions& o, const std::vector<double>& tol) {
  const auto& problem = ev.problem();
  const auto& space = ev.space();
  const std::vector<Stage> stages = o.stages.empty() ? default_stages(problem, space) : o.stages;
  const std::size_t n = stages.size();
  std::vector<std::size_t> pj(n), tj(n);
  for (std::size_t k = 0; k < n; ++k) {
    pj[k] = space.index(stages[k].parameter);
    tj[k] = problem.target_index(stages[k].target);
  }
  NewtonOutcome out;
  auto all_within = [&](const TraceEntry& e) { return entry_within(tol, e); };
  // Merit: worst target in units of its tolerance (the stopping rule's own measure).
  auto merit = [&](const TraceEntry& e) {
    if (!e.usable) return std::numeric_limits<double>::infinity();
    double m = 0.0;
    for (std::size_t i = 0; i < tol.size(); ++i)
      m = std::max(m, std::abs(e.residuals[i]) / (tol[i] > 0.0 ? tol[i] : 1e-12));
    return m;
  };
  // For the ETA: the RMS of the residuals in units of their tolerances, smoother than the worst
  // one (a step that improves one target and not the worst still shows its progress).
  auto rms_merit = [&](const TraceEntry& e) {
    if (!e.usable || tol.empty()) return std::numeric_limits<double>::infinity();
    double ss = 0.0;
    for (std::size_t i = 0; i < tol.size(); ++i) {
      const double q = e.residuals[i] / (tol[i] > 0.0 ? tol[i] : 1e-12);
      ss += q * q;
    }
    return std::sqrt(ss / static_cast<double>(tol.size()));
  };
  auto paired = [&](const TraceEntry& e) {
    std::vector<double> g(n);
    for (std::size_t k = 0; k < n; ++k) g[k] = e.residuals[tj[k]];
    return g;
  };

  // Expected work (calibrate/eta.hpp): the Jacobian batch, then quasi-Newton steps; a step
  // that fails is halved up to four times, so one attempt costs up to five evaluations.
  const double prior_high = 5.0;
  const WorkEstimate jacobian = batch_work(n, ev.concurrency());
  auto steps_work = [&](double before, double now) {
    const StepRange k = steps_left(before, now, prior_high, static_cast<double>(ev.remaining()));
    return lone_work(k.low, k.expected, k.high);
  };
  const double inf = std::numeric_limits<double>::infinity();
  ev.expect(jacobian + steps_work(inf, inf));
  TraceEntry cur = ev.evaluate_one(u, seed, "newton:start");
  if (!cur.usable) {
    out.notes.push_back("newton: the start point is not usable (" + cur.evaluation.note + ")");
    return out;
  }
  if (all_within(cur) || n == 0) {
    out.converged = all_within(cur);
    return out;
  }
  // Jacobian columns by forward differences, one batch.
  std::vector<std::vector<double>> pts;
  std::vector<double> h(n);
  for (std::size_t k = 0; k < n; ++k) {
    h[k] = u[pj[k]] + o.probe_step <= 1.0 ? o.probe_step : -o.probe_step;
    auto p = u;
    p[pj[k]] += h[k];
    pts.push_back(std::move(p));
  }
  ev.expect(steps_work(inf, rms_merit(cur)));
  auto probes = ev.evaluate(pts, seed, "newton:jacobian");
  // An unusable probe (e.g. a collapsed specimen) is retried on the other side.
  {
    std::vector<std::size_t> redo;
    std::vector<std::vector<double>> again;
    for (std::size_t k = 0; k < n; ++k) {
      if (probes[k].usable || probes[k].evaluation.note == "budget exhausted") continue;
      const double hk = -h[k];
      if (u[pj[k]] + hk < 0.0 || u[pj[k]] + hk > 1.0) continue;
      h[k] = hk;
      auto p = u;
      p[pj[k]] += h[k];
      again.push_back(std::move(p));
      redo.push_back(k);
    }
    if (!again.empty()) {
      const auto r = ev.evaluate(again, seed, "newton:jacobian");
      for (std::size_t m = 0; m < redo.size(); ++m) probes[redo[m]] = r[m];
    }
  }
  std::vector<std::vector<double>> J(n, std::vector<double>(n, 0.0));
  const std::vector<double> g0 = paired(cur);
  for (std::size_t k = 0; k < n; ++k) {
    if (!probes[k].usable) {
      out.notes.push_back("newton: difference probe of " + stages[k].parameter + " not usable (" +
                          probes[k].evaluation.note + ")");
      out.stalled = true;
      return out;
    }
    const std::vector<double> gk = paired(probes[k]);
    for (std::size_t i = 0; i < n; ++i) J[i][k] = (gk[i] - g0[i]) / h[k];
  }
  // A probe may already be better than the start.
  for (const auto& p : probes)
    if (merit(p) < merit(cur)) {
      cur = p;
      u = p.unit;
    }

  double shrink = 1.0;
  double merit_before = inf;  // rms_merit before the last accepted step
  while (ev.remaining() > 0 && !all_within(cur)) {
    const std::vector<double> g = paired(cur);
    std::vector<double> d;
    std::vector<double> rhs(n);
    for (std::size_t i = 0; i < n; ++i) rhs[i] = -g[i];
    if (!solve_dense(J, rhs, d)) {
      out.notes.push_back("newton: singular Jacobian (a parameter does not move its target)");
      out.stalled = true;
      break;
    }
    double dmax = 0.0;
    for (double v : d) dmax = std::max(dmax, std::abs(v));
    const double scale = shrink * (dmax > o.max_step ? o.max_step / dmax : 1.0);
    auto p = u;
    std::vector<double> step(n);
    for (std::size_t k = 0; k < n; ++k) {
      p[pj[k]] = std::clamp(u[pj[k]] + scale * d[k], 0.0, 1.0);
      step[k] = p[pj[k]] - u[pj[k]];
    }
    double sn = 0.0;
    for (double v : step) sn += v * v;
    if (!(sn > 1e-16)) {
      out.notes.push_back("newton: step vanished at a bound (a target may be out of reach)");
      out.stalled = true;
      break;
    }
    ++out.iterations;
    {
      // After this step: the steps the merit history predicts, less this one.
      const StepRange k =
          steps_left(merit_before, rms_merit(cur), prior_high, static_cast<double>(ev.remaining()));
      ev.expect(lone_work(std::max(0.0, k.low - 1.0), std::max(0.0, k.expected - 1.0),
                          std::max(0.0, k.high - 1.0)));
    }
    const TraceEntry e = ev.evaluate_one(p, seed, "newton:step");
    if (!e.usable) {
      if (e.evaluation.note == "budget exhausted") break;
      shrink *= 0.5;  // infeasible: retreat towards the current point
      if (shrink < 1.0 / 16.0) {
        out.notes.push_back("newton: no usable point along the step");
        out.stalled = true;
        break;
      }
      continue;
    }
    // Broyden's good update with the actual step: J += (dg - J s) s^T / (s^T s).
    const std::vector<double> ge = paired(e);
    for (std::size_t i = 0; i < n; ++i) {
      double js = 0.0;
      for (std::size_t k = 0; k < n; ++k) js += J[i][k] * step[k];
      const double c = (ge[i] - g[i] - js) / sn;
      for (std::size_t k = 0; k < n; ++k) J[i][k] += c * step[k];
    }
    if (merit(e) < merit(cur)) {
      merit_before = rms_merit(cur);
      cur = e;
      u = p;
      shrink = 1.0;
    } else {
      shrink *= 0.5;
      if (shrink < 1.0 / 16.0) {
        out.notes.push_back(
            "newton: no decrease along the step (response rougher than the tolerance?)");
        out.stalled = true;
        break;
      }
    }
  }
  ev.expect({});
  out.converged = all_within(cur);
  return out;
}

}  // namespace creepdem::calibrate
