// The [calibration] table of a study: bad input is reported (file:line, key, value,
// constraint), all at once, before any DEM run; the sample studies' tables are valid.
#include <gtest/gtest.h>

#include <omp.h>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "calibrate/dem/calibration_file.hpp"
#include "calibrate/dem/dem_model.hpp"
#include "study/study_file.hpp"

using namespace creepdem::calibrate;

namespace {
std::string errors_of(const std::string& text) {
  try {
    (void)dem::read_calibration(text, "t.toml");
  } catch (const dem::CalibrationFileError& e) {
    return e.what();
  }
  return "";
}
std::string read(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(CalibrationFile, ReadsAndConvertsToSi) {
  const auto f = dem::read_calibration(R"(
[calibration]
strategy = "joint"
max_evaluations = 40
noise_tolerance_factor = 0
[calibration.targets]
youngs_modulus_GPa = 37.23
peak_stress_MPa = 36.3
[calibration.parameters.effective_modulus_GPa]
initial = 34.15
lower = 10
upper = 80
[calibration.parameters.control_gap_mm]
initial = -0.03
lower = -0.06
upper = 0.01
)",
                                       "t.toml");
  EXPECT_EQ(f.options.strategy, "joint");
  EXPECT_EQ(f.options.max_evaluations, 40u);
  EXPECT_EQ(f.options.noise_tolerance_factor, 0.0);
  ASSERT_EQ(f.problem.targets.size(), 2u);
  ASSERT_EQ(f.problem.parameters.size(), 2u);
  auto target = [&](const std::string& n) {
    for (const auto& t : f.problem.targets)
      if (t.name == n) return t;
    return TargetSpec{};
  };
  auto param = [&](const std::string& n) {
    for (const auto& p : f.problem.parameters)
      if (p.name == n) return p;
    return ParameterSpec{};
  };
  EXPECT_DOUBLE_EQ(target("youngs_modulus").value, 37.23e9);
  EXPECT_DOUBLE_EQ(target("peak_stress").value, 36.3e6);
  EXPECT_DOUBLE_EQ(param("effective_modulus").upper, 80e9);
  EXPECT_TRUE(param("effective_modulus").log_scale);
  EXPECT_DOUBLE_EQ(param("control_gap").lower, -0.06e-3);
  EXPECT_FALSE(param("control_gap").log_scale);  // signed: a gap may be an overlap
}

TEST(CalibrationFile, BadInputIsReportedAllAtOnceWithLines) {
  const std::string e = errors_of(R"(
[calibration]
strategy = "simplex"
[calibration.targets]
youngs_modulus_GPa = -3
porosity = 0.1
[calibration.parameters.effective_modulus_GPa]
initial = 30
lower = -5
upper = 80
[calibration.parameters.cohesion_MPa]
initial = 50
lower = 90
upper = 60
[calibration.parameters.friction_deg]
initial = 30
)");
  EXPECT_NE(
      e.find("t.toml:3: key 'calibration.strategy' must be one of staged, newton, joint, nlopt"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:5: target 'calibration.targets.youngs_modulus_GPa' = -3: must be > 0"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("unknown target 'calibration.targets.porosity'"), std::string::npos) << e;
  EXPECT_NE(e.find("'calibration.parameters.effective_modulus_GPa.lower' = -5: must be >= 0"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("'calibration.parameters.cohesion_MPa.lower' = 90 > 'upper' = 60"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("unknown parameter 'calibration.parameters.friction_deg'"), std::string::npos)
      << e;
}

// TOML spells nan and inf: every one in bounds, targets, tolerances and ties is named by line.
TEST(CalibrationFile, NonFiniteNumbersAreErrorsWithFileLineAndKey) {
  const std::string e = errors_of(R"(
[calibration]
[calibration.targets]
youngs_modulus_GPa = inf
[calibration.tolerances]
youngs_modulus_percent = nan
[calibration.parameters.effective_modulus_GPa]
initial = 30
lower = nan
upper = +inf
[calibration.parameters.cohesion_MPa]
initial = -inf
lower = 1
upper = 60
[calibration.ties]
tensile_strength_per_cohesion = nan
)");
  EXPECT_NE(
      e.find(
          "t.toml:4: key 'calibration.targets.youngs_modulus_GPa' = inf: must be a finite number"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:6: key 'calibration.tolerances.youngs_modulus_percent' = nan: must be a "
                   "finite number"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:9: key 'calibration.parameters.effective_modulus_GPa.lower' = nan: must "
                   "be a finite number"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:10: key 'calibration.parameters.effective_modulus_GPa.upper' = inf: "
                   "must be a finite number"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:12: key 'calibration.parameters.cohesion_MPa.initial' = -inf: must be a "
                   "finite number"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:16: key 'calibration.ties.tensile_strength_per_cohesion' = nan: must be "
                   "a finite number"),
            std::string::npos)
      << e;
}

TEST(CalibrationFile, MissingTablesAreNamed) {
  EXPECT_NE(errors_of("name = 'x'\n").find("no [calibration] table"), std::string::npos);
  const std::string e = errors_of("[calibration]\nworkers = 0\n");
  EXPECT_NE(e.find("[calibration.targets] is required"), std::string::npos) << e;
  EXPECT_NE(e.find("[calibration.parameters.*] is required"), std::string::npos) << e;
  EXPECT_NE(e.find("t.toml:2: key 'calibration.workers' must be an integer >= 1"),
            std::string::npos)
      << e;
}

TEST(CalibrationFile, SampleStudiesAreValid) {
  for (const char* p : {"studies/sample1.toml", "studies/sample2.toml"}) {
    const auto f = dem::read_calibration(read(p), p);
    EXPECT_EQ(f.problem.targets.size(), 2u) << p;
    EXPECT_EQ(f.problem.ties.size(), 1u) << p;
  }
}

TEST(CalibrationFile, NoiseToleranceFactorMustBeNonNegative) {
  const std::string e = errors_of(R"(
[calibration]
noise_tolerance_factor = -1
[calibration.targets]
peak_stress_MPa = 36.3
[calibration.parameters.cohesion_MPa]
initial = 49
lower = 5
upper = 150
)");
  EXPECT_NE(e.find("t.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("noise_tolerance_factor"), std::string::npos) << e;
}

// [calibration.tolerances] replaces a target's default 1 % by a percent of its value; every
// misuse is named with its line.
TEST(CalibrationFile, TolerancesArePercentOfTheirTarget) {
  const auto f = dem::read_calibration(R"(
[calibration]
[calibration.targets]
youngs_modulus_GPa = 26.54
peak_stress_MPa = 31.35
[calibration.tolerances]
peak_stress_percent = 2
[calibration.parameters.cohesion_MPa]
initial = 45
lower = 5
upper = 150
)",
                                       "t.toml");
  for (const auto& t : f.problem.targets) {
    if (t.name == "peak_stress") {
      EXPECT_DOUBLE_EQ(t.tolerance, 0.02 * 31.35e6);
    } else {
      EXPECT_EQ(t.tolerance, 0.0) << t.name;  // default: 1 % of scale
    }
  }
  const std::string e = errors_of(R"(
[calibration]
[calibration.targets]
peak_stress_MPa = 31.35
[calibration.tolerances]
peak_stress_percent = 0
youngs_modulus_percent = 2
lm_to_fj_ratio_percent = 1
[calibration.parameters.cohesion_MPa]
initial = 45
lower = 5
upper = 150
)");
  EXPECT_NE(
      e.find("t.toml:6: key 'calibration.tolerances.peak_stress_percent' = 0: must be in (0, 50]"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:7: key 'calibration.tolerances.youngs_modulus_percent': its target "
                   "'youngs_modulus' is not in [calibration.targets]"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:8: unknown key 'calibration.tolerances.lm_to_fj_ratio_percent'"),
            std::string::npos)
      << e;
}

// The platen-strain E is a target of its own (GPa in the file, Pa inside) with its own band.
TEST(CalibrationFile, PlatenModulusIsATarget) {
  const auto f = dem::read_calibration(R"(
[calibration]
[calibration.targets]
youngs_modulus_platen_GPa = 25.2
peak_stress_MPa = 31.35
[calibration.tolerances]
youngs_modulus_platen_percent = 0.5
[calibration.parameters.effective_modulus_GPa]
initial = 44
lower = 10
upper = 120
)",
                                       "t.toml");
  ASSERT_EQ(f.problem.targets.size(), 2u);
  const auto it =
      std::find_if(f.problem.targets.begin(), f.problem.targets.end(),
                   [](const TargetSpec& t) { return t.name == "youngs_modulus_platen"; });
  ASSERT_NE(it, f.problem.targets.end());
  EXPECT_DOUBLE_EQ(it->value, 25.2e9);
  EXPECT_DOUBLE_EQ(it->tolerance, 0.005 * 25.2e9);
}

// The roughness probe's three keys: read in SI-free units (counts, unit-cube step, factor);
// each misuse names its line, key, value and constraint.
TEST(CalibrationFile, RoughnessProbeKeysAreReadAndChecked) {
  const auto f = dem::read_calibration(R"(
[calibration]
roughness_probes = 6
roughness_step = 2e-4
roughness_tolerance_factor = 1.5
[calibration.targets]
peak_stress_MPa = 31.35
[calibration.parameters.cohesion_MPa]
initial = 45
lower = 5
upper = 150
)",
                                       "t.toml");
  EXPECT_EQ(f.options.roughness_probes, 6u);
  EXPECT_DOUBLE_EQ(f.options.roughness_step, 2e-4);
  EXPECT_DOUBLE_EQ(f.options.roughness_tolerance_factor, 1.5);
  const std::string e = errors_of(R"(
[calibration]
roughness_probes = 1
roughness_step = 0.5
roughness_tolerance_factor = -2
[calibration.targets]
peak_stress_MPa = 31.35
[calibration.parameters.cohesion_MPa]
initial = 45
lower = 5
upper = 150
)");
  EXPECT_NE(
      e.find(
          "t.toml:3: key 'calibration.roughness_probes' must be 0 (no probe) or an integer >= 2"),
      std::string::npos)
      << e;
  EXPECT_NE(
      e.find("t.toml:4: key 'calibration.roughness_step' = 0.5 must be a number in (0, 0.01]"),
      std::string::npos)
      << e;
  EXPECT_NE(
      e.find("t.toml:5: key 'calibration.roughness_tolerance_factor' = -2 must be a number >= 0"),
      std::string::npos)
      << e;
}

// Thread share of the DEM model (no DEM run): a lone evaluation gets every core, side-by-side
// evaluations split them, MPI ranks (never told) and an explicit --threads keep their count.
TEST(DemUcsModelThreads, CoresAreSharedAmongConcurrentEvaluations) {
  const creepdem::study::Study q = creepdem::study::load_study("studies/quick.toml");
  omp_set_num_threads(4);  // OpenMP's default as the model sees it (ctest sets 1)
  dem::DemUcsModel autom(q, "unused", 0);
  EXPECT_EQ(autom.threads_per_evaluation(), 1);  // not told: one (MPI ranks)
  autom.set_concurrent_evaluations(1);
  EXPECT_EQ(autom.threads_per_evaluation(), 4);
  autom.set_concurrent_evaluations(2);
  EXPECT_EQ(autom.threads_per_evaluation(), 2);
  autom.set_concurrent_evaluations(3);
  EXPECT_EQ(autom.threads_per_evaluation(), 1);
  autom.set_concurrent_evaluations(16);
  EXPECT_EQ(autom.threads_per_evaluation(), 1);
  dem::DemUcsModel fixed(q, "unused", 3);
  fixed.set_concurrent_evaluations(1);
  EXPECT_EQ(fixed.threads_per_evaluation(), 3);
  omp_set_num_threads(1);
}
