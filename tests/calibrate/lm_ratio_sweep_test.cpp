// LM-to-FJ ratio sweep (seed Fig. 8) on the quick specimen, first creep stage only (the
// schedule cut after stage 1: about 4 s per ratio). At phi_B = 1 bonded flat-joint elements do
// not slide, so the creep of the hold comes from the LM contacts alone: none at ratio 0 (g_c =
// g_i), more creep with more LM contacts. Measured on this specimen (docs/calibrate.md, "LM-ratio
// sweep"): 0 % -1.3e-7, 5 % 5.1e-7, 10 % 2.3e-6, 17.5 % 2.5e-6, 25 % 4.0e-6. The thresholds sit
// inside those gaps; the tiny 10 x 20 mm specimen of tests/study/helpers.hpp cannot be used
// (its circle strain drifts by 8e-5 in the hold even without LM contacts).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibrate/dem/lm_ratio_sweep.hpp"
#include "calibrate/executor.hpp"
#include "study/study_file.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using namespace creepdem;
using namespace creepdem::calibrate::dem;

namespace {

using creepdem::calibrate::testing::read;
using creepdem::calibrate::testing::temp_dir;

double get(const calibrate::Evaluation& e, const std::string& k) {
  const auto it = e.responses.find(k);
  return it == e.responses.end() ? NAN : it->second;
}

}  // namespace

TEST(LmRatioSweep, QuickFirstStageCreepGrowsWithTheRatio) {
  const study::Study q = study::load_study("studies/quick.toml");
  ASSERT_EQ(q.contacts.flat_joint.bonded_fraction, 1.0);  // creep only through LM contacts
  const fs::path dir = temp_dir("lmsweep");
  SweepPlan plan;
  plan.values = {0.0, 0.1, 0.25};
  plan.through_stage = true;
  ASSERT_TRUE(plan.validate(q).empty());
  CreepModelOptions mo;
  mo.through_stage = true;
  mo.cache_dir = (dir / "specimens").string();
  DemCreepModel model(q, mo);
  calibrate::SerialExecutor serial;
  const calibrate::SweepResult r = calibrate::run_sweep(plan.spec(q), model, serial, nullptr);
  ASSERT_EQ(r.rows.size(), 3u);
  double creep[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& e = r.rows[i].evaluation;
    ASSERT_TRUE(e.feasible) << e.note;
    creep[i] = get(e, "creep_strain_stage1");
    std::printf("ratio %.3f: reached %.4f, %g LM, g_c %.3e m, creep strain %.4e\n", plan.values[i],
                get(e, "lm_to_fj_ratio_reached"), get(e, "linear_contacts"), get(e, "control_gap"),
                creep[i]);
    EXPECT_EQ(e.responses.count("creep_strain_stage2"), 0u);  // the schedule was cut after stage 1
    if (plan.values[i] > 0.0) {
      EXPECT_NEAR(get(e, "lm_to_fj_ratio_reached"), plan.values[i], 0.005);
    }
    // The curve starts at zero creep strain and ends at the stage's creep strain, t / T ~ 1.
    const CreepCurve c = curve_of(e);
    ASSERT_GE(c.t_norm.size(), 20u);
    EXPECT_EQ(c.t_norm.front(), 0.0);
    EXPECT_EQ(c.creep_strain.front(), 0.0);
    // The hold ends at the first chunk boundary (test.chunk_steps cycles) past its planned
    // duration: 50 of ~1e5 cycles, so within 1e-3.
    EXPECT_GE(c.t_norm.back(), 1.0);
    EXPECT_LT(c.t_norm.back(), 1.0 + 1e-3);
    EXPECT_NEAR(c.creep_strain.back(), creep[i], 1e-12);
    for (std::size_t k = 1; k < c.t_norm.size(); ++k) ASSERT_GT(c.t_norm[k], c.t_norm[k - 1]);
  }
  EXPECT_EQ(get(r.rows[0].evaluation, "linear_contacts"), 0.0);
  EXPECT_EQ(get(r.rows[0].evaluation, "lm_to_fj_ratio_reached"), 0.0);
  EXPECT_GT(get(r.rows[2].evaluation, "linear_contacts"),
            get(r.rows[1].evaluation, "linear_contacts"));
  EXPECT_GT(creep[2], 1e-6);
  EXPECT_LT(std::fabs(creep[0]), 0.1 * creep[2]);
  EXPECT_GT(creep[1], creep[0] + 1e-6);
  EXPECT_GT(creep[2], creep[1]);
  fs::remove_all(dir);
}

#if defined(SWEEP_EXE) && defined(SWEEP_MPIEXEC)
// `mpirun -n 2 sweep ...` must write the same summary.csv and curves.csv as one process.
TEST(LmRatioSweep, MpiTwoRanksWriteTheSameCsvAsOneProcess) {
  const fs::path dir = temp_dir("lmsweep-mpi");
  const std::string common =
      " studies/quick.toml --values 0,0.175 --through-stage --threads 1 --no-cache --no-figure "
      "--cache " +
      (dir / "cache").string();
  const std::string one =
      std::string(SWEEP_EXE) + common + " --out " + (dir / "one").string() + " > /dev/null";
  const std::string two = std::string(SWEEP_MPIEXEC) +
                          " --allow-run-as-root --oversubscribe -n 2 " + SWEEP_EXE + common +
                          " --out " + (dir / "two").string() + " > /dev/null";
  int rc = std::system(one.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << one;
  rc = std::system(two.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << two;
  for (const char* f : {"summary.csv", "curves.csv"}) {
    const std::string a = read(dir / "one" / f), b = read(dir / "two" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f << " differs between one process and mpirun -n 2";
  }
  EXPECT_NE(read(dir / "two" / "provenance.json").find("\"mpi_ranks\": 2"), std::string::npos);
  fs::remove_all(dir);
}
#endif
