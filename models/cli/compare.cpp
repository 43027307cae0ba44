// compare: fit the continuum creep models to a reference record and write a report.
//   compare --mapping studies/lab/z3leine.toml --out out/z3leine
//   compare --data test.csv --out out/test          (CSV with conventional headers)
// Exit codes: 0 ok, 1 bad input, 2 solver/tool failure, 3 unexpected error.
#include <CLI/CLI.hpp>

#include <cmath>
#include <exception>
#include <iostream>
#include <sstream>

#include "io/gnuplot.hpp"
#include "io/output_dir.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/model_registry.hpp"
#include "models/report/compare.hpp"

int main(int argc, char** argv) {
  namespace m = creepdem::models;
  CLI::App app{"Fit Burgers-family creep models to a reference creep record and report"};
  std::string kind = "lab", data, mapping, loss = "none";
  m::CompareOptions o;
  bool no_plots = false, no_per_hold = false, no_lateral = false;
  app.add_option("--reference-kind", kind, "reference reader: lab (CSV + mapping) or dem (a creepdem results.h5)")
      ->capture_default_str();
  app.add_option("--data", data, "reference data file (lab CSV, or results.h5 with --reference-kind dem); optional if a lab mapping names it");
  app.add_option("--mapping", mapping, "lab mapping TOML (columns, units, segmentation)");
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
  app.add_flag("--no-per-hold", no_per_hold, "skip the per-hold Burgers and damage fits");
  app.add_flag("--no-lateral", no_lateral, "do not fit the lateral strain");
  app.add_option("--max-hold-points", o.max_hold_points, "samples per hold for the per-hold fits")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (data.empty() && mapping.empty())
      throw m::InputError("give --data and/or --mapping");
    o.loss = m::parse_robust_loss(loss);
    o.plots = !no_plots;
    o.per_hold = !no_per_hold;
    o.lateral = !no_lateral;
    const auto reader = m::make_reference_reader(kind, data, mapping);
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
  } catch (const creepdem::io::GnuplotError& e) {
    std::cerr << "compare: figures: " << e.what() << " (install gnuplot with a PNG terminal, or pass --no-plots)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "compare: unexpected error: " << e.what() << "\n";
    return 3;
  }
}
