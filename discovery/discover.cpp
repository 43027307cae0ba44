#include "discovery/discover.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "models/errors.hpp"
#include "models/fit/goodness.hpp"
#include "models/random.hpp"
#include "models/report/compare.hpp"

namespace creepdem::discovery {

namespace m = creepdem::models;

std::vector<std::string> DiscoveryOptions::validate() const {
  std::vector<std::string> e;
  if (base != "burgers" && base != "norton_burgers" && base != "dem")
    e.push_back("discovery.base = '" + base + "' must be burgers, norton_burgers or dem");
  for (const auto& k : effects) {
    try {
      (void)parse_effect(k);
    } catch (const m::InputError& x) {
      e.push_back(std::string("discovery.effects: ") + x.what());
    }
  }
  if (max_fit_points < 50) e.push_back("discovery.max_fit_points must be >= 50");
  if (!(bic_threshold >= 0.0)) e.push_back("discovery.bic_threshold must be >= 0");
  if (bootstrap_resamples < 1) e.push_back("discovery.bootstrap_resamples must be >= 1");
  if (!(bootstrap_acceptance > 0.0 && bootstrap_acceptance <= 1.0))
    e.push_back("discovery.bootstrap_acceptance must be in (0, 1]");
  if (!(stability_factor > 1.0)) e.push_back("discovery.stability_factor must be > 1");
  if (!(noise_window >= 0.0)) e.push_back("discovery.noise_window must be >= 0 (0 = auto)");
  if (!(significance > 0.0 && significance < 1.0))
    e.push_back("discovery.significance must be in (0, 1)");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-3))
    e.push_back("discovery.relative_tolerance must be in (0, 1e-3)");
  if (max_iterations <= 0) e.push_back("discovery.max_iterations must be > 0");
  if (max_effects < 1) e.push_back("discovery.max_effects must be >= 1");
  if (!(damage_exponent > 0.0)) e.push_back("discovery.damage_exponent must be > 0");
  if (!(temperature_bin > 0.0)) e.push_back("discovery.temperature_bin must be > 0");
  return e;
}

const EffectInfo& DiscoveryResult::info_of(Effect e) const {
  for (const auto& i : effect_infos)
    if (i.effect == e) return i;
  return info(e);
}

std::string CandidateScore::verdict() const {
  if (!not_applicable.empty()) return "not applicable: " + not_applicable;
  if (!pass_bic) return "rejected: Delta BIC below threshold";
  if (!heldout_done) return "rejected: held-out check impossible (fewer than 2 creep holds)";
  if (!pass_heldout) return "rejected: no improvement on held-out stages";
  if (!bootstrap) return "not bootstrapped (a stronger candidate was accepted)";
  if (!pass_bootstrap) return "rejected: unstable under block bootstrap";
  return "accepted";
}

