// creep: run a creep-test study (studies/README.md) end to end.
//
//   creep validate STUDY.toml
//   creep run STUDY.toml --out DIR [--threads N] [--resume] [--cache DIR]
//   creep ucs STUDY.toml [--threads N] [--cache DIR] [--series FILE.csv]
//
// A run works in DIR.partial/ (checkpoint.h5 every --checkpoint-interval of wall time and at
// every stage end) and moves the finished results to DIR only at the end, so DIR's previous
// content survives bad input, a crash or a kill. --resume continues from DIR.partial/.
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "io/h5_archive.hpp"
#include "study/genesis.hpp"
#include "study/record_io.hpp"
#include "study/results.hpp"
#include "study/run_directory.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

namespace fs = std::filesystem;
using namespace creepdem;

namespace {

std::string hms(double s) {
  if (!(s >= 0.0) || s > 1e7) return "?";
  const long t = static_cast<long>(s);
  return fmt::format("{}h{:02}m{:02}s", t / 3600, (t / 60) % 60, t % 60);
}

void print_progress(const study::Progress& p, double elapsed, std::int64_t cycles, double eta) {
  const double rate = elapsed > 0.0 ? static_cast<double>(cycles) / elapsed : 0.0;
  fmt::print(stderr,
             "[stage {} {}] t_DEM {:.4e} s  sigma1 {:7.3f} MPa  eps1 {:.4e}  cracks T {} S {}  "
             "{:.0f} steps/s  {:.0f} %  ETA {}\n",
             p.stage, p.phase, p.t_dem, p.sigma1 / 1e6, p.eps1, p.tension_cracks, p.shear_cracks,
             rate, 100.0 * p.fraction, hms(eta));
}

int cmd_validate(const std::string& path) {
  const study::Study s = study::load_study(path);
  fmt::print("{}: valid study '{}' (seed {}, {} balls, {} stages, friction {}, time scale {})\n", path,
             s.name, s.seed, study::genesis_particle_count(s.sample), s.test.stages.size(),
             s.contacts.friction.law, study::to_string(s.test.time_scale.mode));
  return 0;
}

int cmd_run(const std::string& path, const std::string& out, bool resume, const std::string& cache,
            double checkpoint_interval) {
  const study::Study s = study::load_study(path);  // before touching anything on disk
  study::RunDirectoryOptions o;
  o.resume = resume;
  o.cache_dir = cache;
  o.checkpoint_interval = checkpoint_interval;
  o.log = [](const std::string& m) { fmt::print(stderr, "{}\n", m); };
  o.progress = print_progress;
  const auto r = study::run_to_directory(s, out, o);
  const study::RunRecord& rec = r.record;
  fmt::print(stderr, "creep: done in {} ({} steps); E = {:.2f} GPa, peak {:.2f} MPa, failure: {}\n",
             hms(r.wall_seconds), rec.steps, rec.youngs_modulus / 1e9, rec.peak_stress / 1e6,
             rec.failure.failed ? rec.failure.description : "none");
  fmt::print("{}\n", r.out_dir);
  return 0;
}

int cmd_ucs(const std::string& path, const std::string& cache, const std::string& series) {
  const study::Study s = study::load_study(path);
  // Checked before the run, so a bad path costs no simulation.
  if (!series.empty() && !fs::is_directory(fs::absolute(series).parent_path()))
    throw std::runtime_error("--series '" + series + "': directory does not exist");
  auto log = [](const std::string& m) { fmt::print(stderr, "{}\n", m); };
  const auto r = study::run_ucs_test(s, {}, {cache.empty() ? ".creepdem-cache" : cache, log});
  fmt::print("{{\"E_GPa\": {:.4f}, \"E_platen_GPa\": {:.4f}, \"peak_MPa\": {:.4f}, \"strain_at_peak\": {:.6e}, \"tension_cracks\": {}, "
             "\"shear_cracks\": {}, \"steps\": {}, \"seconds\": {:.2f}, \"flat_joints\": {}, \"linear\": {}}}\n",
             r.youngs_modulus / 1e9, r.youngs_modulus_platen / 1e9, r.peak_stress / 1e6, r.strain_at_peak, r.tension_cracks, r.shear_cracks,
             r.steps, r.wall_seconds, r.genesis.flat_joints, r.genesis.linear_contacts);
  if (!series.empty()) study::write_text_file(series, study::series_csv(r.series));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"creep: bonded-particle DEM creep tests (UCMCT) from a TOML study"};
  app.require_subcommand(1);
  std::string study_path, out, cache, series;
  bool resume = false;
  int threads = 0;
  double checkpoint_interval = 0.0;
  auto* validate = app.add_subcommand("validate", "check a study file and exit");
  validate->add_option("study", study_path, "study TOML")->required();
  auto* run = app.add_subcommand("run", "run a study");
  run->add_option("study", study_path, "study TOML")->required();
  run->add_option("--out", out, "result directory (replaced at the end)")->required();
  run->add_option("--threads", threads, "OpenMP threads (0 = the study's engine.threads, else OMP_NUM_THREADS or all cores)");
  run->add_flag("--resume", resume, "continue from <out>.partial/checkpoint.h5");
  run->add_option("--cache", cache, "genesis cache (default <out>/../.creepdem-cache)");
  run->add_option("--checkpoint-interval", checkpoint_interval, "wall seconds between checkpoints (default: study)");
  auto* ucs = app.add_subcommand("ucs", "plain UCS test on the study's specimen (JSON on stdout)");
  ucs->add_option("study", study_path, "study TOML")->required();
  ucs->add_option("--threads", threads, "OpenMP threads (0 = the study's engine.threads, else OMP_NUM_THREADS or all cores)");
  ucs->add_option("--cache", cache, "genesis cache (default ./.creepdem-cache)");
  ucs->add_option("--series", series, "also write the sampled curve (sigma1, circle and platen strains, cracks) as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    if (threads > 0) omp_set_num_threads(threads);
    if (*validate) return cmd_validate(study_path);
    if (threads <= 0) {
      // Neither flag nor study: OpenMP's default (OMP_NUM_THREADS, else all cores; two threads
      // run the renumbered sample1 specimen 1.26-1.51x faster than one on the 2-core machine,
      // docs/performance.md).
      const study::Study s = study::load_study(study_path);
      if (s.engine.threads > 0) omp_set_num_threads(s.engine.threads);
    }
    if (*run) return cmd_run(study_path, out, resume, cache, checkpoint_interval);
    if (*ucs) return cmd_ucs(study_path, cache, series);
  } catch (const creepdem::study::StudyError& e) {
    fmt::print(stderr, "creep: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "creep: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
