#include <gtest/gtest.h>

#include "dem/contact_models/linear.hpp"
#include "rpt/friction.hpp"

using namespace creepdem;

TEST(LinearModel, DeformabilityStiffness) {
  dem::LinearParams p;
  p.effective_modulus = 34.15e9;
  p.stiffness_ratio = 1.8;
  // kn = E* * 2 min(R1,R2) / (R1+R2) (t = 1 m): equal radii give E*.
  EXPECT_DOUBLE_EQ(p.kn_ball_ball(1e-3, 1e-3), 34.15e9);
  EXPECT_DOUBLE_EQ(p.kn_ball_ball(0.6e-3, 0.9e-3), 34.15e9 * 1.2e-3 / 1.5e-3);
  EXPECT_DOUBLE_EQ(p.kn_ball_wall(0.7e-3), 2.0 * 34.15e9);
  EXPECT_DOUBLE_EQ(p.ks_from_kn(1.8e9), 1e9);
}

TEST(LinearModel, ValidationListsEveryViolation) {
  dem::LinearParams p;
  p.effective_modulus = -1;
  p.stiffness_ratio = 0;
  p.normal_damping_ratio = 1.5;
  const auto e = p.validate("contact.linear");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NE(e[0].find("contact.linear.effective_modulus = -1"), std::string::npos);
  EXPECT_NE(e[1].find("stiffness_ratio"), std::string::npos);
  EXPECT_NE(e[2].find("normal_damping_ratio = 1.5: must be in [0, 1)"), std::string::npos);
}

TEST(LinearModel, HandComputedUpdate) {
  dem::LinearParams p;
  p.normal_stiffness = 1e6;
  p.shear_stiffness = 5e5;
  const rpt::ConstantFriction law{0.5};
  // Overlap 1e-6 m -> Fn = 1 N; shear increment 1e-6 m -> trial -0.5 N, under the cap 0.5 N.
  dem::LinearKinematics k{-1e-6, 0.0, 1e-3, 1e-3};
  auto r = dem::update_linear(0.0, 1e6, 5e5, p, law, k, 1.0);
  EXPECT_DOUBLE_EQ(r.normal_force, 1.0);
  EXPECT_DOUBLE_EQ(r.shear_force, -0.5);
  EXPECT_FALSE(r.slipping);
  // A further increment exceeds the Coulomb cap: |Fs| = mu Fn, slipping.
  r = dem::update_linear(r.spring_shear, 1e6, 5e5, p, law, k, 1.0);
  EXPECT_DOUBLE_EQ(r.shear_force, -0.5);
  k.ds_dot = 2e-3;
  r = dem::update_linear(-0.5, 1e6, 5e5, p, law, k, 1.0);
  EXPECT_DOUBLE_EQ(r.shear_force, -0.5);
  EXPECT_TRUE(r.slipping);
  // Trial -1.5 N capped to -0.5 N: 1 N / ks = 2e-6 m slipped under 0.5 N.
  EXPECT_NEAR(r.slip_work, 0.5 * 2e-6, 1e-18);
  // Open contact: no force, no tension.
  k.gap = 1e-9;
  r = dem::update_linear(-0.5, 1e6, 5e5, p, law, k, 1.0);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(r.spring_shear, 0.0);
}

TEST(LinearModel, DashpotNeverPullsInNoTensionMode) {
  dem::LinearParams p;
  p.normal_stiffness = 1e6;
  p.shear_stiffness = 1e6;
  p.normal_damping_ratio = 0.5;
  const rpt::ConstantFriction law{0.5};
  dem::LinearKinematics k{-1e-9, 10.0, 0.0, 1e-6};  // fast opening at a tiny overlap
  auto r = dem::update_linear(0.0, 1e6, 1e6, p, law, k, 1.0);
  EXPECT_GE(r.normal_force, 0.0);
  p.dashpot_no_tension = false;
  r = dem::update_linear(0.0, 1e6, 1e6, p, law, k, 1.0);
  EXPECT_LT(r.normal_force, 0.0);
}
