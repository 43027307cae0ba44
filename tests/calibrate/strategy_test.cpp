// Acceptance on the noisy synthetic model: staged, newton and joint strategies bring E and
// sigma_peak within 1 % and the LM ratio within 0.5 points in at most 60 evaluations, on two
// problems with different targets and the same settings. Responses are checked directly, not
// through the result's own flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

using testing::kProblemA;
using testing::kProblemB;
using testing::TargetValues;

void expect_meets_acceptance(const CalibrationResult& r, const TargetValues& t, const char* label) {
  std::printf(
      "[%s] converged=%d evaluations_to_converge=%zu (noise %zu) total=%zu E=%.5g sigma=%.5g "
      "ratio=%.5f  %s\n",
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
  const auto r =
      run_calibration(testing::tied_problem(kProblemA), model, testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemA, ("A " + GetParam()).c_str());
}

TEST_P(Strategies, ProblemBConverges) {
  SyntheticRockModel model;
  const auto r =
      run_calibration(testing::tied_problem(kProblemB), model, testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemB, ("B " + GetParam()).c_str());
}

TEST_P(Strategies, ExtraTargetFreesBothStrengths) {
  SyntheticRockModel model;
  // sigma_t = 4 MPa gives this macroscopic tensile strength at the B ratio (closed form of the
  // model).
  const double tensile_macro = 0.7 * 4e6 * (1.0 - 0.5 * kProblemB.lm_to_fj_ratio);
  const auto r = run_calibration(testing::extra_target_problem(kProblemB, tensile_macro), model,
                                 testing::quiet_options(GetParam()));
  expect_meets_acceptance(r, kProblemB, ("B+tensile " + GetParam()).c_str());
  EXPECT_LE(std::abs(r.responses.at("tensile_strength_macro") / tensile_macro - 1.0), 0.01);
  for (const auto& m : r.identifiability.messages)
    std::printf("  identifiability: %s\n", m.c_str());
  EXPECT_TRUE(r.identifiability.identifiable);
}

INSTANTIATE_TEST_SUITE_P(CalibrateStrategy, Strategies,
                         ::testing::Values("staged", "newton", "joint"));

// Options that spend the budget on an estimate: one evaluation left for a single staged sweep,
// no identifiability.
CalibrationOptions estimate_only(std::size_t noise_seeds, std::size_t roughness_probes) {
  auto o = testing::quiet_options("staged");
  o.noise_seeds = noise_seeds;
  o.roughness_probes = roughness_probes;
  o.max_evaluations = std::max<std::size_t>(noise_seeds, 1) + roughness_probes + 1;
  o.identifiability = false;
  o.staged.max_sweeps = 1;
  return o;
}

TEST(CalibrateStrategy, NoiseEstimateMatchesTheModelsNoise) {
  SyntheticRockModel model;  // 1 % relative noise by construction
  const auto o = estimate_only(16, 0);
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

// The synthetic model's rough part (0.4 of its noise, hashed from every parameter bit) has a
// relative standard deviation of noise * 0.4 / sqrt(0.88) of the response; its smooth wobble and
// trend cannot move within a 1e-4 unit step. So the probe must find that value, which the
// result states relative to the target: times response(start) / target.
TEST(CalibrateStrategy, RoughnessProbeMeasuresTheRoughPartOfTheResponse) {
  SyntheticRockModel model;
  const auto o = estimate_only(0, 48);
  const auto r = run_calibration(testing::tied_problem(kProblemA), model, o);
  ASSERT_TRUE(r.roughness.estimated);
  EXPECT_EQ(r.roughness_evaluations, 49u);  // the start and 48 probes
  EXPECT_EQ(r.roughness.points, 49u);
  ASSERT_EQ(r.trace.at(0).stage, "roughness");
  const auto start = model.smooth(r.trace.at(0).parameters);
  const double rough = 0.01 * 0.4 / std::sqrt(0.88);
  const double exact_e = rough * start.at("youngs_modulus") / kProblemA.youngs_modulus;
  const double exact_s = rough * start.at("peak_stress") / kProblemA.peak_stress;
  const double e = r.roughness.relative.at("youngs_modulus"),
               s = r.roughness.relative.at("peak_stress");
  std::printf("roughness: E %.5f (exact %.5f) sigma %.5f (exact %.5f)\n", e, exact_e, s, exact_s);
  // A 49-point standard deviation is within +-30 % of the truth at 3 sigma.
  EXPECT_GT(e, 0.7 * exact_e);
  EXPECT_LT(e, 1.3 * exact_e);
  EXPECT_GT(s, 0.7 * exact_s);
  EXPECT_LT(s, 1.3 * exact_s);
}

// A band tighter than the roughness (0.1 % against 0.3-0.5 %) is not met in 60 evaluations; the
// probe widens it to 2x the measured roughness, notes it, and the calibration then converges.
TEST(CalibrateStrategy, RoughnessProbeWidensABandTighterThanTheRoughness) {
  SyntheticRockModel model;
  auto problem = testing::tied_problem(kProblemA);
  problem.targets[0].tolerance = 0.001 * kProblemA.youngs_modulus;
  problem.targets[1].tolerance = 0.001 * kProblemA.peak_stress;
  auto o = testing::quiet_options("newton");
  o.noise_seeds = 0;
  const auto without = run_calibration(problem, model, o);
  std::printf("without the probe: converged=%d after %zu evaluations: %s\n", without.converged,
              without.evaluations_to_converge, without.termination.c_str());
  EXPECT_FALSE(without.converged);  // the band is below what one packing can resolve
  o.roughness_probes = 8;
  const auto r = run_calibration(problem, model, o);
  std::printf("with it: converged=%d after %zu evaluations\n", r.converged,
              r.evaluations_to_converge);
  ASSERT_TRUE(r.roughness.estimated);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& f = r.fits[i];
    const double want = 2.0 * r.roughness.relative.at(f.name) * f.target;
    EXPECT_NEAR(f.tolerance, want, 1e-9 * want) << f.name;
    EXPECT_GT(f.tolerance, 0.002 * f.target) << f.name;  // wider than the study's band
  }
  std::size_t raised = 0;
  for (const auto& n : r.notes)
    raised += n.find("roughness on the calibration specimen") != std::string::npos;
  EXPECT_EQ(raised, 2u);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LE(std::abs(r.responses.at("youngs_modulus") / kProblemA.youngs_modulus - 1.0),
            r.fits[0].tolerance / r.fits[0].target);
  EXPECT_LE(std::abs(r.responses.at("peak_stress") / kProblemA.peak_stress - 1.0),
            r.fits[1].tolerance / r.fits[1].target);
}

TEST_P(Strategies, InfeasiblePointsAreSteppedAround) {
  SyntheticRockSettings s;
  s.collapse_above_gap = 2.4e-5;  // just above the start (2e-5): the first probe and stencil hit it
  SyntheticRockModel model(s);
  const auto r =
      run_calibration(testing::tied_problem(kProblemB), model, testing::quiet_options(GetParam()));
  std::size_t infeasible = 0;
  for (const auto& t : r.trace) infeasible += t.evaluation.feasible ? 0 : 1;
  std::printf("infeasible evaluations: %zu\n", infeasible);
  EXPECT_GT(infeasible, 0u);
  expect_meets_acceptance(r, kProblemB, ("B collapsing region " + GetParam()).c_str());
}

}  // namespace
}  // namespace creepdem::calibrate
