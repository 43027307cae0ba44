// The run driver's ETA rate and thread fallback as pure functions of their measurements.
#include <gtest/gtest.h>

#include <cmath>

#include "study/drive_control.hpp"

using namespace creepdem::study;

// A constant rate gives the exact remaining time, from the second report on.
TEST(RecentRate, ConstantRateGivesTheExactRemainingTime) {
  RecentRate r(5);
  EXPECT_EQ(r.rate(), 0.0);
  EXPECT_EQ(r.remaining_seconds(100.0), -1.0);  // unknown before two reports
  r.add(0.0, 0.0);
  EXPECT_EQ(r.remaining_seconds(100.0), -1.0);
  for (int k = 1; k <= 20; ++k) {
    r.add(2.5 * k, 4000.0 * 2.5 * k);  // 4000 cycles/s
    EXPECT_DOUBLE_EQ(r.rate(), 4000.0);
    EXPECT_DOUBLE_EQ(r.remaining_seconds(1.2e6), 300.0);
  }
  EXPECT_EQ(r.remaining_seconds(0.0), 0.0);  // nothing left
  EXPECT_EQ(r.remaining_seconds(-5.0), 0.0);
}

// After a change of rate the estimate is exactly the new rate once `window` reports have
// followed it, and between the two rates before. The case of the issue: 150 cycles/s for the
// first 20 minutes (a loaded machine), then 4 600 cycles/s; the average since the start still
// says 5x too long ten reports after the change, the window is exact.
TEST(RecentRate, TracksARateChangeWithinTheWindow) {
  const std::size_t n = 12;
  RecentRate r(n);
  double t = 0.0, w = 0.0;
  r.add(t, w);
  for (int k = 0; k < 240; ++k) {  // 5 s reports at 150 cycles/s
    t += 5.0;
    w += 5.0 * 150.0;
    r.add(t, w);
  }
  EXPECT_DOUBLE_EQ(r.rate(), 150.0);
  for (std::size_t k = 1; k <= 2 * n; ++k) {
    t += 5.0;
    w += 5.0 * 4600.0;
    r.add(t, w);
    if (k < n) {
      EXPECT_GT(r.rate(), 150.0);
      EXPECT_LT(r.rate(), 4600.0);
    } else {
      EXPECT_NEAR(r.rate(), 4600.0, 1e-9 * 4600.0) << "report " << k;
    }
  }
  const double left = 5e6;
  EXPECT_NEAR(r.remaining_seconds(left), left / 4600.0, 1e-6);
  const double average = w / t;  // what the average since the start would say
  EXPECT_GT(left / average, 4.0 * left / 4600.0);
}

// A single slow stretch moves the estimate by at most 1/window of its weight in time.
TEST(RecentRate, OneStallDoesNotDominate) {
  RecentRate r(10);
  r.add(0.0, 0.0);
  double t = 0.0, w = 0.0;
  for (int k = 0; k < 10; ++k) {
    t += 1.0;
    w += 1000.0;
    r.add(t, w);
  }
  t += 1.0;  // one second with no progress (a checkpoint write)
  r.add(t, w);
  EXPECT_DOUBLE_EQ(r.rate(), 900.0);  // 9 000 cycles over the last 10 s
}

namespace {

// Drives a governor against a machine whose cycles/s per thread count is given by `speed`;
// returns the counts used, one per stretch, with a stretch's nominal length.
template <class Speed>
std::vector<int> simulate(ThreadGovernor& g, double& now, double until, Speed speed) {
  std::vector<int> used;
  while (now < until) {
    const int t = g.threads();
    const double len = g.stretch_seconds(5.0);
    const auto cycles = static_cast<std::int64_t>(speed(t, now) * len);
    now += len;
    g.record(t, len, cycles, now);
    used.push_back(t);
  }
  return used;
}

}  // namespace

TEST(ThreadGovernor, CandidatesHalveDownToOne) {
  EXPECT_EQ(ThreadGovernor(1).candidates(), std::vector<int>({1}));
  EXPECT_EQ(ThreadGovernor(2).candidates(), std::vector<int>({2, 1}));
  EXPECT_EQ(ThreadGovernor(8).candidates(), std::vector<int>({8, 4, 2, 1}));
  EXPECT_EQ(ThreadGovernor(6).candidates(), std::vector<int>({6, 3, 1}));
}

