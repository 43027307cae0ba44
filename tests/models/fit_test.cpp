// Fitting recovers known parameters: exactly (noise-free) and within the reported standard
// errors (1 % white noise). Closed-form/autodiff path and CVODE/numeric path.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/fit/goodness.hpp"
#include "models/random.hpp"
#include "models/simulate.hpp"

namespace creepdem::models {
namespace {

const BurgersParams kTrue{8e9, 2e16, 5e9, 5e13};

// Three ramp-and-hold stages (2 MPa/h ramps, 40 h holds) and one unloading.
PiecewiseLinear stepped_history() {
  const double h = 3600.0;
  return PiecewiseLinear(
      {0, 2.5 * h, 42.5 * h, 44 * h, 84 * h, 85.5 * h, 125.5 * h, 130 * h, 170 * h},
      {0, 5e6, 5e6, 8e6, 8e6, 11e6, 11e6, 2e6, 2e6});
}

std::vector<double> grid(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

std::vector<double> closed(const PiecewiseLinear& s, const std::vector<double>& t) {
  std::vector<double> y;
  for (double x : t)
    y.push_back(burgers_strain(kTrue.maxwell_modulus, kTrue.maxwell_viscosity, kTrue.kelvin_modulus,
                               kTrue.kelvin_viscosity, s, x));
  return y;
}

const std::vector<double> kStart{1.3e10, 1.0e16, 3e9, 1.5e14};

TEST(ModelsFitBurgers, ClosedFormRecoversNoiseFreeParameters) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 400);
  const auto y = closed(s, t);
  const FitResult r = fit_burgers_closed_form(s, t, y, kStart, FitOptions{});
  ASSERT_TRUE(r.converged) << r.message;
  const auto truth = kTrue.to_vector();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.values[i] / truth[i], 1.0, 1e-4) << r.names[i];
  EXPECT_LT(r.rmse, 1e-10);
}

TEST(ModelsFitBurgers, OnePercentNoiseWithinThreeStandardErrors) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 600);
  auto y = closed(s, t);
  double ymax = 0.0;
  for (double v : y) ymax = std::max(ymax, std::abs(v));
  Rng rng(20240611);
  const double sd = 0.01 * ymax;  // 1 % of the largest strain, white
  for (auto& v : y) v += sd * rng.normal();
  const FitResult r = fit_burgers_closed_form(s, t, y, kStart, FitOptions{});
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.covariance_ok);
  const auto truth = kTrue.to_vector();
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::isfinite(r.std_errors[i]));
    EXPECT_GT(r.std_errors[i], 0.0);
    EXPECT_LT(std::abs(r.values[i] - truth[i]), 3.0 * r.std_errors[i]) << r.names[i];
  }
  // The residual RMSE estimates the noise level.
  EXPECT_NEAR(r.rmse / sd, 1.0, 0.1);
}

// A record without creep (strain = sigma / E_M): the Kelvin element and the Maxwell viscosity
// are not identifiable. The fit still returns values, without standard errors, and says so
// without Ceres' own diagnostics on the terminal (glog's "near rank deficient" lines).
TEST(ModelsFitBurgers, UnidentifiableParametersGiveNoStandardErrorsAndNoCeresLog) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 400);
  std::vector<double> y;
  for (double x : t) y.push_back(s.value(x) / kTrue.maxwell_modulus);
  testing::internal::CaptureStderr();
  const FitResult r = fit_burgers_closed_form(s, t, y, kStart, FitOptions{});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("rank deficient"), std::string::npos) << err;
  EXPECT_EQ(err.find("InitGoogleLogging"), std::string::npos) << err;
  EXPECT_FALSE(r.covariance_ok);
  EXPECT_NEAR(r.values[0] / kTrue.maxwell_modulus, 1.0, 1e-3);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(std::isnan(r.std_errors[i])) << r.names[i];
}

TEST(ModelsFitBurgers, HuberLossResistsOutliers) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 400);
  auto y = closed(s, t);
  Rng rng(7);
  for (auto& v : y) v += 1e-6 * rng.normal();
  for (std::size_t i = 13; i < y.size(); i += 37) y[i] += 2e-4;  // spikes, ~10 % of max strain
  FitOptions plain, huber;
  huber.loss = RobustLoss::huber;
  const FitResult a = fit_burgers_closed_form(s, t, y, kStart, plain);
  const FitResult b = fit_burgers_closed_form(s, t, y, kStart, huber);
  const double truth = kTrue.maxwell_viscosity;
  EXPECT_LT(std::abs(b.values[1] - truth), 0.2 * std::abs(a.values[1] - truth));
}

