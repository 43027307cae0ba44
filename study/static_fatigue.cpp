#include "study/static_fatigue.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/core.h>

#include "dem/conventions.hpp"
#include "io/atomic_file.hpp"
#include "io/gnuplot.hpp"
#include "study/results.hpp"

namespace creepdem::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number for JSON: null when not finite.
std::string jnum(double v, const char* f = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "null";
}
std::string cnum(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }

// t_DEM / t_lab as the study maps it before any run (0: known only after stage 1).
double known_time_scale(const Study& s, std::string& source) {
  switch (s.test.time_scale.mode) {
    case TimeScaleMode::given:
      source = "given in the study (test.time_scale.t_dem_per_t_lab)";
      return s.test.time_scale.t_dem_per_t_lab;
    case TimeScaleMode::friction_rate_scale:
      source = "1/S of the RPT friction law (contacts.friction.rate_scale)";
      return 1.0 / s.contacts.friction.rate_scale();
    case TimeScaleMode::lab_stage1_creep_strain:
      break;
  }
  source =
      "not known: the study maps time by the stage-1 creep strain of a UCMCT "
      "(lab_stage1_creep_strain)";
  return 0.0;
}

// The single-stage hold study: stage 0 seats at sigma_i, stage 1 loads to `stress` and holds
// it for max_hold of DEM time (time scale 1, so the stage's lab duration is DEM time).
Study hold_study(Study u, double stress, const FatigueOptions& o) {
  u.test.stages.assign(1, StageSpec{stress, o.max_hold, false});
  u.test.schedule_file.clear();
  u.test.continue_to_failure = false;
  u.test.time_scale = TimeScaleSpec{};
  u.test.time_scale.mode = TimeScaleMode::given;
  u.test.time_scale.t_dem_per_t_lab = 1.0;
  u.test.failure.creep_rate_window = o.rate_window;
  // The stress-loss test from the third rate window on, as the runaway test: a tenth of a long
  // cap would hold back the detection of a collapse outside the measurement circle (which the
  // circle's strain rate does not see).
  u.test.failure.stress_loss_delay = 3.0 * o.rate_window;
  u.test.failure.post_failure_strain =
      0.0;  // t_f is known at detection; the collapse is not needed
  u.output.snapshots = false;
  return u;
}

FatigueHold hold_of(const RunRecord& r, double fraction, double stress, double time_scale) {
  FatigueHold h;
  h.fraction = fraction;
  h.stress = stress;
  const StageRecord* creep = nullptr;
  for (const auto& st : r.stages)
    if (st.kind == StageKind::creep && st.index == 1) creep = &st;
  if (r.failure.failed && r.failure.during == StageKind::loading) {
    h.outcome = FatigueOutcome::failed_on_loading;
    h.t_failure = 0.0;
  } else if (!creep) {
    throw std::logic_error(
        "static fatigue: the hold run has no creep stage and no loading failure");
  } else if (r.failure.failed) {
    h.outcome = FatigueOutcome::failed;
    h.t_failure = r.failure.t_dem - creep->t_dem_start;
  } else {
    h.outcome = FatigueOutcome::censored;
    h.t_failure = creep->t_dem_end - creep->t_dem_start;
  }
  h.criterion = r.failure.failed ? r.failure.description : "";
  if (creep) {
    // eps1 at the detection (the record's last row at or before it) minus the hold's start.
    const double t_end = creep->t_dem_start + h.t_failure;
    double e = creep->eps1_start;
    for (const auto& row : r.series)
      if (row.t_dem >= creep->t_dem_start && row.t_dem <= t_end) e = row.eps1;
    h.creep_strain = e - creep->eps1_start;
  }
  h.t_failure_lab = time_scale > 0.0 ? h.t_failure / time_scale : kNaN;
  for (const auto& c : r.cracks)
    (c.mode == dem::CrackMode::tension ? h.tension_cracks : h.shear_cracks) += 1;
  h.steps = r.steps;
  h.wall_seconds = r.wall_seconds;
  return h;
}

}  // namespace

