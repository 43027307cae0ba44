// LM-to-FJ ratio 0 % against 17.5 %: first-stage creep strain (seed: no creep without LM).
// Runs studies/lm0.toml and the same specimen with the seed's ratio, with the same DEM hold,
// and compares the platen creep strain. Measured (this test's 0.01 s hold, 102 s on one
// thread): 9.02e-8 at 0 % against 1.249e-6 at 17.5 % (7.2 %); the circle agrees with the
// platens at 17.5 %: 4.08e-7 and 1.232e-6. The
// 0 % specimen is not free of LM contacts: the contacts that form during loading are LM
// contacts with RPT friction (docs/creep_test.md), which is the residual creep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "helpers.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

namespace {

// Creep strain of the first creep hold from the platen gap: it needs no fit at all (a circle
// whose fit included a floater drifted by +-1.5e-6 over this hold with constant friction, while
// the platen strain stayed constant to 1e-11).
double first_platen_creep(const RunRecord& r) {
  for (const auto& st : r.stages) {
    if (st.kind != StageKind::creep) continue;
    double first = NAN, last = NAN;
    for (const auto& row : r.series) {
      if (row.t_dem < st.t_dem_start || row.t_dem > st.t_dem_end) continue;
      if (std::isnan(first)) first = row.eps1_platen;
      last = row.eps1_platen;
    }
    return last - first;
  }
  return NAN;
}

}  // namespace

TEST(StudyLmRatio, NoLinearContactsMeansLessFirstStageCreep) {
  Study lm0 = load_study("studies/lm0.toml");
  lm0.test.stages.resize(1);
  lm0.test.continue_to_failure = false;
  // The same DEM hold for both (the study's own mode, lab_stage1_creep_strain, holds each run
  // until it has crept the lab's 1.16e-6, which made both runs report 1.16e-6 by construction):
  // a fixed map t_DEM = 0.01 s for the 43 120 s lab hold.
  lm0.test.time_scale.mode = TimeScaleMode::given;
  lm0.test.time_scale.t_dem_per_t_lab = 0.01 / lm0.test.stages[0].lab_duration;
  Study lm175 = lm0;
  lm175.genesis.control_gap.reset();
  lm175.genesis.target_lm_to_fj = 0.1751;
  const std::string dir = temp_dir("lmratio");
  const RunRecord a = run_study(lm0, {dir, {}});
  const RunRecord b = run_study(lm175, {dir, {}});
  const double c0 = first_platen_creep(a), c175 = first_platen_creep(b);
  std::printf(
      "first-stage creep strain (platens): LM 0 %% = %.4e (%zu LM at genesis), LM 17.5 %% = %.4e "
      "(%zu LM); measurement circle: %.4e and %.4e\n",
      c0, a.genesis.linear_contacts, c175, b.genesis.linear_contacts, first_creep(a),
      first_creep(b));
  EXPECT_EQ(a.genesis.linear_contacts, 0u);
  EXPECT_GT(b.genesis.linear_contacts, 0u);
  EXPECT_GT(c175, 0.0);
  EXPECT_LT(std::fabs(c0), 0.1 * c175);  // "almost no creep" without LM contacts
}
