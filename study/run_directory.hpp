#pragma once
// A whole study run into a result directory, the way `creep run` does it: the run works in
// OUT.partial/ (checkpoint.h5 every checkpoint interval of wall time and at every stage end)
// and the finished results replace OUT only at the end, so OUT's previous content survives bad
// input, a crash, a kill or an interruption. The one implementation behind `creep run` and the
// Python module's creepdem.run().
#include <functional>
#include <string>

#include "study/run_driver.hpp"
#include "study/run_record.hpp"
#include "study/study_file.hpp"

namespace creepdem::study {

struct RunDirectoryOptions {
  bool resume = false;  // continue from OUT.partial/checkpoint.h5
  // Replace OUT even if it is not a creepdem result, and discard an unfinished run's
  // checkpoint (io/output_dir.hpp: without it both are refused before any work).
  bool force = false;
  bool adapt_threads = true;       // DriveOptions::adapt_threads
  std::string cache_dir;           // genesis cache; empty = OUT/../.creepdem-cache
  double checkpoint_interval = 0;  // [s] wall; 0 = the study's output.checkpoint_interval
  double progress_interval = 5;    // [s] wall between progress callbacks
  std::function<void(const std::string&)> log;  // genesis and run messages (may be empty)
  // As DriveOptions::progress and DriveOptions::stop_requested (RunInterrupted keeps the
  // checkpoint in OUT.partial/).
  std::function<void(const Progress&, const DriveReport&)> progress;
  std::function<bool()> stop_requested;
};

struct RunDirectoryResult {
  RunRecord record;
  std::string out_dir;      // absolute
  double wall_seconds = 0;  // this call, genesis included
};

// Throws io::OutputError for an output that may not be replaced, another run holding it, or
// an unfinished checkpoint without resume or force, and std::runtime_error for resume without
// a checkpoint (all before touching anything); RunInterrupted when stopped; and whatever
// genesis, the run or the writers throw.
[[nodiscard]] RunDirectoryResult run_to_directory(const Study& study, const std::string& out_dir,
                                                  const RunDirectoryOptions& options = {});

}  // namespace creepdem::study