const char* to_string(FatigueOutcome o) {
  switch (o) {
    case FatigueOutcome::failed:
      return "failed";
    case FatigueOutcome::censored:
      return "censored";
    case FatigueOutcome::failed_on_loading:
      return "failed_on_loading";
  }
  return "?";
}

std::vector<double> parse_fractions(const std::vector<std::string>& tokens,
                                    const std::string& what) {
  std::vector<std::string> e;
  std::vector<double> v;
  for (const auto& tok : tokens) {
    const auto b = tok.find_first_not_of(" \t"), last = tok.find_last_not_of(" \t");
    const std::string t = b == std::string::npos ? "" : tok.substr(b, last - b + 1);
    char* end = nullptr;
    const double x = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size()) {
      e.push_back(what + ": '" + tok + "' is not a number");
    } else {
      v.push_back(x);
    }
  }
  if (tokens.empty()) e.push_back(what + ": the list of stress fractions is empty");
  dem::throw_if_invalid("static fatigue", e);
  return v;
}

void validate_fatigue_options(const FatigueOptions& o, const std::string& what) {
  std::vector<std::string> e;
  if (o.fractions.empty()) e.push_back(what + ": the list of stress fractions is empty");
  for (double f : o.fractions)
    if (!(std::isfinite(f) && f > 0.0 && f < 1.0))
      e.push_back(what + ": stress fraction " + dem::format_value(f) + " is outside (0, 1)");
  if (o.ucs && !(std::isfinite(*o.ucs) && *o.ucs > 0.0))
    e.push_back("UCS = " + dem::format_value(*o.ucs) + " Pa is not finite and > 0");
  if (!(std::isfinite(o.max_hold) && o.max_hold > 0.0))
    e.push_back("hold cap = " + dem::format_value(o.max_hold) + " s is not finite and > 0");
  if (!(std::isfinite(o.rate_window) && o.rate_window > 0.0))
    e.push_back("rate window = " + dem::format_value(o.rate_window) + " s is not finite and > 0");
  else if (o.rate_window > o.max_hold)
    e.push_back("rate window = " + dem::format_value(o.rate_window) + " s exceeds the hold cap " +
                dem::format_value(o.max_hold) + " s");
  dem::throw_if_invalid("static fatigue", e);
}

LogTimeFit fit_log_time(const std::vector<double>& x, const std::vector<double>& t) {
  if (x.size() != t.size() || x.size() < 2)
    throw dem::InputError("fit_log_time: needs at least two (x, t) pairs, got " +
                          std::to_string(std::min(x.size(), t.size())));
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  std::vector<double> y(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] > 0.0 && std::isfinite(t[i]) && std::isfinite(x[i])))
      throw dem::InputError("fit_log_time: point " + std::to_string(i) + " (x " +
                            dem::format_value(x[i]) + ", t " + dem::format_value(t[i]) +
                            ") needs finite x and t > 0");
    y[i] = std::log(t[i]);
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) throw dem::InputError("fit_log_time: needs at least two distinct x");
  LogTimeFit f;
  f.points = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (x.size() > 2) {
    double ssr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - f.intercept - f.slope * x[i];
      ssr += r * r;
    }
    const double s2 = ssr / (n - 2.0);
    f.slope_se = std::sqrt(s2 / sxx);
    f.intercept_se = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  } else {
    f.slope_se = f.intercept_se = kNaN;
  }
  return f;
}

