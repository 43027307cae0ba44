// Acceptance on the noisy synthetic model: staged, newton and joint strategies bring E and sigma_peak
// within 1 % and the LM ratio within 0.5 points in at most 60 evaluations, on two problems
// with different targets and the same settings. Responses are checked directly, not through
// the result's own flags.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

using testing::kProblemA;
using testing::kProblemB;
using testing::TargetValues;

void expect_meets_acceptance(const CalibrationResult& r, const TargetValues& t, const char* label) {
  std::printf("[%s] converged=%d evaluations_to_converge=%zu (noise %zu) total=%zu E=%.5g sigma=%.5g ratio=%.5f  %s\n",
              label, r.converged, r.evaluations_to_converge, r.noise_evaluations, r.evaluations,
              r.responses.at("youngs_modulus"), r.responses.at("peak_stress"),
              r.responses.at("lm_to_fj_ratio"), r.termination.c_str());
  EXPECT_TRUE(r.converged) << label;
  EXPECT_LE(r.evaluations_to_converge, 60u) << label;
  EXPECT_LE(std::abs(r.responses.at("youngs_modulus") / t.youngs_modulus - 1.0), 0.01) << label;
  EXPECT_LE(std::abs(r.responses.at("peak_stress") / t.peak_stress - 1.0), 0.01) << label;
  EXPECT_LE(std::abs(r.responses.at("lm_to_fj_ratio") - t.lm_to_fj_ratio), 0.005) << label;
}

class Strategies : public ::testing::TestWithParam<std::string> {};

TEST_P(Strategies, ProblemAConverges) {
  SyntheticRockModel model;
  const auto r = run_calibration(testing::tied_problem(kProblemA), model, testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemA, ("A " + GetParam()).c_str());
}

TEST_P(Strategies, ProblemBConverges) {
  SyntheticRockModel model;
  const auto r = run_calibration(testing::tied_problem(kProblemB), model, testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemB, ("B " + GetParam()).c_str());
}

TEST_P(Strategies, ExtraTargetFreesBothStrengths) {
  SyntheticRockModel model;
  // sigma_t = 4 MPa gives this macroscopic tensile strength at the B ratio (closed form of the model).
  const double tensile_macro = 0.7 * 4e6 * (1.0 - 0.5 * kProblemB.lm_to_fj_ratio);
  const auto r = run_calibration(testing::extra_target_problem(kProblemB, tensile_macro), model,
                                 testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemB, ("B+tensile " + GetParam()).c_str());
  EXPECT_LE(std::abs(r.responses.at("tensile_strength_macro") / tensile_macro - 1.0), 0.01);
  for (const auto& m : r.identifiability.messages) std::printf("  identifiability: %s\n", m.c_str());
  EXPECT_TRUE(r.identifiability.identifiable);
}

INSTANTIATE_TEST_SUITE_P(CalibrateStrategy, Strategies, ::testing::Values("staged", "newton", "joint"));

TEST(CalibrateStrategy, NoiseEstimateMatchesTheModelsNoise) {
  SyntheticRockModel model;  // 1 % relative noise by construction
  auto o = testing::quiet_options("staged");
  o.noise_seeds = 16;
  o.max_evaluations = 17;
  o.identifiability = false;
  o.staged.max_sweeps = 1;
  const auto r = run_calibration(testing::tied_problem(kProblemA), model, o);
  ASSERT_TRUE(r.noise.estimated);
  EXPECT_EQ(r.noise.seeds.size(), 16u);
  // A 16-sample standard deviation is within about +-35 % of the truth at 2 sigma.
  const double rel_e = r.noise.std_dev.at("youngs_modulus") / r.noise.mean.at("youngs_modulus");
  const double rel_s = r.noise.std_dev.at("peak_stress") / r.noise.mean.at("peak_stress");
  std::printf("noise: E %.4f sigma %.4f ratio %.5f resolution %.3g\n", rel_e, rel_s,
              r.noise.std_dev.at("lm_to_fj_ratio"), r.noise.misfit_resolution);
  EXPECT_GT(rel_e, 0.0065);
  EXPECT_LT(rel_e, 0.0135);
  EXPECT_GT(rel_s, 0.0065);
  EXPECT_LT(rel_s, 0.0135);
  EXPECT_GT(r.noise.std_dev.at("lm_to_fj_ratio"), 0.0013);
  EXPECT_LT(r.noise.std_dev.at("lm_to_fj_ratio"), 0.0027);
}

TEST_P(Strategies, InfeasiblePointsAreSteppedAround) {
  SyntheticRockSettings s;
  s.collapse_above_gap = 2.4e-5;  // just above the start (2e-5): the first probe and stencil hit it
  SyntheticRockModel model(s);
  const auto r = run_calibration(testing::tied_problem(kProblemB), model, testing::quiet_options(GetParam()));
  std::size_t infeasible = 0;
  for (const auto& t : r.trace) infeasible += t.evaluation.feasible ? 0 : 1;
  std::printf("infeasible evaluations: %zu\n", infeasible);
  EXPECT_GT(infeasible, 0u);
  expect_meets_acceptance(r, kProblemB, ("B collapsing region " + GetParam()).c_str());
}

}  // namespace
}  // namespace creepdem::calibrate
