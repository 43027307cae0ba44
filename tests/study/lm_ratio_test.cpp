// LM-to-FJ ratio 0 % against 17.5 %: first-stage creep strain (seed: no creep without LM).
// Runs studies/lm0.toml and the same specimen with the seed's ratio; prints both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "helpers.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

TEST(StudyLmRatio, NoLinearContactsMeansLessFirstStageCreep) {
  Study lm0 = load_study("studies/lm0.toml");
  lm0.test.stages.resize(1);
  lm0.test.continue_to_failure = false;
  Study lm175 = lm0;
  lm175.genesis.control_gap.reset();
  lm175.genesis.target_lm_to_fj = 0.1751;
  const std::string dir = temp_dir("lmratio");
  const RunRecord a = run_study(lm0, {dir, {}});
  const RunRecord b = run_study(lm175, {dir, {}});
  const double c0 = first_creep(a), c175 = first_creep(b);
  std::printf("first-stage creep strain: LM 0 %% = %.4e (%zu LM), LM 17.5 %% = %.4e (%zu LM)\n", c0,
              a.genesis.linear_contacts, c175, b.genesis.linear_contacts);
  EXPECT_EQ(a.genesis.linear_contacts, 0u);
  EXPECT_GT(b.genesis.linear_contacts, 0u);
  EXPECT_GT(c175, 0.0);
  EXPECT_LT(std::fabs(c0), 0.1 * c175);  // "almost no creep" without LM contacts
}