namespace {

struct Grid {
  std::vector<std::size_t> index;  // record samples used by the fits
  std::vector<double> t, y;
};

Grid make_grid(const m::LabRecord& rec, std::size_t max_points) {
  Grid g;
  const std::size_t stride = std::max<std::size_t>(1, (rec.size() + max_points - 1) / max_points);
  for (std::size_t i = 0; i < rec.size(); i += stride) g.index.push_back(i);
  if (g.index.back() != rec.size() - 1) g.index.push_back(rec.size() - 1);
  for (auto i : g.index) {
    g.t.push_back(rec.time[i]);
    g.y.push_back(rec.axial_strain[i]);
  }
  return g;
}

std::vector<double> residuals(std::span<const double> pred, std::span<const double> y) {
  std::vector<double> r(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) r[i] = pred[i] - y[i];
  return r;
}

double sum_sq(std::span<const double> r) {
  double s = 0.0;
  for (double v : r) s += v * v;
  return s;
}

// Delta BIC of candidate over base with the noise variance profiled out (SSE/N) and the
// sample size replaced by N_eff = N / tau_int of the candidate's residuals:
//   Delta BIC = N_eff ln(SSE_base/SSE_cand) - k ln N_eff    (Schwarz 1978 with N -> N_eff).
struct Score {
  double delta_bic = 0.0, n_eff = 0.0, tau = 1.0;
};
Score score(double sse_base, double sse_cand, std::span<const double> cand_residual, int k,
            bool correlated) {
  Score s;
  s.tau = correlated ? integrated_autocorrelation_time(cand_residual) : 1.0;
  s.n_eff = static_cast<double>(cand_residual.size()) / s.tau;
  const double ratio = sse_cand > 0.0 ? sse_base / sse_cand : 1.0;
  s.delta_bic = s.n_eff * std::log(std::max(ratio, 1e-300)) - k * std::log(std::max(s.n_eff, 2.0));
  return s;
}

// Effect size relative to neutral, for the stability check.
bool stable_size(const EffectInfo& inf, double fitted, double resampled, double factor) {
  if (inf.log_neutral) {
    const double q = resampled / fitted;
    return q > 1.0 / factor && q < factor;
  }
  const double a = fitted - inf.neutral, b = resampled - inf.neutral;
  if (!(a * b > 0.0)) return false;
  const double q = b / a;
  return q > 1.0 / factor && q < factor;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Block ordinal per stage for the held-out folds: a creep hold, the loading ramp before it and
// the unloading / recovery after it form one block.
std::vector<int> stage_blocks(const std::vector<m::Stage>& stages) {
  std::vector<int> ord(stages.size(), -1);
  int c = -1;
  for (std::size_t k = 0; k < stages.size(); ++k)
    if (stages[k].kind == m::StageKind::creep_hold) ord[k] = ++c;
  const int n_holds = c + 1;
  int prev = -1;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    if (ord[k] >= 0 && stages[k].kind == m::StageKind::creep_hold) {
      prev = ord[k];
      continue;
    }
    if (stages[k].kind == m::StageKind::loading) {
      ord[k] = std::min(prev + 1, std::max(n_holds - 1, 0));
    } else {
      ord[k] = std::max(prev, 0);
    }
  }
  return ord;
}

Localisation localise(const m::LabRecord& rec, const std::vector<m::Stage>& stages,
                      const std::vector<m::StageSummary>& summary, std::span<const double> pred,
                      const DiscoveryOptions& o) {
  Localisation loc;
  const std::vector<double> r = residuals(pred, rec.axial_strain);
  const std::vector<double> q = rec.deviator();
  loc.rmse = std::sqrt(sum_sq(r) / static_cast<double>(r.size()));
  std::vector<Segment> holds;
  std::vector<double> durations;
  for (const auto& s : stages)
    if (m::is_hold(s.kind)) {
      holds.push_back({s.begin, s.end});
      durations.push_back(s.t_end - s.t_begin);
    }
  const double window = o.noise_window > 0.0 ? o.noise_window
                        : durations.empty()  ? (rec.time.back() - rec.time.front()) / 6.0
                                             : median(durations) / 6.0;
  loc.noise = estimate_noise(rec.time, r, holds, window);
  const double phi = std::max(0.0, loc.noise.ar1);
  const double tau = (1.0 + phi) / (1.0 - phi);
  const double sigma = loc.noise.total > 0.0 ? loc.noise.total : robust_sigma(r);
  {
    const auto w = prewhiten(r, phi);
    loc.runs = runs_test(w);
    loc.ljung_box = ljung_box(w, 20, 0);
  }
  // Phases per stage.
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const m::Stage& st = stages[k];
    const double d = st.t_end - st.t_begin;
    std::vector<std::pair<std::string, double>> cuts;  // phase name and its end time
    switch (st.kind) {
      case m::StageKind::loading:
        cuts = {{"loading jump", st.t_end}};
        break;
      case m::StageKind::unloading:
        cuts = {{"unloading", st.t_end}};
        break;
      case m::StageKind::recovery_hold:
        cuts = {{"recovery", st.t_end}};
        break;
      case m::StageKind::other_hold:
        cuts = {{"other hold", st.t_end}};
        break;
      case m::StageKind::creep_hold:
        // Primary: the first quarter of the hold; tertiary: the last quarter of a hold whose
        // rate rises (models' accelerating flag), secondary in between.
        if (k < summary.size() && summary[k].accelerating)
          cuts = {{"primary", st.t_begin + 0.25 * d},
                  {"secondary", st.t_begin + 0.75 * d},
                  {"tertiary", st.t_end}};
        else
          cuts = {{"primary", st.t_begin + 0.25 * d}, {"secondary", st.t_end}};
        break;
    }
    std::size_t i = st.begin;
    double t0 = st.t_begin;
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      const auto& [name, t1] = cuts[c];
      const bool last = c + 1 == cuts.size();
      PhaseResidual p;
      p.stage = k + 1;
      p.kind = st.kind;
      p.phase = name;
      p.t_begin = t0;
      p.t_end = t1;
      std::vector<double> seg;
      while (i < st.end && (last || rec.time[i] < t1)) seg.push_back(r[i++]);
      t0 = t1;
      p.points = seg.size();
      if (seg.empty()) continue;
      double sum = 0.0;
      for (double v : seg) sum += v;
      p.bias = sum / static_cast<double>(seg.size());
      p.rmse = std::sqrt(sum_sq(seg) / static_cast<double>(seg.size()));
      if (sigma > 0.0) {
        p.bias_z = p.bias / (sigma * std::sqrt(tau / static_cast<double>(seg.size())));
        p.bias_p = normal_two_sided_p(p.bias_z);
      }
      const auto w = prewhiten(seg, phi);
      p.runs = runs_test(w);
      p.ljung_box = ljung_box(w, std::min<std::size_t>(10, seg.size() / 5), 0);
      loc.phases.push_back(p);
    }
  }
  const double alpha =
      o.significance / (3.0 * static_cast<double>(std::max<std::size_t>(loc.phases.size(), 1)));
  for (auto& p : loc.phases)
    p.significant = p.bias_p < alpha || p.runs.p < alpha || p.ljung_box.p < alpha;
  // Covariate regression on hold samples.
  std::vector<double> y;
  std::vector<std::vector<double>> cov(rec.temperature.empty() ? 3 : 4);
  for (const auto& st : stages) {
    if (!m::is_hold(st.kind)) continue;
    for (std::size_t i = st.begin; i < st.end; ++i) {
      y.push_back(r[i]);
      cov[0].push_back(q[i]);
      cov[1].push_back(rec.time[i] - st.t_begin);
      cov[2].push_back(rec.axial_strain[i]);
      if (!rec.temperature.empty()) cov[3].push_back(rec.temperature[i]);
    }
  }
  std::vector<std::string> names{"stress", "time_in_stage", "cumulative_strain"};
  if (!rec.temperature.empty()) names.push_back("temperature");
  loc.covariates = gls_regression(y, cov, names, phi);
  return loc;
}

