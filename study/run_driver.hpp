#pragma once
// Drives a UCMCT run to its end with periodic checkpoints, so that a kill loses at most one
// checkpoint interval: the one loop behind `creep run` and the creep test after `calibrate`.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "study/genesis.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study {

// Engine, runner and record of a run in one HDF5 file (groups /sim, /runner, /record),
// written atomically by io::write_archives.
void write_run_checkpoint(const std::string& file, const UcmctRun& run);
// The run restored from such a file; throws (io or InputError) if it does not belong to the
// study (engine and contact settings are checked by the engine's restore).
[[nodiscard]] std::unique_ptr<UcmctRun> read_run_checkpoint(const Study& study, const std::string& file);

struct DriveOptions {
  std::string checkpoint_file;       // empty: no checkpoints
  double checkpoint_interval = 120;  // wall seconds (and at every stage end)
  double print_every = 5;            // wall seconds between progress callbacks
  // Progress with the wall time since driving started, the cycles run since then and the
  // estimated wall time left (from the progress made since driving started; < 0 unknown).
  std::function<void(const Progress&, double elapsed_s, std::int64_t cycles, double eta_s)> progress;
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
      : std::runtime_error(checkpoint_file.empty() ? "run interrupted (no checkpoint file)"
                                                   : "run interrupted; checkpoint kept in " + checkpoint_file),
        checkpoint_file_(checkpoint_file) {}
  [[nodiscard]] const std::string& checkpoint_file() const noexcept { return checkpoint_file_; }

 private:
  std::string checkpoint_file_;
};

// Wall seconds left, extrapolated from the progress made since driving started, so a resumed
// run is timed by its own speed and not by the fraction its earlier life completed:
// elapsed_s * (1 - fraction_now) / (fraction_now - fraction_at_start). 0 when finished, -1 when
// nothing has been done yet (unknown).
[[nodiscard]] double remaining_wall_time(double elapsed_s, double fraction_at_start, double fraction_now);

// Advances `run` until done; writes a final checkpoint too.
void drive_run(UcmctRun& run, const DriveOptions& options);

}  // namespace creepdem::study
