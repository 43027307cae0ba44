#include "models/report/compare.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "io/gnuplot.hpp"
#include "io/output_dir.hpp"
#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/model_registry.hpp"
#include "creepdem/version.hpp"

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
      const double step = std::abs(st.level - s[seg.stages[k - 1].begin > 0 ? seg.stages[k - 1].begin - 1 : 0]);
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
  if (!seg.stages.empty() && !is_hold(seg.stages.back().kind)) add(t.back(), s.back());
  else add(t.back(), bv.back());
  // The first hold starts at the first sample: its level replaces the first sample's stress.
  if (!seg.stages.empty() && is_hold(seg.stages.front().kind)) bv.front() = seg.stages.front().level;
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
    if (std::isfinite(it->modulus) && it->modulus > 0) p[0] = it->modulus;
    else if (eps0 > 0) p[0] = sigma / eps0;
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
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::clamp(p[i], specs[i].lower, specs[i].upper);
  return p;
}

namespace {

std::string fmt(double v, int prec = 6) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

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
    const double a = 1.0 / ((r + 1.0) * std::pow(peak_stress / kReferenceStress, r) * 100.0 *
                            duration);
    p = {b[0], b[1], b[2], b[3], a, r};
  }
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::clamp(p[i], specs[i].lower, specs[i].upper);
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

std::string plot_script(const std::string& terminal, const std::vector<ModelComparison>& models,
                        bool rates) {
  std::ostringstream g;
  g << io::kGnuplotTmpDefault << "\nset terminal " << terminal << " size 1200,800 noenhanced\n";
  if (!rates) {
    g << "set output 'strain_vs_time.png'.tmp\nset xlabel 'time [h]'\nset ylabel 'axial strain [%]'\n"
         "set key left top\nset grid\n"
         "plot 'plots/data.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'reference'";
    for (std::size_t m = 0; m < models.size(); ++m)
      g << ", 'plots/data.dat' using 1:" << m + 3 << " with lines lw 1.5 title '"
        << models[m].fit.model << "'";
  } else {
    g << "set output 'log_rate_vs_log_time.png'.tmp\nset logscale xy\nset format y '%.0e'\n"
         "set xlabel 'time since hold start [h]'\nset ylabel 'axial strain rate [1/s]'\n"
         "set key outside right\nset grid\n"
         "plot 'plots/rates.dat' using 1:($2>0?$2:1/0) with points pt 7 ps 0.5 lc rgb 'black' "
         "title 'reference (local regression)'";
    for (std::size_t m = 0; m < models.size(); ++m)
      g << ", 'plots/rates.dat' using 1:($" << m + 3 << ">0?$" << m + 3
        << ":1/0) with lines lw 1.5 title '" << models[m].fit.model << "'";
  }
  g << "\n";
  return g.str();
}


// The specimen block of a lab export (LabRecord::metadata) as a Markdown list.
std::string specimen_markdown(const LabRecord& rec) {
  if (rec.metadata.empty()) return {};
  std::string md = "- specimen and test (from the file):\n";
  for (const auto& [k, v] : rec.metadata) md += "  - " + k + ": " + v + "\n";
  return md;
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
// hold with enough samples; at most max_points per hold (uniform subsample, last kept).
std::vector<HoldComparison> fit_holds(const std::string& signal, const LabRecord& rec,
                                      const std::vector<double>& y,
                                      const std::vector<Stage>& stages,
                                      const std::vector<StageSummary>& summaries,
                                      const FitOptions& fo, std::size_t max_points) {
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
    h.burgers = fit_hold(HoldForm::burgers, st.level, tau, e, fo);
    h.damage = fit_hold(HoldForm::damage_burgers, st.level, tau, e, fo);
    out.push_back(std::move(h));
  }
  return out;
}

