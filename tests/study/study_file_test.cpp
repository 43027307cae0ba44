// Study files: every shipped study validates; violations name file:line:column, key, value and
// constraint; all of them are reported at once; unknown keys are rejected.
#include <gtest/gtest.h>

#include <filesystem>

#include "helpers.hpp"
#include "study/study_file.hpp"

using namespace creepdem::study;
using creepdem::study::testing::read_text;
using creepdem::study::testing::replace;

namespace {

std::vector<std::string> errors_of(const std::string& text) {
  try {
    (void)parse_study(text, "bad.toml", "studies");
  } catch (const StudyError& e) {
    return e.messages();
  }
  return {};
}

int line_of(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  return static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(p), '\n')) + 1;
}

}  // namespace

TEST(StudyFile, EveryShippedStudyValidates) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("studies")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    const Study s = load_study(e.path().string());
    EXPECT_FALSE(s.name.empty());
    EXPECT_GT(s.sample.width, 0.0);
    EXPECT_FALSE(s.test.stages.empty() && !s.test.continue_to_failure);
    ++n;
  }
  EXPECT_GE(n, 4);  // sample1, sample2, quick, lm0
}

TEST(StudyFile, UnitsAreConvertedToSi) {
  const Study s = load_study("studies/quick.toml");
  EXPECT_DOUBLE_EQ(s.sample.width, 20.0e-3);
  EXPECT_DOUBLE_EQ(s.contacts.linear.effective_modulus, 34.15e9);
  EXPECT_DOUBLE_EQ(s.contacts.flat_joint.cohesion, 49.48e6);
  // The shipped reading of the seed's Table 4: phi_b = 0 (PFC fj_fa default), ball friction 30 deg.
  EXPECT_EQ(s.contacts.flat_joint.friction_angle, 0.0);
  EXPECT_DOUBLE_EQ(s.contacts.friction.mu_max, 0.577);
  std::string t = read_text("studies/quick.toml");
  replace(t, "friction_angle_deg = 0 ", "friction_angle_deg = 30 ");
  EXPECT_NEAR(parse_study(t, "phi30.toml", "studies").contacts.flat_joint.friction_angle,
              30.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.test.stages.at(0).lab_duration, 100.0 * 3600.0);
  EXPECT_DOUBLE_EQ(s.genesis.isotropic_stress, 0.363e6);
  EXPECT_DOUBLE_EQ(s.contacts.friction.eyring.jump_distance, 0.3e-9);
}

TEST(StudyFile, ScheduleFileSuppliesTheStages) {
  const Study s = load_study("studies/sample1.toml");
  ASSERT_EQ(s.test.stages.size(), 11u);
  EXPECT_DOUBLE_EQ(s.test.stages[0].stress, 3.3e6);
  EXPECT_DOUBLE_EQ(s.test.stages[0].lab_duration, 43120.0);
  EXPECT_TRUE(s.test.stages.back().ends_in_failure);
}

TEST(StudyFile, BadValueNamesFileLineKeyValueAndConstraint) {
  std::string t = read_text("studies/quick.toml");
  replace(t, "cohesion_MPa = 49.48", "cohesion_MPa = -3");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  const std::string expect = "bad.toml:" + std::to_string(line_of(t, "cohesion_MPa = -3")) + ":";
  EXPECT_EQ(errs[0].rfind(expect, 0), 0u) << errs[0];
  EXPECT_NE(errs[0].find("contacts.flat_joint.cohesion_MPa"), std::string::npos) << errs[0];
  EXPECT_NE(errs[0].find("-3"), std::string::npos) << errs[0];
  EXPECT_NE(errs[0].find(">= 0"), std::string::npos) << errs[0];
}

TEST(StudyFile, AllViolationsAreReportedAtOnce) {
  std::string t = read_text("studies/quick.toml");
  replace(t, "radius_ratio = 1.5", "radius_ratio = 0.5");
  replace(t, "law = \"rpt_creep\"", "law = \"coulomb\"");
  replace(t, "[output]", "[output]\nsample_interval_dems = 1");
  const auto errs = errors_of(t);
  std::string all;
  for (const auto& e : errs) all += e + "\n";
  EXPECT_NE(all.find("sample.radius_ratio' = 0.5"), std::string::npos) << all;
  EXPECT_NE(all.find("contacts.friction.law' = 'coulomb': must be one of constant"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("output.sample_interval_dems' is not part of the schema"), std::string::npos)
      << all;
  EXPECT_NE(all.find("bad.toml:" + std::to_string(line_of(t, "sample_interval_dems")) + ":"),
            std::string::npos)
      << all;
}

TEST(StudyFile, MissingPhysicsKeyHasNoDefault) {
  std::string t = read_text("studies/quick.toml");
  replace(t, "density_kg_per_m3 = 2737", "");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("sample.density_kg_per_m3' is missing"), std::string::npos) << errs[0];
}