std::vector<double> on_record(const BaseModel& base, const EffectFit& f, const m::LabRecord& rec) {
  return base.predict(f, rec.time);
}

}  // namespace

m::PiecewiseLinear ramp_fitted_history(const std::vector<double>& t, const std::vector<double>& q,
                                       const m::SegmentationResult& seg) {
  // Holds in order, with the record start as a pseudo-hold at its first stress.
  struct Hold {
    double level, t_first, t_last;
  };
  std::vector<Hold> holds;
  bool first_is_hold = false;
  for (std::size_t k = 0; k < seg.stages.size(); ++k) {
    const auto& st = seg.stages[k];
    if (!m::is_hold(st.kind)) continue;
    if (st.begin == 0) first_is_hold = true;
    holds.push_back({st.level, t[st.begin], t[st.end - 1]});
  }
  if (!first_is_hold) holds.insert(holds.begin(), Hold{q.front(), t.front(), t.front()});
  std::vector<double> bt, bv;
  const auto add = [&](double time, double value) {
    if (bt.empty() || time > bt.back()) {
      bt.push_back(time);
      bv.push_back(value);
    }
  };
  add(holds.front().t_first, holds.front().level);
  for (std::size_t h = 0; h < holds.size(); ++h) {
    add(holds[h].t_last, holds[h].level);
    if (h + 1 == holds.size()) break;
    const Hold& a = holds[h];
    const Hold& b = holds[h + 1];
    // Least-squares line through the ramp samples clear of both levels (5 % of the step).
    const double step = b.level - a.level, band = 0.05 * std::abs(step);
    double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] <= a.t_last || t[i] >= b.t_first) continue;
      if (std::abs(q[i] - a.level) < band || std::abs(q[i] - b.level) < band) continue;
      s0 += 1;
      s1 += t[i];
      s2 += t[i] * t[i];
      sy += q[i];
      sty += t[i] * q[i];
    }
    // The ramp lies between the last sample still at level a and the first already at b: a
    // logger sampling slower than the ramp puts no sample on it, and the ramp is then at most
    // as long as that gap (not the span to the first sample of the segmented hold).
    double lo = a.t_last, hi = b.t_first;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] <= a.t_last || t[i] >= b.t_first) continue;
      if (std::abs(q[i] - a.level) < band) lo = std::max(lo, t[i]);
      if (std::abs(q[i] - b.level) < band) hi = std::min(hi, t[i]);
    }
    double t_up = lo, t_down = hi;
    const double det = s0 * s2 - s1 * s1;
    if (s0 >= 2 && det > 0.0) {
      const double slope = (s0 * sty - s1 * sy) / det;
      const double icpt = (sy - slope * s1) / s0;
      if (slope * step > 0.0) {
        // Samples on the ramp: the fitted line places it (within the segmented gap).
        t_up = std::clamp((a.level - icpt) / slope, a.t_last, b.t_first);
        t_down = std::clamp((b.level - icpt) / slope, t_up, b.t_first);
      }
    }
    // A degenerate line (zero length) falls back to the bounds, so the breakpoints increase.
    if (!(t_down > t_up)) {
      t_up = lo;
      t_down = hi > lo ? hi : b.t_first;
    }
    add(t_up, a.level);
    add(t_down, b.level);
  }
  // A record ending on a ramp follows it to its last sample.
  if (!seg.stages.empty() && !m::is_hold(seg.stages.back().kind))
    add(t.back(), q.back());
  else
    add(t.back(), bv.back());
  return {bt, bv};
}

