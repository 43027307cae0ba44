#include "models/report/compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "io/output_dir.hpp"
#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/model_registry.hpp"
#include "models/report/compare_steps.hpp"

namespace creepdem::models {

namespace fs = std::filesystem;

std::vector<std::string> CompareOptions::validate() const {
  std::vector<std::string> e;
  if (out_dir.empty()) e.push_back("compare.out_dir must be given");
  if (models.empty()) e.push_back("compare.models: at least one model");
  const auto known = model_names();
  for (const auto& m : models)
    if (std::find(known.begin(), known.end(), m) == known.end())
      e.push_back("compare.models: unknown model '" + m + "'");
  if (max_fit_points < 10) e.push_back("compare.max_fit_points must be >= 10");
  if (max_iterations <= 0) e.push_back("compare.max_iterations must be > 0");
  if (max_hold_points < 6) e.push_back("compare.max_hold_points must be >= 6");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-3))
    e.push_back("compare.relative_tolerance must be in (0, 1e-3)");
  return e;
}

const HoldFit* HoldComparison::fit(const std::string& model) const {
  const auto it =
      std::find_if(fits.begin(), fits.end(), [&](const HoldFit& f) { return f.model == model; });
  return it == fits.end() ? nullptr : &*it;
}

std::vector<double> hold_log_grid(double duration) {
  // The last time stops 2 % short of the hold's end: the end is the next ramp's breakpoint,
  // where a model rate already includes the unloading or loading rate.
  const double first = std::min(60.0, 0.5 * duration), last = 0.98 * duration;
  std::vector<double> tau;
  for (int j = 0; j <= 40; ++j) tau.push_back(first * std::pow(last / first, j / 40.0));
  return tau;
}

PiecewiseLinear idealised_history(const std::vector<double>& t, const std::vector<double>& s,
                                  const SegmentationResult& seg) {
  std::vector<double> bt{t.front()}, bv{s.front()};
  const auto add = [&](double time, double value) {
    if (time > bt.back()) {
      bt.push_back(time);
      bv.push_back(value);
    }
  };
  for (std::size_t k = 0; k < seg.stages.size(); ++k) {
    const Stage& st = seg.stages[k];
    if (!is_hold(st.kind)) continue;
    // Samples of the neighbouring ramps already (or still) at this hold's level belong to it:
    // a logger slower than the ramp puts no sample on the ramp, which then lies inside the
    // gap between two samples, not across the whole segmented ramp stage.
    std::size_t first = st.begin, last = st.end - 1;
    if (k > 0 && !is_hold(seg.stages[k - 1].kind)) {
      const double step =
          std::abs(st.level - s[seg.stages[k - 1].begin > 0 ? seg.stages[k - 1].begin - 1 : 0]);
      const double b = std::max(4.0 * seg.noise, 0.05 * step);
      while (first > seg.stages[k - 1].begin && std::abs(s[first - 1] - st.level) < b) --first;
    }
    if (k + 1 < seg.stages.size() && !is_hold(seg.stages[k + 1].kind)) {
      const Stage& r = seg.stages[k + 1];
      const double step = std::abs(st.level - s[r.end - 1]);
      const double b = std::max(4.0 * seg.noise, 0.05 * step);
      while (last + 1 < r.end && std::abs(s[last + 1] - st.level) < b) ++last;
    }
    add(t[first], st.level);
    add(t[last], st.level);
  }
  // A record ending on a ramp follows it to its last sample.
  if (!seg.stages.empty() && !is_hold(seg.stages.back().kind))
    add(t.back(), s.back());
  else
    add(t.back(), bv.back());
  // The first hold starts at the first sample: its level replaces the first sample's stress.
  if (!seg.stages.empty() && is_hold(seg.stages.front().kind))
    bv.front() = seg.stages.front().level;
  return {bt, bv};
}

