#include "models/report/compare.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/model_registry.hpp"
#include "models/report/gnuplot.hpp"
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
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-3))
    e.push_back("compare.relative_tolerance must be in (0, 1e-3)");
  return e;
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
  for (const auto& st : seg.stages) {
    if (!is_hold(st.kind)) continue;
    add(st.t_begin, st.level);
    add(t[st.end - 1], st.level);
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

void write_file(const fs::path& dir, const std::string& name, const std::string& text,
                std::vector<std::string>& files) {
  std::ofstream out(dir / name);
  out << text;
  if (!out) throw InputError("cannot write " + (dir / name).string());
  files.push_back(name);
}

std::vector<double> start_for(const std::string& name, const FitResult* burgers,
                              const std::vector<double>& bstart, double peak_stress,
                              double duration) {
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

// Strain rate rising inside any creep hold by more than 1 %: the model produces tertiary creep.
bool accelerates(const SimulationResult& sim, const std::vector<Stage>& stages) {
  for (const auto& st : stages) {
    if (st.kind != StageKind::creep_hold) continue;
    double rmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = st.begin; i < st.end && i < sim.strain_rate.size(); ++i) {
      const double r = sim.strain_rate[i];
      rmin = std::min(rmin, r);
      if (rmin > 0 && r > 1.01 * rmin) return true;
    }
  }
  return false;
}

std::string plot_script(const std::string& terminal, const std::vector<ModelComparison>& models,
                        bool rates) {
  std::ostringstream g;
  g << "set terminal " << terminal << " size 1200,800 noenhanced\n";
  if (!rates) {
    g << "set output 'strain_vs_time.png'\nset xlabel 'time [h]'\nset ylabel 'axial strain [%]'\n"
         "set key left top\nset grid\n"
         "plot 'plots/data.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'reference'";
    for (std::size_t m = 0; m < models.size(); ++m)
      g << ", 'plots/data.dat' using 1:" << m + 3 << " with lines lw 1.5 title '"
        << models[m].fit.model << "'";
  } else {
    g << "set output 'log_rate_vs_log_time.png'\nset logscale xy\nset format y '%.0e'\n"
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

}  // namespace

CompareSummary run_compare(const ReferenceReader& reader, const CompareOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (const auto e = o.validate(); !e.empty()) {
    std::string m = "invalid compare options:";
    for (const auto& x : e) m += "\n  " + x;
    throw InputError(m);
  }
  const fs::path out = fs::absolute(o.out_dir);
  if (!out.has_parent_path() || !fs::is_directory(out.parent_path()))
    throw InputError("output parent directory " + out.parent_path().string() + " does not exist");
  if (fs::exists(out) && !fs::is_directory(out))
    throw InputError(out.string() + " exists and is not a directory");

  CompareSummary sum;
  sum.reference = reader.read();
  const LabRecord& rec = sum.reference.record;
  const std::vector<double> q = rec.deviator();
  sum.segmentation = segment_stress(rec.time, q, sum.reference.segmentation);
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
  std::vector<double> ft, fy;
  const std::size_t stride = std::max<std::size_t>(1, rec.size() / o.max_fit_points);
  for (std::size_t i = 0; i < rec.size(); i += stride) {
    ft.push_back(rec.time[i]);
    fy.push_back(rec.axial_strain[i]);
  }
  if (ft.back() != rec.time.back()) {
    ft.push_back(rec.time.back());
    fy.push_back(rec.axial_strain.back());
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
    const auto start = start_for(name, burgers_fit, bstart, peak, duration);
    ModelComparison mc;
    mc.fit = name == "burgers" ? fit_burgers_closed_form(history.stress, ft, fy, start, fo)
                               : fit_model(*model, history, ft, fy, start, fo, sim);
    const SimulationResult pred = simulate(*model, mc.fit.values, history, rec.time, sim);
    std::vector<double> p(rec.size(), std::numeric_limits<double>::quiet_NaN());
    std::copy(pred.strain.begin(), pred.strain.end(), p.begin());
    mc.stages = stage_errors(stages, rec.axial_strain, p);
    mc.overall = overall_error(rec.axial_strain, p);
    mc.failed = pred.failed;
    mc.failure_time = pred.failure_time;
    mc.accelerates = pred.failed || accelerates(pred, stages);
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

  // ---- write everything into a temporary sibling, then rename ----
  const fs::path tmp = out.parent_path() / (out.filename().string() + ".tmp-" +
                                            std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp / "plots");
  try {
    write_file(tmp, "stages.csv", stage_table_csv(sum.stages), sum.files);
    write_file(tmp, "stages.md", stage_table_markdown(sum.stages), sum.files);
    {
      std::ostringstream c;
      c.precision(10);
      c << "model,parameter,value,std_error,unit,fixed,method\n";
      for (const auto& m : sum.models)
        for (std::size_t i = 0; i < m.fit.names.size(); ++i)
          c << m.fit.model << "," << m.fit.names[i] << "," << m.fit.values[i] << ","
            << fmt(m.fit.std_errors[i], 10) << "," << m.fit.units[i] << ","
            << (m.fit.fixed[i] ? "yes" : "no") << "," << m.fit.method << "\n";
      write_file(tmp, "fit_parameters.csv", c.str(), sum.files);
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
      write_file(tmp, "stage_errors.csv", c.str(), sum.files);
      write_file(tmp, "stage_errors.md", md_err.str(), sum.files);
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
      write_file(tmp, "plots/data.dat", d.str(), sum.files);
      std::ostringstream r;
      r.precision(6);
      r << "# time_since_hold_start_h data_rate_per_s";
      for (const auto& m : sum.models) r << " " << m.fit.model << "_rate_per_s";
      r << "\n";
      for (const auto& st : stages) {
        if (st.kind != StageKind::creep_hold) continue;
        const double t0 = st.t_begin, t1 = rec.time[st.end - 1];
        std::vector<double> tc;
        for (int j = 0; j <= 40; ++j) {
          const double tau = std::min(60.0, 0.5 * (t1 - t0)) * std::pow((t1 - t0) / std::min(60.0, 0.5 * (t1 - t0)), j / 40.0);
          tc.push_back(t0 + tau);
        }
        std::vector<std::vector<double>> mr;
        for (const auto& m : sum.models) {
          const auto s = simulate(*make_model(m.fit.model), m.fit.values, history, tc, sim);
          mr.push_back(s.strain_rate);
        }
        for (std::size_t j = 0; j < tc.size(); ++j) {
          const double tau = tc[j] - t0;
          const double hw = 0.3 * tau;
          const LocalFit f = local_linear_fit(rec.time, rec.axial_strain, tc[j], hw, st.begin, st.end);
          r << tau / 3600 << " " << (f.count >= 5 ? fmt(f.slope) : "nan");
          for (const auto& v : mr) r << " " << (j < v.size() ? fmt(v[j]) : "nan");
          r << "\n";
        }
        r << "\n";  // gnuplot: a blank line separates the holds
      }
      write_file(tmp, "plots/rates.dat", r.str(), sum.files);
    }
    std::string plot_note;
    if (o.plots) {
      const std::string term = gnuplot_png_terminal();
      if (term.empty()) throw SolverError("gnuplot with a png terminal is required (or --no-plots)");
      write_file(tmp, "plots/strain_vs_time.gp", plot_script(term, sum.models, false), sum.files);
      write_file(tmp, "plots/log_rate_vs_log_time.gp", plot_script(term, sum.models, true), sum.files);
      // Scripts use paths relative to the output directory so they can be re-run from there.
      run_gnuplot("plots/strain_vs_time.gp", tmp.string());
      run_gnuplot("plots/log_rate_vs_log_time.gp", tmp.string());
      sum.files.push_back("strain_vs_time.png");
      sum.files.push_back("log_rate_vs_log_time.png");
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
       << ")\n- fitted signal: axial strain vs "
       << (rec.has_confining() ? "deviator stress sigma1 - sigma3" : "axial stress") << "\n\n"
       << "## Segmentation\n\nwindow " << fmt(sum.segmentation.window / 3600, 4)
       << " h, hold threshold " << fmt(sum.segmentation.rate_threshold * 3600 / 1e6, 4)
       << " MPa/h, min hold " << fmt(sum.segmentation.min_hold / 3600, 4) << " h, stress noise "
       << fmt(sum.segmentation.noise / 1e6, 3) << " MPa. Models are driven by the idealised "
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
       << md_err.str() << "\n## Tertiary creep\n\n";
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
    md << "\n## Figures\n\n";
    if (o.plots)
      md << "![strain vs time](strain_vs_time.png)\n\n![log rate vs log time]"
            "(log_rate_vs_log_time.png)\n\n(" << plot_note << ")\n";
    else
      md << "Plots disabled (--no-plots); data in plots/*.dat.\n";
    md << "\nRun time " << fmt(sum.seconds, 3) << " s.\n";
    write_file(tmp, "report.md", md.str(), sum.files);

    // Swap into place: the old directory survives until the new one is complete.
    if (fs::exists(out)) {
      const fs::path old = out.parent_path() / (out.filename().string() + ".old-" +
                                                std::to_string(::getpid()));
      fs::rename(out, old);
      fs::rename(tmp, out);
      fs::remove_all(old);
    } else {
      fs::rename(tmp, out);
    }
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return sum;
}

}  // namespace creepdem::models