FatigueResult run_static_fatigue(const Study& study, const FatigueOptions& o,
                                 const ParameterOverrides& overrides, const RunOptions& opt) {
  validate_fatigue_options(o, "fractions");
  const auto t0 = std::chrono::steady_clock::now();
  const Study s = with_overrides(study, overrides);
  FatigueResult res;
  res.max_hold = o.max_hold;
  res.rate_window = o.rate_window;
  res.stress_corrosion = s.contacts.stress_corrosion.enabled;
  res.time_scale = known_time_scale(s, res.time_scale_source);
  if (o.ucs) {
    res.ucs = *o.ucs;
  } else {
    const UcsResult u = run_ucs_test(s, {}, opt);
    res.ucs = u.peak_stress;
    res.ucs_measured = true;
    res.genesis = u.genesis;
    if (opt.log)
      opt.log(fmt::format("static fatigue: UCS {:.3f} MPa ({} steps, {:.1f} s)", res.ucs / 1e6,
                          u.steps, u.wall_seconds));
  }
  // Every hold target must lie above the seating stress of stage 0.
  for (double f : o.fractions)
    if (!(f * res.ucs > s.test.initial_stress))
      throw dem::InputError("static fatigue: stress fraction " + dem::format_value(f) +
                            " of the UCS " + dem::format_value(res.ucs / 1e6) +
                            " MPa is not above test.initial_stress_MPa = " +
                            dem::format_value(s.test.initial_stress / 1e6));
  std::vector<double> fx, ft;
  for (double f : o.fractions) {
    const double stress = f * res.ucs;
    const RunRecord r = run_study(hold_study(s, stress, o), opt);
    res.genesis = r.genesis;
    res.holds.push_back(hold_of(r, f, stress, res.time_scale));
    const auto& h = res.holds.back();
    if (h.outcome == FatigueOutcome::failed) {
      fx.push_back(f);
      ft.push_back(h.t_failure);
    }
    if (opt.log)
      opt.log(fmt::format(
          "static fatigue: {:.3f} UCS = {:.3f} MPa: {} after {:.4e} s DEM{}{} ({} steps, {:.1f} s)",
          f, stress / 1e6, to_string(h.outcome), h.t_failure, h.criterion.empty() ? "" : ": ",
          h.criterion, h.steps, h.wall_seconds));
  }
  bool distinct = false;
  for (double x : fx) distinct = distinct || x != fx.front();
  if (fx.size() >= 2 && distinct) res.fit = fit_log_time(fx, ft);
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string fatigue_json(const FatigueResult& r) {
  std::ostringstream js;
  js << "{\"ucs_MPa\": " << jnum(r.ucs / 1e6)
     << ", \"ucs_measured\": " << (r.ucs_measured ? "true" : "false")
     << ", \"stress_corrosion\": " << (r.stress_corrosion ? "true" : "false")
     << ", \"max_hold_dem_s\": " << jnum(r.max_hold)
     << ", \"rate_window_dem_s\": " << jnum(r.rate_window)
     << ", \"t_dem_per_t_lab\": " << (r.time_scale > 0.0 ? jnum(r.time_scale) : "null")
     << ", \"time_scale_source\": \"" << r.time_scale_source << "\", \"holds\": [";
  for (std::size_t k = 0; k < r.holds.size(); ++k) {
    const auto& h = r.holds[k];
    js << (k ? ", " : "") << "{\"fraction\": " << jnum(h.fraction)
       << ", \"stress_MPa\": " << jnum(h.stress / 1e6) << ", \"outcome\": \""
       << to_string(h.outcome) << "\", \"t_failure_dem_s\": " << jnum(h.t_failure)
       << ", \"t_failure_lab_s\": " << jnum(h.t_failure_lab)
       << ", \"creep_strain\": " << jnum(h.creep_strain) << ", \"criterion\": \"" << h.criterion
       << "\", \"tension_cracks\": " << h.tension_cracks << ", \"shear_cracks\": " << h.shear_cracks
       << ", \"steps\": " << h.steps << ", \"seconds\": " << jnum(h.wall_seconds, "{:.2f}") << "}";
  }
  js << "], \"fit\": ";
  if (r.fit)
    js << "{\"x\": \"sigma/UCS\", \"y\": \"ln(t_failure_dem_s)\", \"slope\": " << jnum(r.fit->slope)
       << ", \"slope_se\": " << jnum(r.fit->slope_se)
       << ", \"intercept\": " << jnum(r.fit->intercept)
       << ", \"intercept_se\": " << jnum(r.fit->intercept_se) << ", \"points\": " << r.fit->points
       << "}";
  else
    js << "null";
  js << ", \"seconds\": " << jnum(r.wall_seconds, "{:.2f}") << "}";
  return js.str();
}

std::string fatigue_csv(const FatigueResult& r) {
  std::string s =
      "fraction,stress_MPa,outcome,t_failure_dem_s,t_failure_lab_s,creep_strain,tension_cracks,"
      "shear_cracks,criterion\n";
  for (const auto& h : r.holds)
    s += cnum(h.fraction) + "," + cnum(h.stress / 1e6) + "," + to_string(h.outcome) + "," +
         cnum(h.t_failure) + "," + cnum(h.t_failure_lab) + "," + cnum(h.creep_strain) + "," +
         std::to_string(h.tension_cracks) + "," + std::to_string(h.shear_cracks) + ",\"" +
         h.criterion + "\"\n";
  return s;
}

void write_fatigue_figure(const std::string& dir, const FatigueResult& r,
                          const std::string& gnuplot) {
  namespace fs = std::filesystem;
  std::string failed, censored;
  for (const auto& h : r.holds) {
    const std::string row = cnum(h.fraction) + "," + cnum(h.t_failure) + "\n";
    if (h.outcome == FatigueOutcome::failed)
      failed += row;
    else if (h.outcome == FatigueOutcome::censored)
      censored += row;
  }
  if (failed.empty() && censored.empty())
    throw io::GnuplotError("", "",
                           "static fatigue: nothing to plot (every specimen failed on the ramp)");
  io::write_file_atomic((fs::path(dir) / "fatigue_failed.csv").string(),
                        "fraction,t_failure_dem_s\n" + failed);
  io::write_file_atomic((fs::path(dir) / "fatigue_censored.csv").string(),
                        "fraction,t_cap_dem_s\n" + censored);
  const std::string term = io::png_terminal(gnuplot);
  std::ostringstream gp;
  gp << io::kGnuplotTmpDefault << "\n";
  gp << "set terminal " << term << " size 800,560"
     << (term == "pngcairo" ? " noenhanced font ',11'" : "") << "\n";
  gp << "set output 'fatigue.png'." << io::kGnuplotTmpVariable << "\n";
  gp << "set datafile separator comma\nset grid\nset key left bottom noenhanced\nset logscale "
        "y\nset offsets 0.02, 0.02, 0, 0\n";
  gp << "set xlabel 'sigma / UCS'\nset ylabel 't_f [DEM s] (log scale)'\n";
  gp << "set title "
     << io::gnuplot_quote(fmt::format("static fatigue, UCS {:.2f} MPa, stress corrosion {}",
                                      r.ucs / 1e6, r.stress_corrosion ? "on" : "off"))
     << " noenhanced\n";
  std::string plot = "plot ";
  bool any = false;
  if (!failed.empty()) {
    plot += "'fatigue_failed.csv' using 1:2 skip 1 with points pt 7 ps 1.5 title 'failed'";
    any = true;
  }
  if (!censored.empty()) {
    plot += std::string(any ? ", \\\n     " : "") +
            "'fatigue_censored.csv' using 1:2 skip 1 with points pt 9 ps 1.5 title 'censored (no "
            "failure by the cap)'";
    any = true;
  }
  if (r.fit)
    plot += fmt::format(
        ", \\\n     exp({:.10g} + {:.10g} * x) with lines lw 2 title {}", r.fit->intercept,
        r.fit->slope,
        io::gnuplot_quote(fmt::format("ln t_f = {:.3g} + ({:.3g} +- {:.2g}) sigma/UCS",
                                      r.fit->intercept, r.fit->slope, r.fit->slope_se)));
  gp << plot << "\nunset output\n";
  io::run_gnuplot({dir, "fatigue.gp", gp.str(), {"fatigue.png"}}, gnuplot);
}

}  // namespace creepdem::study
