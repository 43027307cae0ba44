// Identifiability: closed-form Jacobians, then the c / sigma_t trade-off of the synthetic model
// and its two resolutions (tie, extra target).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

using testing::kProblemA;

TEST(CalibrateIdentifiability, ClosedFormJacobians) {
  IdentifiabilityOptions o;
  const auto good =
      analyse_identifiability({"x", "y"}, {"a", "b"}, {{2.0, 0.0}, {0.0, 1.0}}, 0.0, o);
  EXPECT_TRUE(good.identifiable);
  EXPECT_NEAR(good.condition_number, 4.0, 1e-12);  // (2/1)^2
  EXPECT_NEAR(good.correlation[0][1], 0.0, 1e-12);
  // Only the sum x + y is seen: correlation -1, one null direction (1, -1)/sqrt 2.
  const auto sum = analyse_identifiability({"x", "y"}, {"a"}, {{1.0, 1.0}}, 0.0, o);
  EXPECT_FALSE(sum.identifiable);
  EXPECT_EQ(sum.rank, 1u);
  ASSERT_EQ(sum.trade_offs.size(), 1u);
  EXPECT_NEAR(sum.trade_offs[0].correlation, -1.0, 1e-6);
  ASSERT_EQ(sum.null_directions.size(), 1u);
  EXPECT_NEAR(std::abs(sum.null_directions[0][0]), 1.0 / std::sqrt(2.0), 1e-12);
  // A tiny second singular value below the noise resolution also counts as unresolved.
  const auto noisy =
      analyse_identifiability({"x", "y"}, {"a", "b"}, {{1.0, 1.0}, {1.0, 1.01}}, 0.05, o);
  EXPECT_EQ(noisy.rank, 1u);
  EXPECT_FALSE(noisy.identifiable);
}

void print(const IdentifiabilityReport& r, const char* label) {
  std::printf("[%s] rank %zu cond %.3g\n", label, r.rank, r.condition_number);
  for (const auto& m : r.messages) std::printf("  %s\n", m.c_str());
}

TEST(CalibrateIdentifiability, DetectsCohesionTensileTradeOff) {
  SyntheticRockModel model;
  const auto r =
      run_calibration(testing::untied_problem(kProblemA), model, testing::quiet_options("joint"));
  print(r.identifiability, "untied");
  // The targets are still met (sigma_peak only needs the combination) ...
  EXPECT_TRUE(r.converged);
  // ... but c and sigma_t are not determined.
  const auto& id = r.identifiability;
  ASSERT_TRUE(id.computed);
  EXPECT_FALSE(id.identifiable);
  EXPECT_LT(id.rank, 4u);
  bool found = false;
  for (const auto& t : id.trade_offs)
    if ((t.first == "cohesion" && t.second == "tensile_strength") ||
        (t.first == "tensile_strength" && t.second == "cohesion")) {
      found = true;
      EXPECT_GT(std::abs(t.correlation), 0.95);
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(id.trade_offs.size(), 1u);  // E* and g_c stay determined
}

TEST(CalibrateIdentifiability, RatioTieResolvesTheTradeOff) {
  SyntheticRockModel model;
  const auto r =
      run_calibration(testing::tied_problem(kProblemA), model, testing::quiet_options("joint"));
  print(r.identifiability, "tied");
  EXPECT_TRUE(r.identifiability.identifiable);
  EXPECT_EQ(r.identifiability.rank, 3u);
  EXPECT_TRUE(r.identifiability.trade_offs.empty());
  EXPECT_LT(r.identifiability.condition_number, 1e3);
  EXPECT_DOUBLE_EQ(r.parameters.at("tensile_strength"), 0.3 * r.parameters.at("cohesion"));
}

TEST(CalibrateIdentifiability, ExtraTargetResolvesTheTradeOff) {
  SyntheticRockModel model;
  const auto r = run_calibration(testing::extra_target_problem(kProblemA, 2.5e6), model,
                                 testing::quiet_options("joint"));
  print(r.identifiability, "extra target");
  EXPECT_TRUE(r.identifiability.identifiable);
  EXPECT_EQ(r.identifiability.rank, 4u);
}

}  // namespace
}  // namespace creepdem::calibrate
