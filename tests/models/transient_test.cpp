// The transient-creep models of models/transient.hpp: CVODE against their closed forms under
// constant stress and stepped / ramped histories (< 1e-6 relative), and Ceres fits that recover
// known parameters (noise-free) and bracket them within 3 standard errors (1 % white noise).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/model_registry.hpp"
#include "models/random.hpp"
#include "models/simulate.hpp"
#include "models/transient.hpp"

namespace creepdem::models {
namespace {

constexpr double kH = 3600.0;

// Salt-like parameter sets (strains of order 1e-3 at 15 MPa, transients over tens of hours).
// power_transient: steady 1e-9 /s and transient 5e-4 after 1 h at 15 MPa.
const std::vector<double> kPower{
    2e10, 1e-9 / std::pow(15.0, 4.0), 4.0, 5e-4 / std::pow(15.0, 1.5), 1.5, 0.3};
const std::vector<double> kLog{2e10, 1e-9 / std::pow(15.0, 4.0), 4.0, 0.23, 1e-3};
const std::vector<double> kLubby2{2e10, 1e17, -0.15, 3e10, -0.1, 3e14, -0.08};
const std::vector<double> kProny{2e10, 1e17, 1e11, 5e10, 3e10, 2e10, 4e10};

std::vector<double> log_times(double a, double b, int n) {
  std::vector<double> v{0.0};
  for (int i = 0; i < n; ++i) v.push_back(a * std::pow(b / a, i / double(n - 1)));
  return v;
}

// Stepped history 6 -> 12 -> 18 -> 4 MPa (hold 40 h each), as a SteppedStress.
SteppedStress steps() { return {{0.0, 40 * kH, 80 * kH, 120 * kH}, {6e6, 12e6, 18e6, 4e6}}; }

// Output times: log-spaced inside every hold of `s`, so each transient is resolved.
std::vector<double> hold_times(const std::vector<double>& starts, double end, int per_hold) {
  std::vector<double> t;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const double t1 = i + 1 < starts.size() ? starts[i + 1] : end;
    for (double u : log_times(20.0, t1 - starts[i] - 1.0, per_hold)) t.push_back(starts[i] + u);
  }
  return t;
}

double worst_relative(const SimulationResult& r, const std::vector<double>& t,
                      const std::function<double(double)>& ref) {
  double worst = 0.0, scale = 0.0;
  for (double x : t) scale = std::max(scale, std::abs(ref(x)));
  EXPECT_EQ(r.strain.size(), t.size());
  for (std::size_t i = 0; i < r.strain.size(); ++i)
    worst = std::max(worst, std::abs(r.strain[i] - ref(t[i])) / scale);
  return worst;
}

TEST(ModelsTransientCvode, PowerLawConstantStressMatchesClosedForm) {
  const PowerTransientModel model;
  const double s = 15e6;
  const LoadHistory h{PiecewiseLinear({0.0}, {s}), {}};
  const auto t = log_times(1.0, 3e5, 60);
  const auto r = simulate(model, kPower, h, t);
  const auto ref = [&](double x) {
    return s / kPower[0] + kPower[1] * std::pow(15.0, kPower[2]) * x +
           kPower[3] * std::pow(15.0, kPower[4]) * std::pow(x / kH, kPower[5]);
  };
  const double w = worst_relative(r, t, ref);
  std::printf("power_transient constant stress: worst relative %.3g\n", w);
  EXPECT_LT(w, 1e-6);
}

TEST(ModelsTransientCvode, PowerLawRampsStepsAndUnloadingMatchStrainHardeningClosedForm) {
  const PowerTransientModel model;
  // Ramps at 2 MPa/h, holds, a jump, an unloading to 3 MPa and to zero (transient stops).
  const PiecewiseLinear s(
      {0, 3 * kH, 40 * kH, 40 * kH, 80 * kH, 84 * kH, 120 * kH, 121 * kH, 150 * kH},
      {0, 6e6, 6e6, 14e6, 14e6, 3e6, 3e6, 0.0, 0.0});
  const LoadHistory h{s, {}};
  std::vector<double> t;
  for (int i = 0; i <= 300; ++i) t.push_back(150 * kH * i / 300.0);
  const auto r = simulate(model, kPower, h, t);
  const double w =
      worst_relative(r, t, [&](double x) { return power_transient_strain(kPower, s, x); });
  std::printf("power_transient ramps/steps: worst relative %.3g\n", w);
  EXPECT_LT(w, 1e-6);
  // Strain hardening: after the step to 14 MPa the transient continues from the strain reached,
  // so its rate is below that of a virgin specimen loaded to 14 MPa at the same clock time.
  const double tau = 1 * kH;
  const double hardened =
      r.strain_rate[static_cast<std::size_t>((40 * kH + tau) / (150 * kH) * 300)];
  const double virgin =
      kPower[3] * kPower[5] * std::pow(14.0, kPower[4]) * std::pow(tau / kH, kPower[5] - 1.0) / kH;
  EXPECT_LT(hardened, virgin);
}

TEST(ModelsTransientCvode, LogarithmicConstantAndSteppedMatchClosedForm) {
  const LogTransientModel model;
  const double s = 15e6;
  {
    const LoadHistory h{PiecewiseLinear({0.0}, {s}), {}};
    const auto t = log_times(1.0, 3e5, 60);
    const auto r = simulate(model, kLog, h, t);
    const auto ref = [&](double x) {
      return s / kLog[0] * (1.0 + kLog[3] * std::log1p(kLog[4] * x)) +
             kLog[1] * std::pow(15.0, kLog[2]) * x;
    };
    const double w = worst_relative(r, t, ref);
    std::printf("log_transient constant stress: worst relative %.3g\n", w);
    EXPECT_LT(w, 1e-6);
  }
  const SteppedStress st = steps();
  const LoadHistory h{st.to_piecewise(160 * kH), {}};
  const auto t = hold_times(st.step_times, 160 * kH, 40);
  const auto r = simulate(model, kLog, h, t);
  const double w =
      worst_relative(r, t, [&](double x) { return log_transient_strain(kLog, st, x); });
  std::printf("log_transient stepped: worst relative %.3g\n", w);
  EXPECT_LT(w, 1e-6);
}

TEST(ModelsTransientCvode, Lubby2ConstantAndSteppedMatchClosedForm) {
  const Lubby2Model model;
  const SteppedStress st = steps();
  const LoadHistory h{st.to_piecewise(160 * kH), {}};
  const auto t = hold_times(st.step_times, 160 * kH, 40);
  const auto r = simulate(model, kLubby2, h, t);
  const double w = worst_relative(r, t, [&](double x) { return lubby2_strain(kLubby2, st, x); });
  std::printf("lubby2 stepped: worst relative %.3g\n", w);
  EXPECT_LT(w, 1e-6);
  // With all exponents zero LUBBY2 is Burgers.
  std::vector<double> p = kLubby2;
  p[2] = p[4] = p[6] = 0.0;
  const auto rb = simulate(model, p, h, t);
  const double wb = worst_relative(
      rb, t, [&](double x) { return burgers_strain(p[0], p[1], p[3], p[5], h.stress, x); });
  EXPECT_LT(wb, 1e-6);
}

TEST(ModelsTransientCvode, PronyMatchesBoltzmannSuperposition) {
  const PronyModel model;
  const PiecewiseLinear s(
      {0, 3 * kH, 40 * kH, 40 * kH, 80 * kH, 84 * kH, 120 * kH, 121 * kH, 150 * kH},
      {0, 6e6, 6e6, 14e6, 14e6, 3e6, 3e6, 0.0, 0.0});
  const LoadHistory h{s, {}};
  std::vector<double> t;
  for (int i = 0; i <= 300; ++i) t.push_back(150 * kH * i / 300.0);
  const auto r = simulate(model, kProny, h, t);
  const double w =
      worst_relative(r, t, [&](double x) { return prony_strain(model, kProny, s, x); });
  std::printf("prony ramps/steps/recovery: worst relative %.3g\n", w);
  EXPECT_LT(w, 1e-6);
  // One element is Burgers.
  const PronyModel one(1, 1e4, 1e4);
  const std::vector<double> p1{8e9, 2e16, 5e9};  // tau = 1e4 s: eta_K = 5e13 Pa s
  for (double x : {1e3, 5e4, 2e5, 5e5})
    EXPECT_NEAR(prony_strain(one, p1, s, x), burgers_strain(8e9, 2e16, 5e9, 5e13, s, x), 1e-15);
  EXPECT_THROW(PronyModel(0), InputError);
  EXPECT_THROW(PronyModel(3, 1e3, 1e3), InputError);
}

TEST(ModelsTransientRegistry, NamesAndParameterValidation) {
  for (const char* n : {"power_transient", "log_transient", "lubby2", "prony"}) {
    const auto m = make_model(n);
    EXPECT_EQ(m->name(), n);
    EXPECT_TRUE(m->validate(m->typical_parameters()).empty()) << n;
  }
  std::vector<double> bad = kPower;
  bad[5] = 1.5;  // time exponent must be < 1
  EXPECT_THROW(PowerTransientModel().require_valid(bad), InputError);
}

// ---- fits ----

struct FitCase {
  std::unique_ptr<CreepModel> model;
  std::vector<double> truth;
};

// The record of a fit test: four holds (6, 12, 18 MPa, then unloading to 4 MPa) with 1-h ramps,
// sampled log-spaced inside each hold.
LoadHistory fit_history() {
  return {PiecewiseLinear({0, kH, 40 * kH, 41 * kH, 80 * kH, 81 * kH, 120 * kH, 121 * kH, 160 * kH},
                          {0, 6e6, 6e6, 12e6, 12e6, 18e6, 18e6, 4e6, 4e6}),
          {}};
}
std::vector<double> fit_times() {
  return hold_times({kH, 41 * kH, 81 * kH, 121 * kH}, 160 * kH, 35);
}

std::vector<double> perturbed(const CreepModel& m, const std::vector<double>& p) {
  // Log parameters x1.5 / x0.7 alternately, linear ones shifted by 10 % of their range.
  const auto specs = m.parameters();
  std::vector<double> s = p;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (specs[i].log_scale)
      s[i] *= i % 2 ? 0.7 : 1.5;
    else
      s[i] += (i % 2 ? -0.05 : 0.05) * (specs[i].upper - specs[i].lower);
    s[i] = std::clamp(s[i], specs[i].lower, specs[i].upper);
  }
  return s;
}