DiscoveryResult run_discovery(const BaseModel& base, const m::LabRecord& rec,
                              const m::SegmentationResult& seg,
                              const std::vector<m::StageSummary>& summary,
                              const DiscoveryOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (const auto e = o.validate(); !e.empty()) {
    std::string msg = "invalid discovery options:";
    for (const auto& x : e) msg += "\n  " + x;
    throw m::InputError(msg);
  }
  if (rec.size() < 20) throw m::InputError("discovery: the record has fewer than 20 samples");
  m::require_plausible(rec);
  DiscoveryResult res;
  res.base = base.name();
  res.segmentation = seg;
  res.stages = summary;
  for (const auto& i : effect_library()) res.effect_infos.push_back(base.effect_info(i.effect));
  const auto& stages = seg.stages;
  const Grid g = make_grid(rec, o.max_fit_points);
  res.fit_points = g.t.size();

  // 1. Base fit and localisation.
  res.base_fit = base.fit(std::nullopt, g.t, g.y, nullptr);
  res.times = rec.time;
  res.data = rec.axial_strain;
  res.prediction_before = on_record(base, res.base_fit, rec);
  res.before = localise(rec, stages, summary, res.prediction_before, o);

  // Held-out folds on the grid.
  const std::vector<int> blocks = stage_blocks(stages);
  std::vector<int> grid_fold(g.t.size(), 0);
  int n_holds = 0;
  for (const auto& s : stages) n_holds += s.kind == m::StageKind::creep_hold ? 1 : 0;
  for (std::size_t j = 0; j < g.index.size(); ++j)
    for (std::size_t k = 0; k < stages.size(); ++k)
      if (g.index[j] >= stages[k].begin && g.index[j] < stages[k].end) grid_fold[j] = blocks[k] % 2;
  const auto heldout_sse = [&](std::optional<Effect> e, const EffectFit& warm) {
    double sse = 0.0;
    for (int fold = 0; fold < 2; ++fold) {
      std::vector<double> tt, yt, th, yh;
      for (std::size_t j = 0; j < g.t.size(); ++j) {
        if (grid_fold[j] == fold) {
          th.push_back(g.t[j]);
          yh.push_back(g.y[j]);
        } else {
          tt.push_back(g.t[j]);
          yt.push_back(g.y[j]);
        }
      }
      if (tt.size() < 10 || th.empty()) continue;
      const EffectFit f = base.fit(e, tt, yt, &warm);
      sse += sum_sq(residuals(base.predict(f, th), yh));
    }
    return sse;
  };

  // 2. Candidates.
  std::vector<Effect> wanted;
  for (const auto& k : o.effects) wanted.push_back(parse_effect(k));
  const auto base_res = residuals(base.predict(res.base_fit, g.t), g.y);
  double heldout_base = -1.0;
  for (const auto& [effect, why] : base.effects()) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), effect) == wanted.end())
      continue;
    CandidateScore c;
    c.effect = effect;
    c.not_applicable = why;
    if (why.empty()) {
      // A candidate whose fit fails (the solver names why) is reported, not fatal.
      try {
        c.fit = base.fit(effect, g.t, g.y, &res.base_fit);
      } catch (const m::SolverError& e) {
        c.not_applicable = std::string("fit failed: ") + e.what();
        res.candidates.push_back(std::move(c));
        continue;
      }
      const auto cr = residuals(base.predict(c.fit, g.t), g.y);
      const Score s = score(res.base_fit.sse, c.fit.sse, cr, res.info_of(effect).extra_parameters,
                            o.correlated_noise);
      c.delta_bic = s.delta_bic;
      c.n_eff = s.n_eff;
      c.tau_int = s.tau;
      c.pass_bic = c.delta_bic > o.bic_threshold;
      if (c.pass_bic && n_holds >= 2) {
        try {
          if (heldout_base < 0.0) heldout_base = heldout_sse(std::nullopt, res.base_fit);
          c.heldout_done = true;
          c.heldout_base = heldout_base;
          c.heldout_candidate = heldout_sse(effect, c.fit);
          c.pass_heldout = c.heldout_candidate < c.heldout_base;
        } catch (const m::SolverError&) {
          c.heldout_candidate = std::numeric_limits<double>::quiet_NaN();  // counts as no gain
        }
      }
    }
    res.candidates.push_back(std::move(c));
  }

  // Bootstrap in order of Delta BIC until one candidate holds up.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < res.candidates.size(); ++i)
    if (res.candidates[i].pass_bic && res.candidates[i].pass_heldout) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return res.candidates[a].delta_bic > res.candidates[b].delta_bic;
  });
  for (std::size_t ci : order) {
    CandidateScore& c = res.candidates[ci];
    const EffectInfo& inf = res.info_of(c.effect);
    const auto pred = base.predict(c.fit, g.t);
    const auto cr = residuals(pred, g.y);
    const auto block = static_cast<std::size_t>(
        std::clamp(3.0 * c.tau_int, 10.0, static_cast<double>(g.t.size()) / 5.0));
    m::Rng rng(o.seed + 7919 * static_cast<std::uint64_t>(ci));
    BootstrapSummary b;
    std::vector<double> values;
    const double fitted = c.fit.value(inf.parameter);
    for (std::size_t k = 0; k < o.bootstrap_resamples; ++k) {
      const auto e = block_resample(cr, block, [&rng] { return rng.uniform(); });
      std::vector<double> ys(g.t.size());
      for (std::size_t i = 0; i < ys.size(); ++i) ys[i] = pred[i] - e[i];
      EffectFit fb, fc;
      try {
        fb = base.fit(std::nullopt, g.t, ys, &res.base_fit);
        fc = base.fit(c.effect, g.t, ys, &c.fit);
      } catch (const m::SolverError&) {
        ++b.resamples;  // a resample whose fit fails does not accept
        continue;
      }
      const auto rc = residuals(base.predict(fc, g.t), ys);
      const Score s = score(fb.sse, fc.sse, rc, inf.extra_parameters, o.correlated_noise);
      const double v = fc.value(inf.parameter);
      values.push_back(v);
      ++b.resamples;
      if (s.delta_bic > o.bic_threshold) {
        ++b.accepted;
        if (stable_size(inf, fitted, v, o.stability_factor)) ++b.stable;
      }
    }
    b.parameter_median = quantile(values, 0.5);
    b.parameter_lo = quantile(values, 0.16);
    b.parameter_hi = quantile(values, 0.84);
    c.bootstrap = b;
    c.pass_bootstrap = b.acceptance() >= o.bootstrap_acceptance;
    if (c.pass_bootstrap) {
      res.named = c.effect;
      break;
    }
  }

  if (res.named) {
    double named_bic = 0.0;
    for (const auto& c : res.candidates)
      if (c.effect == *res.named) named_bic = c.delta_bic;
    for (const auto& c : res.candidates)
      if (c.effect != *res.named && c.pass_bic && c.pass_heldout &&
          named_bic - c.delta_bic < o.bic_threshold)
        res.competing.push_back(c.effect);
  }

  // 3. Re-fit with the named effect (the candidate fit is that re-calibration) and the gap.
  res.final_fit = res.base_fit;
  if (res.named)
    for (const auto& c : res.candidates)
      if (c.effect == *res.named) res.final_fit = c.fit;
  res.prediction_after = res.named ? on_record(base, res.final_fit, rec) : res.prediction_before;
  res.after = localise(rec, stages, summary, res.prediction_after, o);
  const auto eb = m::stage_errors(stages, rec.axial_strain, res.prediction_before);
  const auto ea = m::stage_errors(stages, rec.axial_strain, res.prediction_after);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    GapRow row;
    row.stage = k + 1;
    row.kind = stages[k].kind;
    row.t_begin = stages[k].t_begin;
    row.t_end = stages[k].t_end;
    row.points = eb[k].points;
    row.rmse_before = eb[k].rmse;
    row.rmse_after = ea[k].rmse;
    row.bias_before = eb[k].bias;
    row.bias_after = ea[k].bias;
    res.gap.push_back(row);
  }
  res.rmse_before = res.before.rmse;
  res.rmse_after = res.after.rmse;
  DiscoveryRound round;
  round.base = base.name();
  round.candidates = res.candidates;
  round.named = res.named;
  round.competing = res.competing;
  round.rmse_before = res.rmse_before;
  round.rmse_after = res.rmse_after;
  for (const auto& g : res.gap) round.stage_rmse_after.push_back(g.rmse_after);
  res.rounds.push_back(std::move(round));
  if (res.named) res.named_sequence.push_back(*res.named);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

