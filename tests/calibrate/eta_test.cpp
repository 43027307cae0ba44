// The calibration ETA (calibrate/eta.hpp) on closed-form cases, and on whole runs of the
// synthetic model: the expected work follows the strategy, not the evaluation budget.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "calibrate/eta.hpp"
#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

TEST(CalibrateEta, RoundsOfABatch) {
  EXPECT_EQ(rounds(3, 2), 2u);  // the noise batch of sample1: three specimens on two workers
  EXPECT_EQ(rounds(4, 2), 2u);
  EXPECT_EQ(rounds(0, 2), 0u);
  EXPECT_EQ(rounds(5, 1), 5u);
  EXPECT_EQ(rounds(5, 0), 5u);  // no workers reported: one at a time
  const WorkEstimate b = batch_work(3, 2);
  EXPECT_EQ(b.low, 2.0);
  EXPECT_EQ(b.high, 2.0);
  EXPECT_EQ(b.evaluations, 3.0);
}

// Linear convergence at the observed ratio bounds the steps from above, a quadratic model
// through the last two merits from below: closed forms.
TEST(CalibrateEta, StepsLeftFromTheMeritHistory) {
  // 500 -> 50: rho = 0.1, linear: ceil(log 50 / log 10) = 2; quadratic C = 50/500^2:
  // 50 -> 0.5, one step; expected ceil(sqrt(1 * 2)) = 2.
  StepRange k = steps_left(500.0, 50.0, 5.0, 60.0);
  EXPECT_EQ(k.low, 1.0);
  EXPECT_EQ(k.expected, 2.0);
  EXPECT_EQ(k.high, 2.0);
  // 16 -> 8: rho = 1/2, linear 3 steps (8, 4, 2, 1); quadratic C = 1/32: 8 -> 2 -> 0.125, 2 steps.
  k = steps_left(16.0, 8.0, 5.0, 60.0);
  EXPECT_EQ(k.low, 2.0);
  EXPECT_EQ(k.expected, 3.0);  // ceil(sqrt(6))
  EXPECT_EQ(k.high, 3.0);
  // Within tolerance: nothing left.
  k = steps_left(3.0, 0.9, 5.0, 60.0);
  EXPECT_EQ(k.high, 0.0);
  // No decrease, or no history: the prior.
  k = steps_left(2.0, 4.0, 5.0, 60.0);
  EXPECT_EQ(k.low, 1.0);
  EXPECT_EQ(k.expected, 2.0);
  EXPECT_EQ(k.high, 5.0);
  k = steps_left(INFINITY, 40.0, 5.0, 60.0);
  EXPECT_EQ(k.high, 5.0);
  // Slow linear convergence is capped by what is left of the budget.
  k = steps_left(100.0, 99.0, 5.0, 7.0);
  EXPECT_EQ(k.high, 7.0);
  EXPECT_LE(k.expected, 7.0);
}

TEST(CalibrateEta, RangeFromRoundsAndRoundTimes) {
  RoundTimes t;
  EXPECT_LT(eta_range(lone_work(1, 2, 3), t, 0, 0, 0).expected, 0.0);  // nothing measured: unknown
  t.add(10.0);
  t.add(30.0);
  t.add(20.0);
  EXPECT_EQ(t.min, 10.0);
  EXPECT_EQ(t.max, 30.0);
  EXPECT_DOUBLE_EQ(t.mean, 20.0);
  // Constant work: low rounds x shortest, expected x mean, high x longest, plus a running batch.
  const EtaRange e = eta_range(lone_work(2, 3, 4), t, 1.0, 2.0, 3.0);
  EXPECT_DOUBLE_EQ(e.low, 21.0);
  EXPECT_DOUBLE_EQ(e.expected, 62.0);
  EXPECT_DOUBLE_EQ(e.high, 123.0);
  EXPECT_EQ(format_eta(e), "~0h01m02s (0h00m21s-0h02m03s)");
  // A constant round time and a known round count: one figure, exact.
  RoundTimes c;
  c.add(90.0);
  const EtaRange x = eta_range(batch_work(4, 2), c, 0, 0, 0);
  EXPECT_DOUBLE_EQ(x.expected, 180.0);
  EXPECT_EQ(format_eta(x), "~0h03m00s");
  WorkEstimate b = lone_work(1, 50, 50);
  b.budget_bound = true;
  EXPECT_EQ(format_eta(eta_range(b, c, 0, 0, 0)), "<= 1h15m00s (evaluation budget)");
  EXPECT_EQ(capped(lone_work(2, 5, 9), 4.0).high, 4.0);
}

