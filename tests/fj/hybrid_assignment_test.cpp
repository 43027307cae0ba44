// Hybrid FJ + LM assignment: the control gap hits the LM/FJ count ratio to within one contact.
#include "dem/hybrid_assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace creepdem::dem {
namespace {

// Distinct, deterministic gaps in [lo, hi): the golden-ratio (Weyl) sequence.
std::vector<double> weyl_gaps(std::size_t n, double lo, double hi) {
  std::vector<double> g(n);
  const double phi = 0.6180339887498949;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::fmod(0.5 + static_cast<double>(i) * phi, 1.0);
    g[i] = lo + (hi - lo) * u;
  }
  return g;
}

TEST(HybridAssignment, SolveControlGapHitsTargetRatioWithinOneContact) {
  const double g_o = 1e-6;
  const std::vector<double> gaps = weyl_gaps(12000, -2e-6, 2e-6);
  const auto within = static_cast<double>(
      std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g <= g_o; }));
  for (const double ratio : {0.0, 0.05, 0.175, 1.0, 3.7}) {
    const ControlGapSolution s = solve_control_gap_detailed(gaps, g_o, ratio);
    const double n_fj_exact = within / (1.0 + ratio);
    EXPECT_LT(std::abs(static_cast<double>(s.counts.flat_joint) - n_fj_exact), 1.0) << ratio;
    EXPECT_EQ(static_cast<double>(s.counts.flat_joint + s.counts.linear), within);
    EXPECT_EQ(s.counts.none, gaps.size() - static_cast<std::size_t>(within));
    EXPECT_LE(s.control_gap, g_o);
    // count_hybrid and an independent count agree with the reported counts.
    const HybridCounts c = count_hybrid(gaps, s.control_gap, g_o);
    EXPECT_EQ(c.flat_joint, s.counts.flat_joint);
    EXPECT_EQ(c.linear, s.counts.linear);
    EXPECT_EQ(c.none, s.counts.none);
    const auto fj = static_cast<std::size_t>(
        std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g < s.control_gap; }));
    EXPECT_EQ(fj, c.flat_joint);
    EXPECT_DOUBLE_EQ(s.achieved_ratio, c.lm_to_fj_ratio());
    EXPECT_DOUBLE_EQ(solve_control_gap(gaps, g_o, ratio), s.control_gap);
  }
}

// The seed's counts, 1588 LM and 9069 FJ among 10657 contacts within g_o, are met exactly.
TEST(HybridAssignment, ReproducesTheSeedCountsExactly) {
  const double g_o = 5e-7;
  std::vector<double> gaps = weyl_gaps(10657, -1e-6, g_o);  // all within g_o
  const std::vector<double> far = weyl_gaps(700, 1.1 * g_o, 4e-6);
  gaps.insert(gaps.end(), far.begin(), far.end());
  const ControlGapSolution s = solve_control_gap_detailed(gaps, g_o, 1588.0 / 9069.0);
  EXPECT_EQ(s.counts.flat_joint, 9069u);
  EXPECT_EQ(s.counts.linear, 1588u);
  EXPECT_EQ(s.counts.none, 700u);
  EXPECT_NEAR(s.achieved_ratio, 0.175102, 1e-6);
}

// With ties at the nearest rank the other neighbour is taken; if both are tied it throws.
TEST(HybridAssignment, TiesAndImpossibleTargetsAreReported) {
  const double g_o = 1.0;
  // 10 contacts, target N_FJ = 10/1.25 = 8 exactly: the 8th and 9th gaps tie, so no g_c gives
  // 8, and 7 or 9 would miss an integer target by a whole contact.
  const std::vector<double> tied = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.7, 0.9};
  EXPECT_THROW((void)solve_control_gap(tied, g_o, 0.25), std::runtime_error);
  // Target N_FJ = 10/1.3 = 7.69: nearest 8 is blocked by the tie, 7 is accepted.
  const ControlGapSolution s = solve_control_gap_detailed(tied, g_o, 0.3);
  EXPECT_EQ(s.counts.flat_joint, 7u);
  EXPECT_EQ(s.counts.linear, 3u);
  try {
    (void)solve_control_gap(std::vector<double>(10, 0.0), g_o, 0.175);
    FAIL() << "all-equal gaps cannot be split";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tied"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)solve_control_gap(std::vector<double>{2.0, 3.0}, g_o, 0.175),
               std::runtime_error);  // nothing within g_o
  // Target N_FJ = 1/6: N_FJ = 1 is the only admissible neighbour (N_FJ = 0 has no ratio) ...
  EXPECT_EQ(solve_control_gap_detailed(std::vector<double>{0.0}, g_o, 5.0).counts.flat_joint, 1u);
  // ... and when that contact sits exactly at g_o it cannot be a flat joint (g < g_c <= g_o).
  try {
    (void)solve_control_gap(std::vector<double>{g_o}, g_o, 5.0);
    FAIL() << "a single contact at g_o cannot be a flat joint";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no flat joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)solve_control_gap(tied, g_o, -0.1), std::invalid_argument);
  EXPECT_THROW((void)solve_control_gap(std::vector<double>{0.0, NAN}, g_o, 0.1),
               std::invalid_argument);
  EXPECT_THROW((void)count_hybrid(tied, 2.0, g_o), std::invalid_argument);  // g_c > g_o
}

TEST(HybridAssignment, CountHybridAppliesTheBoundaryRule) {
  // g < g_c -> FJ; g_c <= g <= g_o -> LM (both ends inclusive); g > g_o -> none.
  const std::vector<double> gaps = {-1.0, 0.0, 0.5, 1.0, 1.0000001};
  const HybridCounts c = count_hybrid(gaps, 0.0, 1.0);
  EXPECT_EQ(c.flat_joint, 1u);
  EXPECT_EQ(c.linear, 3u);
  EXPECT_EQ(c.none, 1u);
  EXPECT_DOUBLE_EQ(c.lm_to_fj_ratio(), 3.0);
  EXPECT_TRUE(std::isinf(count_hybrid(gaps, -2.0, 1.0).lm_to_fj_ratio()));
  EXPECT_EQ(classify_hybrid(0.0, 0.0, 1.0), HybridModel::linear);
}

}  // namespace
}  // namespace creepdem::dem
