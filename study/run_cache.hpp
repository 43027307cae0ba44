#pragma once
// Finished creep tests (UCMCT) cached on disk, so that the programs that only read a run's
// record (`compare --study`, `discover --study`) do not repeat a DEM run they already made.
// One results file per run, "<cache_dir>/run-<key>.h5" in the layout of write_results
// (docs/results.md), written atomically. The key follows the genesis cache's scheme
// (study/cache_key.hpp): the specimen's key plus every field of the study that changes the
// test (friction law, stress corrosion, [test], the sampling of [output]) and the code version
// (git describe, as calibrate's cache identity), so an edit of the study or of the code runs
// the DEM again. Numerics that do not change the record (threads, checkpoint interval) are
// not part of it.
#include <functional>
#include <string>

#include "study/genesis.hpp"
#include "study/run_record.hpp"
#include "study/study_file.hpp"

namespace creepdem::study {

struct RunCacheOptions {
  std::string cache_dir;                        // runs and genesis specimens; must be given
  std::function<void(const std::string&)> log;  // one line per lookup and per run (may be empty)
  bool adapt_threads = true;                    // DriveOptions::adapt_threads
};

struct CachedRun {
  RunRecord record;
  std::string file;  // the cached results file
  std::string key;
  bool from_cache = false;  // true: read from `file`, no DEM run
  double seconds = 0;       // wall time of this call (genesis and run included on a miss)
};

// Key of the run of `s` on the specimen with key `specimen_key` (sample_cache_key of the study
// the specimen was made from; DemBase runs every candidate on one specimen).
[[nodiscard]] std::string run_cache_key(const Study& s, const std::string& specimen_key);
[[nodiscard]] std::string run_cache_key(const Study& s);  // on the study's own specimen
[[nodiscard]] std::string run_cache_file(const std::string& cache_dir, const std::string& key);

// The study's run from the cache, else genesis (cached) and the run, then stored. An
// unreadable cache entry is run again and replaced. Throws std::invalid_argument for an
// empty cache_dir, and whatever genesis, the run or the writer throw.
[[nodiscard]] CachedRun cached_run(const Study& s, const RunCacheOptions& o);
// The same on a given specimen (made from a study with sample_cache_key == specimen_key).
[[nodiscard]] CachedRun cached_run(const Study& s, const Sample& specimen,
                                   const RunCacheOptions& o);

}  // namespace creepdem::study