// One thread available: never anything else, never a probe.
TEST(ThreadGovernor, OneThreadNeverProbes) {
  ThreadGovernor g(1);
  double now = 0.0;
  for (int t : simulate(g, now, 600.0, [](int, double) { return 3000.0; })) EXPECT_EQ(t, 1);
  EXPECT_EQ(g.stretch_seconds(5.0), 5.0);
}

// An idle machine: two threads are faster, so two threads stay chosen; one thread is measured
// once per re-probe interval for one probe (2 s of every 60 s), never chosen.
TEST(ThreadGovernor, IdleMachineKeepsAllThreads) {
  ThreadGovernor g(2, 60.0, 2.0);
  double now = 0.0;
  const auto used = simulate(g, now, 600.0, [](int t, double) { return t == 2 ? 4600.0 : 3300.0; });
  int ones = 0;
  for (int t : used) ones += t == 1;
  EXPECT_EQ(g.chosen(), 2);
  EXPECT_EQ(g.switches(), 0);
  EXPECT_GE(ones, 9);  // about one probe a minute over 10 minutes
  EXPECT_LE(ones, 11);
}

// Load arrives at t = 100 s (two threads drop 20x, one thread keeps 90 %), leaves at 400 s.
// The governor falls back to one thread within one stretch after the drop plus one probe,
// and returns to two threads within one re-probe interval after the load leaves.
TEST(ThreadGovernor, FallsBackUnderLoadAndReturnsWhenItLeaves) {
  ThreadGovernor g(2, 60.0, 2.0);
  auto loaded = [](double t) { return t >= 100.0 && t < 400.0; };
  auto speed = [&](int n, double t) {
    if (!loaded(t)) return n == 2 ? 4600.0 : 3300.0;
    return n == 2 ? 230.0 : 3000.0;
  };
  double now = 0.0;
  (void)simulate(g, now, 100.0, speed);
  EXPECT_EQ(g.chosen(), 2);
  (void)simulate(g, now, 100.0 + 5.0 + 5.0 + 2.0 + 0.1,
                 speed);  // a stretch into the load, its slow one, the probe
  EXPECT_EQ(g.chosen(), 1);
  double slow = 0.0;  // wall seconds spent on two threads while loaded
  double t = now;
  while (t < 400.0) {
    const int n = g.threads();
    const double len = g.stretch_seconds(5.0);
    if (n == 2) slow += len;
    t += len;
    g.record(n, len, static_cast<std::int64_t>(speed(n, t - len) * len), t);
    if (t > 150.0) {
      EXPECT_EQ(g.chosen(), 1) << t;
    }
  }
  EXPECT_LE(slow, 6 * 2.0 + 1e-9);  // only the probes: one per minute
  now = t;
  (void)simulate(g, now, 400.0 + 60.0 + 2.0 + 5.0, speed);
  EXPECT_EQ(g.chosen(), 2);
}

// A probe that is only a little faster (within the hysteresis) does not flip the choice.
TEST(ThreadGovernor, HysteresisKeepsTheChoiceOnNearTies) {
  ThreadGovernor g(2, 60.0, 2.0, 0.05);
  double now = 0.0;
  (void)simulate(g, now, 600.0, [](int t, double) { return t == 2 ? 3000.0 : 3100.0; });
  EXPECT_EQ(g.chosen(), 2);
  EXPECT_EQ(g.switches(), 0);
}

// Started on a loaded machine: the first round measures both counts for one probe each, so
// the slow count costs one probe (2 s), not a whole stretch.
TEST(ThreadGovernor, StartedUnderLoadLeavesTheSlowCountAfterOneProbe) {
  ThreadGovernor g(2, 60.0, 2.0);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.stretch_seconds(5.0), 2.0);  // a probe
  double now = 0.0;
  (void)simulate(g, now, 4.0, [](int t, double) { return t == 2 ? 230.0 : 3000.0; });
  EXPECT_EQ(now, 4.0);
  EXPECT_EQ(g.chosen(), 1);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.stretch_seconds(5.0), 5.0);  // a normal stretch
}
