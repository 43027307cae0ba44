// sweep input checks (calibrate/dem/lm_ratio_sweep.hpp, apps/sweep.cpp): every bad input is
// reported, naming key, value and constraint, before any DEM run; the CLI exits non-zero and
// leaves the results folder as it was. No DEM run here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "calibrate/dem/lm_ratio_sweep.hpp"
#include "calibrate/errors.hpp"
#include "study/study_file.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using namespace creepdem;
using namespace creepdem::calibrate::dem;

namespace {

study::Study quick() { return study::load_study("studies/quick.toml"); }

bool has(const std::vector<std::string>& e, const std::string& part) {
  return std::any_of(e.begin(), e.end(),
                     [&](const std::string& m) { return m.find(part) != std::string::npos; });
}

std::string dump(const std::vector<std::string>& e) {
  std::string s;
  for (const auto& m : e) s += m + "\n";
  return s;
}

using creepdem::calibrate::testing::read;
using creepdem::calibrate::testing::temp_dir;

}  // namespace

TEST(SweepInput, DefaultPlanOnQuickIsValid) {
  SweepPlan p;
  p.values = default_ratios();
  EXPECT_TRUE(p.validate(quick()).empty()) << dump(p.validate(quick()));
  const auto spec = p.spec(quick());
  EXPECT_EQ(spec.parameter, "target_lm_to_fj_ratio");
  ASSERT_EQ(spec.values.size(), 5u);
  EXPECT_DOUBLE_EQ(spec.values[3], 0.175);
  ASSERT_EQ(spec.specimen_seeds.size(), 1u);
  EXPECT_EQ(spec.specimen_seeds[0], quick().seed);  // default: the study's specimen
}

TEST(SweepInput, UnitSuffixedKeysConvertToSi) {
  SweepPlan p;
  p.parameter = "cohesion_MPa";
  p.values = {30.0, 45.5};
  ASSERT_TRUE(p.validate(quick()).empty());
  const auto spec = p.spec(quick());
  EXPECT_EQ(spec.parameter, "cohesion");
  EXPECT_DOUBLE_EQ(spec.values[1], 45.5e6);
  p.parameter = "control_gap_mm";
  p.values = {-0.002};  // a negative gap is an overlap: allowed
  EXPECT_TRUE(p.validate(quick()).empty());
  EXPECT_DOUBLE_EQ(p.spec(quick()).values[0], -2e-6);
}

TEST(SweepInput, EveryViolationNamesKeyValueAndConstraint) {
  SweepPlan p;
  p.values = {0.0, -0.05, 0.1, 0.1};
  p.curve_stage = 5;
  p.seeds = {3, 3};
  const auto e = p.validate(quick());
  EXPECT_TRUE(has(e, "--values[1] = -0.05: target_lm_to_fj_ratio must be >= 0")) << dump(e);
  EXPECT_TRUE(has(e, "--values[3] = 0.1: duplicate of --values[2]")) << dump(e);
  EXPECT_TRUE(has(e, "--stage = 5: the study has 3 stage(s)")) << dump(e);
  EXPECT_TRUE(has(e, "--seeds[1] = 3: duplicate")) << dump(e);
  EXPECT_EQ(e.size(), 4u) << dump(e);

  SweepPlan u;
  u.parameter = "cohesion";  // without its unit
  u.values = {1.0};
  EXPECT_TRUE(
      has(u.validate(quick()),
          "--parameter = 'cohesion': not a sweepable parameter (one of effective_modulus_GPa"));

  SweepPlan z;
  z.parameter = "effective_modulus_GPa";
  z.values = {0.0, 30.0};
  EXPECT_TRUE(has(z.validate(quick()), "--values[0] = 0: effective_modulus_GPa must be > 0"));

  SweepPlan empty;
  EXPECT_TRUE(has(empty.validate(quick()), "--values: empty value list"));

  SweepPlan ucs;
  ucs.test = SweepTest::ucs;
  ucs.values = {0.1};
  EXPECT_TRUE(has(ucs.validate(quick()), "not available with --test ucs"));

  SweepPlan t;
  t.parameter = "temperature_K";
  t.values = {293.0, -10.0};
  EXPECT_TRUE(has(t.validate(quick()), "--values[1] = -10: temperature_K must be > 0"))
      << dump(t.validate(quick()));
}

TEST(SweepInput, ListReaderNamesTheBadItem) {
  std::vector<std::string> e;
  const auto v = parse_value_list("--values", "0, 0.05,abc,1e-1,", e);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_DOUBLE_EQ(v[3], 0.1);
  EXPECT_TRUE(std::isnan(v[2]));  // keeps the positions of later items
  EXPECT_TRUE(has(e, "--values[2] = 'abc': not a number")) << dump(e);
  EXPECT_TRUE(has(e, "--values[4] = '': not a number")) << dump(e);
  EXPECT_EQ(e.size(), 2u);
  e.clear();
  EXPECT_TRUE(parse_value_list("--values", "  ", e).empty());
  EXPECT_TRUE(e.empty());
  const auto s = parse_seed_list("--seeds", "1,-2,7", e);
  EXPECT_EQ(s, (std::vector<std::uint64_t>{1, 7}));
  EXPECT_TRUE(has(e, "--seeds[1] = '-2': not an integer >= 0")) << dump(e);
}

