// sweep: one study parameter over a list of values on the DEM. By default the LM-to-FJ ratio
// sensitivity of the seed's Fig. 8: `sweep STUDY.toml` runs the creep test at
// target_lm_to_fj_ratio = 0, 0.05, 0.10, 0.175, 0.25 and plots the creep strain of the first
// hold against t / stage duration, one curve per ratio. `--parameter KEY --values a,b,c` sweeps
// any parameter of the table in calibrate/dem/parameters.hpp (effective_modulus_GPa,
// cohesion_MPa, tensile_strength_MPa, control_gap_mm; temperature_K of the RPT law, creep test
// only); `--test ucs` uses the UCS test instead of the creep test. Evaluations run on --workers
// local threads, or on the ranks of `mpirun -n K sweep ...` (same CSVs as one process), and are
// cached like calibration evaluations.
//
// Output (written in DIR.partial/, renamed to DIR at the end; bad input touches nothing):
//   summary.csv, curves.csv, provenance.json, study.toml, figures/creep_curves.png
//   (calibrate/dem/lm_ratio_sweep.hpp describes each).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "calibrate/cache.hpp"
#include "calibrate/csv.hpp"
#include "calibrate/dem/dem_model.hpp"
#include "calibrate/dem/executor_choice.hpp"
#include "calibrate/dem/lm_ratio_sweep.hpp"
#include "calibrate/dem/parameters.hpp"
#include "calibrate/errors.hpp"
#include "io/gnuplot.hpp"
#include "io/output_dir.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

namespace fs = std::filesystem;
using namespace creepdem;
namespace cd = creepdem::calibrate::dem;

