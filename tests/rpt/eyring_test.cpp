// Eyring law constants, inverses and validation (rpt/eyring.hpp) against closed forms.
#include "rpt/eyring.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepdem::rpt {
namespace {

bool any_contains(const std::vector<std::string>& msgs, const std::string& s) {
  for (const auto& m : msgs) {
    if (m.find(s) != std::string::npos) return true;
  }
  return false;
}

// Seed paper Table 1 (T = 293 K, lambda = 3e-10 m, dF = 100 kJ/mol, n1 = 1e9 /N) and its
// Eq. 6 prefactor 2.727e-15 m/s; beta = 37.08 = lambda/(2 k T n1) (Eyring 1936;
// docs/physics.md 4.2).
TEST(RptEyring, TableOneConstants) {
  const EyringLaw law;  // defaults are Table 1
  EXPECT_NEAR(law.alpha0(), 2.727e-15, 1e-3 * 2.727e-15);
  EXPECT_NEAR(law.beta(), 37.08, 1e-3 * 37.08);
  EXPECT_DOUBLE_EQ(law.alpha(), law.alpha0());  // S = 1
  // The "alpha = lambda (2kT/h) exp(-dF/RT)" notation is twice alpha0.
  const double kt = kBoltzmann * 293.0;
  const double alpha_2 = 3e-10 * 2.0 * kt / kPlanck * std::exp(-100e3 / (kGasConstant * 293.0));
  EXPECT_NEAR(alpha_2 / 2.0, law.alpha0(), 1e-14 * law.alpha0());
  // Eq. 5 as printed (no lambda) is off by 1/lambda.
  EXPECT_NEAR(1.0 / (2.0 * kt * 1e9), law.beta() / 3e-10, 1e-12 * law.beta() / 3e-10);
}

TEST(RptEyring, RateScaleMultipliesAlphaOnly) {
  EyringParams p;
  p.rate_scale = 1e10;
  const EyringLaw fast(p), slow;
  EXPECT_NEAR(fast.alpha(), 1e10 * slow.alpha0(), 1e-14 * fast.alpha());
  EXPECT_DOUBLE_EQ(fast.alpha0(), slow.alpha0());
  EXPECT_DOUBLE_EQ(fast.beta(), slow.beta());
  EXPECT_NEAR(fast.rate_sinh(0.3), 1e10 * slow.rate_sinh(0.3), 1e-13 * fast.rate_sinh(0.3));
}

// Seed Eq. 6: sdot = 2.727e-15 exp(37 mu). Rounded constants, so 1e-3 on alpha plus
// 0.0008 mu on beta (37.08 vs 37.0801...).
TEST(RptEyring, ExpFormIsSeedEquationSix) {
  const EyringLaw law;
  for (double mu : {0.2, 0.4, 0.6, 0.8}) {
    const double seed = 2.727e-15 * std::exp(37.08 * mu);
    EXPECT_NEAR(law.rate_exp(mu) / seed, 1.0, 1.5e-3) << "mu = " << mu;
  }
}

TEST(RptEyring, SinhAndExpAgreeForLargeArgument) {
  const EyringLaw law;
  for (double mu : {0.3, 0.5, 0.8}) {
    // 2 sinh(z) = e^z (1 - e^{-2z}) exactly.
    const double z = law.beta() * mu;
    EXPECT_NEAR(law.rate_sinh(mu) / law.rate_exp(mu), 1.0 - std::exp(-2.0 * z), 1e-14);
  }
}

TEST(RptEyring, InverseRoundTripsBothForms) {
  for (double s : {1.0, 1e10}) {
    EyringParams p;
    p.rate_scale = s;
    const EyringLaw law(p);
    for (double mu : {0.0, 1e-3, 0.05, 0.2, 0.5, 0.8, 1.2}) {
      EXPECT_NEAR(law.mu_sinh(law.rate_sinh(mu)), mu, 1e-12) << "sinh, mu = " << mu;
      EXPECT_NEAR(law.mu_exp(law.rate_exp(mu)), mu, 1e-12) << "exp, mu = " << mu;
    }
    for (double v : {1e-20, 1e-12, 1e-6, 1e-2, 1.0}) {
      EXPECT_NEAR(law.rate_sinh(law.mu_sinh(v)) / v, 1.0, 1e-12) << "sinh, v = " << v;
      EXPECT_NEAR(law.rate_exp(law.mu_exp(v)) / v, 1.0, 1e-12) << "exp, v = " << v;
    }
  }
}

TEST(RptEyring, InverseLimits) {
  const EyringLaw law;
  EXPECT_EQ(law.mu_sinh(0.0), 0.0);
  EXPECT_NEAR(law.mu_exp(law.alpha()), 0.0, 1e-15);
  EXPECT_LT(law.mu_exp(0.5 * law.alpha()), 0.0);
  EXPECT_TRUE(std::isinf(law.mu_exp(0.0)) && law.mu_exp(0.0) < 0.0);
  // 0.0621 of friction per decade of speed: ln(10)/beta (docs/physics.md 4.2).
  EXPECT_NEAR(law.mu_exp(1e-3) - law.mu_exp(1e-4), std::log(10.0) / law.beta(), 1e-14);
  EXPECT_NEAR(std::log(10.0) / law.beta(), 0.0621, 1e-4);
}

// Raising T raises the rate at fixed mu by
//   v2/v1 = (T2/T1) exp(dF/R (1/T1 - 1/T2)) sinh(beta2 mu)/sinh(beta1 mu),  beta ~ 1/T.
TEST(RptEyring, TemperatureRaisesRateAsPredicted) {
  const double t1 = 293.0, df = 100e3, lam = 3e-10, n1 = 1e9;
  const EyringLaw cold;
  for (double t2 : {303.0, 313.0, 333.0}) {
    EyringParams p;
    p.temperature = t2;
    const EyringLaw hot(p);
    const double b1 = lam / (2.0 * kBoltzmann * t1 * n1), b2 = lam / (2.0 * kBoltzmann * t2 * n1);
    for (double mu : {0.1, 0.5, 0.8}) {
      const double expect = (t2 / t1) * std::exp(df / kGasConstant * (1.0 / t1 - 1.0 / t2)) *
                            std::sinh(b2 * mu) / std::sinh(b1 * mu);
      const double got = hot.rate_sinh(mu) / cold.rate_sinh(mu);
      EXPECT_GT(got, 1.0);
      EXPECT_NEAR(got / expect, 1.0, 1e-12) << "T2 = " << t2 << ", mu = " << mu;
    }
  }
  // docs/physics.md 4.2 (313 K, 333 K), rounded to 2-3 digits.
  EyringParams p313, p333;
  p313.temperature = 313.0;
  p333.temperature = 333.0;
  EXPECT_NEAR(EyringLaw(p313).alpha0() / 4.0e-14, 1.0, 0.02);
  EXPECT_NEAR(EyringLaw(p333).alpha0() / 4.3e-13, 1.0, 0.02);
  EXPECT_NEAR(EyringLaw(p313).beta(), 34.7, 0.05);
  EXPECT_NEAR(EyringLaw(p333).beta(), 32.6, 0.05);
}

TEST(RptEyring, DefaultsValidate) {
  EXPECT_TRUE(EyringParams{}.validate().empty());
  EXPECT_TRUE(EyringLaw{}.validate().empty());
}

TEST(RptEyring, ValidateReportsEveryViolationWithKeyAndValue) {
  EyringParams p;
  p.temperature = -5.0;
  p.jump_distance = 0.0;
  p.activation_energy = -1.0;
  p.bonds_per_newton = NAN;
  p.rate_scale = INFINITY;
  const auto e = p.validate("friction.eyring");
  ASSERT_EQ(e.size(), 5u);
  EXPECT_TRUE(any_contains(e, "friction.eyring.temperature = -5"));
  EXPECT_TRUE(any_contains(e, "friction.eyring.jump_distance = 0"));
  EXPECT_TRUE(any_contains(e, "friction.eyring.activation_energy = -1"));
  EXPECT_TRUE(any_contains(e, "friction.eyring.bonds_per_newton = nan"));
  EXPECT_TRUE(any_contains(e, "friction.eyring.rate_scale = inf"));
  EXPECT_TRUE(any_contains(e, "> 0 [K]"));
}

// dF/(R T) = 12027 at T = 1 K: exp() underflows, alpha0 = 0, the inverse would divide by 0.
TEST(RptEyring, ValidateReportsUnderflowOfDerivedConstants) {
  EyringParams p;
  p.temperature = 1.0;
  EXPECT_TRUE(p.validate().empty());
  const auto e = EyringLaw(p).validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(any_contains(e, "eyring.alpha0*rate_scale = 0"));
}

TEST(RptEyring, FormNamesRoundTrip) {
  for (EyringForm f : {EyringForm::kSinh, EyringForm::kExp}) {
    EXPECT_EQ(parse_eyring_form(to_string(f)), f);
  }
  try {
    (void)parse_eyring_form("tanh");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& ex) {
    const std::string what = ex.what();
    EXPECT_NE(what.find("'tanh'"), std::string::npos);
    EXPECT_NE(what.find("sinh, exp"), std::string::npos);
  }
}

}  // namespace
}  // namespace creepdem::rpt
