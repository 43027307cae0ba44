#include "study/drive_control.hpp"

#include <algorithm>

namespace creepdem::study {

RecentRate::RecentRate(std::size_t window) : window_(std::max<std::size_t>(1, window)) {}

void RecentRate::add(double wall_s, double work) {
  samples_.emplace_back(wall_s, work);
  while (samples_.size() > window_ + 1) samples_.pop_front();
}

double RecentRate::rate() const {
  if (samples_.size() < 2) return 0.0;
  const double dt = samples_.back().first - samples_.front().first;
  return dt > 0.0 ? (samples_.back().second - samples_.front().second) / dt : 0.0;
}

double RecentRate::remaining_seconds(double work_left) const {
  if (!(work_left > 0.0)) return 0.0;
  const double r = rate();
  return r > 0.0 ? work_left / r : -1.0;
}

ThreadGovernor::ThreadGovernor(int max_threads, double reprobe_interval_s, double probe_s,
                               double hysteresis)
    : reprobe_(reprobe_interval_s), probe_(probe_s), hysteresis_(hysteresis) {
  for (int t = std::max(1, max_threads);; t /= 2) {
    candidates_.push_back(t);
    if (t == 1) break;
  }
  measured_.resize(candidates_.size());
  chosen_ = current_ = candidates_.front();
  // A first round measures every count for one probe each (the chosen one first), so a run
  // started on a loaded machine leaves a slow count after one probe rather than one stretch.
  if (candidates_.size() > 1) probing_ = candidates_;
}

ThreadGovernor::Measured& ThreadGovernor::of(int threads) {
  const auto it = std::find(candidates_.begin(), candidates_.end(), threads);
  return measured_[static_cast<std::size_t>(it - candidates_.begin())];
}

double ThreadGovernor::stretch_seconds(double normal_s) const {
  return probing_.empty() ? normal_s : std::min(probe_, normal_s);
}

void ThreadGovernor::record(int threads, double wall_s, std::int64_t cycles, double now_s) {
  if (std::find(candidates_.begin(), candidates_.end(), threads) == candidates_.end()) return;
  if (!(wall_s > 0.0) || cycles <= 0) {
    plan(now_s);
    return;
  }
  const double rate = static_cast<double>(cycles) / wall_s;
  of(threads) = {rate, now_s};
  const bool probe = !probing_.empty() && threads == probing_.front();
  if (probe) {
    probing_.erase(probing_.begin());
    if (probing_.empty()) {
      // End of a round: the fastest of this round's figures (the chosen count's last stretch
      // came just before it), with hysteresis in favour of the chosen count.
      int best = chosen_;
      for (int c : candidates_) {
        if (c == chosen_ || of(c).rate < 0.0) continue;
        if (of(c).rate > (1.0 + hysteresis_) * of(chosen_).rate && of(c).rate > of(best).rate)
          best = c;
      }
      if (best != chosen_) {
        chosen_ = best;
        ++switches_;
      }
      last_chosen_rate_ = of(chosen_).rate;
    }
  } else if (threads == chosen_) {
    if (last_chosen_rate_ > 0.0 && rate < 0.5 * last_chosen_rate_) {
      // The chosen count slowed down by half or more: the load changed, measure the others now.
      probing_.clear();
      for (int c : candidates_)
        if (c != chosen_) probing_.push_back(c);
    }
    last_chosen_rate_ = rate;
  }
  plan(now_s);
}

void ThreadGovernor::plan(double now_s) {
  if (probing_.empty())
    for (std::size_t k = 0; k < candidates_.size(); ++k)
      if (candidates_[k] != chosen_ && now_s - measured_[k].at >= reprobe_)
        probing_.push_back(candidates_[k]);
  current_ = probing_.empty() ? chosen_ : probing_.front();
}

}  // namespace creepdem::study
