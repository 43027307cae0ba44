// Per-hold fits (fit_hold): the hold forms are exact inside a hold of a multistage history
// (Burgers closed-form superposition; damage-Burgers integrated by CVODE), so noise-free holds
// are recovered to the stated tolerances, including the history-dependent Kelvin amplitude and
// remaining life; a Burgers hold form cannot follow an accelerating (tertiary) hold.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/burgers_closed_form.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/random.hpp"
#include "models/simulate.hpp"

namespace creepdem::models {
namespace {

constexpr double kH = 3600.0;
constexpr double kEM = 8e9, kEtaM = 2e16, kEK = 5e9, kEtaK = 5e13;  // tau_K = 1e4 s

// Two holds by jumps: sigma1 over [0, t1), sigma2 from t1.
PiecewiseLinear two_jumps(double s1, double s2, double t1, double t_end) {
  return PiecewiseLinear({0, t1, t1, t_end}, {s1, s1, s2, s2});
}

std::vector<double> hold_times(double duration, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(duration * i / (n - 1));
  return v;
}

// The second hold (s2 from t1 on, after s1 over [0, t1)) of the closed-form Burgers record.
constexpr double kS1 = 5e6, kS2 = 9e6, kT1 = 4e4, kHold = 30 * kH;
std::vector<double> burgers_second_hold(const std::vector<double>& tau) {
  const auto hist = two_jumps(kS1, kS2, kT1, kT1 + kHold);
  std::vector<double> y;
  for (double x : tau) y.push_back(burgers_strain(kEM, kEtaM, kEK, kEtaK, hist, kT1 + x));
  return y;
}

TEST(ModelsHoldFit, BurgersSecondHoldRecoversViscosityAndKelvinAmplitude) {
  const double s1 = kS1, s2 = kS2, t1 = kT1, hold = kHold;
  const auto tau = hold_times(hold, 300);
  const auto y = burgers_second_hold(tau);
  const HoldFit f = fit_hold(HoldForm::burgers, s2, tau, y, FitOptions{});
  ASSERT_TRUE(f.converged);
  // Kelvin strain at the second hold's start: sigma1/E_K (1 - exp(-t1/tau_K)).
  const double tk = kEtaK / kEK;
  const double amp = s2 / kEK - s1 / kEK * (1.0 - std::exp(-t1 / tk));
  EXPECT_NEAR(f.values[0] / y.front(), 1.0, 1e-9);
  EXPECT_NEAR(f.values[1] / kEtaM, 1.0, 1e-4);
  EXPECT_NEAR(f.values[2] / amp, 1.0, 1e-4);
  EXPECT_NEAR(f.values[3] / tk, 1.0, 1e-4);
  EXPECT_LT(f.rmse, 1e-9 * (y.back() - y.front()));
  EXPECT_GT(f.r2, 1.0 - 1e-12);
  // The fitted rate equals the closed-form rate at the hold's end.
  const double rate = s2 / kEtaM + amp / tk * std::exp(-hold / tk);
  EXPECT_NEAR(f.rate_end / rate, 1.0, 1e-4);
}

TEST(ModelsHoldFit, DamageHoldRecoversRemainingLifeAndBurgersCannotFollowIt) {
  const double s1 = 10e6, s2 = 14e6, t1 = 20 * kH;
  const double r = 4.0, ad = 1.0 / ((r + 1.0) * std::pow(s2 / 1e6, r) * 60.0 * kH);  // t_f(s2) = 60 h
  const DamageBurgersParams p{kEM, kEtaM, kEK, kEtaK, ad, r};
  // Damage after hold 1, then the remaining life at s2 (integral of the Kachanov law).
  const double x0r1 = 1.0 - (r + 1.0) * ad * std::pow(s1 / 1e6, r) * t1;  // (1 - D0)^(r+1)
  ASSERT_GT(x0r1, 0.0);
  const double life = x0r1 / ((r + 1.0) * ad * std::pow(s2 / 1e6, r));
  const double hold = 0.98 * life;  // the record ends just before failure
  const auto hist = two_jumps(s1, s2, t1, t1 + 2 * life);
  const auto tau = hold_times(hold, 400);
  std::vector<double> t;
  for (double x : tau) t.push_back(t1 + x);
  const DamageBurgersModel model;
  const SimulationResult sim = simulate(model, p.to_vector(), LoadHistory{hist, {}}, t);
  ASSERT_EQ(sim.strain.size(), t.size());
  // CVODE fails at t1 + life: the remaining-life formula itself.
  const SimulationResult fail = simulate(model, p.to_vector(), LoadHistory{hist, {}},
                                         std::vector<double>{t1 + 1.5 * life});
  ASSERT_TRUE(fail.failed);
  EXPECT_NEAR((fail.failure_time - t1) / life, 1.0, 1e-4);

  const HoldFit d = fit_hold(HoldForm::damage_burgers, s2, tau, sim.strain, FitOptions{});
  const double creep = sim.strain.back() - sim.strain.front();
  EXPECT_NEAR(d.values[4] / life, 1.0, 1e-3) << "remaining life";
  EXPECT_NEAR(d.values[5] / r, 1.0, 1e-2) << "damage exponent";
  EXPECT_NEAR(d.values[1] / (kEtaM * std::pow(x0r1, 1.0 / (r + 1.0))), 1.0, 1e-3) << "eta_M (1 - D0)";
  EXPECT_LT(d.rmse, 1e-6 * creep);
  // The Maxwell rate rises by (1 - 0.98)^(-1/(r+1)) = 2.19 over the hold; with the decaying
  // Kelvin rate the end rate is ~1.9x the minimum.
  EXPECT_GT(d.rate_end, 1.5 * d.rate_min);

  const HoldFit b = fit_hold(HoldForm::burgers, s2, tau, sim.strain, FitOptions{});
  EXPECT_GT(b.rmse, 100.0 * d.rmse);
  EXPECT_LE(b.rate_end, b.rate_min * (1.0 + 1e-12));  // a Burgers hold never accelerates
}

TEST(ModelsHoldFit, OnePercentNoiseWithinThreeStandardErrors) {
  const double s2 = kS2;
  const auto tau = hold_times(kHold, 400);
  auto y = burgers_second_hold(tau);
  const double creep = y.back() - y.front();
  Rng rng(7);
  for (auto& v : y) v += 0.01 * creep * rng.normal();
  const HoldFit f = fit_hold(HoldForm::burgers, s2, tau, y, FitOptions{});
  ASSERT_TRUE(f.covariance_ok);
  EXPECT_LT(std::abs(f.values[1] - kEtaM), 3.0 * f.std_errors[1]);
  EXPECT_NEAR(f.rmse / (0.01 * creep), 1.0, 0.15);
}

TEST(ModelsHoldFit, RejectsBadInput) {
  const std::vector<double> tau{0, 1, 2, 3, 4, 5}, y{0, 1, 2, 3, 4, 5};
  EXPECT_THROW((void)fit_hold(HoldForm::burgers, -1.0, tau, y, FitOptions{}), InputError);
  const std::vector<double> shifted{1, 2, 3, 4, 5, 6};
  EXPECT_THROW((void)fit_hold(HoldForm::burgers, 1e6, shifted, y, FitOptions{}), InputError);
  const std::vector<double> few{0, 1, 2, 3, 4}, fy{0, 1, 2, 3, 4};
  EXPECT_THROW((void)fit_hold(HoldForm::burgers, 1e6, few, fy, FitOptions{}), InputError);
}

}  // namespace
}  // namespace creepdem::models
