#pragma once
// Drives a UCMCT run to its end with periodic checkpoints, so that a kill loses at most one
// checkpoint interval: the one loop behind `creep run` and the creep test after `calibrate`.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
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
[[nodiscard]] std::unique_ptr<UcmctRun> read_run_checkpoint(const Study& study,
                                                            const std::string& file);

// What the driver reports with each progress line.
struct DriveReport {
  double elapsed_s = 0;          // wall time since driving started
  std::int64_t cycles = 0;       // cycles run since then
  double recent_rate = 0;        // cycles/s over the last RecentRate window (0 unknown)
  double eta_s = -1;             // steps_left / recent_rate; 0 finished, < 0 unknown
  bool eta_upper_bound = false;  // Progress::steps_left_upper_bound
  int threads = 1;               // OpenMP threads of the last stretch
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
  // Asked after every advance (about every 0.1-print_every wall seconds); true stops the run
  // between two chunks: drive_run writes the checkpoint (if any) and throws RunInterrupted.
  // The Python module uses it for Ctrl-C.
  std::function<bool()> stop_requested;
};

// Thrown by drive_run when stop_requested said so; the checkpoint file (if any) holds the run
// at that point, so `--resume` continues it.
class RunInterrupted : public std::runtime_error {
 public:
  explicit RunInterrupted(const std::string& checkpoint_file)
      : std::runtime_error(checkpoint_file.empty()
                               ? "run interrupted (no checkpoint file)"
                               : "run interrupted; checkpoint kept in " + checkpoint_file),
        checkpoint_file_(checkpoint_file) {}
  [[nodiscard]] const std::string& checkpoint_file() const noexcept { return checkpoint_file_; }

 private:
  std::string checkpoint_file_;
};

// Advances `run` until done; writes a final checkpoint too. The ETA is the schedule's cycles
// left (Progress::steps_left) over the cycles/s of the last `rate_window` stretches. With
// adapt_threads the OpenMP thread count of the calling thread may change between stretches
// (restored at the end); results are bit-identical for any count. Returns the report of the
// last stretch.
DriveReport drive_run(UcmctRun& run, const DriveOptions& options);

}  // namespace creepdem::study
