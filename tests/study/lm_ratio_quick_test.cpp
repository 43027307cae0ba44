// LM-to-FJ ratio 0 % against the seed's 17.5 % on the quick specimen, first creep stage, phi_B = 1
// (the seed, Fig. 8 and section 5: no creep without LM contacts). Bonded FJ elements do not
// slide, so the creep strain of the hold must come from the LM contacts; with none at
// installation it must be near zero. The 0.1 factor and the 1e-6 floor: measured 2.5e-6
// (17.5 %) against -1.3e-7 (0 %) on this specimen (docs/creep_test.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "helpers.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

TEST(StudyLmRatioQuick, NoLinearContactsMeansNoFirstStageCreep) {
  Study lm175 = load_study("studies/quick.toml");
  ASSERT_EQ(lm175.contacts.flat_joint.bonded_fraction, 1.0);  // creep only through LM contacts
  lm175.test.stages.resize(1);
  lm175.test.continue_to_failure = false;
  Study lm0 = lm175;
  lm0.genesis.target_lm_to_fj.reset();
  lm0.genesis.control_gap = lm0.genesis.installation_gap;  // every installed pair a flat joint
  const std::string dir = temp_dir("lmratio_quick");
  const RunRecord a = run_study(lm0, {dir, {}});
  const RunRecord b = run_study(lm175, {dir, {}});
  const double c0 = first_creep(a), c175 = first_creep(b);
  std::printf(
      "quick, first-stage creep strain: LM 0 %% = %.4e (%zu LM), LM 17.5 %% = %.4e (%zu LM, g_c = "
      "%.3e m)\n",
      c0, a.genesis.linear_contacts, c175, b.genesis.linear_contacts, b.genesis.control_gap);
  EXPECT_EQ(a.genesis.linear_contacts, 0u);
  EXPECT_NEAR(b.genesis.lm_to_fj_ratio, 0.1751, 0.005);
  EXPECT_LT(b.genesis.control_gap,
            0.0);  // LM contacts are touching pairs, as the seed's g_c < 0 implies
  EXPECT_GT(c175, 1e-6);
  EXPECT_LT(std::fabs(c0), 0.1 * c175);
  std::filesystem::remove_all(dir);
}