// A model with a fixed wall time per evaluation (sleeping, so the machine's load hardly
// matters), for the whole-run checks below.
class TimedModel final : public Model {
 public:
  explicit TimedModel(double seconds) : seconds_(seconds) {}
  Evaluation evaluate(const std::map<std::string, double>& p, std::uint64_t seed) override {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds_));
    return inner_.evaluate(p, seed);
  }
  std::string cache_identity() const override { return inner_.cache_identity(); }
  std::vector<ParameterInfo> parameters() const override { return inner_.parameters(); }
  std::vector<ResponseInfo> responses() const override { return inner_.responses(); }

 private:
  SyntheticRockModel inner_;
  double seconds_;
};

struct Seen {
  std::vector<ProgressReport> reports;
  CalibrationResult result;
};

Seen run(const std::string& strategy, std::size_t workers) {
  TimedModel model(0.1);
  auto o = testing::quiet_options(strategy);
  o.workers = workers;
  o.noise_seeds = 3;
  Seen s;
  s.result = run_calibration(testing::tied_problem(testing::kProblemA), model, o,
                             [&](const ProgressReport& p) { s.reports.push_back(p); });
  return s;
}

// Newton on two workers, budget 60: after the noise batch the expected evaluations left are
// those the run actually needed (within the range's width), a small fraction of the 57 the
// budget would allow; the ETA range holds the actual remaining wall time.
TEST(CalibrateEta, NewtonEtaFollowsTheStrategyNotTheBudget) {
  const Seen s = run("newton", 2);
  ASSERT_TRUE(s.result.converged);
  const auto total = static_cast<double>(s.result.evaluations);
  ASSERT_GE(s.reports.size(), 3u);
  std::printf("newton: %zu evaluations in all\n", s.result.evaluations);
  std::size_t checked = 0;
  const double end = s.reports.back().elapsed_seconds;
  for (const auto& p : s.reports) {
    const double actual_left = total - static_cast<double>(p.evaluations);
    std::printf("  after %zu (%s): expected %.1f left, actual %.0f; ETA %s, actual %.2f s\n",
                p.evaluations, p.stage.c_str(), p.evaluations_left, actual_left, p.eta_text.c_str(),
                end - p.elapsed_seconds);
    if (p.evaluations < 3 || p.stage == "identifiability") continue;
    ++checked;
    EXPECT_FALSE(p.eta_budget_bound);
    EXPECT_LE(std::abs(p.evaluations_left - actual_left), 4.0) << p.stage;
    EXPECT_LT(p.evaluations_left, 0.5 * static_cast<double>(p.budget - p.evaluations)) << p.stage;
    // Round times of a sleeping model: the range holds the truth up to scheduling jitter.
    const double actual_s = end - p.elapsed_seconds;
    EXPECT_GE(actual_s, 0.5 * p.eta_low_seconds) << p.stage;
    EXPECT_LE(actual_s, 2.0 * p.eta_high_seconds + 0.05) << p.stage;
  }
  EXPECT_GE(checked, 2u);
  EXPECT_EQ(s.reports.back().evaluations_left, 0.0);
}

// Staged on one worker: every report's expected work is near the actual rest (within 6 of 21
// evaluations here; the per-stage guesses of staged.cpp are rougher than Newton's), never the
// budget.
TEST(CalibrateEta, StagedEtaFollowsTheStrategy) {
  const Seen s = run("staged", 1);
  ASSERT_TRUE(s.result.converged);
  const auto total = static_cast<double>(s.result.evaluations);
  std::printf("staged: %zu evaluations in all\n", s.result.evaluations);
  for (const auto& p : s.reports) {
    const double actual_left = total - static_cast<double>(p.evaluations);
    std::printf("  after %zu (%s): expected %.1f left, actual %.0f; ETA %s\n", p.evaluations,
                p.stage.c_str(), p.evaluations_left, actual_left, p.eta_text.c_str());
    if (p.evaluations < 3 || p.stage == "identifiability") continue;
    EXPECT_FALSE(p.eta_budget_bound);
    EXPECT_LE(std::abs(p.evaluations_left - actual_left), 6.0) << p.stage;
    EXPECT_LT(p.evaluations_left, 0.5 * static_cast<double>(p.budget - p.evaluations)) << p.stage;
  }
}

// Without a model of the path (nlopt), the ETA says it is bounded by the budget.
TEST(CalibrateEta, NloptEtaIsMarkedAsBudgetBound) {
  const Seen s = run("nlopt", 1);
  bool marked = false;
  for (const auto& p : s.reports)
    if (p.stage.rfind("nlopt", 0) == 0) marked = marked || p.eta_budget_bound;
  EXPECT_TRUE(marked);
}

}  // namespace
}  // namespace creepdem::calibrate