TEST(StudyFile, ExactlyOneOfControlGapAndRatio) {
  std::string t = read_text("studies/quick.toml");
  replace(t, "target_lm_to_fj_ratio = 0.1751",
          "target_lm_to_fj_ratio = 0.1751\ncontrol_gap_mm = -0.001");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("exactly one of control_gap_mm and target_lm_to_fj_ratio"),
            std::string::npos);
}

TEST(StudyFile, SyntaxErrorHasPosition) {
  const auto errs = errors_of("schema_version = 1\nname = \"x\nseed = 3\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].rfind("bad.toml:2:", 0), 0u) << errs[0];
}

TEST(StudyFile, PackingModulusIsOptionalAndPositive) {
  std::string t = read_text("studies/quick.toml");
  EXPECT_FALSE(parse_study(t, "quick.toml", "studies").genesis.packing_modulus.has_value());
  std::string u = t;
  replace(u, "installation_gap_mm = 0.0", "packing_modulus_GPa = 20\ninstallation_gap_mm = 0.0");
  EXPECT_DOUBLE_EQ(*parse_study(u, "quick.toml", "studies").genesis.packing_modulus, 20e9);
  replace(t, "installation_gap_mm = 0.0", "packing_modulus_GPa = -1\ninstallation_gap_mm = 0.0");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("packing_modulus_GPa"), std::string::npos) << errs[0];
}

TEST(StudyFile, StressFreeLinearContactsIsAnOptionalBoolean) {
  std::string t = read_text("studies/quick.toml");
  EXPECT_FALSE(parse_study(t, "quick.toml", "studies").genesis.stress_free_linear_contacts);
  std::string u = t;
  replace(u, "installation_gap_mm = 0.0",
          "stress_free_linear_contacts = true\ninstallation_gap_mm = 0.0");
  EXPECT_TRUE(parse_study(u, "quick.toml", "studies").genesis.stress_free_linear_contacts);
  replace(t, "installation_gap_mm = 0.0",
          "stress_free_linear_contacts = 1\ninstallation_gap_mm = 0.0");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(
      errs[0].find("bad.toml:" + std::to_string(line_of(t, "stress_free_linear_contacts")) + ":"),
      std::string::npos)
      << errs[0];
  EXPECT_NE(errs[0].find("stress_free_linear_contacts"), std::string::npos) << errs[0];
  EXPECT_NE(errs[0].find("must be true or false"), std::string::npos) << errs[0];
}

TEST(StudyFile, TimestepFactorIsOptionalInZeroOne) {
  std::string t = read_text("studies/quick.toml");
  EXPECT_EQ(parse_study(t, "quick.toml", "studies").test.timestep_factor, 0.0);  // automatic
  replace(t, "continue_to_failure = false", "continue_to_failure = false\ntimestep_factor = 1.5");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("test.timestep_factor"), std::string::npos) << errs[0];
  EXPECT_NE(errs[0].find("1.5"), std::string::npos) << errs[0];
}

TEST(StudyFile, TestLocalDampingIsOptionalInZeroPoint99) {
  std::string t = read_text("studies/quick.toml");
  EXPECT_LT(parse_study(t, "quick.toml", "studies").test.local_damping, 0.0);  // the engine's
  std::string u = t;
  replace(u, "continue_to_failure = false", "continue_to_failure = false\nlocal_damping = 0.9");
  EXPECT_DOUBLE_EQ(parse_study(u, "quick.toml", "studies").test.local_damping, 0.9);
  replace(t, "continue_to_failure = false", "continue_to_failure = false\nlocal_damping = 1.0");
  const auto errs = errors_of(t);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].find("test.local_damping"), std::string::npos) << errs[0];
}

// The generated studies of docs/secondary_creep.md (scripts/secondary_creep_studies.sh).
TEST(StudyFile, SecondaryCreepStudiesValidate) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("studies/secondary")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    (void)load_study(e.path().string());
    ++n;
  }
  EXPECT_EQ(n, 21);  // 16 flat-joint and 5 viscous-bond studies
}