void check_fit(const CreepModel& model, const std::vector<double>& truth, double noise_tol) {
  const LoadHistory h = fit_history();
  const auto t = fit_times();
  SimulationSettings sim;
  sim.relative_tolerance = 1e-10;
  const auto y0 = simulate(model, truth, h, t, sim).strain;
  FitOptions fo;
  fo.max_iterations = 200;
  const auto start = perturbed(model, truth);
  {
    const FitResult r = fit_model(model, h, t, y0, start, fo, sim);
    double worst = 0.0;
    for (std::size_t i = 0; i < truth.size(); ++i)
      worst =
          std::max(worst, std::abs(r.values[i] - truth[i]) / std::max(std::abs(truth[i]), 1e-3));
    std::printf("%s noise-free: worst relative parameter error %.3g (%d iterations, %.2f s)\n",
                model.name().c_str(), worst, r.iterations, r.seconds);
    EXPECT_LT(worst, noise_tol) << model.name();
  }
  double ymax = 0.0;
  for (double v : y0) ymax = std::max(ymax, std::abs(v));
  Rng rng(20251218);
  std::vector<double> y = y0;
  for (auto& v : y) v += 0.01 * ymax * rng.normal();
  const FitResult r = fit_model(model, h, t, y, truth, fo, sim);
  ASSERT_TRUE(r.covariance_ok) << model.name() << ": " << r.message;
  int inside = 0;
  const auto specs = model.parameters();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    // In the fitted coordinate: u = log p for log-scale parameters (sigma_u = sigma_p / p),
    // where the covariance is computed and the likelihood is close to Gaussian.
    const double z = specs[i].log_scale
                         ? std::log(r.values[i] / truth[i]) / (r.std_errors[i] / r.values[i])
                         : (r.values[i] - truth[i]) / r.std_errors[i];
    std::printf("  %-28s true %-12.5g fit %-12.5g se %-10.3g z %.2f\n", r.names[i].c_str(),
                truth[i], r.values[i], r.std_errors[i], z);
    inside += std::abs(z) < 3.0;
  }
  EXPECT_EQ(inside, static_cast<int>(truth.size())) << model.name();
}

TEST(ModelsTransientFit, PowerLawRecoversParameters) {
  check_fit(PowerTransientModel{}, kPower, 1e-4);
}
TEST(ModelsTransientFit, LogarithmicRecoversParameters) {
  check_fit(LogTransientModel{}, kLog, 1e-4);
}
TEST(ModelsTransientFit, Lubby2RecoversParameters) { check_fit(Lubby2Model{}, kLubby2, 1e-4); }
// Three elements whose times (3e2, 3e3, 3e4 s) the 40-h holds resolve: a longer retardation
// time than the record is not identifiable from it (its covariance is rank-deficient).
TEST(ModelsTransientFit, PronyRecoversParameters) {
  check_fit(PronyModel(3, 3e2, 3e4), {2e10, 1e17, 5e10, 3e10, 2e10}, 1e-4);
}

}  // namespace
}  // namespace creepdem::models
