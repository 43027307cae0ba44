#include "calibrate/staged.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace creepdem::calibrate {

std::vector<std::string> StagedOptions::validate(const CalibrationProblem& problem,
                                                 const ParameterSpace& space) const {
  std::vector<std::string> e;
  const auto& names = space.free_names();
  std::set<std::string> params;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const auto& s = stages[k];
    const std::string sk = "staged.stages[" + std::to_string(k) + "]";
    if (std::find(names.begin(), names.end(), s.parameter) == names.end())
      e.push_back(sk + ".parameter = '" + s.parameter + "' is not a free parameter");
    else if (!params.insert(s.parameter).second)
      e.push_back(sk + ".parameter = '" + s.parameter + "' appears in two stages");
    bool found = false;
    for (const auto& t : problem.targets) found = found || t.name == s.target;
    if (!found) e.push_back(sk + ".target = '" + s.target + "' is not a target of the problem");
  }
  if (max_sweeps == 0) e.push_back("staged.max_sweeps = 0 violates > 0");
  if (max_evaluations_per_stage < 2) e.push_back("staged.max_evaluations_per_stage violates >= 2");
  if (!(probe_step > 0.0 && probe_step <= 0.5))
    e.push_back("staged.probe_step = " + format_number(probe_step) + " violates 0 < step <= 0.5");
  if (!(max_step >= probe_step && max_step <= 1.0))
    e.push_back("staged.max_step = " + format_number(max_step) +
                " violates probe_step <= step <= 1");
  if (probes == 0) e.push_back("staged.probes = 0 violates > 0");
  return e;
}

std::vector<Stage> default_stages(const CalibrationProblem& problem, const ParameterSpace& space) {
  // Order matters for Gauss-Seidel: the LM ratio depends on g_c only, E mostly on E* (and g_c),
  // sigma_peak on the strengths (and weakly on the others), so each stage meets settled inputs.
  static const std::pair<const char*, const char*> kPairs[] = {
      {"control_gap", "lm_to_fj_ratio"},
      {"effective_modulus", "youngs_modulus"},
      {"effective_modulus",
       "youngs_modulus_platen"},  // E from the platen strain, if that is the target
      {"tensile_strength", "tensile_strength_macro"},
      {"tensile_strength", "ucs_to_bts_ratio"},
      {"cohesion", "peak_stress"},
      {"tensile_strength", "peak_stress"},
  };
  const auto& names = space.free_names();
  std::set<std::string> used_p, used_t;
  std::vector<Stage> out;
  for (const auto& [p, t] : kPairs) {
    const bool has_p = std::find(names.begin(), names.end(), p) != names.end();
    bool has_t = false;
    for (const auto& x : problem.targets) has_t = has_t || x.name == t;
    if (has_p && has_t && !used_p.count(p) && !used_t.count(t)) {
      out.push_back({p, t});
      used_p.insert(p);
      used_t.insert(t);
    }
  }
  return out;
}

namespace {

struct Sample {
  double u;
  double g;  // normalised residual of the stage target
};

// Next point of a safeguarded secant: secant through the two samples closest to the root; if a
// sign change is known and the secant leaves the bracket, bisect the bracket instead.
double next_point(const std::vector<Sample>& s, double max_step, bool& bracketed) {
  std::vector<Sample> v = s;
  std::sort(v.begin(), v.end(),
            [](const Sample& a, const Sample& b) { return std::abs(a.g) < std::abs(b.g); });
  const Sample& best = v[0];
  double lo = -1.0, hi = 2.0;  // bracket [lo, hi] around the root if any
  bracketed = false;
  const Sample* neg = nullptr;
  const Sample* pos = nullptr;
  for (const auto& x : s) {
    if (x.g < 0 && (!neg || x.g > neg->g)) neg = &x;
    if (x.g > 0 && (!pos || x.g < pos->g)) pos = &x;
  }
  if (neg && pos) {
    bracketed = true;
    lo = std::min(neg->u, pos->u);
    hi = std::max(neg->u, pos->u);
  }
  double cand;
  const Sample& second = bracketed ? (best.g < 0 ? *pos : *neg) : v[1];
  const double du = second.u - best.u;
  const double dg = second.g - best.g;
  if (du != 0.0 && dg != 0.0)
    cand = best.u - best.g * du / dg;
  else
    cand = 0.5 * (lo + hi);
  if (bracketed) {
    // Stay strictly inside the bracket, off its ends, so each step shrinks it.
    const double w = hi - lo;
    if (!(cand > lo + 0.02 * w && cand < hi - 0.02 * w)) cand = 0.5 * (lo + hi);
  } else {
    cand = std::clamp(cand, best.u - max_step, best.u + max_step);
  }
  return std::clamp(cand, 0.0, 1.0);
}

}  // namespace

