#include "study/run_cache.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include <fmt/core.h>

#include "creepdem/version.hpp"
#include "io/h5_archive.hpp"
#include "study/cache_key.hpp"
#include "study/results.hpp"
#include "study/run_driver.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Bump when the UCMCT protocol changes in a way the code version would not show.
constexpr int kRunCacheVersion = 1;

std::string run_text(const Study& s, const std::string& specimen_key) {
  detail::KeyText k;
  k.add("run_cache", static_cast<double>(kRunCacheVersion)).add("code", std::string(kGitDescribe));
  k.add("specimen", specimen_key);
  // The study's own specimen key covers the engine, contacts and friction parameters; it
  // differs from specimen_key when the test runs on a specimen made at other settings.
  k.add("study_sample", sample_cache_key(s));
  const auto& sc = s.contacts.stress_corrosion;
  k.add("sc.on", sc.enabled ? 1.0 : 0.0);
  if (sc.enabled)
    k.add("sc.rate", sc.rate).add("sc.exp", sc.exponent).add("sc.ratio", sc.activation_ratio);
  const auto& t = s.test;
  k.add("si", t.initial_stress)
      .add("s3", t.confining_stress)
      .add("rate", t.loading_strain_rate)
      .add("to_failure", t.continue_to_failure ? 1.0 : 0.0)
      .add("r_meas", t.measurement_radius);
  k.add("stages", static_cast<double>(t.stages.size()));
  for (std::size_t i = 0; i < t.stages.size(); ++i) {
    const std::string p = "stage" + std::to_string(i + 1);
    k.add(p + ".s", t.stages[i].stress).add(p + ".d", t.stages[i].lab_duration);
  }
  const auto& ts = t.time_scale;
  k.add("ts.mode", to_string(ts.mode))
      .add("ts.ratio", ts.t_dem_per_t_lab)
      .add("ts.eps1", ts.lab_stage1_creep_strain)
      .add("ts.max", ts.max_stage1_dem_time);
  const auto& f = t.failure;
  k.add("f.peak", f.peak_drop)
      .add("f.post", f.post_peak_drop)
      .add("f.rate", f.creep_rate_factor)
      .add("f.min", f.creep_min_strain)
      .add("f.loss", f.stress_loss)
      .add("f.limit", f.strain_limit)
      .add("f.margin", f.post_failure_strain);
  k.add("servo", t.servo_gain)
      .add("servo_max", t.servo_max_speed_factor)
      .add("chunk", static_cast<double>(t.chunk_steps));
  k.add("f.window", f.creep_rate_window)
      .add("f.loss_delay", f.stress_loss_delay)
      .add("dt_factor", t.timestep_factor)
      .add("damping", t.local_damping)
      .add("hold_acc", t.hold_acceleration);
  k.add("dt_sample", s.output.sample_interval)
      .add("log_rows", static_cast<double>(s.output.log_samples_per_decade))
      .add("snapshots", s.output.snapshots ? 1.0 : 0.0);
  return k.str();
}

// The cached record, or false for a missing or unreadable entry (run it again).
bool try_read(const std::string& file, RunRecord& r) {
  if (!fs::exists(file)) return false;
  try {
    r = record_from_archive(io::read_archive(file));
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

CachedRun lookup_or_run(const Study& s, const std::string& specimen_key, const Sample* specimen,
                        const RunCacheOptions& o) {
  if (o.cache_dir.empty()) throw std::invalid_argument("cached_run: no cache directory");
  const auto t0 = Clock::now();
  CachedRun c;
  c.key = run_cache_key(s, specimen_key);
  c.file = run_cache_file(o.cache_dir, c.key);
  const auto log = [&](const std::string& m) {
    if (o.log) o.log(m);
  };
  if (try_read(c.file, c.record)) {
    c.from_cache = true;
    c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    log(fmt::format("creep run {} from the cache ({})", c.key, c.file));
    return c;
  }
  log(fmt::format("creep run {}: not in the cache, running the DEM", c.key));
  Sample made;
  if (!specimen) {
    made = make_sample(s, {o.cache_dir, o.log});
    specimen = &made;
  }
  UcmctRun run(s, *specimen);
  DriveOptions d;
  d.adapt_threads = o.adapt_threads;
  (void)drive_run(run, d);
  c.record = run.finish();
  fs::create_directories(o.cache_dir);
  write_results(c.file, c.record);
  c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  log(fmt::format("creep run {}: {:.1f} s{}, stored in {}", c.key, c.seconds,
                  c.record.failure.failed ? ", failed: " + c.record.failure.description : "",
                  c.file));
  return c;
}

}  // namespace

std::string run_cache_key(const Study& s, const std::string& specimen_key) {
  return detail::hex64(fnv1a64(run_text(s, specimen_key)));
}

std::string run_cache_key(const Study& s) { return run_cache_key(s, sample_cache_key(s)); }

std::string run_cache_file(const std::string& cache_dir, const std::string& key) {
  return (fs::path(cache_dir) / ("run-" + key + ".h5")).string();
}

CachedRun cached_run(const Study& s, const RunCacheOptions& o) {
  return lookup_or_run(s, sample_cache_key(s), nullptr, o);
}

CachedRun cached_run(const Study& s, const Sample& specimen, const RunCacheOptions& o) {
  return lookup_or_run(s, specimen.report.summary.cache_key, &specimen, o);
}

}  // namespace creepdem::study