TEST(ModelsFitBurgers, FixedParameterStaysAndBadStartIsAnError) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 200);
  const auto y = closed(s, t);
  FitOptions o;
  o.fixed = {"maxwell_modulus"};
  auto start = kStart;
  start[0] = kTrue.maxwell_modulus;
  const FitResult r = fit_burgers_closed_form(s, t, y, start, o);
  EXPECT_NEAR(r.values[0], kTrue.maxwell_modulus, 1e-12 * kTrue.maxwell_modulus);
  EXPECT_TRUE(r.fixed[0]);
  EXPECT_NEAR(r.values[1] / kTrue.maxwell_viscosity, 1.0, 1e-4);
  o.fixed = {"nonsense"};
  EXPECT_THROW((void)fit_burgers_closed_form(s, t, y, start, o), InputError);
  EXPECT_THROW((void)fit_burgers_closed_form(s, t, y, {-1.0, 1e16, 1e9, 1e13}, FitOptions{}),
               InputError);
}

TEST(ModelsFitCvode, BurgersThroughCvodeRecoversParameters) {
  const auto s = stepped_history();
  const auto t = grid(600.0, 170 * 3600.0, 150);
  const auto y = closed(s, t);
  const BurgersModel model;
  const FitResult r =
      fit_model(model, LoadHistory{s, {}}, t, y, kStart, FitOptions{}, SimulationSettings{});
  const auto truth = kTrue.to_vector();
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(r.values[i] / truth[i], 1.0, 1e-4) << r.names[i] << " " << r.message;
}

TEST(ModelsFitCvode, DamageBurgersRecoversDamageLaw) {
  // Two creep stages (15 MPa, then 20 MPa until just before failure): the two stress levels
  // separate A_D from r, the accelerating tail separates damage from the Maxwell viscosity.
  const DamageBurgersModel model;
  // eta_M and tau_K = 1000 s chosen so every mechanism contributes ~1e-3 strain.
  const DamageBurgersParams truth{8e9, 2e14, 5e9, 5e12, 1e-9, 3.0};
  const LoadHistory h{PiecewiseLinear({0.0, 2e4, 2e4}, {15e6, 15e6, 20e6}), {}};
  const auto probe = simulate(model, truth.to_vector(), h, grid(0.0, 1e5, 2));
  ASSERT_TRUE(probe.failed);
  const auto t = grid(0.0, 2e4 + 0.97 * (probe.failure_time - 2e4), 80);
  const auto sim = simulate(model, truth.to_vector(), h, t);
  ASSERT_EQ(sim.strain.size(), t.size());
  const std::vector<double> start{9e9, 1.6e14, 6e9, 4e12, 1.2e-9, 2.7};
  const FitResult r = fit_model(model, h, t, sim.strain, start, FitOptions{}, SimulationSettings{});
  const auto tv = truth.to_vector();
  for (std::size_t i = 0; i < tv.size(); ++i)
    EXPECT_NEAR(r.values[i] / tv[i], 1.0, 1e-4) << r.names[i] << " " << r.message;
}

TEST(ModelsGoodness, StageErrorsAreExactForKnownResiduals) {
  std::vector<Stage> st(2);
  st[0].begin = 0;
  st[0].end = 2;
  st[1].begin = 2;
  st[1].end = 4;
  const std::vector<double> d{1, 3, 0, 2};
  const std::vector<double> p{2, 2, 0, 2};
  const auto e = stage_errors(st, d, p);
  EXPECT_DOUBLE_EQ(e[0].rmse, 1.0);
  EXPECT_DOUBLE_EQ(e[0].r2, 0.0);  // SS_res = 2 = SS_tot
  EXPECT_DOUBLE_EQ(e[1].rmse, 0.0);
  EXPECT_DOUBLE_EQ(e[1].r2, 1.0);
}

TEST(ModelsRng, DeterministicAndStandardNormal) {
  Rng a(42), b(42);
  double sum = 0.0, sq = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    sum += x;
    sq += x * x;
  }
  // Mean and variance of N(0,1) estimated from n samples: standard errors 1/sqrt(n), sqrt(2/n).
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sq / n, 1.0, 5.0 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace creepdem::models