TEST(SweepInput, RatioZeroMeansControlGapEqualsInstallationGap) {
  const study::Study q = quick();
  CreepModelOptions o;
  o.through_stage = true;
  DemCreepModel m(q, o);
  const study::Study s0 = m.study_for({{"target_lm_to_fj_ratio", 0.0}}, 11);
  EXPECT_FALSE(s0.genesis.target_lm_to_fj.has_value());
  ASSERT_TRUE(s0.genesis.control_gap.has_value());
  EXPECT_EQ(*s0.genesis.control_gap, q.genesis.installation_gap);
  EXPECT_EQ(s0.seed, 11u);
  EXPECT_EQ(s0.test.stages.size(), 1u);  // through stage 1
  EXPECT_FALSE(s0.test.continue_to_failure);
  const study::Study s1 = m.study_for({{"target_lm_to_fj_ratio", 0.1}}, 11);
  EXPECT_FALSE(s1.genesis.control_gap.has_value());
  EXPECT_EQ(s1.genesis.target_lm_to_fj.value_or(-1.0), 0.1);
  const study::Study s2 = m.study_for({{"cohesion", 12e6}}, 11);
  EXPECT_EQ(s2.contacts.flat_joint.cohesion, 12e6);
  EXPECT_EQ(s2.genesis.target_lm_to_fj, q.genesis.target_lm_to_fj);  // untouched
  EXPECT_EQ(m.study_for({{"temperature", 333.0}}, 1).contacts.friction.eyring.temperature, 333.0);
  EXPECT_THROW((void)m.study_for({{"porosity", 0.1}}, 1), creepdem::calibrate::InputError);
  // Every model response but the curve and wall time reaches the summary.
  calibrate::SweepResult r;
  calibrate::SweepRow row;
  row.evaluation.responses = {{"curve.t_norm.00000", 0.0}, {"curve.creep_strain.00000", 0.0},
                              {"curve.t_norm.00001", 0.5}, {"curve.creep_strain.00001", 2e-6},
                              {"wall_seconds", 3.0},       {"creep_strain_stage1", 2e-6}};
  r.rows.push_back(row);
  const CreepCurve c = curve_of(r.rows[0].evaluation);
  EXPECT_EQ(c.t_norm, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(c.creep_strain, (std::vector<double>{0.0, 2e-6}));
  const auto stripped = without_curves(r);
  EXPECT_EQ(stripped.rows[0].evaluation.responses.size(), 1u);
  EXPECT_EQ(stripped.rows[0].evaluation.responses.count("creep_strain_stage1"), 1u);
}

#ifdef SWEEP_EXE
// Bad input through the CLI: exit code 2, the message names the key, and an existing results
// folder is untouched (no DIR.partial either).
TEST(SweepInput, CliRejectsBadInputAndLeavesResultsAlone) {
  const fs::path dir = temp_dir("sweep-cli");
  const fs::path out = dir / "res";
  fs::create_directories(out);
  { std::ofstream(out / "marker.txt") << "previous results\n"; }
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"--parameter porosity --values 0.1", "--parameter = 'porosity': not a sweepable parameter"},
      {"--values ''", "--values: empty value list"},
      {"--values 0,-0.1", "--values[1] = -0.1: target_lm_to_fj_ratio must be >= 0"},
      {"--parameter cohesion_MPa", "--values: required for --parameter cohesion_MPa"},
      {"--stage 9", "--stage = 9: the study has 3 stage(s)"},
      {"--seeds 1,b", "--seeds[1] = 'b': not an integer >= 0"},
      // Valid input, but --out is not an earlier result: refused before any run.
      {"--values 0.1", "is a directory that does not hold a creepdem result"},
  };
  for (const auto& c : cases) {
    const fs::path err = dir / "stderr.txt";
    const std::string cmd = std::string(SWEEP_EXE) + " studies/quick.toml --out " + out.string() +
                            " --cache " + (dir / "cache").string() + " " + c.args + " 2> " +
                            err.string();
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << c.args << ": status " << rc;
    const std::string msg = read(err);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.args << ":\n" << msg;
    EXPECT_EQ(read(out / "marker.txt"), "previous results\n") << c.args;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << c.args;
    EXPECT_FALSE(fs::exists(dir / "cache")) << c.args;
  }
  fs::remove_all(dir);
}
#endif