std::vector<double> burgers_start_values(const LabRecord& rec,
                                         const std::vector<StageSummary>& stages) {
  const BurgersModel model;
  const auto specs = model.parameters();
  std::vector<double> p = model.typical_parameters();
  const auto it = std::find_if(stages.begin(), stages.end(), [](const StageSummary& s) {
    return s.kind == StageKind::creep_hold;
  });
  if (it != stages.end()) {
    const double sigma = it->level;
    const double dur = it->t_end - it->t_begin;
    // eps(0+) of the hold, from the record sample at its start.
    const auto k = static_cast<std::size_t>(
        std::lower_bound(rec.time.begin(), rec.time.end(), it->t_begin) - rec.time.begin());
    const double eps0 = rec.axial_strain[std::min(k, rec.size() - 1)];
    if (std::isfinite(it->modulus) && it->modulus > 0)
      p[0] = it->modulus;
    else if (eps0 > 0)
      p[0] = sigma / eps0;
    const double steady = (std::isfinite(it->rate_final) && it->rate_final > 0) ? it->rate_final
                          : (std::isfinite(it->rate_min) && it->rate_min > 0)   ? it->rate_min
                                                                                : 0.0;
    if (steady > 0) p[1] = sigma / steady;
    // Back-extrapolated steady line: intercept eps_B at the hold start.
    const double eps_end = eps0 + it->creep_strain;
    const double eps_b = eps_end - steady * dur;
    if (eps_b > eps0) p[2] = sigma / (eps_b - eps0);
    p[3] = p[2] * dur / 10.0;  // tau_K ~ a tenth of the hold
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = std::clamp(p[i], specs[i].lower, specs[i].upper);
  return p;
}

namespace {

// Start values tried for a model (the best fit is kept): the strain-hardening transients have
// distinct minima for a weak stress dependence (each hold continues the previous transient)
// and a strong one (each stress step restarts it).
int start_variants(const std::string& name) {
  return name == "power_transient" ? 3 : name == "log_transient" ? 2 : 1;
}

std::vector<double> start_for(const std::string& name, const FitResult* burgers,
                              const std::vector<double>& bstart, double peak_stress,
                              double duration, int variant = 0) {
  const std::vector<double> b = burgers ? burgers->values : bstart;
  const auto model = make_model(name);
  const auto specs = model->parameters();
  std::vector<double> p;
  if (name == "burgers") {
    p = b;
  } else if (name == "norton_burgers") {
    // n = 3 and the Norton rate equal to the linear one at the peak hold stress.
    const double n = 3.0;
    const double rate = peak_stress / b[1];
    p = {b[0], rate / std::pow(peak_stress / kReferenceStress, n), n, b[2], b[3]};
  } else if (name == "power_transient" || name == "log_transient") {
    // Norton steady state as norton_burgers; the transient carries the Burgers Kelvin strain
    // sigma/E_K at the peak stress after about three Kelvin times.
    const double n = 3.0;
    const double steady = variant == 0 ? 1.0 : variant == 1 ? 0.3 : 0.1;
    const double a_n = steady * (peak_stress / b[1]) / std::pow(peak_stress / kReferenceStress, n);
    const double tau_k = b[3] / b[2], kelvin = peak_stress / b[2];
    if (name == "power_transient") {
      const double m = variant == 0 ? 0.35 : 0.3;
      const double n_tr = variant == 0 ? 1.0 : variant == 1 ? 4.0 : 8.0;
      const double a = kelvin / (std::pow(peak_stress / kReferenceStress, n_tr) *
                                 std::pow(3.0 * tau_k / 3600.0, m));
      p = {b[0], a_n, n, a, n_tr, m};
    } else {
      const double rate = variant == 0 ? 10.0 / tau_k : 1e-2;
      p = {b[0], a_n, n, kelvin * b[0] / (peak_stress * std::log1p(rate * 3.0 * tau_k)), rate};
    }
  } else if (name == "lubby2") {
    p = {b[0], b[1], 0.0, b[2], 0.0, b[3], 0.0};  // Burgers: all stress exponents zero
  } else if (name == "prony") {
    // The Burgers Kelvin compliance shared equally by the elements.
    p = {b[0], b[1]};
    const std::size_t n = specs.size() - 2;
    for (std::size_t i = 0; i < n; ++i) p.push_back(static_cast<double>(n) * b[2]);
  } else {
    // Damage slow enough that t_f at the peak stress is 100 record durations (r = 3).
    const double r = 3.0;
    const double a =
        1.0 / ((r + 1.0) * std::pow(peak_stress / kReferenceStress, r) * 100.0 * duration);
    p = {b[0], b[1], b[2], b[3], a, r};
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = std::clamp(p[i], specs[i].lower, specs[i].upper);
  return p;
}

// Strain rate rising inside a creep hold by more than 1 %: the model produces tertiary creep.
bool accelerates_in(const SimulationResult& sim, const Stage& st) {
  if (st.kind != StageKind::creep_hold) return false;
  double rmin = std::numeric_limits<double>::infinity();
  // The hold's last sample is the idealised history's next breakpoint, where the model rate
  // already includes the following ramp's elastic rate: it is left out.
  for (std::size_t i = st.begin; i + 1 < st.end && i < sim.strain_rate.size(); ++i) {
    const double r = sim.strain_rate[i];
    rmin = std::min(rmin, r);
    if (rmin > 0 && r > 1.01 * rmin) return true;
  }
  return false;
}

// Uniform subsample of the sample indices [begin, end) to about max_points, always keeping the
// last one (the fits' data).
std::vector<std::size_t> subsample(std::size_t begin, std::size_t end, std::size_t max_points) {
  const std::size_t stride = std::max<std::size_t>(1, (end - begin) / max_points);
  std::vector<std::size_t> idx;
  for (std::size_t i = begin; i < end; i += stride) idx.push_back(i);
  if (idx.back() != end - 1) idx.push_back(end - 1);
  return idx;
}

// Per-hold fits of one signal (axial strain, or the lateral extension -eps_3) on every creep
// hold with enough samples, with every whole-record model (its fit is the start of
// fit_hold_from_rest); at most max_points per hold (uniform subsample, last kept).
std::vector<HoldComparison> fit_holds(const std::string& signal, const PreparedRecord& p,
                                      const std::vector<double>& y,
                                      const std::vector<ModelComparison>& models,
                                      std::size_t max_points) {
  const LabRecord& rec = p.record();
  const auto& stages = p.segmentation.stages;
  const auto& summaries = p.stages;
  std::vector<HoldComparison> out;
  double previous = stages.empty() ? 0.0 : rec.deviator().front();
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& st = stages[k];
    if (!is_hold(st.kind)) continue;
    const double step = st.level - previous;
    previous = st.level;
    if (st.kind != StageKind::creep_hold || st.end - st.begin < 6 || !(st.level > 0.0)) continue;
    std::vector<double> tau, e;
    for (std::size_t i : subsample(st.begin, st.end, max_points)) {
      tau.push_back(rec.time[i] - rec.time[st.begin]);
      e.push_back(y[i]);
    }
    HoldComparison h;
    h.signal = signal;
    h.stage = k + 1;
    h.stress = st.level;
    h.step = step;
    h.t_begin = rec.time[st.begin];
    h.duration = tau.back();
    h.creep_strain = e.back() - e.front();
    h.data_accelerates = k < summaries.size() && summaries[k].accelerating;
    for (const auto& m : models)
      h.fits.push_back(
          fit_hold_model(m.fit.model, st.level, tau, e, m.fit.values, p.fit, p.simulation));
    out.push_back(std::move(h));
  }
  return out;
}

// Least-squares slope of log(sigma/eta_M) on log(sigma) over the axial holds.
double norton_exponent(const std::vector<HoldComparison>& holds) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (const auto& h : holds) {
    const HoldFit* b = h.fit("burgers");
    if (h.signal != "axial" || !b) continue;
    const double x = std::log(h.stress), yv = std::log(h.stress / b->values[1]);
    sx += x;
    sy += yv;
    sxx += x * x;
    sxy += x * yv;
    n += 1;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || !(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / den;
}

}  // namespace

PreparedRecord prepare_record(const ReferenceReader& reader, const CompareOptions& o) {
  PreparedRecord p;
  p.reference = reader.read();
  require_plausible(p.reference.record);
  const LabRecord& rec = p.reference.record;
  p.deviator = rec.deviator();
  const std::vector<double>& q = p.deviator;
  p.segmentation = p.reference.known_stages ? *p.reference.known_stages
                                            : segment_stress(rec.time, q, p.reference.segmentation);
  p.stages = analyse_stages(rec, p.segmentation, p.reference.segmentation);

  p.history = LoadHistory{idealised_history(rec.time, q, p.segmentation), {}};
  {
    double ss = 0.0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
      const double d = p.history.stress.value(rec.time[i]) - q[i];
      ss += d * d;
    }
    p.history_rms_error = std::sqrt(ss / static_cast<double>(rec.size()));
  }
  // Uniform subsample for the fits, always keeping the last sample.
  p.fit_index = subsample(0, rec.size(), o.max_fit_points);
  for (std::size_t i : p.fit_index) {
    p.fit_times.push_back(rec.time[i]);
    p.fit_strain.push_back(rec.axial_strain[i]);
  }
  // Lateral extension -eps_3, positive as the specimen bulges.
  if (o.lateral && rec.lateral_strain.size() == rec.size()) {
    p.lateral.resize(rec.size());
    for (std::size_t i = 0; i < rec.size(); ++i) p.lateral[i] = -rec.lateral_strain[i];
  }

  for (const auto& s : p.stages)
    if (s.kind == StageKind::creep_hold) p.peak_stress = std::max(p.peak_stress, s.level);
  if (!(p.peak_stress > 0.0))
    throw InputError(p.reference.source + ": no creep hold found by the segmentation");
  p.duration = rec.time.back() - rec.time.front();
  p.burgers_start = burgers_start_values(rec, p.stages);

  p.simulation.relative_tolerance = o.relative_tolerance;
  p.simulation.strain_absolute_tolerance = 1e-12;
  p.fit.loss = o.loss;
  p.fit.max_iterations = o.max_iterations;
  return p;
}

RecordFits fit_record_models(const PreparedRecord& p, const CompareOptions& o) {
  const LabRecord& rec = p.record();
  const auto& stages = p.segmentation.stages;
  const auto& history = p.history;
  const auto& sim = p.simulation;
  RecordFits out;
  const FitResult* burgers_fit = nullptr;
  out.models.reserve(o.models.size());  // burgers_fit points into it
  std::vector<std::string> order = o.models;
  // Burgers first: its fit seeds the others.
  std::stable_partition(order.begin(), order.end(),
                        [](const std::string& m) { return m == "burgers"; });
  for (const auto& name : order) {
    const auto model = make_model(name);
    ModelComparison mc;
    for (int v = 0; v < start_variants(name); ++v) {
      const auto start =
          start_for(name, burgers_fit, p.burgers_start, p.peak_stress, p.duration, v);
      FitResult f =
          name == "burgers"
              ? fit_burgers_closed_form(history.stress, p.fit_times, p.fit_strain, start, p.fit)
              : fit_model(*model, history, p.fit_times, p.fit_strain, start, p.fit, sim);
      if (v == 0 || f.rmse < mc.fit.rmse) {
        const double seconds = mc.fit.seconds;
        mc.fit = std::move(f);
        mc.fit.seconds += seconds;
      } else {
        mc.fit.seconds += f.seconds;
      }
    }
    const SimulationResult pred = simulate(*model, mc.fit.values, history, rec.time, sim);
    std::vector<double> pr(rec.size(), std::numeric_limits<double>::quiet_NaN());
    std::copy(pred.strain.begin(), pred.strain.end(), pr.begin());
    mc.stages = stage_errors(stages, rec.axial_strain, pr);
    mc.overall = overall_error(rec.axial_strain, pr);
    if (!std::isfinite(mc.overall.rmse) && !pred.failed)
      throw SolverError(name +
                        ": the fitted model gives a non-finite RMSE over the record "
                        "(predictions or data overflow)");
    mc.failed = pred.failed;
    mc.failure_time = pred.failure_time;
    for (const auto& st : stages) mc.stage_accelerates.push_back(accelerates_in(pred, st));
    mc.accelerates =
        pred.failed || std::find(mc.stage_accelerates.begin(), mc.stage_accelerates.end(), true) !=
                           mc.stage_accelerates.end();
    for (std::size_t i = 0; i < mc.fit.values.size(); ++i)
      mc.free_parameters += i < mc.fit.fixed.size() && mc.fit.fixed[i] ? 0 : 1;
    {
      const double n = static_cast<double>(mc.overall.points);
      const double sse = mc.overall.rmse * mc.overall.rmse * n;
      mc.bic = n > 0 && sse > 0
                   ? n * std::log(sse / n) + static_cast<double>(mc.free_parameters) * std::log(n)
                   : std::numeric_limits<double>::quiet_NaN();
    }
    if (name == "burgers") {
      for (std::size_t i = 0; i < pred.strain.size(); ++i) {
        const auto& v = mc.fit.values;
        const double c = burgers_strain(v[0], v[1], v[2], v[3], history.stress, rec.time[i]);
        out.closed_form_vs_cvode = std::max(out.closed_form_vs_cvode, std::abs(c - pred.strain[i]));
      }
    }
    out.models.push_back(std::move(mc));
    if (name == "burgers") burgers_fit = &out.models.back().fit;
  }
  return out;
}

std::vector<ModelComparison> fit_lateral_model(const PreparedRecord& p) {
  // Whole-record Burgers on the lateral extension, driven by the same stress history.
  std::vector<ModelComparison> out;
  if (p.lateral.empty()) return out;
  const LabRecord& rec = p.record();
  LabRecord lat = rec;
  lat.axial_strain = p.lateral;
  const auto lat_stages = analyse_stages(lat, p.segmentation, p.reference.segmentation);
  std::vector<double> ly;
  for (std::size_t i : p.fit_index) ly.push_back(p.lateral[i]);
  ModelComparison mc;
  mc.fit = fit_burgers_closed_form(p.history.stress, p.fit_times, ly,
                                   burgers_start_values(lat, lat_stages), p.fit);
  mc.fit.model = "burgers_lateral";
  std::vector<double> pr(rec.size());
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const auto& v = mc.fit.values;
    pr[i] = burgers_strain(v[0], v[1], v[2], v[3], p.history.stress, rec.time[i]);
  }
  mc.stages = stage_errors(p.segmentation.stages, p.lateral, pr);
  mc.overall = overall_error(p.lateral, pr);
  out.push_back(std::move(mc));
  return out;
}

