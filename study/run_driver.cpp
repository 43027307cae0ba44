#include "study/run_driver.hpp"

#include <algorithm>
#include <chrono>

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
  return std::make_unique<UcmctRun>(study, io::read_archive(file, "/sim"), io::read_archive(file, "/runner"),
                                    unpack_record(io::read_archive(file, "/record")));
}

double remaining_wall_time(double elapsed_s, double fraction_at_start, double fraction_now) {
  if (fraction_now >= 1.0) return 0.0;
  const double done = fraction_now - fraction_at_start;
  return done > 0.0 ? elapsed_s * (1.0 - fraction_now) / done : -1.0;
}

void drive_run(UcmctRun& run, const DriveOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Progress start = run.progress();
  auto last_ckpt = t0, last_print = t0;
  const double interval = o.checkpoint_interval > 0.0 ? o.checkpoint_interval : 1e300;
  while (!run.done()) {
    const double since = std::chrono::duration<double>(Clock::now() - last_ckpt).count();
    const auto r = run.advance(std::max(0.1, std::min(o.print_every, interval - since)));
    const auto now = Clock::now();
    if (o.progress && (std::chrono::duration<double>(now - last_print).count() >= o.print_every ||
                       r != AdvanceResult::budget)) {
      const Progress p = run.progress();
      const double el = std::chrono::duration<double>(now - t0).count();
      o.progress(p, el, p.steps - start.steps, remaining_wall_time(el, start.fraction, p.fraction));
      last_print = now;
    }
    if (!o.checkpoint_file.empty() &&
        (r == AdvanceResult::stage_end || std::chrono::duration<double>(now - last_ckpt).count() >= interval)) {
      write_run_checkpoint(o.checkpoint_file, run);
      last_ckpt = Clock::now();
    }
    if (o.stop_requested && !run.done() && o.stop_requested()) {
      if (!o.checkpoint_file.empty()) write_run_checkpoint(o.checkpoint_file, run);
      throw RunInterrupted(o.checkpoint_file);
    }
  }
  if (!o.checkpoint_file.empty()) write_run_checkpoint(o.checkpoint_file, run);
}

}  // namespace creepdem::study
