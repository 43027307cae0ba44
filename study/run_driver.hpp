#pragma once
// Drives a UCMCT run to its end with periodic checkpoints, so that a kill loses at most one
// checkpoint interval: the one loop behind `creep run` and the creep test after `calibrate`.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "study/drive_control.hpp"
#include "study/genesis.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study {

// Engine, runner and record of a run in one HDF5 file (groups /sim, /runner, /record),
// written atomically by io::write_archives.
void write_run_checkpoint(const std::string& file, const UcmctRun& run);
// The run restored from such a file; throws (io or InputError) if it does not belong to the
// study (engine and contact settings are checked by the engine's restore).
[[nodiscard]] std::unique_ptr<UcmctRun> read_run_checkpoint(const Study& study, const std::string& file);

// What the driver reports with each progress line.
struct DriveReport {
  double elapsed_s = 0;        // wall time since driving started
  std::int64_t cycles = 0;     // cycles run since then
  double recent_rate = 0;      // cycles/s over the last RecentRate window (0 unknown)
  double eta_s = -1;           // steps_left / recent_rate; 0 finished, < 0 unknown
  bool eta_upper_bound = false;  // Progress::steps_left_upper_bound
  int threads = 1;             // OpenMP threads of the last stretch
};

struct DriveOptions {
  std::string checkpoint_file;       // empty: no checkpoints
  double checkpoint_interval = 120;  // wall seconds (and at every stage end)
  double print_every = 5;            // wall seconds between progress callbacks
  std::size_t rate_window = 12;      // reports in the ETA's rate window
  // Thread fallback under load (ThreadGovernor): between omp_get_max_threads() at the start
  // and 1; off runs every cycle with the count found at the start.
  bool adapt_threads = true;
  double thread_reprobe_interval = 60;  // wall seconds between re-measurements of the others
  double thread_probe_seconds = 2;      // wall length of one probe
  std::function<void(const Progress&, const DriveReport&)> progress;
};

// Advances `run` until done; writes a final checkpoint too. The ETA is the schedule's cycles
// left (Progress::steps_left) over the cycles/s of the last `rate_window` stretches. With
// adapt_threads the OpenMP thread count of the calling thread may change between stretches
// (restored at the end); results are bit-identical for any count. Returns the report of the
// last stretch.
DriveReport drive_run(UcmctRun& run, const DriveOptions& options);

}  // namespace creepdem::study