HoldFits fit_hold_models(const PreparedRecord& p, const std::vector<ModelComparison>& models,
                         const CompareOptions& o) {
  HoldFits out;
  if (!o.per_hold) return out;
  out.holds = fit_holds("axial", p, p.record().axial_strain, models, o.max_hold_points);
  if (!p.lateral.empty()) {
    auto l = fit_holds("lateral", p, p.lateral, models, o.max_hold_points);
    out.holds.insert(out.holds.end(), l.begin(), l.end());
  }
  out.norton_exponent = norton_exponent(out.holds);
  return out;
}

HoldJudgement judge_holds(const PreparedRecord& p, std::vector<ModelComparison>& models) {
  const LabRecord& rec = p.record();
  const auto& stages = p.segmentation.stages;
  HoldJudgement out;
  // Per-hold strain rates on a log-time grid: data by local regression, every model from its
  // whole-record fit.
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& st = stages[k];
    if (st.kind != StageKind::creep_hold || st.end - st.begin < 6) continue;
    HoldRateCurve c;
    c.stage = k + 1;
    c.stress = st.level;
    c.t_begin = st.t_begin;
    c.tau = hold_log_grid(rec.time[st.end - 1] - st.t_begin);
    std::vector<double> tc;
    for (double tau : c.tau) tc.push_back(st.t_begin + tau);
    for (double tau : c.tau) {
      const LocalFit f = local_linear_fit(rec.time, rec.axial_strain, st.t_begin + tau, 0.3 * tau,
                                          st.begin, st.end);
      c.data.push_back(f.count >= 5 && f.slope > 0.0 ? f.slope
                                                     : std::numeric_limits<double>::quiet_NaN());
    }
    for (const auto& m : models) {
      const auto sm = simulate(*make_model(m.fit.model), m.fit.values, p.history, tc, p.simulation);
      std::vector<double> r(tc.size(), std::numeric_limits<double>::quiet_NaN());
      std::copy(sm.strain_rate.begin(), sm.strain_rate.end(), r.begin());
      c.models.push_back(std::move(r));
    }
    out.curves.push_back(std::move(c));
  }
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    auto& m = models[mi];
    double all = 0.0;
    std::size_t all_n = 0;
    for (const auto& c : out.curves) {
      HoldRateError e;
      e.stage = c.stage;
      e.stress = c.stress;
      double ss = 0.0;
      for (std::size_t j = 0; j < c.tau.size(); ++j) {
        const double d = c.data[j], v = c.models[mi][j];
        if (!(d > 0.0)) continue;
        // A model rate that is not positive inside a creep hold is counted as 3 decades off.
        const double err = v > 0.0 ? std::log10(v / d) : -3.0;
        ss += err * err;
        ++e.points;
      }
      e.rms_log10 = e.points ? std::sqrt(ss / static_cast<double>(e.points))
                             : std::numeric_limits<double>::quiet_NaN();
      const std::size_t k = c.stage - 1;
      e.data_accelerates = k < p.stages.size() && p.stages[k].accelerating;
      // A model that fails (stops) before or inside the hold has no rate there: counted as
      // following a tertiary hold only if it failed inside it.
      e.model_accelerates =
          (k < m.stage_accelerates.size() && m.stage_accelerates[k]) ||
          (m.failed && m.failure_time >= stages[k].t_begin && m.failure_time <= stages[k].t_end);
      const bool rate_bad = !(e.rms_log10 <= kHoldRateFailure);
      const bool tertiary_bad = e.data_accelerates && !e.model_accelerates;
      e.fails = rate_bad || tertiary_bad;
      e.why = !e.fails                   ? ""
              : !e.points                ? "no data rate"
              : rate_bad && tertiary_bad ? "rate+tertiary"
              : rate_bad                 ? "rate"
                                         : "tertiary";
      all += ss;
      all_n += e.points;
      m.hold_rates.push_back(e);
    }
    m.rate_error = all_n ? std::sqrt(all / static_cast<double>(all_n))
                         : std::numeric_limits<double>::quiet_NaN();
  }
  out.ranking.resize(models.size());
  std::iota(out.ranking.begin(), out.ranking.end(), std::size_t{0});
  {
    // Fewest holds failed (a tertiary hold missed counts like a rate miss), then the rate
    // error, then BIC; NaN sorts last.
    const auto key = [](double v) {
      return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
    };
    const auto failed = [](const ModelComparison& m) {
      return std::count_if(m.hold_rates.begin(), m.hold_rates.end(),
                           [](const HoldRateError& e) { return e.fails; });
    };
    std::stable_sort(out.ranking.begin(), out.ranking.end(), [&](std::size_t a, std::size_t b) {
      const auto& x = models[a];
      const auto& y = models[b];
      if (failed(x) != failed(y)) return failed(x) < failed(y);
      if (key(x.rate_error) != key(y.rate_error)) return key(x.rate_error) < key(y.rate_error);
      return key(x.bic) < key(y.bic);
    });
  }
  return out;
}

