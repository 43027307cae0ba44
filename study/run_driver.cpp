#include "study/run_driver.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "io/h5_archive.hpp"
#include "study/record_io.hpp"

namespace creepdem::study {

void write_run_checkpoint(const std::string& file, const UcmctRun& run) {
  const dem::Archive sim = run.sim_archive();
  const dem::Archive runner = run.runner_archive();
  const dem::Archive record = pack_record(run.record());
  io::write_archives(file, {{"/sim", &sim}, {"/runner", &runner}, {"/record", &record}});
}

std::unique_ptr<UcmctRun> read_run_checkpoint(const Study& study, const std::string& file) {
  // Every checkpoint this version writes carries checksums; one without is not trusted.
  constexpr auto verify = io::Checksum::required;
  const dem::Archive sim = io::read_archive(file, "/sim", verify);
  const dem::Archive runner = io::read_archive(file, "/runner", verify);
  const dem::Archive record = io::read_archive(file, "/record", verify);
  try {
    return std::make_unique<UcmctRun>(study, sim, runner, unpack_record(record));
  } catch (const dem::InputError& e) {
    throw dem::InputError(file + ": " + e.what());
  } catch (const std::out_of_range& e) {
    throw dem::InputError(file + ": inconsistent checkpoint (" + std::string(e.what()) + ")");
  }
}

DriveReport drive_run(UcmctRun& run, const DriveOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto since = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const std::int64_t start_steps = run.simulation().step_count();
  const int max_threads = omp_get_max_threads();
  ThreadGovernor governor(o.adapt_threads ? max_threads : 1, o.thread_reprobe_interval,
                          o.thread_probe_seconds);
  RecentRate recent(o.rate_window);
  recent.add(0.0, 0.0);
  auto last_ckpt = t0, last_print = t0;
  const double interval = o.checkpoint_interval > 0.0 ? o.checkpoint_interval : 1e300;
  DriveReport rep;
  rep.threads = max_threads;
  while (!run.done()) {
    const int nt = o.adapt_threads ? governor.threads() : max_threads;
    if (nt != omp_get_max_threads()) omp_set_num_threads(nt);
    const auto s0 = Clock::now();
    const std::int64_t c0 = run.simulation().step_count();
    const double budget = std::min(o.print_every, interval - since(last_ckpt, s0));
    const auto r =
        run.advance(std::max(0.1, o.adapt_threads ? governor.stretch_seconds(budget) : budget));
    const auto now = Clock::now();
    const std::int64_t cycles = run.simulation().step_count();
    const double el = since(t0, now);
    governor.record(nt, since(s0, now), cycles - c0, el);
    recent.add(el, static_cast<double>(cycles - start_steps));
    rep.elapsed_s = el;
    rep.cycles = cycles - start_steps;
    rep.recent_rate = recent.rate();
    rep.threads = nt;
    if (o.progress && (since(last_print, now) >= o.print_every || r != AdvanceResult::budget)) {
      const Progress p = run.progress();
      rep.eta_s = p.phase == "done"
                      ? 0.0
                      : (p.steps_left > 0.0 ? recent.remaining_seconds(p.steps_left) : -1.0);
      rep.eta_upper_bound = p.steps_left_upper_bound;
      o.progress(p, rep);
      last_print = now;
    }
    if (!o.checkpoint_file.empty() &&
        (r == AdvanceResult::stage_end || since(last_ckpt, now) >= interval)) {
      write_run_checkpoint(o.checkpoint_file, run);
      last_ckpt = Clock::now();
    }
    if (o.stop_requested && !run.done() && o.stop_requested()) {
      if (!o.checkpoint_file.empty()) write_run_checkpoint(o.checkpoint_file, run);
      throw RunInterrupted(o.checkpoint_file);
    }
  }
  if (omp_get_max_threads() != max_threads) omp_set_num_threads(max_threads);
  if (!o.checkpoint_file.empty()) write_run_checkpoint(o.checkpoint_file, run);
  rep.eta_s = 0.0;
  return rep;
}

}  // namespace creepdem::study
