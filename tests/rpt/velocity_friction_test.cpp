// RptVelocityFriction: the inverse law with the clamp policy, and its Coulomb cap.
#include "rpt/velocity_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace creepdem::rpt {
namespace {

TEST(RptVelocity, DefaultsAreValidSinhZeroToOne) {
  const RptVelocityFriction f;
  EXPECT_TRUE(f.validate().empty());
  EXPECT_EQ(f.params().form, EyringForm::kSinh);
  EXPECT_EQ(f.params().mu_min, 0.0);
  EXPECT_EQ(f.max_mu(), 1.0);
}

TEST(RptVelocity, MuFollowsInverseLawBetweenClamps) {
  for (EyringForm form : {EyringForm::kSinh, EyringForm::kExp}) {
    RptVelocityParams p;
    p.form = form;
    p.mu_min = 0.05;
    p.mu_max = 0.9;
    const RptVelocityFriction f(p);
    const EyringLaw& law = f.law();
    for (double mu : {0.06, 0.3, 0.6, 0.89}) {
      EXPECT_NEAR(f.mu(law.rate(form, mu)), mu, 1e-12) << to_string(form) << " mu " << mu;
    }
    EXPECT_EQ(f.mu(law.rate(form, 0.01)), 0.05);
    EXPECT_EQ(f.mu(law.rate(form, 0.95)), 0.9);
  }
}

// Near zero speed: sinh gives 0 at rest, exp gives -inf; both end at mu_min, never negative.
TEST(RptVelocity, ZeroSpeedPolicy) {
  for (EyringForm form : {EyringForm::kSinh, EyringForm::kExp}) {
    RptVelocityParams p;
    p.form = form;
    const RptVelocityFriction f0(p);
    EXPECT_EQ(f0.mu(0.0), 0.0) << to_string(form);
    EXPECT_EQ(f0.mu(0.1 * f0.law().alpha()),
              form == EyringForm::kExp ? 0.0 : f0.law().mu_sinh(0.1 * f0.law().alpha()));
    p.mu_min = 0.2;
    const RptVelocityFriction f1(p);
    EXPECT_EQ(f1.mu(0.0), 0.2) << to_string(form);
    // A resting contact then carries up to mu_min Fn, and slips beyond it.
    const auto stick = f1.update(-150.0, 1e3, 0.0, 1e9, 1e-7);
    EXPECT_EQ(stick.shear_force, -150.0);
    EXPECT_FALSE(stick.slipping);
    const auto slip = f1.update(-250.0, 1e3, 0.0, 1e9, 1e-7);
    EXPECT_EQ(slip.shear_force, -200.0);
    EXPECT_TRUE(slip.slipping);
  }
  // With the default mu_min = 0 a resting contact carries no shear: it must slide to mobilise
  // friction (the law's own behaviour: any shear creeps).
  const auto r = RptVelocityFriction{}.update(5.0, 1e3, 0.0, 1e9, 1e-7);
  EXPECT_EQ(r.shear_force, 0.0);
  EXPECT_TRUE(r.slipping);
}

TEST(RptVelocity, CoulombCapWithRateDependentMu) {
  RptVelocityParams p;
  p.eyring.rate_scale = 1e10;
  const RptVelocityFriction f(p);
  const double v = 1e-3, fn = 2e3;
  const double cap = f.law().mu_sinh(v) * fn;
  ASSERT_GT(cap, 0.0);
  const auto in = f.update(0.5 * cap, fn, v, 1e9, 1e-7);
  EXPECT_EQ(in.shear_force, 0.5 * cap);
  EXPECT_FALSE(in.slipping);
  const auto out = f.update(-3.0 * cap, fn, v, 1e9, 1e-7);
  EXPECT_NEAR(out.shear_force, -cap, 1e-12 * cap);
  EXPECT_TRUE(out.slipping);
  static_assert(noexcept(f.update(0.0, 0.0, 0.0, 0.0, 0.0)));
}

TEST(RptVelocity, ValidateNamesKeys) {
  RptVelocityParams p;
  p.mu_min = -0.1;
  p.mu_max = NAN;
  p.eyring.temperature = 0.0;
  const auto e = RptVelocityFriction(p).validate();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NE(e[0].find("friction.eyring.temperature = 0"), std::string::npos);
  EXPECT_NE(e[1].find("friction.mu_min = -0.1"), std::string::npos);
  EXPECT_NE(e[2].find("friction.mu_max = nan"), std::string::npos);
  RptVelocityParams q;
  q.mu_min = 0.5;
  q.mu_max = 0.4;
  const auto e2 = q.validate();
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_NE(e2[0].find(">= mu_min"), std::string::npos);
}

}  // namespace
}  // namespace creepdem::rpt