DiscoveryResult discover_with(const BaseModel& base, const m::LabRecord& rec,
                              const m::SegmentationSettings& settings, const DiscoveryOptions& o) {
  if (rec.size() < 20) throw m::InputError("discovery: the record has fewer than 20 samples");
  m::require_plausible(rec);
  const m::SegmentationResult seg = m::segment_stress(rec.time, rec.deviator(), settings);
  const auto summary = m::analyse_stages(rec, seg, settings);
  return run_discovery(base, rec, seg, summary, o);
}

DiscoveryResult discover(const m::LabRecord& rec, const m::SegmentationSettings& settings,
                         const DiscoveryOptions& o) {
  if (o.base == "dem")
    throw m::InputError("discovery: base 'dem' needs a study (discover_with and a DemBase)");
  if (const auto e = o.validate(); !e.empty()) {
    std::string msg = "invalid discovery options:";
    for (const auto& x : e) msg += "\n  " + x;
    throw m::InputError(msg);
  }
  if (rec.size() < 20) throw m::InputError("discovery: the record has fewer than 20 samples");
  m::require_plausible(rec);
  const std::vector<double> q = rec.deviator();
  const m::SegmentationResult seg = m::segment_stress(rec.time, q, settings);
  const auto summary = m::analyse_stages(rec, seg, settings);
  m::LoadHistory history{ramp_fitted_history(rec.time, q, seg), {}};
  double temp_mean = 293.15;
  if (!rec.temperature.empty()) {
    // Bin means (default 2 h): every breakpoint ends a CVODE stage, so a few per day keep the
    // integration cheap while following daily lab-temperature cycles.
    std::vector<double> bt, bv;
    double sum = 0.0;
    for (double v : rec.temperature) sum += v;
    temp_mean = sum / static_cast<double>(rec.size());
    const double bin = o.temperature_bin;
    std::size_t i = 0;
    while (i < rec.size()) {
      const double t0 = rec.time[i];
      double s = 0.0, st = 0.0;
      std::size_t n = 0;
      while (i < rec.size() && rec.time[i] < t0 + bin) {
        s += rec.temperature[i];
        st += rec.time[i];
        ++n;
        ++i;
      }
      const double tc = st / static_cast<double>(n);
      if (bt.empty() || tc > bt.back()) {
        bt.push_back(tc);
        bv.push_back(s / static_cast<double>(n));
      }
    }
    history.temperature = m::PiecewiseLinear(bt, bv);
  }
  double peak = 0.0;
  std::vector<double> levels;
  for (const auto& s : summary)
    if (s.kind == m::StageKind::creep_hold) {
      peak = std::max(peak, s.level);
      levels.push_back(s.level);
    }
  if (!(peak > 0.0)) throw m::InputError(rec.source + ": no creep hold found by the segmentation");
  ContinuumBaseOptions bo;
  bo.base = o.base;
  bo.relative_tolerance = o.relative_tolerance;
  bo.max_iterations = o.max_iterations;
  bo.effects.norton_reference_stress = median(levels);
  bo.effects.damage_exponent = o.damage_exponent;
  bo.effects.reference_temperature = temp_mean;
  bo.effects.time_origin = rec.time.front();
  const std::vector<double> start = m::burgers_start_values(rec, summary);
  const double duration = rec.time.back() - rec.time.front();
  DiscoveryResult res =
      run_discovery(ContinuumBase(history, start, peak, duration, bo), rec, seg, summary, o);
  // Iterate: the named effect joins the base, which is re-fitted (from the step's final fit)
  // and localised again, and the remaining candidates are scored against it.
  DiscoveryResult last = res;
  while (last.named && res.named_sequence.size() < o.max_effects) {
    bo.included = res.named_sequence;
    bo.start_by_name.clear();
    for (std::size_t i = 0; i < last.final_fit.names.size(); ++i)
      bo.start_by_name.emplace_back(last.final_fit.names[i], last.final_fit.values[i]);
    last = run_discovery(ContinuumBase(history, start, peak, duration, bo), rec, seg, summary, o);
    res.seconds += last.seconds;
    res.rounds.push_back(last.rounds.front());
    if (!last.named) break;
    res.named_sequence.push_back(*last.named);
    res.final_fit = last.final_fit;
    res.prediction_after = last.prediction_after;
    res.after = last.after;
    res.rmse_after = last.rmse_after;
    for (std::size_t k = 0; k < res.gap.size() && k < last.gap.size(); ++k) {
      res.gap[k].rmse_after = last.gap[k].rmse_after;
      res.gap[k].bias_after = last.gap[k].bias_after;
    }
  }
  return res;
}

}  // namespace creepdem::discovery