StagedOutcome run_staged(Evaluator& ev, std::vector<double>& u, std::uint64_t seed,
                         const StagedOptions& o, const std::vector<double>& tol) {
  const auto& problem = ev.problem();
  const auto& space = ev.space();
  const std::vector<Stage> stages = o.stages.empty() ? default_stages(problem, space) : o.stages;
  StagedOutcome out;
  std::map<std::string, double> slope;  // d g / d u per stage parameter, kept across sweeps

  auto all_within = [&](const TraceEntry& e) { return entry_within(tol, e); };
  // Expected work (calibrate/eta.hpp), in rounds of `probes` points. A stage not yet started
  // whose target is out of tolerance: 1-2 rounds with a remembered slope (a Newton step on it,
  // then a secant), 2-3 without (probe, secant, secant), at most max_evaluations_per_stage;
  // the running stage from its residual history (steps_left). Gauss-Seidel may need another
  // sweep (cross-couplings): none expected, one of two rounds per stage at most.
  const double per_round = static_cast<double>(rounds(o.probes, ev.concurrency()));
  const double cap = static_cast<double>(o.max_evaluations_per_stage);
  auto work = [&](double low, double expected, double high) {
    WorkEstimate w = lone_work(low * per_round, expected * per_round, high * per_round);
    w.evaluations = expected * static_cast<double>(o.probes);
    return w;
  };
  auto later_stages = [&](std::size_t from, std::size_t sweep, const TraceEntry& at) {
    WorkEstimate w;
    for (std::size_t k = from; k < stages.size(); ++k) {
      const std::size_t t = problem.target_index(stages[k].target);
      if (at.usable && std::abs(at.residuals[t]) <= tol[t]) continue;
      const bool known = slope.count(stages[k].parameter) > 0;
      w += work(1.0, known ? 1.5 : 2.5, std::min(cap, known ? 2.0 : 3.0));
    }
    if (sweep + 1 < o.max_sweeps) w += work(0.0, 0.0, 2.0 * static_cast<double>(stages.size()));
    return w;
  };

  ev.expect(later_stages(0, 0, {}));
  TraceEntry cur = ev.evaluate_one(u, seed, "staged:start");
  for (std::size_t sweep = 0; sweep < o.max_sweeps; ++sweep) {
    if (all_within(cur)) {
      out.converged = true;
      break;
    }
    ++out.sweeps;
    for (std::size_t si = 0; si < stages.size(); ++si) {
      const auto& st = stages[si];
      const std::size_t j = space.index(st.parameter);
      const std::size_t t = problem.target_index(st.target);
      const std::string label = "staged:" + st.parameter;
      if (!cur.usable || std::abs(cur.residuals[t]) <= tol[t]) continue;
      std::vector<Sample> hist{{u[j], cur.residuals[t]}};
      std::vector<TraceEntry> entries{cur};
      std::size_t used = 0;
      std::vector<double> infeasible;  // stage-parameter values that gave no usable result
      double retreat = -1.0;           // next point after an infeasible one, if set
      while (used < o.max_evaluations_per_stage && ev.remaining() > 0) {
        // Propose this round's points: a Newton step on the remembered slope, else a probe.
        std::vector<double> cand;
        if (retreat >= 0.0) {
          cand.push_back(retreat);
          retreat = -1.0;
        } else if (hist.size() == 1) {
          const auto it = slope.find(st.parameter);
          if (it != slope.end() && it->second != 0.0)
            cand.push_back(
                std::clamp(u[j] - hist[0].g / it->second, u[j] - o.max_step, u[j] + o.max_step));
          else
            cand.push_back(u[j] + (u[j] + o.probe_step <= 1.0 ? o.probe_step : -o.probe_step));
        } else {
          bool br = false;
          cand.push_back(next_point(hist, o.max_step, br));
        }
        // Extra points for parallel rounds spread around the main candidate.
        for (std::size_t k = 1; k < o.probes; ++k) {
          const double d = o.probe_step * static_cast<double>((k + 1) / 2) * (k % 2 ? 1.0 : -1.0);
          cand.push_back(cand[0] + d);
        }
        std::vector<std::vector<double>> pts;
        for (double c : cand) {
          auto p = u;
          p[j] = std::clamp(c, 0.0, 1.0);
          pts.push_back(std::move(p));
        }
        {
          // This stage after this round (its two best residuals in tolerance units), then the rest.
          auto v = hist;
          std::sort(v.begin(), v.end(),
                    [](const Sample& a, const Sample& b) { return std::abs(a.g) < std::abs(b.g); });
          const double tt = std::max(tol[t], 1e-12);
          const double now = std::abs(v[0].g) / tt;
          const double before =
              v.size() > 1 ? std::abs(v[1].g) / tt : std::numeric_limits<double>::infinity();
          const StepRange k = steps_left(
              before, now, 3.0, cap - static_cast<double>(used) / static_cast<double>(o.probes));
          ev.expect(work(std::max(0.0, k.low - 1.0), std::max(0.0, k.expected - 1.0),
                         std::max(0.0, k.high - 1.0)) +
                    later_stages(si + 1, sweep, cur));
        }
        const auto res = ev.evaluate(pts, seed, label);
        used += res.size();
        bool progressed = false;
        for (std::size_t k = 0; k < res.size(); ++k) {
          if (!res[k].usable) {
            if (res[k].evaluation.note != "budget exhausted") infeasible.push_back(pts[k][j]);
            continue;
          }
          const double uk = pts[k][j];
          bool dup = false;
          for (const auto& h : hist) dup = dup || h.u == uk;
          if (dup) continue;
          hist.push_back({uk, res[k].residuals[t]});
          entries.push_back(res[k]);
          progressed = true;
        }
        if (!progressed) {
          // Infeasible: retreat halfway towards the best feasible sample (a first probe flips
          // to the other side instead); give up once the retreat is below a probe step.
          const auto bestf = std::min_element(
              hist.begin(), hist.end(),
              [](const Sample& a, const Sample& b) { return std::abs(a.g) < std::abs(b.g); });
          if (infeasible.empty() || used >= o.max_evaluations_per_stage) break;
          const double bad = infeasible.back();
          double next = hist.size() == 1 ? bestf->u - (bad - bestf->u) : 0.5 * (bestf->u + bad);
          next = std::clamp(next, 0.0, 1.0);
          if (std::abs(next - bestf->u) < 0.25 * o.probe_step) break;
          retreat = next;
          continue;
        }
        const auto best = std::min_element(
            hist.begin(), hist.end(),
            [](const Sample& a, const Sample& b) { return std::abs(a.g) < std::abs(b.g); });
        if (std::abs(best->g) <= tol[t]) break;
        // Pinned at a bound with the residual keeping its sign: the target is out of reach.
        if ((best->u == 0.0 || best->u == 1.0) && hist.size() >= 3) {
          bool same_sign = true;
          for (const auto& h : hist) same_sign = same_sign && (h.g > 0) == (best->g > 0);
          if (same_sign) {
            out.notes.push_back(st.target + " not reachable by " + st.parameter +
                                " within its bounds");
            break;
          }
        }
      }
      // Remember the secant slope through the two best samples for the next sweep.
      if (hist.size() >= 2) {
        auto v = hist;
        std::sort(v.begin(), v.end(),
                  [](const Sample& a, const Sample& b) { return std::abs(a.g) < std::abs(b.g); });
        if (v[1].u != v[0].u) {
          const double s = (v[1].g - v[0].g) / (v[1].u - v[0].u);
          if (s != 0.0 && std::isfinite(s)) slope[st.parameter] = s;
        }
      }
      // Move to the sample with the smallest stage residual.
      std::size_t bi = 0;
      for (std::size_t k = 1; k < hist.size(); ++k)
        if (std::abs(hist[k].g) < std::abs(hist[bi].g)) bi = k;
      u[j] = hist[bi].u;
      cur = entries[bi];
      if (all_within(cur)) break;
    }
    if (ev.remaining() == 0) break;
  }
  ev.expect({});
  out.converged = all_within(cur);
  return out;
}

}  // namespace creepdem::calibrate
