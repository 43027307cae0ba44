#pragma once
// Two pieces of the run driver that depend on nothing but measurements, so they are tested as
// pure functions: the recent progress rate behind the ETA, and the thread-count choice that
// keeps a run fast when other processes share the cores.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

namespace creepdem::study {

// Work per wall second over the last `window` intervals between reports (a sliding window of
// window + 1 cumulative samples). A run's speed changes with the machine's load and with its
// phase (loading, holds, post-failure), so the average since the start misjudges the rest of
// the run; the window forgets everything older than `window` reports. Exact for a constant
// rate, and exactly the new rate once `window` reports have followed a change.
class RecentRate {
 public:
  explicit RecentRate(std::size_t window = 12);
  // Cumulative wall time and work (e.g. cycles) at a report; non-decreasing wall times.
  void add(double wall_s, double work);
  // Work per second over the window; 0 while fewer than two samples or no wall time passed.
  [[nodiscard]] double rate() const;
  // work_left / rate(); 0 when nothing is left, -1 when the rate is unknown.
  [[nodiscard]] double remaining_seconds(double work_left) const;
  [[nodiscard]] std::size_t window() const { return window_; }

 private:
  std::size_t window_;
  std::deque<std::pair<double, double>> samples_;
};

// Chooses the OpenMP thread count of the next stretch of cycles from the cycles/s measured
// with each count. A team of T threads needs T cores at every barrier: with other processes on
// the cores, libgomp's spin-wait at each barrier burns the core a descheduled partner needs,
// and two threads ran 9-25x slower than one (docs/performance.md, "Under load"). The engine's
// results are bit-identical for any thread count, so the count may change between chunks.
//
// Candidates: max_threads, max_threads / 2, ..., 1. A first round runs each for `probe_s`
// and keeps the fastest. The chosen count then runs until one of the
// others' measurement is older than `reprobe_interval_s`, or until its own rate falls below
// half of its previous stretch (the load came); then every stale candidate runs for
// `probe_s`, and the fastest measured in this round is kept. A candidate replaces the current
// one only when it is more than `hysteresis` faster, so noise does not flip the choice.
class ThreadGovernor {
 public:
  ThreadGovernor(int max_threads, double reprobe_interval_s = 60.0, double probe_s = 2.0,
                 double hysteresis = 0.05);
  // Threads for the next stretch and its wall length (the caller may stop it earlier).
  [[nodiscard]] int threads() const { return current_; }
  [[nodiscard]] double stretch_seconds(double normal_s) const;
  // The stretch just run: `cycles` in `wall_s` seconds with `threads`, ending at `now_s`.
  void record(int threads, double wall_s, std::int64_t cycles, double now_s);
  [[nodiscard]] const std::vector<int>& candidates() const { return candidates_; }
  // Times the choice changed (probes excluded); for reports.
  [[nodiscard]] int switches() const { return switches_; }
  [[nodiscard]] int chosen() const { return chosen_; }

 private:
  struct Measured {
    double rate = -1.0;  // cycles/s, < 0 never measured
    double at = -1e300;  // when
  };
  [[nodiscard]] Measured& of(int threads);
  void plan(double now_s);

  std::vector<int> candidates_;
  std::vector<Measured> measured_;
  double reprobe_, probe_, hysteresis_;
  int chosen_;                // the count that runs between probes
  int current_;               // the count of the next stretch (chosen_ or a probe)
  std::vector<int> probing_;  // counts still to probe in this round
  double last_chosen_rate_ = -1.0;
  int switches_ = 0;
};

}  // namespace creepdem::study
