// discover: find where the calibrated base model and a creep record disagree, name the missing
// effect, re-fit with it and report the gap before and after (docs/discovery.md).
//   discover --data LAB.csv --mapping MAP.toml [--base burgers] --out DIR
// Exit codes: 0 ok, 1 bad input, 2 solver/tool failure, 3 unexpected error.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "discovery/discover.hpp"
#include "discovery/report.hpp"
#include "models/errors.hpp"
#include "models/report/reference.hpp"

int main(int argc, char** argv) {
  namespace m = creepdem::models;
  namespace d = creepdem::discovery;
  CLI::App app{"Discrepancy discovery: localise, name and add the missing effect"};
  std::string kind = "lab", data, mapping, out;
  d::DiscoveryOptions o;
  bool no_plots = false;
  app.add_option("--reference-kind", kind, "record reader (models' make_reference_reader)")
      ->capture_default_str();
  app.add_option("--data", data, "record file (lab CSV); optional if the mapping names it");
  app.add_option("--mapping", mapping, "lab mapping TOML (columns, units, segmentation)");
  app.add_option("--base", o.base, "base model: burgers or norton_burgers")->capture_default_str();
  app.add_option("--out", out, "output directory (replaced atomically)")->required();
  app.add_option("--effects", o.effects, "candidate effects (default: the whole library)");
  app.add_option("--max-fit-points", o.max_fit_points, "samples used by the fits")
      ->capture_default_str();
  app.add_option("--bic-threshold", o.bic_threshold, "accept only if Delta BIC exceeds this")
      ->capture_default_str();
  app.add_option("--bootstrap", o.bootstrap_resamples, "block-bootstrap resamples")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "bootstrap seed")->capture_default_str();
  app.add_option("--max-iterations", o.max_iterations, "Ceres iterations per fit")
      ->capture_default_str();
  app.add_option("--rtol", o.relative_tolerance, "CVODE relative tolerance")->capture_default_str();
  app.add_option("--temperature-bin-s", o.temperature_bin,
                 "bin of the temperature history's breakpoints [s]")->capture_default_str();
  app.add_flag("--no-plots", no_plots, "skip the gnuplot figure");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (data.empty() && mapping.empty()) throw m::InputError("give --data and/or --mapping");
    const auto reader = m::make_reference_reader(kind, data, mapping);
    const m::ReferenceRecord ref = reader->read();
    const d::DiscoveryResult r = d::discover(ref.record, ref.segmentation, o);
    d::ReportInfo info{ref.source, ref.mapping, ref.description, ""};
    for (int i = 0; i < argc; ++i) info.command += (i ? " " : "") + std::string(argv[i]);
    const auto files = d::write_report(r, info, out, !no_plots);
    std::cout << "discover: " << ref.source << " (" << ref.record.size() << " rows), base "
              << r.base << ": named effect "
              << (r.named ? d::info(*r.named).key : "none") << "; RMSE "
              << r.rmse_before * 100 << " % -> " << r.rmse_after * 100 << " %; report " << out
              << "/report.md (" << r.seconds << " s)\n";
    for (const auto& c : r.candidates)
      std::cout << "  " << d::info(c.effect).key << ": Delta BIC "
                << (c.not_applicable.empty() ? std::to_string(c.delta_bic) : "-") << ", "
                << c.verdict() << "\n";
    return 0;
  } catch (const m::InputError& e) {
    std::cerr << "discover: error: " << e.what() << "\n";
    return 1;
  } catch (const m::SolverError& e) {
    std::cerr << "discover: solver error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "discover: unexpected error: " << e.what() << "\n";
    return 3;
  }
}
