// Problem and option validation: every violation at once, naming key, value and constraint,
// and no model evaluation before the problem is valid.
#include <gtest/gtest.h>

#include "calibrate/errors.hpp"
#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

using testing::CountingModel;
using testing::kProblemA;

std::string error_of(const CalibrationProblem& p, Model& m, const CalibrationOptions& o) {
  try {
    (void)run_calibration(p, m, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(CalibrateValidation, ValidProblemHasNoErrors) {
  SyntheticRockModel model;
  EXPECT_TRUE(
      testing::tied_problem(kProblemA).validate(model.parameters(), model.responses()).empty());
}

TEST(CalibrateValidation, ReportsEveryViolationBeforeAnyEvaluation) {
  SyntheticRockModel inner;
  CountingModel model(inner);
  CalibrationProblem p = testing::tied_problem(kProblemA);
  p.parameters.push_back({"friction_angle", 30.0, 0.0, 45.0, true, false});  // unknown
  p.parameters[1].lower = -5e6;    // cohesion below zero (and then log_scale with lower <= 0)
  p.parameters[0].lower = 3e11;    // lower > upper (2e11) and initial below lower
  p.parameters[3].initial = 2e-4;  // outside [0, 1e-4]
  p.targets[1].weight = 0.0;
  p.targets.erase(p.targets.begin());  // youngs_modulus missing
  p.targets.push_back({"porosity", 0.1, 1.0, 0.0, 0.0});

  const std::string msg = error_of(p, model, testing::quiet_options("staged"));
  EXPECT_EQ(model.calls.load(), 0u);
  for (const char* expected : {
           "parameters.friction_angle: unknown parameter",
           "parameters.cohesion.lower = -5e+06 violates lower >= 0",
           "parameters.cohesion.lower = -5e+06 violates lower > 0 required by log_scale",
           "parameters.effective_modulus.lower = 3e+11 violates lower <= upper = 2e+11",
           "parameters.effective_modulus.initial = 3e+10 violates lower <= initial <= upper",
           "parameters.control_gap.initial = 0.0002 violates lower <= initial <= upper = [0, "
           "0.0001]",
           "targets.peak_stress.weight = 0 violates 0 < weight < inf",
           "targets.youngs_modulus: missing (required by the study)",
           "targets.porosity: unknown target",
       })
    EXPECT_NE(msg.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << msg;
  EXPECT_NE(msg.find("(9 errors)"), std::string::npos) << msg;
}

TEST(CalibrateValidation, ZeroTargetNeedsAScaleAndTiesAreChecked) {
  SyntheticRockModel model;
  CalibrationProblem p = testing::tied_problem(kProblemA);
  p.targets[2].value = 0.0;
  p.targets[2].scale = 0.0;
  p.ties[0].ratio = -1.0;
  p.ties.push_back({"control_gap", "nothing", 1.0});
  const auto e = p.validate(model.parameters(), model.responses());
  auto has = [&](const std::string& s) {
    for (const auto& x : e)
      if (x.find(s) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("targets.lm_to_fj_ratio.scale = 0 with value = 0"));
  EXPECT_TRUE(has("ties.tensile_strength.ratio = -1 violates 0 < ratio < inf"));
  EXPECT_TRUE(has("ties.control_gap.reference = 'nothing' is not a parameter of the problem"));
  EXPECT_TRUE(has("parameters.control_gap.free = true conflicts with a tie"));
}

TEST(CalibrateValidation, OptionsAreCheckedBeforeAnyEvaluation) {
  SyntheticRockModel inner;
  CountingModel model(inner);
  auto o = testing::quiet_options("nlopt");
  o.nlopt.algorithm = "newton";
  const std::string msg = error_of(testing::tied_problem(kProblemA), model, o);
  EXPECT_NE(msg.find("nlopt.algorithm = 'newton' is unknown (known: bobyqa, cobyla, neldermead, "
                     "sbplx, crs2_lm, esch, isres)"),
            std::string::npos)
      << msg;
  o = testing::quiet_options("staged");
  o.staged.stages = {{"cohesion", "peak_stress"}};
  const std::string msg3 = error_of(testing::tied_problem(kProblemA), model, o);
  EXPECT_NE(msg3.find("staged: target 'youngs_modulus' has no stage"), std::string::npos) << msg3;
  EXPECT_EQ(model.calls.load(), 0u);
  // The default stages pair the extra target with tensile_strength: valid, so it runs.
  o.staged.stages.clear();
  const std::string msg2 = error_of(testing::extra_target_problem(kProblemA, 2e6), model, o);
  EXPECT_TRUE(msg2.empty()) << msg2;
  EXPECT_GT(model.calls.load(), 0u);
  // The roughness probe's options, on a model that must not be called.
  CountingModel fresh(inner);
  o = testing::quiet_options("newton");
  o.noise_seeds = 4;
  o.max_evaluations = 20;
  o.roughness_probes = 16;  // 16 + 4 leaves nothing for the optimiser
  o.roughness_step = 0.02;
  o.roughness_tolerance_factor = -1;
  const std::string msg4 = error_of(testing::tied_problem(kProblemA), fresh, o);
  EXPECT_NE(msg4.find("calibration.roughness_probes = 16 violates roughness_probes + "
                      "max(noise_seeds, 1) < max_evaluations = 20"),
            std::string::npos)
      << msg4;
  EXPECT_NE(msg4.find("calibration.roughness_step = 0.02 violates 0 < step <= 0.01"),
            std::string::npos)
      << msg4;
  EXPECT_NE(msg4.find("calibration.roughness_tolerance_factor = -1 violates >= 0"),
            std::string::npos)
      << msg4;
  o.roughness_probes = 1;
  o.roughness_step = 1e-4;
  o.roughness_tolerance_factor = 2;
  const std::string msg5 = error_of(testing::tied_problem(kProblemA), fresh, o);
  EXPECT_NE(msg5.find("calibration.roughness_probes = 1 violates 0 (no probe) or >= 2"),
            std::string::npos)
      << msg5;
  EXPECT_EQ(fresh.calls.load(), 0u);
}

// The platen-strain E is paired with E* as the circle's E is; a study that targets both leaves
// one of them without a stage, and that is reported before any evaluation.
TEST(CalibrateValidation, PlatenModulusTargetIsPairedWithEffectiveModulus) {
  auto p = testing::tied_problem(kProblemA);
  p.targets[0].name = "youngs_modulus_platen";
  p.required_targets.clear();
  const ParameterSpace space(p);
  bool paired = false;
  for (const auto& st : default_stages(p, space))
    paired =
        paired || (st.target == "youngs_modulus_platen" && st.parameter == "effective_modulus");
  EXPECT_TRUE(paired);
  p.targets.push_back({"youngs_modulus", kProblemA.youngs_modulus, 1.0, 0.0, 0.0});
  std::string msg;
  for (const auto& e : testing::quiet_options("newton").validate(p, ParameterSpace(p)))
    msg += e + "\n";
  EXPECT_NE(msg.find("staged: target 'youngs_modulus_platen' has no stage"), std::string::npos)
      << msg;
}

TEST(CalibrateValidation, UnitCubeRoundTripAndTies) {
  const CalibrationProblem p = testing::tied_problem(kProblemA);
  const ParameterSpace s(p);
  ASSERT_EQ(s.size(), 3u);
  const auto u = s.initial_unit();
  const auto x = s.full_parameters(u);
  EXPECT_NEAR(x.at("effective_modulus"), 30e9, 30e9 * 1e-14);
  EXPECT_NEAR(x.at("control_gap"), 2e-5, 1e-19);
  EXPECT_DOUBLE_EQ(x.at("tensile_strength"), 0.3 * x.at("cohesion"));
  EXPECT_EQ(s.to_physical(0, 0.0), 1e9);  // bounds map exactly
  EXPECT_EQ(s.to_physical(0, 1.0), 2e11);
  // log scale: the midpoint is the geometric mean
  EXPECT_NEAR(s.to_physical(0, 0.5), std::sqrt(1e9 * 2e11), 1.0);
}

}  // namespace
}  // namespace creepdem::calibrate