CompareSummary run_compare(const ReferenceReader& reader, const CompareOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (const auto e = o.validate(); !e.empty()) {
    std::string m = "invalid compare options:";
    for (const auto& x : e) m += "\n  " + x;
    throw InputError(m);
  }
  // The output rules of every creepdem program (io/output_dir.hpp), before any work.
  const fs::path out = io::normalize_output_path(o.out_dir);
  if (!fs::is_directory(out.parent_path()))
    throw InputError("output parent directory " + out.parent_path().string() + " does not exist");
  io::check_replaceable(out, o.force);
  const io::OutputLock lock(out);

  const PreparedRecord p = prepare_record(reader, o);
  CompareSummary sum;
  sum.reference = p.reference;
  sum.segmentation = p.segmentation;
  sum.stages = p.stages;
  sum.history_rms_error = p.history_rms_error;
  RecordFits fits = fit_record_models(p, o);
  sum.models = std::move(fits.models);
  sum.closed_form_vs_cvode = fits.closed_form_vs_cvode;
  sum.lateral_models = fit_lateral_model(p);
  HoldFits holds = fit_hold_models(p, sum.models, o);
  sum.holds = std::move(holds.holds);
  sum.hold_norton_exponent = holds.norton_exponent;
  HoldJudgement judged = judge_holds(p, sum.models);
  sum.hold_rate_curves = std::move(judged.curves);
  sum.ranking = std::move(judged.ranking);

  write_compare(out, p, tabulate_compare(p, sum), sum, o, t_start);
  return sum;
}

}  // namespace creepdem::models
