#pragma once
// Contiguous per-thread ranges whose sizes follow each thread's measured speed.
//
// Why: on a shared VM the two vCPUs need not run at the same speed (the CI machine ran the same
// single-thread bench at 29 and 44 ns per contact-step on its two cores). With an even static
// split the fast thread waits at every barrier for the slow one; schedule(dynamic) moves the
// items between the cores' caches every step and was slower still (42 against 19 ns per
// contact-step on the 4k bench). Here each thread keeps one contiguous range (its data stay in
// its cache) and the boundaries drift towards equal busy times.
//
// Results never depend on the split: every loop that uses it writes per-item outputs, and its
// reductions are max / or. Only the speed does.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace creepdem::dem {

class LoadSplit {
 public:
  // Runs body(lo, hi, t) on thread t for its range of [0, n); one call on the calling thread
  // (t = 0) when `serial`, or when OpenMP has one thread.
  template <class Body>
  void run(std::int64_t n, bool serial, Body&& body) {
    const int nt = serial ? 1 : omp_get_max_threads();
    if (nt <= 1) {
      body(std::int64_t{0}, n, 0);
      return;
    }
    prepare(nt);
    std::int64_t* bounds = bounds_.data();
    for (int t = 0; t <= nt; ++t)
      bounds[t] = static_cast<std::int64_t>(cumulative_[t] * static_cast<double>(n));
    bounds[nt] = n;
    double* busy = busy_.data();
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      const int m = omp_get_num_threads();
      std::int64_t lo, hi;
      if (m == nt) {
        lo = bounds[t];
        hi = bounds[t + 1];
      } else {  // fewer threads than asked (nested region, thread limit): even split, untimed
        lo = n * t / m;
        hi = n * (t + 1) / m;
      }
      const double t0 = omp_get_wtime();
      body(lo, hi, t);
      if (m == nt) busy[t * kPad] += omp_get_wtime() - t0;
    }
  }

  // Moves the shares towards equal busy times (called once per cycle). Each thread's speed is
  // share/busy; the new share is a damped step towards the speeds' proportions.
  void rebalance() {
    const int nt = threads_;
    if (nt <= 1) return;
    double total = 0.0;
    for (int t = 0; t < nt; ++t) {
      if (!(busy_[t * kPad] > 0.0)) return;  // some thread had nothing timed yet
      total += share_[t] / busy_[t * kPad];
    }
    for (int t = 0; t < nt; ++t) {
      const double target = share_[t] / busy_[t * kPad] / total;
      share_[t] = std::clamp((1.0 - kGain) * share_[t] + kGain * target, kMinShare / nt, 1.0);
      busy_[t * kPad] = 0.0;
    }
    normalise();
  }

  [[nodiscard]] std::vector<double> shares() const { return share_; }

 private:
  static constexpr int kPad = 8;            // one cache line of doubles per thread's timer
  static constexpr double kGain = 0.2;      // damping of the share update per cycle
  static constexpr double kMinShare = 0.1;  // a thread keeps >= 10 % of its even share

  void prepare(int nt) {
    if (nt == threads_) return;
    threads_ = nt;
    share_.assign(static_cast<std::size_t>(nt), 1.0 / nt);
    busy_.assign(static_cast<std::size_t>(nt) * kPad, 0.0);
    bounds_.assign(static_cast<std::size_t>(nt) + 1, 0);
    normalise();
  }

  void normalise() {
    double s = 0.0;
    for (double v : share_) s += v;
    cumulative_.assign(share_.size() + 1, 0.0);
    for (std::size_t t = 0; t < share_.size(); ++t) {
      share_[t] /= s;
      cumulative_[t + 1] = cumulative_[t] + share_[t];
    }
  }

  int threads_ = 0;
  std::vector<double> share_, cumulative_, busy_;
  std::vector<std::int64_t> bounds_;
};

}  // namespace creepdem::dem
