// compare: fit the continuum creep models to a reference record and write a report.
//   compare --mapping studies/lab/z3leine.toml --out out/z3leine
//   compare --data test.csv --out out/test          (CSV with conventional headers)
//   compare --study studies/sample2.toml --out out/s2  (the study's DEM creep test, run once
//            and cached on disk: study/run_cache.hpp; then every model fitted to it)
// Exit codes: 0 ok, 1 bad input, 2 solver/tool failure, 3 unexpected error.
#include <CLI/CLI.hpp>

#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "io/gnuplot.hpp"
#include "io/output_dir.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/model_registry.hpp"
#include "models/report/compare.hpp"
#ifdef CREEPDEM_HAVE_STUDY
#include "study/run_cache.hpp"
#include "study/study_file.hpp"
#endif

int main(int argc, char** argv) {
  namespace m = creepdem::models;
  CLI::App app{"Fit Burgers-family creep models to a reference creep record and report"};
  std::string kind = "lab", data, mapping, loss = "none";
  m::CompareOptions o;
  bool no_plots = false, no_per_hold = false, no_lateral = false, quiet = false;
  std::string study_file, cache_dir;
  app.add_option("--reference-kind", kind,
                 "reference reader: lab (CSV + mapping) or dem (a creepdem results.h5)")
      ->capture_default_str();
  app.add_option("--data", data,
                 "reference data file (lab CSV, or results.h5 with --reference-kind dem); optional "
                 "if a lab mapping names it");
  app.add_option("--mapping", mapping, "lab mapping TOML (columns, units, segmentation)");
  app.add_option("--study", study_file,
                 "reference = this study's DEM creep test (UCMCT), run once and cached on disk");
  app.add_option("--cache", cache_dir,
                 "with --study: cache of DEM runs and specimens (default: --out's "
                 "parent/.creepdem-cache, as creep run)");
  app.add_flag("--quiet", quiet, "with --study: no cache and genesis lines on stderr");
  app.add_option("--out", o.out_dir, "output directory (replaced atomically)")->required();
  app.add_option("--models", o.models, "models to fit")->capture_default_str();
  app.add_option("--loss", loss, "robust loss: none, huber, cauchy")->capture_default_str();
  app.add_option("--max-fit-points", o.max_fit_points, "samples used by the fits")
      ->capture_default_str();
  app.add_option("--max-iterations", o.max_iterations, "Ceres iterations per fit")
      ->capture_default_str();
  app.add_option("--rtol", o.relative_tolerance, "CVODE relative tolerance")->capture_default_str();
  app.add_flag("--no-plots", no_plots, "skip gnuplot figures");
  app.add_flag("--force", o.force, "replace --out even if it is not a creepdem result");
  app.add_flag("--no-per-hold", no_per_hold,
               "skip the per-hold fits (every model on each hold alone)");
  app.add_flag("--no-lateral", no_lateral, "do not fit the lateral strain");
  app.add_option("--max-hold-points", o.max_hold_points, "samples per hold for the per-hold fits")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    o.loss = m::parse_robust_loss(loss);
    o.plots = !no_plots;
    o.per_hold = !no_per_hold;
    o.lateral = !no_lateral;
    std::unique_ptr<m::ReferenceReader> reader;
    if (!study_file.empty()) {
      if (!data.empty() || !mapping.empty() || kind != "lab")
        throw m::InputError(
            "--study is the reference: give it without --data, --mapping and --reference-kind");
#ifdef CREEPDEM_HAVE_STUDY
      // Options and the output are refused before the DEM run (it can take hours).
      if (const auto e = o.validate(); !e.empty()) {
        std::string msg = "invalid compare options:";
        for (const auto& x : e) msg += "\n  " + x;
        throw m::InputError(msg);
      }
      const auto out_dir = creepdem::io::normalize_output_path(o.out_dir);
      if (!std::filesystem::is_directory(out_dir.parent_path()))
        throw m::InputError("output parent directory " + out_dir.parent_path().string() +
                            " does not exist");
      creepdem::io::check_replaceable(out_dir, o.force);
      const auto study = creepdem::study::load_study(study_file);
      creepdem::study::RunCacheOptions ro;
      ro.cache_dir =
          cache_dir.empty() ? (out_dir.parent_path() / ".creepdem-cache").string() : cache_dir;
      if (!quiet)
        ro.log = [](const std::string& line) { std::cerr << "compare: " << line << "\n"; };
      // A failure of the DEM itself (genesis not in equilibrium, a diverged run) is a solver
      // failure of this command (exit 2); bad study values were refused above (exit 1).
      const auto run = [&] {
        try {
          return creepdem::study::cached_run(study, ro);
        } catch (const creepdem::dem::InputError&) {
          throw;
        } catch (const creepdem::io::OutputError&) {
          throw;
        } catch (const std::runtime_error& e) {
          throw m::SolverError("the DEM creep test of " + study_file + " failed: " + e.what());
        }
      }();
      std::cout << "compare: DEM creep test of " << study_file << ": "
                << (run.from_cache ? "reused from the cache" : "run") << " (" << run.file << ", "
                << run.seconds << " s)\n";
      reader = m::make_reference_reader("dem", run.file, "");
#else
      throw m::InputError("--study: this build has no study/ (CREEPDEM_PARTS)");
#endif
    } else {
      if (data.empty() && mapping.empty())
        throw m::InputError("give --data and/or --mapping, or --study");
      reader = m::make_reference_reader(kind, data, mapping);
    }
    const auto s = m::run_compare(*reader, o);
    std::cout << "compare: reference " << s.reference.source << " (" << s.reference.record.size()
              << " rows), " << s.models.size() << " models fitted, report " << o.out_dir
              << "/report.md (" << s.seconds << " s)\n";
    // Non-finite numbers (a model failing before the first sample, constant data) as "n/a".
    const auto num = [](double v) {
      if (!std::isfinite(v)) return std::string("n/a");
      std::ostringstream o;
      o << v;
      return o.str();
    };
    for (const auto& mc : s.models)
      std::cout << "  " << mc.fit.model << ": RMSE " << num(mc.overall.rmse * 100) << " %, R^2 "
                << num(mc.overall.r2) << ", per-hold log10 rate error " << num(mc.rate_error)
                << (mc.failed ? ", fails" : "") << "\n";
    for (const auto& mc : s.lateral_models)
      std::cout << "  " << mc.fit.model << ": RMSE " << num(mc.overall.rmse * 100) << " %, R^2 "
                << num(mc.overall.r2) << "\n";
    if (!s.ranking.empty()) {
      std::cout << "  best: " << s.models[s.ranking.front()].fit.model
                << " (model_ranking.csv); fails in holds:\n";
      for (const std::size_t i : s.ranking) {
        std::string failing;
        for (const auto& e : s.models[i].hold_rates)
          if (e.fails)
            failing += (failing.empty() ? "" : " ") + std::to_string(e.stage) + "(" + e.why + ")";
        std::cout << "    " << s.models[i].fit.model << ": " << (failing.empty() ? "none" : failing)
                  << "\n";
      }
    }
    if (!s.holds.empty())
      std::cout << "  per-hold fits: " << s.holds.size() << " (hold_fits.csv), Norton exponent "
                << s.hold_norton_exponent << "\n";
    return 0;
  } catch (const m::InputError& e) {
    std::cerr << "compare: error: " << e.what() << "\n";
    return 1;
  } catch (const m::SolverError& e) {
    std::cerr << "compare: solver error: " << e.what() << "\n";
    return 2;
  } catch (const creepdem::io::OutputError& e) {
    std::cerr << "compare: " << e.what() << "\n";
    return 1;
#ifdef CREEPDEM_HAVE_STUDY
  } catch (
      const creepdem::dem::InputError& e) {  // study file errors (StudyError: file:line:col: key)
    std::cerr << "compare: error: " << e.what() << "\n";
    return 1;
#endif
  } catch (const creepdem::io::GnuplotError& e) {
    std::cerr << "compare: figures: " << e.what()
              << " (install gnuplot with a PNG terminal, or pass --no-plots)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "compare: unexpected error: " << e.what() << "\n";
    return 3;
  }
}
