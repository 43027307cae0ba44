// RptCreepSlipFriction: the exact relaxation against an independent RK4 integration of the
// same ODE, its semigroup property, large arguments, and the cap.
#include "rpt/creep_slip_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace creepdem::rpt {
namespace {

// dT/dt = -ks rate(T/Fn) for T >= 0, by classical RK4 with the step set to 0.002 of the local
// relaxation time 1/|d(dT/dt)/dT| (the ODE is stiff at first and slow later).
double rk4_relax(const EyringLaw& law, EyringForm form, double t0, double fn, double ks,
                 double dt) {
  const double b = law.beta() / fn;
  auto f = [&](double t) { return -ks * law.rate(form, t / fn); };
  auto stiffness = [&](double t) {
    const double d = form == EyringForm::kSinh ? 2.0 * std::cosh(b * t) : std::exp(b * t);
    return ks * law.alpha() * b * d;
  };
  double t = t0, time = 0.0;
  while (time < dt) {
    const double h = std::min(0.002 / stiffness(t), dt - time);
    const double k1 = f(t), k2 = f(t + 0.5 * h * k1), k3 = f(t + 0.5 * h * k2), k4 = f(t + h * k3);
    t += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    time += h;
  }
  return t;
}

RptCreepSlipFriction make(EyringForm form, double rate_scale, double mu_max = 100.0) {
  RptCreepParams p;
  p.form = form;
  p.eyring.rate_scale = rate_scale;
  p.mu_max = mu_max;
  return RptCreepSlipFriction(p);
}

TEST(RptCreepSlip, DefaultsAreValid) {
  const RptCreepSlipFriction f;
  EXPECT_TRUE(f.validate().empty());
  EXPECT_EQ(f.params().form, EyringForm::kSinh);
  EXPECT_EQ(f.max_mu(), 1.0);
  static_assert(noexcept(f.update(0.0, 0.0, 0.0, 0.0, 0.0)));
}

// Real time (S = 1), Fn = 1 kN, ks = 1 GN/m, from milliseconds to a day, and a scaled case.
TEST(RptCreepSlip, ExactUpdateMatchesRk4) {
  const double fn = 1e3, ks = 1e9;
  struct Case {
    double s, ratio, dt;
    bool exp_too;  // the exp form reaches its zero floor where the ODE itself crosses zero
  };
  for (EyringForm form : {EyringForm::kSinh, EyringForm::kExp}) {
    for (const Case c :
         {Case{1.0, 0.55, 1e-3, true}, Case{1.0, 0.55, 1.0, true}, Case{1.0, 0.55, 3600.0, true},
          Case{1.0, 0.55, 86400.0, true}, Case{1.0, 0.9, 10.0, true}, Case{1e10, 0.3, 1e-7, true},
          Case{1e10, 0.3, 1e-4, true}, Case{1e10, 0.05, 1e-5, true},
          Case{1e10, 0.05, 1e-3, false}}) {
      if (form == EyringForm::kExp && !c.exp_too) continue;
      const auto law = make(form, c.s);
      const double t0 = c.ratio * fn;
      const double exact = law.relax(t0, fn, ks, c.dt);
      const double ref = rk4_relax(law.law(), form, t0, fn, ks, c.dt);
      EXPECT_NEAR(exact / ref, 1.0, 1e-8)
          << to_string(form) << " S=" << c.s << " T/N=" << c.ratio << " dt=" << c.dt;
      EXPECT_LT(exact, t0);
      EXPECT_GT(exact, 0.0);
    }
  }
}

// docs/physics.md eq. 4.4-2 (exp form): T0/N = 0.55 relaxes to 0.434 after 1 s, 0.214 after 1 h and
// 0.128 after 1 day (3 digits).
TEST(RptCreepSlip, ExpFormMatchesPhysicsNoteExample) {
  const auto law = make(EyringForm::kExp, 1.0);
  EXPECT_NEAR(law.relax(550.0, 1e3, 1e9, 1.0) / 1e3, 0.434, 6e-4);
  EXPECT_NEAR(law.relax(550.0, 1e3, 1e9, 3600.0) / 1e3, 0.214, 6e-4);
  EXPECT_NEAR(law.relax(550.0, 1e3, 1e9, 86400.0) / 1e3, 0.128, 6e-4);
}

TEST(RptCreepSlip, TwoHalfStepsEqualOneStep) {
  const double fn = 1e3, ks = 1e9;
  for (EyringForm form : {EyringForm::kSinh, EyringForm::kExp}) {
    const auto law = make(form, 1.0);
    for (double ratio : {0.05, 0.3, 0.55, 2.0}) {
      for (double dt : {1e-6, 1.0, 1e4}) {
        const double t0 = ratio * fn;
        const double one = law.relax(t0, fn, ks, dt);
        const double two = law.relax(law.relax(t0, fn, ks, 0.5 * dt), fn, ks, 0.5 * dt);
        EXPECT_NEAR(two / one, 1.0, 1e-12) << to_string(form) << " T/N=" << ratio << " dt=" << dt;
      }
    }
  }
}

// First order in dt: T - T_new = ks rate(T/Fn) dt (1 + O(dt)).
TEST(RptCreepSlip, SmallStepIsForwardEuler) {
  const double fn = 1e3, ks = 1e9, t0 = 400.0, dt = 1e-6;  // b dT ~ 3e-7
  for (EyringForm form : {EyringForm::kSinh, EyringForm::kExp}) {
    const auto law = make(form, 1.0);
    const double euler = ks * law.law().rate(form, t0 / fn) * dt;
    EXPECT_NEAR((t0 - law.relax(t0, fn, ks, dt)) / euler, 1.0, 1e-6) << to_string(form);
  }
}

// b T / 2 = 55 and 740: tanh(bT/2) rounds to 1, so a naive atanh(tanh(.) e^-k) would return
// the wrong answer; while b T_new stays large the sinh and exp ODEs agree to e^{-2 b T_new}.
TEST(RptCreepSlip, LargeArgumentsStayAccurate) {
  const double fn = 1e3, ks = 1e9;
  const auto s = make(EyringForm::kSinh, 1.0, 1e3);
  const auto e = make(EyringForm::kExp, 1.0, 1e3);
  for (double ratio : {3.0, 40.0}) {
    for (double dt : {1e-30, 1e-12, 1e-3}) {
      const double t0 = ratio * fn;
      const double ts = s.relax(t0, fn, ks, dt), te = e.relax(t0, fn, ks, dt);
      ASSERT_TRUE(std::isfinite(ts));
      ASSERT_GT(s.law().beta() * te / fn, 20.0);
      EXPECT_NEAR(ts / te, 1.0, 1e-12) << "T/N=" << ratio << " dt=" << dt;
      // Closed form of the exp ODE, written out.
      const double b = e.law().beta() / fn;
      const double closed = -std::log(std::exp(-b * t0) + b * ks * e.law().alpha() * dt) / b;
      EXPECT_NEAR(te / closed, 1.0, 1e-12);
    }
  }
}

TEST(RptCreepSlip, SignSymmetryAndFloors) {
  const double fn = 1e3, ks = 1e9;
  const auto s = make(EyringForm::kSinh, 1.0);
  const auto e = make(EyringForm::kExp, 1.0);
  EXPECT_EQ(s.relax(-550.0, fn, ks, 7.0), -s.relax(550.0, fn, ks, 7.0));
  EXPECT_EQ(e.relax(-550.0, fn, ks, 7.0), -e.relax(550.0, fn, ks, 7.0));
  // sinh: relaxes towards zero without crossing it; exp would cross and is floored at 0.
  const double small = s.relax(20.0, fn, ks, 1e8);
  EXPECT_GT(small, 0.0);
  EXPECT_LT(small, 20.0);
  EXPECT_EQ(e.relax(20.0, fn, ks, 1e8), 0.0);
  // dt = 0 leaves the trial force alone.
  EXPECT_EQ(s.update(550.0, fn, 0.0, ks, 0.0).shear_force, 550.0);
}

TEST(RptCreepSlip, CoulombCapAfterRelaxation) {
  const double fn = 1e3, ks = 1e9;
  RptCreepParams p;  // mu_max = 1
  const RptCreepSlipFriction f(p);
  // Too short to relax 2 kN below 1 kN: capped, slipping.
  const auto capped = f.update(-2000.0, fn, 0.0, ks, 1e-12);
  EXPECT_EQ(capped.shear_force, -1000.0);
  EXPECT_TRUE(capped.slipping);
  // Below the cap: relaxed, not slipping.
  const auto creep = f.update(800.0, fn, 0.0, ks, 1.0);
  EXPECT_FALSE(creep.slipping);
  EXPECT_NEAR(creep.shear_force, f.relax(800.0, fn, ks, 1.0), 0.0);
  EXPECT_LT(creep.shear_force, 800.0);
  // No normal force, no strength.
  const auto loose = f.update(5.0, 0.0, 0.0, ks, 1.0);
  EXPECT_EQ(loose.shear_force, 0.0);
  EXPECT_TRUE(loose.slipping);
}

// The most a contact can carry after one step, whatever the trial force: z_new = atanh(e^-kappa)
// as z -> inf, i.e. mu_dt = 2 atanh(exp(-kappa)) / beta = ln coth(kappa/2) / beta
//                         ~ ln(Fn / (beta ks alpha0 S dt)) / beta.
TEST(RptCreepSlip, OneStepStrengthCeiling) {
  const double fn = 1e3, ks = 1e9, dt = 1e-7;
  for (double scale : {1.0, 1e10}) {
    const auto law = make(EyringForm::kSinh, scale, 1e3);
    const double beta = law.law().beta();
    const double kappa = 2.0 * law.law().alpha() * ks * beta / fn * dt;
    // atanh(y) = (ln(1+y) - ln(1-y))/2 with 1 - e^-kappa from expm1 (kappa ~ 1e-14 here).
    const double mu_dt = (std::log1p(std::exp(-kappa)) - std::log(-std::expm1(-kappa))) / beta;
    const double got = law.update(1e9, fn, 0.0, ks, dt).shear_force / fn;
    EXPECT_NEAR(got / mu_dt, 1.0, 1e-12) << "S=" << scale;
    EXPECT_NEAR(got, std::log(fn / (beta * ks * law.law().alpha() * dt)) / beta, 1e-6);
  }
  // 0.87 in real time, 0.25 at S = 1e10 (docs/rpt.md).
  EXPECT_NEAR(make(EyringForm::kSinh, 1.0, 1e3).update(1e9, fn, 0.0, ks, dt).shear_force / fn,
              0.869, 1e-3);
  EXPECT_NEAR(make(EyringForm::kSinh, 1e10, 1e3).update(1e9, fn, 0.0, ks, dt).shear_force / fn,
              0.248, 1e-3);
}

TEST(RptCreepSlip, ValidateNamesKeys) {
  RptCreepParams p;
  p.mu_max = -1.0;
  p.eyring.rate_scale = 0.0;
  const auto e = p.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("friction.eyring.rate_scale = 0"), std::string::npos);
  EXPECT_NE(e[1].find("friction.mu_max = -1"), std::string::npos);
}

}  // namespace
}  // namespace creepdem::rpt