// Least-squares slope of log(sigma/eta_M) on log(sigma) over the axial holds.
double norton_exponent(const std::vector<HoldComparison>& holds) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (const auto& h : holds) {
    if (h.signal != "axial") continue;
    const double x = std::log(h.stress), yv = std::log(h.stress / h.burgers.values[1]);
    sx += x; sy += yv; sxx += x * x; sxy += x * yv; n += 1;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || !(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / den;
}

std::string holds_table_csv(const std::vector<HoldComparison>& holds) {
  std::ostringstream c;
  c.precision(10);
  c << "signal,stage,stress_MPa,step_MPa,t_begin_h,duration_h,creep_strain,data_accelerates,"
       "form,parameter,value,std_error,unit,rmse,r2,rate_end_per_s,rate_min_per_s,converged\n";
  for (const auto& h : holds)
    for (const HoldFit* f : {&h.burgers, &h.damage})
      for (std::size_t i = 0; i < f->names.size(); ++i)
        c << h.signal << "," << h.stage << "," << h.stress / 1e6 << "," << h.step / 1e6 << ","
          << h.t_begin / 3600 << "," << h.duration / 3600 << "," << h.creep_strain << ","
          << (h.data_accelerates ? "yes" : "no") << "," << to_string(f->form) << ","
          << f->names[i] << "," << f->values[i] << "," << fmt(f->std_errors[i], 10) << ","
          << f->units[i] << "," << f->rmse << "," << fmt(f->r2, 10) << "," << f->rate_end << ","
          << f->rate_min << "," << (f->converged ? "yes" : "no") << "\n";
  return c.str();
}

std::string holds_table_markdown(const std::vector<HoldComparison>& holds, const std::string& signal) {
  std::ostringstream m;
  m << "| stage | sigma [MPa] | hold [h] | creep strain | data accel. | Burgers eta_M [Pa s] | "
       "Burgers tau_K [h] | Burgers RMSE / creep | Burgers R^2 | damage t_r [h] | damage r | "
       "damage RMSE / creep | damage R^2 | damage rate end / min |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& h : holds) {
    if (h.signal != signal) continue;
    const double c = std::abs(h.creep_strain) > 0 ? std::abs(h.creep_strain) : 1.0;
    const auto& b = h.burgers;
    const auto& d = h.damage;
    m << "| " << h.stage << " | " << fmt(h.stress / 1e6, 4) << " | " << fmt(h.duration / 3600, 4)
      << " | " << fmt(h.creep_strain, 3) << " | " << (h.data_accelerates ? "yes" : "no") << " | "
      << fmt(b.values[1], 3) << " | " << fmt(b.values[3] / 3600, 3) << " | "
      << fmt(b.rmse / c, 3) << " | " << fmt(b.r2, 4) << " | " << fmt(d.values[4] / 3600, 4)
      << " | " << fmt(d.values[5], 3) << " | " << fmt(d.rmse / c, 3) << " | " << fmt(d.r2, 4)
      << " | " << fmt(d.rate_min > 0 ? d.rate_end / d.rate_min : std::nan(""), 3) << " |\n";
  }
  return m.str();
}

}  // namespace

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

  CompareSummary sum;
  sum.reference = reader.read();
  require_plausible(sum.reference.record);
  const LabRecord& rec = sum.reference.record;
  const std::vector<double> q = rec.deviator();
  sum.segmentation = sum.reference.known_stages
                         ? *sum.reference.known_stages
                         : segment_stress(rec.time, q, sum.reference.segmentation);
  sum.stages = analyse_stages(rec, sum.segmentation, sum.reference.segmentation);
  const auto& stages = sum.segmentation.stages;

  const LoadHistory history{idealised_history(rec.time, q, sum.segmentation), {}};
  {
    double ss = 0.0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
      const double d = history.stress.value(rec.time[i]) - q[i];
      ss += d * d;
    }
    sum.history_rms_error = std::sqrt(ss / static_cast<double>(rec.size()));
  }
  // Uniform subsample for the fits, always keeping the last sample.
  const std::vector<std::size_t> fit_idx = subsample(0, rec.size(), o.max_fit_points);
  std::vector<double> ft, fy;
  for (std::size_t i : fit_idx) {
    ft.push_back(rec.time[i]);
    fy.push_back(rec.axial_strain[i]);
  }

  double peak = 0.0;
  for (const auto& s : sum.stages)
    if (s.kind == StageKind::creep_hold) peak = std::max(peak, s.level);
  if (!(peak > 0.0))
    throw InputError(sum.reference.source + ": no creep hold found by the segmentation");
  const double duration = rec.time.back() - rec.time.front();
  const std::vector<double> bstart = burgers_start_values(rec, sum.stages);

  SimulationSettings sim;
  sim.relative_tolerance = o.relative_tolerance;
  sim.strain_absolute_tolerance = 1e-12;
  FitOptions fo;
  fo.loss = o.loss;
  fo.max_iterations = o.max_iterations;

  const FitResult* burgers_fit = nullptr;
  sum.models.reserve(o.models.size());  // burgers_fit points into it
  std::vector<std::string> order = o.models;
  // Burgers first: its fit seeds the others.
  std::stable_partition(order.begin(), order.end(), [](const std::string& m) { return m == "burgers"; });
  for (const auto& name : order) {
    const auto model = make_model(name);
    ModelComparison mc;
    for (int v = 0; v < start_variants(name); ++v) {
      const auto start = start_for(name, burgers_fit, bstart, peak, duration, v);
      FitResult f = name == "burgers" ? fit_burgers_closed_form(history.stress, ft, fy, start, fo)
                                      : fit_model(*model, history, ft, fy, start, fo, sim);
      if (v == 0 || f.rmse < mc.fit.rmse) {
        const double seconds = mc.fit.seconds;
        mc.fit = std::move(f);
        mc.fit.seconds += seconds;
      } else {
        mc.fit.seconds += f.seconds;
      }
    }
    const SimulationResult pred = simulate(*model, mc.fit.values, history, rec.time, sim);
    std::vector<double> p(rec.size(), std::numeric_limits<double>::quiet_NaN());
    std::copy(pred.strain.begin(), pred.strain.end(), p.begin());
    mc.stages = stage_errors(stages, rec.axial_strain, p);
    mc.overall = overall_error(rec.axial_strain, p);
    if (!std::isfinite(mc.overall.rmse) && !pred.failed)
      throw SolverError(name + ": the fitted model gives a non-finite RMSE over the record "
                        "(predictions or data overflow)");
    mc.failed = pred.failed;
    mc.failure_time = pred.failure_time;
    for (const auto& st : stages) mc.stage_accelerates.push_back(accelerates_in(pred, st));
    mc.accelerates = pred.failed || std::find(mc.stage_accelerates.begin(), mc.stage_accelerates.end(),
                                              true) != mc.stage_accelerates.end();
    for (std::size_t i = 0; i < mc.fit.values.size(); ++i)
      mc.free_parameters += i < mc.fit.fixed.size() && mc.fit.fixed[i] ? 0 : 1;
    {
      const double n = static_cast<double>(mc.overall.points);
      const double sse = mc.overall.rmse * mc.overall.rmse * n;
      mc.bic = n > 0 && sse > 0 ? n * std::log(sse / n) + static_cast<double>(mc.free_parameters) * std::log(n)
                                : std::numeric_limits<double>::quiet_NaN();
    }
    if (name == "burgers") {
      for (std::size_t i = 0; i < pred.strain.size(); ++i) {
        const auto& v = mc.fit.values;
        const double c = burgers_strain(v[0], v[1], v[2], v[3], history.stress, rec.time[i]);
        sum.closed_form_vs_cvode = std::max(sum.closed_form_vs_cvode, std::abs(c - pred.strain[i]));
      }
    }
    sum.models.push_back(std::move(mc));
    if (name == "burgers") burgers_fit = &sum.models.back().fit;
  }

  // Lateral extension -eps_3 (positive as the specimen bulges): whole-record Burgers and the
  // per-hold forms, driven by the same stress history.
  std::vector<double> lateral;
  if (o.lateral && rec.lateral_strain.size() == rec.size()) {
    lateral.resize(rec.size());
    for (std::size_t i = 0; i < rec.size(); ++i) lateral[i] = -rec.lateral_strain[i];
    LabRecord lat = rec;
    lat.axial_strain = lateral;
    const auto lat_stages = analyse_stages(lat, sum.segmentation, sum.reference.segmentation);
    std::vector<double> ly;
    for (std::size_t i : fit_idx) ly.push_back(lateral[i]);
    ModelComparison mc;
    mc.fit = fit_burgers_closed_form(history.stress, ft, ly, burgers_start_values(lat, lat_stages), fo);
    mc.fit.model = "burgers_lateral";
    std::vector<double> p(rec.size());
    for (std::size_t i = 0; i < rec.size(); ++i) {
      const auto& v = mc.fit.values;
      p[i] = burgers_strain(v[0], v[1], v[2], v[3], history.stress, rec.time[i]);
    }
    mc.stages = stage_errors(stages, lateral, p);
    mc.overall = overall_error(lateral, p);
    sum.lateral_models.push_back(std::move(mc));
  }
  if (o.per_hold) {
    sum.holds = fit_holds("axial", rec, rec.axial_strain, stages, sum.stages, fo, o.max_hold_points);
    if (!lateral.empty()) {
      auto l = fit_holds("lateral", rec, lateral, stages, sum.stages, fo, o.max_hold_points);
      sum.holds.insert(sum.holds.end(), l.begin(), l.end());
    }
    sum.hold_norton_exponent = norton_exponent(sum.holds);
  }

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
    for (const auto& m : sum.models) {
      const auto sm = simulate(*make_model(m.fit.model), m.fit.values, history, tc, sim);
      std::vector<double> r(tc.size(), std::numeric_limits<double>::quiet_NaN());
      std::copy(sm.strain_rate.begin(), sm.strain_rate.end(), r.begin());
      c.models.push_back(std::move(r));
    }
    sum.hold_rate_curves.push_back(std::move(c));
  }
  for (std::size_t mi = 0; mi < sum.models.size(); ++mi) {
    auto& m = sum.models[mi];
    double all = 0.0;
    std::size_t all_n = 0;
    for (const auto& c : sum.hold_rate_curves) {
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
      e.data_accelerates = k < sum.stages.size() && sum.stages[k].accelerating;
      // A model that fails (stops) before or inside the hold has no rate there: counted as
      // following a tertiary hold only if it failed inside it.
      e.model_accelerates = (k < m.stage_accelerates.size() && m.stage_accelerates[k]) ||
                            (m.failed && m.failure_time >= stages[k].t_begin && m.failure_time <= stages[k].t_end);
      const bool rate_bad = !(e.rms_log10 <= kHoldRateFailure);
      const bool tertiary_bad = e.data_accelerates && !e.model_accelerates;
      e.fails = rate_bad || tertiary_bad;
      e.why = !e.fails ? "" : !e.points ? "no data rate" : rate_bad && tertiary_bad ? "rate+tertiary"
                                                       : rate_bad ? "rate" : "tertiary";
      all += ss;
      all_n += e.points;
      m.hold_rates.push_back(e);
    }
    m.rate_error = all_n ? std::sqrt(all / static_cast<double>(all_n))
                         : std::numeric_limits<double>::quiet_NaN();
  }
  sum.ranking.resize(sum.models.size());
  std::iota(sum.ranking.begin(), sum.ranking.end(), std::size_t{0});
  {
    // Fewest holds failed (a tertiary hold missed counts like a rate miss), then the rate
    // error, then BIC; NaN sorts last.
    const auto key = [](double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::infinity(); };
    const auto failed = [](const ModelComparison& m) {
      return std::count_if(m.hold_rates.begin(), m.hold_rates.end(), [](const HoldRateError& e) { return e.fails; });
    };
    std::stable_sort(sum.ranking.begin(), sum.ranking.end(), [&](std::size_t a, std::size_t b) {
      const auto& x = sum.models[a];
      const auto& y = sum.models[b];
      if (failed(x) != failed(y)) return failed(x) < failed(y);
      if (key(x.rate_error) != key(y.rate_error)) return key(x.rate_error) < key(y.rate_error);
      return key(x.bic) < key(y.bic);
    });
  }

  // ---- write everything into a temporary sibling, then rename ----
  const fs::path tmp = out.parent_path() / (out.filename().string() + ".tmp-" +
                                            std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp / "plots");
  try {
    io::write_result_file(tmp, "stages.csv", stage_table_csv(sum.stages), sum.files);
    io::write_result_file(tmp, "stages.md", stage_table_markdown(sum.stages), sum.files);
    {
      std::ostringstream c;
      c.precision(10);
      c << "model,parameter,value,std_error,unit,fixed,method\n";
      for (const auto& m : sum.models)
        for (std::size_t i = 0; i < m.fit.names.size(); ++i)
          c << m.fit.model << "," << m.fit.names[i] << "," << m.fit.values[i] << ","
            << fmt(m.fit.std_errors[i], 10) << "," << m.fit.units[i] << ","
            << (m.fit.fixed[i] ? "yes" : "no") << "," << m.fit.method << "\n";
      io::write_result_file(tmp, "fit_parameters.csv", c.str(), sum.files);
    }
    std::ostringstream md_err;
    {
      std::ostringstream c;
      c << "model,stage,kind,t_begin_h,t_end_h,points,rmse_pct,r2,bias_pct\n";
      md_err << "| model | stage | kind | t0 [h] | t1 [h] | RMSE [%] | R^2 | bias [%] |\n"
                "|---|---|---|---|---|---|---|---|\n";
      for (const auto& m : sum.models) {
        for (const auto& e : m.stages) {
          const Stage& st = stages[e.stage - 1];
          c << m.fit.model << "," << e.stage << "," << to_string(e.kind) << ","
            << fmt(st.t_begin / 3600) << "," << fmt(st.t_end / 3600) << "," << e.points << ","
            << fmt(e.rmse * 100) << "," << fmt(e.r2) << "," << fmt(e.bias * 100) << "\n";
          md_err << "| " << m.fit.model << " | " << e.stage << " | " << to_string(e.kind) << " | "
                 << fmt(st.t_begin / 3600, 4) << " | " << fmt(st.t_end / 3600, 4) << " | "
                 << fmt(e.rmse * 100, 3) << " | " << fmt(e.r2, 3) << " | "
                 << fmt(e.bias * 100, 3) << " |\n";
        }
        c << m.fit.model << ",all,all,"
          << fmt(rec.time.front() / 3600) << "," << fmt(rec.time.back() / 3600) << ","
          << m.overall.points << "," << fmt(m.overall.rmse * 100) << "," << fmt(m.overall.r2)
          << "," << fmt(m.overall.bias * 100) << "\n";
      }
      io::write_result_file(tmp, "stage_errors.csv", c.str(), sum.files);
      io::write_result_file(tmp, "stage_errors.md", md_err.str(), sum.files);
    }
    if (!sum.hold_rate_curves.empty()) {
      std::ostringstream c;
      c << "model,stage,stress_MPa,points,rms_log10_rate_error\n";
      for (const auto& m : sum.models) {
        for (const auto& e : m.hold_rates)
          c << m.fit.model << "," << e.stage << "," << fmt(e.stress / 1e6) << "," << e.points
            << "," << fmt(e.rms_log10) << "\n";
        c << m.fit.model << ",all,," << "," << fmt(m.rate_error) << "\n";
      }
      io::write_result_file(tmp, "hold_rate_errors.csv", c.str(), sum.files);
      std::ostringstream h;
      h << "model,stage,stress_MPa,points,rms_log10_rate_error,data_accelerates,model_accelerates,"
           "fails,why\n";
      for (const auto& m : sum.models)
        for (const auto& e : m.hold_rates)
          h << m.fit.model << "," << e.stage << "," << fmt(e.stress / 1e6) << "," << e.points << ","
            << fmt(e.rms_log10) << "," << (e.data_accelerates ? "yes" : "no") << ","
            << (e.model_accelerates ? "yes" : "no") << "," << (e.fails ? "yes" : "no") << ","
            << e.why << "\n";
      io::write_result_file(tmp, "model_holds.csv", h.str(), sum.files);
    }
    {
      std::ostringstream c;
      c << "rank,model,free_parameters,points,rmse_pct,bic,delta_bic,rms_log10_rate_error,holds,"
           "failing_holds,tertiary_holds_missed\n";
      const double best_bic = sum.ranking.empty() ? 0.0 : [&] {
        double b = std::numeric_limits<double>::infinity();
        for (const auto& m : sum.models)
          if (std::isfinite(m.bic)) b = std::min(b, m.bic);
        return b;
      }();
      for (std::size_t r = 0; r < sum.ranking.size(); ++r) {
        const auto& m = sum.models[sum.ranking[r]];
        std::string failing, missed;
        for (const auto& e : m.hold_rates) {
          if (e.fails) failing += (failing.empty() ? "" : ";") + std::to_string(e.stage);
          if (e.data_accelerates && !e.model_accelerates)
            missed += (missed.empty() ? "" : ";") + std::to_string(e.stage);
        }
        c << r + 1 << "," << m.fit.model << "," << m.free_parameters << "," << m.overall.points << ","
          << fmt(m.overall.rmse * 100) << "," << fmt(m.bic, 8) << "," << fmt(m.bic - best_bic, 6) << ","
          << fmt(m.rate_error) << "," << m.hold_rates.size() << "," << failing << "," << missed << "\n";
      }
      io::write_result_file(tmp, "model_ranking.csv", c.str(), sum.files);
    }
    // Plot data: strain of data and every model on the record times; rates per creep hold.
    {
      std::ostringstream d;
      d.precision(9);
      d << "# time_h data_pct";
      for (const auto& m : sum.models) d << " " << m.fit.model << "_pct";
      d << "\n";
      std::vector<SimulationResult> preds;
      for (const auto& m : sum.models)
        preds.push_back(simulate(*make_model(m.fit.model), m.fit.values, history, rec.time, sim));
      for (std::size_t i = 0; i < rec.size(); ++i) {
        d << rec.time[i] / 3600 << " " << rec.axial_strain[i] * 100;
        for (const auto& p : preds) d << " " << (i < p.strain.size() ? fmt(p.strain[i] * 100, 9) : "nan");
        d << "\n";
      }
      io::write_result_file(tmp, "plots/data.dat", d.str(), sum.files);
      std::ostringstream r;
      r.precision(6);
      r << "# time_since_hold_start_h data_rate_per_s";
      for (const auto& m : sum.models) r << " " << m.fit.model << "_rate_per_s";
      r << "\n";
      // A blank line separates the holds (one line per hold); two separate gnuplot indices.
      std::ostringstream hr;
      hr.precision(6);
      hr << r.str();
      for (const auto& c : sum.hold_rate_curves) {
        for (std::size_t j = 0; j < c.tau.size(); ++j) {
          std::ostringstream line;
          // gnuplot reads "nan" as missing.
          const auto num = [](double v) { return std::isfinite(v) ? fmt(v) : std::string("nan"); };
          line << c.tau[j] / 3600 << " " << num(c.data[j]);
          for (const auto& v : c.models) line << " " << num(v[j]);
          r << line.str() << "\n";
          hr << line.str() << "\n";
        }
        r << "\n";
        hr << "\n\n";
      }
      io::write_result_file(tmp, "plots/hold_rates.dat", hr.str(), sum.files);
      io::write_result_file(tmp, "plots/rates.dat", r.str(), sum.files);
    }
    if (!sum.holds.empty()) {
      io::write_result_file(tmp, "hold_fits.csv", holds_table_csv(sum.holds), sum.files);
      // Per-hold curves on the hold's own samples; a blank line separates holds (gnuplot).
      for (const std::string signal : {"axial", "lateral"}) {
        std::ostringstream d;
        d.precision(9);
        d << "# time_h data_pct burgers_hold_pct damage_hold_pct (" << signal << ")\n";
        bool any = false;
        for (const auto& h : sum.holds) {
          if (h.signal != signal) continue;
          any = true;
          const Stage& st = stages[h.stage - 1];
          const auto& y = signal == "axial" ? rec.axial_strain : lateral;
          for (std::size_t i = st.begin; i < st.end; ++i) {
            const double tau = rec.time[i] - rec.time[st.begin];
            d << rec.time[i] / 3600 << " " << y[i] * 100 << " "
              << hold_strain(HoldForm::burgers, h.stress, h.burgers.values, tau) * 100 << " "
              << hold_strain(HoldForm::damage_burgers, h.stress, h.damage.values, tau) * 100 << "\n";
          }
          d << "\n";
        }
        if (any) io::write_result_file(tmp, "plots/holds_" + signal + ".dat", d.str(), sum.files);
      }
    }
    if (!sum.lateral_models.empty()) {
      std::ostringstream d;
      d.precision(9);
      d << "# time_h lateral_extension_pct burgers_lateral_pct\n";
      const auto& v = sum.lateral_models.front().fit.values;
      for (std::size_t i = 0; i < rec.size(); ++i)
        d << rec.time[i] / 3600 << " " << lateral[i] * 100 << " "
          << burgers_strain(v[0], v[1], v[2], v[3], history.stress, rec.time[i]) * 100 << "\n";
      io::write_result_file(tmp, "plots/lateral.dat", d.str(), sum.files);
    }
    std::string plot_note;
    if (o.plots) {
      const std::string term = io::png_terminal();
      // Scripts use paths relative to the output directory so they can be re-run from there.
      const auto plot = [&](const std::string& script_name, const std::string& script, const std::string& png) {
        io::run_gnuplot_listed({tmp.string(), script_name, script, {png}}, sum.files);
      };
      plot("plots/strain_vs_time.gp", plot_script(term, sum.models, false), "strain_vs_time.png");
      plot("plots/log_rate_vs_log_time.gp", plot_script(term, sum.models, true), "log_rate_vs_log_time.png");
      const auto has = [&](const std::string& f) {
        return std::find(sum.files.begin(), sum.files.end(), f) != sum.files.end();
      };
      if (!sum.hold_rate_curves.empty()) {
        // One log-log panel per creep hold: data rate (points) and every whole-record model.
        const std::size_t n = sum.hold_rate_curves.size();
        const std::size_t cols = n <= 3 ? n : (n <= 8 ? (n + 1) / 2 : 3);
        const std::size_t rows = (n + cols - 1) / cols;
        std::ostringstream g;
        g << io::kGnuplotTmpDefault << "\nset terminal " << term << " size " << 420 * cols << "," << 340 * rows + 60
          << " noenhanced\nset output 'hold_rates.png'.tmp\nset logscale xy\nset format y '%.0e'\n"
             "set grid\nset key bottom left font ',7'\nset multiplot layout " << rows << ","
          << cols << " title 'strain rate per creep hold: data (local regression) and "
             "whole-record fits'\n";
        for (std::size_t k = 0; k < n; ++k) {
          const auto& c = sum.hold_rate_curves[k];
          g << "set title 'stage " << c.stage << ", " << fmt(c.stress / 1e6, 4) << " MPa'\n"
            << "set xlabel 'time since hold start [h]'\nset ylabel 'rate [1/s]'\n"
            << "plot 'plots/hold_rates.dat' index " << k
            << " using 1:2 with points pt 7 ps 0.6 lc rgb 'black' title 'data'";
          for (std::size_t m = 0; m < sum.models.size(); ++m)
            g << ", '' index " << k << " using 1:" << m + 3 << " with lines lw 1.5 title '"
              << sum.models[m].fit.model << "'";
          g << "\n";
          if (k == 0) g << "unset key\n";
        }
        g << "unset multiplot\n";
        plot("plots/hold_rates.gp", g.str(), "hold_rates.png");
      }
      for (const std::string signal : {"axial", "lateral"}) {
        if (!has("plots/holds_" + signal + ".dat")) continue;
        std::ostringstream g;
        g << io::kGnuplotTmpDefault << "\nset terminal " << term
          << " size 1200,800 noenhanced\nset output 'hold_fits_" << signal << ".png'.tmp\nset xlabel 'time [h]'\nset ylabel '"
          << (signal == "axial" ? "axial strain" : "lateral extension -eps3")
          << " [%]'\nset key left top\nset grid\n"
             "plot 'plots/holds_" << signal << ".dat' using 1:2 with lines lw 2 lc rgb 'black' "
             "title 'reference (creep holds)', '' using 1:3 with lines lw 1.5 lc rgb 'red' "
             "title 'Burgers, fitted per hold', '' using 1:4 with lines lw 1.5 dt 2 lc rgb 'blue' "
             "title 'damage-Burgers, fitted per hold'\n";
        plot("plots/hold_fits_" + signal + ".gp", g.str(), "hold_fits_" + signal + ".png");
      }
      if (has("plots/lateral.dat")) {
        std::ostringstream g;
        g << io::kGnuplotTmpDefault << "\nset terminal " << term
          << " size 1200,800 noenhanced\nset output 'lateral_vs_time.png'.tmp\nset xlabel 'time [h]'\nset ylabel 'lateral extension "
             "-eps3 [%]'\nset key left top\nset grid\nplot 'plots/lateral.dat' using 1:2 with "
             "lines lw 2 lc rgb 'black' title 'reference', '' using 1:3 with lines lw 1.5 "
             "title 'burgers (lateral compliances)'\n";
        plot("plots/lateral_vs_time.gp", g.str(), "lateral_vs_time.png");
      }
      plot_note = "gnuplot terminal `" + term + "`";
    }

    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::ostringstream md;
    md << "# Continuum-model comparison\n\n"
       << "creepdem " << kVersion << " (" << kGitDescribe << ", " << kBuildType << ")\n\n"
       << "## Reference\n\n"
       << "- kind: " << sum.reference.kind << "\n- description: " << sum.reference.description
       << "\n- data: `" << sum.reference.source << "`\n- mapping: "
       << (sum.reference.mapping.empty() ? std::string("header conventions")
                                         : "`" + sum.reference.mapping + "`")
       << "\n- rows used: " << rec.size() << " (exact duplicates dropped: "
       << rec.dropped_duplicates << ", conflicting timestamps averaged: " << rec.merged_conflicts
       << ")\n" << (rec.dialect.empty() ? std::string() : "- read as: " + rec.dialect + "\n")
       << "- fitted signal: axial strain vs "
       << (rec.has_confining() ? "deviator stress sigma1 - sigma3" : "axial stress") << "\n"
       << specimen_markdown(rec) << "\n"
       << "## Segmentation\n\n"
       << (sum.reference.known_stages
               ? "Stages from the reference's own stage records (a DEM run's loading ramps and creep "
                 "holds at their target stress), not segmented from the stress signal. "
               : "window " + fmt(sum.segmentation.window / 3600, 4) + " h, hold threshold " +
                     fmt(sum.segmentation.rate_threshold * 3600 / 1e6, 4) + " MPa/h, min hold " +
                     fmt(sum.segmentation.min_hold / 3600, 4) + " h, stress noise " +
                     fmt(sum.segmentation.noise / 1e6, 3) + " MPa. ")
       << "Models are driven by the idealised "
       << "history (ramps between median hold levels); its RMS deviation from the measured "
       << "stress is " << fmt(sum.history_rms_error / 1e6, 3) << " MPa.\n\n"
       << stage_table_markdown(sum.stages) << "\n(`stages.csv` has every column.)\n\n"
       << "## Fitted parameters\n\nFits use " << ft.size() << " of " << rec.size()
       << " samples (uniform subsample), robust loss: " << to_string(o.loss)
       << ". Standard errors from the Ceres covariance scaled by the residual variance.\n\n"
       << "| model | parameter | value | std. error | unit |\n|---|---|---|---|---|\n";
    for (const auto& m : sum.models)
      for (std::size_t i = 0; i < m.fit.names.size(); ++i)
        md << "| " << m.fit.model << " | " << m.fit.names[i] << " | " << fmt(m.fit.values[i], 5)
           << " | " << fmt(m.fit.std_errors[i], 3) << " | " << m.fit.units[i] << " |\n";
    md << "\n| model | method | overall RMSE [%] | R^2 | converged | iterations | fit time [s] |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const auto& m : sum.models)
      md << "| " << m.fit.model << " | " << m.fit.method << " | " << fmt(m.overall.rmse * 100, 4)
         << " | " << fmt(m.overall.r2, 4) << " | " << (m.fit.converged ? "yes" : "no") << " | "
         << m.fit.iterations << " | " << fmt(m.fit.seconds, 3) << " |\n";
    md << "\nBurgers closed form vs CVODE on the fitted parameters: max difference "
       << fmt(sum.closed_form_vs_cvode, 3) << " (strain).\n\n## Per-stage errors\n\n"
       << md_err.str() << "\n";
    if (!sum.hold_rate_curves.empty()) {
      md << "## Per-hold rate error of the whole-record fits\n\nInside every creep hold, on 41 "
            "log-spaced times from min(60 s, half the hold) to 98 % of it: RMS of log10(model rate / "
            "data rate), the data rate by local linear regression over +-0.3 tau (times with a "
            "non-positive data rate are left out). 0.3 is a factor 2 off on average, 1 a factor "
            "10. `hold_rate_errors.csv` has the numbers, `hold_rates.png` the curves.\n\n"
            "| stage | sigma [MPa] |";
      for (const auto& m : sum.models) md << " " << m.fit.model << " |";
      md << "\n|---|---|";
      for (std::size_t i = 0; i < sum.models.size(); ++i) md << "---|";
      md << "\n";
      for (std::size_t k = 0; k < sum.hold_rate_curves.size(); ++k) {
        md << "| " << sum.hold_rate_curves[k].stage << " | "
           << fmt(sum.hold_rate_curves[k].stress / 1e6, 4) << " |";
        for (const auto& m : sum.models) md << " " << fmt(m.hold_rates[k].rms_log10, 3) << " |";
        md << "\n";
      }
      md << "| all | |";
      for (const auto& m : sum.models) md << " **" << fmt(m.rate_error, 3) << "** |";
      md << "\n\n";
    }
    if (!sum.hold_rate_curves.empty() && !sum.models.empty()) {
      md << "## Which model represents the reference best\n\n"
            "Ranked by the number of holds a model fails in, then by the per-hold rate error "
            "over all holds (how well the whole-record fit follows each hold's transient), then "
            "by BIC. A model fails in a hold when its RMS "
            "log10 rate error there exceeds " << fmt(kHoldRateFailure, 2) << " (a factor 2) or "
            "the hold is tertiary (the reference's rate rises) and the model's rate does not. "
            "BIC = N ln(SSE/N) + k ln N on the whole record (Schwarz 1978); creep residuals are "
            "serially correlated, so only the differences matter. `model_ranking.csv` and "
            "`model_holds.csv` have the numbers.\n\n"
            "| rank | model | k | RMSE [%] | Delta BIC | rate error | fails in holds |\n"
            "|---|---|---|---|---|---|---|\n";
      double best_bic = std::numeric_limits<double>::infinity();
      for (const auto& m : sum.models)
        if (std::isfinite(m.bic)) best_bic = std::min(best_bic, m.bic);
      for (std::size_t r = 0; r < sum.ranking.size(); ++r) {
        const auto& m = sum.models[sum.ranking[r]];
        std::string failing;
        for (const auto& e : m.hold_rates)
          if (e.fails)
            failing += (failing.empty() ? "" : ", ") + std::to_string(e.stage) + " (" + e.why +
                       (e.points ? " " + fmt(e.rms_log10, 2) : "") + ")";
        md << "| " << r + 1 << " | " << m.fit.model << " | " << m.free_parameters << " | "
           << fmt(m.overall.rmse * 100, 4) << " | " << fmt(m.bic - best_bic, 4) << " | "
           << fmt(m.rate_error, 3) << " | " << (failing.empty() ? std::string("none") : failing)
           << " |\n";
      }
      std::string tertiary;
      for (const auto& e : sum.models.front().hold_rates)
        if (e.data_accelerates) tertiary += (tertiary.empty() ? "" : ", ") + std::to_string(e.stage);
      md << "\nTertiary holds of the reference: " << (tertiary.empty() ? std::string("none") : tertiary)
         << ".\n\n";
    }
    md << "## Tertiary creep\n\n";
    int data_tertiary = 0;
    for (const auto& s : sum.stages) data_tertiary += s.accelerating;
    md << "- reference: " << (data_tertiary ? std::to_string(data_tertiary) +
                                                  " creep hold(s) with accelerating strain rate"
                                            : std::string("no accelerating creep hold"))
       << "\n";
    for (const auto& m : sum.models)
      md << "- " << m.fit.model << ": "
         << (m.failed ? "fails at " + fmt(m.failure_time / 3600, 5) + " h"
             : m.accelerates ? std::string("strain rate accelerates in a creep hold")
                             : std::string("no tertiary creep over this record"))
         << "\n";
    if (!sum.holds.empty()) {
      md << "\n## Per-hold fits\n\nEvery creep hold fitted on its own (time since the hold "
            "start, at most " << o.max_hold_points << " samples per hold; `hold_fits.csv` has every "
            "parameter with its standard error). Within a hold both forms are exact for their model "
            "whatever the earlier history: Burgers eps_0 + sigma tau/eta_M + A(1 - exp(-tau/tau_K)), "
            "whose rate can only fall, and damage-Burgers, whose Maxwell dashpot carries Kachanov "
            "damage with remaining life t_r and exponent r (rate diverges at t_r). RMSE is given "
            "relative to the hold's creep strain.\n\n### Axial strain\n\n"
         << holds_table_markdown(sum.holds, "axial");
      md << "\nNorton exponent implied by the per-hold Burgers viscosities (slope of "
            "log(sigma/eta_M) on log sigma): " << fmt(sum.hold_norton_exponent, 3)
         << " (1 for a linear dashpot).\n";
      int acc = 0, damage_better = 0;
      double worst = 0.0;
      for (const auto& h : sum.holds) {
        if (h.signal != "axial" || !h.data_accelerates) continue;
        ++acc;
        if (h.damage.rmse < h.burgers.rmse) ++damage_better;
        if (h.damage.rmse > 0) worst = std::max(worst, h.burgers.rmse / h.damage.rmse);
      }
      if (acc > 0)
        md << "\nIn the " << acc << " accelerating hold(s) the damage form fits better in "
           << damage_better << "; the Burgers hold RMSE is up to " << fmt(worst, 3)
           << " x the damage form's, as the Burgers rate cannot rise.\n";
      else
        md << "\nNo hold of the reference accelerates, so the per-hold fits cannot separate "
              "the two forms by tertiary creep.\n";
      if (std::any_of(sum.holds.begin(), sum.holds.end(),
                      [](const HoldComparison& h) { return h.signal == "lateral"; }))
        md << "\n### Lateral extension -eps_3\n\n" << holds_table_markdown(sum.holds, "lateral");
    }
    if (!sum.lateral_models.empty()) {
      const auto& l = sum.lateral_models.front();
      md << "\n## Lateral strain\n\nBurgers with its own (lateral) compliances fitted to the "
            "lateral extension -eps_3 under the same stress history: ";
      for (std::size_t i = 0; i < l.fit.names.size(); ++i)
        md << (i ? ", " : "") << l.fit.names[i] << " " << fmt(l.fit.values[i], 4) << " "
           << l.fit.units[i] << " (+- " << fmt(l.fit.std_errors[i], 2) << ")";
      md << "; overall RMSE " << fmt(l.overall.rmse * 100, 4) << " %, R^2 " << fmt(l.overall.r2, 4)
         << ".";
      const auto ax = std::find_if(sum.models.begin(), sum.models.end(),
                                   [](const ModelComparison& m) { return m.fit.model == "burgers"; });
      if (ax != sum.models.end()) {
        // A ratio of parameters sitting on a fit bound is the ratio of the bounds, not a result.
        const auto specs = BurgersModel{}.parameters();
        const auto on_bound = [&](const FitResult& f, std::size_t i) {
          return f.values[i] >= specs[i].upper * (1 - 1e-6) || f.values[i] <= specs[i].lower * (1 + 1e-6);
        };
        const auto ratio = [&](std::size_t i) {
          return on_bound(ax->fit, i) || on_bound(l.fit, i)
                     ? std::string("not determined (a value is on its fit bound)")
                     : fmt(ax->fit.values[i] / l.fit.values[i], 4);
        };
        md << " Apparent Poisson ratio E_M(axial)/E_M(lateral) = " << ratio(0)
           << "; steady creep-rate ratio eta_M(axial)/eta_M(lateral) = " << ratio(1) << ".";
      }
      md << "\n";
    }
    md << "\n## Figures\n\n";
    if (o.plots)
      md << "![strain vs time](strain_vs_time.png)\n\n![log rate vs log time]"
            "(log_rate_vs_log_time.png)\n\n";
    for (const std::string f : {"hold_rates.png", "hold_fits_axial.png", "hold_fits_lateral.png", "lateral_vs_time.png"})
      if (o.plots && std::find(sum.files.begin(), sum.files.end(), f) != sum.files.end())
        md << "![" << f << "](" << f << ")\n\n";
    if (o.plots) md << "(" << plot_note << ")\n";
    else
      md << "Plots disabled (--no-plots); data in plots/*.dat.\n";
    md << "\nRun time " << fmt(sum.seconds, 3) << " s.\n";
    io::write_result_file(tmp, "report.md", md.str(), sum.files);

    io::publish_result_dir(tmp, out, "compare");  // the old result survives until then
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return sum;
}

}  // namespace creepdem::models