namespace {

void print_errors(bool root, const std::vector<std::string>& errors) {
  if (!root) return;
  std::fprintf(stderr, "sweep: invalid input (nothing was run or written):\n");
  for (const auto& e : errors) std::fprintf(stderr, "  %s\n", e.c_str());
}

void print_table(const cd::SweepPlan& plan, const calibrate::SweepResult& r) {
  const cd::SweepParameter* p = cd::find_sweep_parameter(plan.parameter);
  const cd::ReportUnit gap = cd::report_unit("control_gap");
  const std::string gap_label = std::string("g_c [") + gap.label + "]";
  std::fprintf(stderr, "sweep: %-22s %6s %5s %12s %11s  creep strain per hold\n", p->key.c_str(),
               "seed", "LM", "ratio", gap_label.c_str());
  for (const auto& row : r.rows) {
    const auto& m = row.evaluation.responses;
    auto get = [&](const std::string& k) {
      const auto it = m.find(k);
      return it == m.end() ? NAN : it->second;
    };
    std::string holds;
    for (const auto& [k, v] : m)
      if (k.rfind("creep_strain_stage", 0) == 0)
        holds += " " + k.substr(13) + "=" + calibrate::format_number(v);
    std::fprintf(
        stderr, "sweep: %-22.6g %6llu %5.0f %12.5g %11.4g %s%s%s\n", row.value / p->to_si,
        static_cast<unsigned long long>(row.specimen_seed), get("linear_contacts"),
        get(plan.test == cd::SweepTest::creep ? "lm_to_fj_ratio_reached" : "lm_to_fj_ratio"),
        get("control_gap") * gap.factor, holds.c_str(),
        row.evaluation.feasible ? "" : " INFEASIBLE: ", row.evaluation.note.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
#ifdef CREEPDEM_HAVE_MPI
  calibrate::MpiSession mpi(argc, argv);
  const bool root = mpi.rank() == 0;
#else
  const bool root = true;
#endif
  CLI::App app{
      "sweep: one study parameter over a list of values (default: the LM-to-FJ ratio, seed Fig. "
      "8)"};
  std::string study_path, out, cache, parameter = cd::kRatioKey, test = "creep",
                                      gnuplot = "gnuplot";
  std::optional<std::string> values_text, seeds_text;
  int stage = 1, threads = 0;
  std::size_t workers = 1;
  bool through = false, no_cache = false, validate_only = false, no_figure = false, force = false;
  app.add_option("study", study_path, "study TOML")->required();
  app.add_option("--parameter", parameter,
                 "swept key (default target_lm_to_fj_ratio), one of " + cd::parameter_keys());
  app.add_option(
      "--values", values_text,
      "comma-separated values in the key's unit (default for the ratio: 0,0.05,0.10,0.175,0.25)");
  app.add_option("--seeds", seeds_text,
                 "comma-separated specimen seeds (default: the study's seed)");
  app.add_option("--test", test, "creep (UCMCT, default) | ucs")
      ->check(CLI::IsMember({"creep", "ucs"}));
  app.add_option("--stage", stage, "study stage (from 1) whose creep hold is plotted (default 1)");
  app.add_flag("--through-stage", through,
               "run the schedule only up to --stage (faster; later holds are not run)");
  app.add_option("--workers", workers, "parallel DEM evaluations on this machine (default 1)");
  app.add_option("--threads", threads,
                 "OpenMP threads per evaluation (default: cores / concurrency)");
  app.add_option("--out", out, "output folder (default out/<study name>-sweep-<key>)");
  app.add_option("--cache", cache,
                 "evaluation and specimen cache folder (default .creepdem-cache)");
  app.add_flag("--no-cache", no_cache,
               "do not read or write evaluation results (specimens are still cached)");
  app.add_option("--gnuplot", gnuplot, "gnuplot executable");
  app.add_flag("--no-figure", no_figure, "skip the gnuplot figure");
  app.add_flag("--force", force, "replace --out even if it is not a creepdem result");
  app.add_flag("--validate", validate_only, "check the input, run nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root ? app.exit(e) : 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = study::utc_now();
  try {
    const study::Study st = study::load_study(study_path);  // before touching anything on disk
    std::vector<std::string> errors;
    cd::SweepPlan plan;
    plan.parameter = parameter;
    plan.test = test == "ucs" ? cd::SweepTest::ucs : cd::SweepTest::creep;
    plan.curve_stage = stage;
    plan.through_stage = through;
    if (values_text)
      plan.values = cd::parse_value_list("--values", *values_text, errors);
    else if (parameter == cd::kRatioKey)
      plan.values = cd::default_ratios();
    else
      errors.push_back("--values: required for --parameter " + parameter);
    if (seeds_text) {
      plan.seeds = cd::parse_seed_list("--seeds", *seeds_text, errors);
      if (plan.seeds.empty()) errors.push_back("--seeds: empty seed list");
    }
    if (workers == 0) errors.push_back("--workers = 0: must be >= 1");
    if (threads < 0) errors.push_back("--threads = " + std::to_string(threads) + ": must be >= 0");
    for (const auto& e : plan.validate(st)) errors.push_back(e);
    if (!errors.empty()) {
      print_errors(root, errors);
      return 2;
    }
    if (cache.empty()) cache = ".creepdem-cache";
    if (out.empty()) out = "out/" + st.name + "-sweep-" + plan.parameter;

    std::size_t concurrency = workers;
#ifdef CREEPDEM_HAVE_MPI
    if (mpi.size() > 1) concurrency = static_cast<std::size_t>(mpi.size());
#endif
    const int cores = std::max(1, omp_get_num_procs());
    const int per_eval = threads > 0 ? threads : std::max(1, cores / static_cast<int>(concurrency));
    const std::string specimens = (fs::path(cache) / "specimens").string();
    std::unique_ptr<calibrate::Model> model;
    if (plan.test == cd::SweepTest::creep) {
      cd::CreepModelOptions mo;
      mo.curve_stage = plan.curve_stage;
      mo.through_stage = plan.through_stage;
      mo.cache_dir = specimens;
      mo.omp_threads = per_eval;
      mo.log = [](const std::string& m) { std::fprintf(stderr, "sweep: %s\n", m.c_str()); };
      model = std::make_unique<cd::DemCreepModel>(st, mo);
    } else {
      model = std::make_unique<cd::DemUcsModel>(st, specimens, per_eval);
    }
    const calibrate::SweepSpec spec = plan.spec(st);
    if (const auto e = spec.validate(*model); !e.empty()) {  // the engine's own checks
      print_errors(root, e);
      return 2;
    }
    if (validate_only) {
      if (root)
        std::fprintf(stderr, "sweep: %s: %zu value(s) x %zu seed(s) of %s, valid\n",
                     study_path.c_str(), spec.values.size(), spec.specimen_seeds.size(),
                     plan.parameter.c_str());
      return 0;
    }
#ifdef CREEPDEM_HAVE_MPI
    cd::ExecutorChoice exec(*model, workers, mpi);
#else
    cd::ExecutorChoice exec(*model, workers);
#endif
    if (!exec.is_root()) {
      exec.serve();
      return 0;
    }
    const fs::path final_dir = io::normalize_output_path(out);
    const fs::path work = final_dir.string() + ".partial";
    io::check_replaceable(final_dir, force);
    io::check_replaceable(work, force, "--out's work directory");
    const io::OutputLock lock(final_dir);
    fs::remove_all(work);
    fs::create_directories(work);
    io::write_result_marker(work, "sweep (work directory)");
    std::unique_ptr<calibrate::EvaluationCache> ecache;
    if (!no_cache) {
      fs::create_directories(cache);
      ecache = std::make_unique<calibrate::EvaluationCache>(
          (fs::path(cache) / "evaluations.jsonl").string());
    }
    std::fprintf(stderr,
                 "sweep: %s, %s over %zu value(s) x %zu seed(s), %s test, %zu worker(s)/rank(s) x "
                 "%d thread(s)\n",
                 st.name.c_str(), plan.parameter.c_str(), spec.values.size(),
                 spec.specimen_seeds.size(), test.c_str(), exec.concurrency(), per_eval);
    const calibrate::SweepResult r =
        calibrate::run_sweep(spec, *model, exec.executor(), ecache.get());
    exec.finish();

    calibrate::write_sweep_csv((work / "summary.csv").string(), cd::without_curves(r));
    if (plan.test == cd::SweepTest::creep)
      cd::write_curves_csv((work / "curves.csv").string(), plan, r);
    calibrate::write_text_atomically((work / "study.toml").string(), st.text);
    bool figure_ok = true;
    if (plan.test == cd::SweepTest::creep && !no_figure) {
      try {
        cd::write_curve_figure((work / "figures").string(), plan, r, gnuplot);
      } catch (const io::GnuplotError& e) {
        figure_ok = false;  // the CSVs stand without the figure
        std::fprintf(stderr, "sweep: warning: no figure: %s\n%s\n", e.what(),
                     e.gnuplot_message().c_str());
      }
    }
    cd::SweepRunInfo info;
    info.started_utc = started;
    info.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    info.workers = workers;
    info.ranks = exec.ranks();
    info.omp_threads = per_eval;
    cd::write_provenance((work / "provenance.json").string(), st, plan, r, info);
    // Swap the finished results in; the previous DIR is removed only after the rename.
    io::publish_result_dir(work, final_dir, "sweep");
    print_table(plan, r);
    std::size_t infeasible = 0;
    for (const auto& row : r.rows) infeasible += row.evaluation.feasible ? 0 : 1;
    std::fprintf(stderr, "sweep: wrote %s (%zu model run(s), %.1f s)%s\n", final_dir.c_str(),
                 r.model_runs, info.wall_seconds, figure_ok ? "" : " without the figure");
    std::printf("%s\n", final_dir.c_str());
    return infeasible ? 3 : 0;
  } catch (const study::StudyError& e) {
    if (root) std::fprintf(stderr, "sweep: %s\n", e.what());
    return 2;
  } catch (const calibrate::InputError& e) {
    if (root) std::fprintf(stderr, "sweep: %s\n", e.what());
    return 2;
  } catch (const io::OutputError& e) {
    if (root) std::fprintf(stderr, "sweep: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    if (root) std::fprintf(stderr, "sweep: error: %s\n", e.what());
    return 1;
  }
}
