// Per-hold fits (fit_hold): the hold forms are exact inside a hold of a multistage history
// (Burgers closed-form superposition; damage-Burgers integrated by CVODE), so noise-free holds
// are recovered to the stated tolerances, including the history-dependent Kelvin amplitude and
// remaining life; a Burgers hold form cannot follow an accelerating (tertiary) hold. Every
// registry model's per-hold fit (fit_hold_model, as compare runs it) recovers a noise-free
// hold that the model itself produces from rest.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/model_registry.hpp"
#include "models/random.hpp"
#include "models/report/compare.hpp"
#include "models/simulate.hpp"
#include "models/transient.hpp"
#include "models/virtual_lab.hpp"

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
  const double r = 4.0,
               ad = 1.0 / ((r + 1.0) * std::pow(s2 / 1e6, r) * 60.0 * kH);  // t_f(s2) = 60 h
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
  const SimulationResult fail =
      simulate(model, p.to_vector(), LoadHistory{hist, {}}, std::vector<double>{t1 + 1.5 * life});
  ASSERT_TRUE(fail.failed);
  EXPECT_NEAR((fail.failure_time - t1) / life, 1.0, 1e-4);

  const HoldFit d = fit_hold(HoldForm::damage_burgers, s2, tau, sim.strain, FitOptions{});
  const double creep = sim.strain.back() - sim.strain.front();
  EXPECT_NEAR(d.values[4] / life, 1.0, 1e-3) << "remaining life";
  EXPECT_NEAR(d.values[5] / r, 1.0, 1e-2) << "damage exponent";
  EXPECT_NEAR(d.values[1] / (kEtaM * std::pow(x0r1, 1.0 / (r + 1.0))), 1.0, 1e-3)
      << "eta_M (1 - D0)";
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

// Parameters of each registry model for a 30-h hold at 10 MPa from rest with a visible
// transient and steady part (the typical values, except damage: t_f = 40 h at 10 MPa).
std::vector<double> hold_parameters(const std::string& name) {
  auto p = make_model(name)->typical_parameters();
  if (name == "damage_burgers") p = {kEM, kEtaM, kEK, kEtaK, 1.0 / (4.0 * 1e3 * 40 * kH), 3.0};
  return p;
}

// What a per-hold fit of a hold from rest must return: eps_0 = sigma/E_M, then the model's
// parameters (fit_hold_from_rest), or the closed forms' eta, A = sigma/E_K, tau_K [, t_r, r].
std::vector<double> expected_hold_values(const std::string& name, const std::vector<double>& p,
                                         double sigma) {
  if (name == "burgers") return {sigma / p[0], p[1], sigma / p[2], p[3] / p[2]};
  if (name == "damage_burgers") {
    const double tr = 1.0 / ((p[5] + 1.0) * p[4] * std::pow(sigma / 1e6, p[5]));
    return {sigma / p[0], p[1], sigma / p[2], p[3] / p[2], tr, p[5]};
  }
  std::vector<double> v = p;
  v[0] = sigma / p[0];
  return v;
}

TEST(ModelsHoldFit, EveryRegistryModelRecoversItsOwnHoldFromRest) {
  const double sigma = 10e6, hold = 30 * kH;
  const auto tau = hold_times(hold, 300);
  const LoadHistory step{PiecewiseLinear({0.0, hold}, {sigma, sigma}), {}};
  SimulationSettings sim;
  sim.relative_tolerance = 1e-10;
  for (const auto& name : model_names()) {
    const auto model = make_model(name);
    const auto specs = model->parameters();
    const auto p = hold_parameters(name);
    const SimulationResult data = simulate(*model, p, step, tau, sim);
    ASSERT_EQ(data.strain.size(), tau.size()) << name;
    const double creep = data.strain.back() - data.strain.front();
    ASSERT_GT(creep, 0.0) << name;
    // Start: the stress dependences at their true values (a whole-record fit's role), every
    // other parameter 30 % off.
    std::vector<double> start = p;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!specs[i].stress_dependence) start[i] = specs[i].log_scale ? 1.3 * p[i] : 0.9 * p[i];
    FitOptions fo;
    fo.max_iterations = 200;
    const HoldFit f = fit_hold_model(name, sigma, tau, data.strain, start, fo, sim);
    EXPECT_EQ(f.model, name);
    EXPECT_EQ(f.method, closed_hold_form(name) ? "closed_form" : "cvode_from_rest") << name;
    std::cout << name << ": RMSE / creep strain " << f.rmse / creep << "\n";
    EXPECT_LT(f.rmse, 1e-5 * creep) << name;
    const auto curve = hold_fit_strain(f, sigma, tau, sim);
    ASSERT_EQ(curve.size(), tau.size());
    for (std::size_t i = 0; i < tau.size(); i += 25)
      EXPECT_NEAR(curve[i], data.strain[i], 2e-5 * creep) << name << " at tau " << tau[i];
    const auto want = expected_hold_values(name, p, sigma);
    ASSERT_EQ(f.values.size(), want.size()) << name;
    for (std::size_t i = 0; i < want.size(); ++i) {
      // Within one hold, a Prony unit much slower than the hold creeps almost linearly and
      // trades off with the Maxwell dashpot: only the strain is checked for those.
      if (name == "prony" && i >= 1) {
        const PronyModel prony;
        if (i == 1 || prony.retardation_time(p, i - 2) > hold / 10) continue;
      }
      if (want[i] == 0.0)
        EXPECT_EQ(f.values[i], 0.0) << name << " " << f.names[i];  // held
      else
        EXPECT_NEAR(f.values[i] / want[i], 1.0, 1e-3) << name << " " << f.names[i];
    }
  }
}

// A record handed to compare as it is (no file).
class RecordReader final : public ReferenceReader {
 public:
  explicit RecordReader(LabRecord r) : r_(std::move(r)) {}
  [[nodiscard]] std::string kind() const override { return "lab"; }
  [[nodiscard]] ReferenceRecord read() const override {
    ReferenceRecord ref;
    ref.kind = "lab";
    ref.description = "virtual lab, two Burgers holds";
    ref.source = "memory";
    ref.record = r_;
    return ref;
  }

 private:
  LabRecord r_;
};

TEST(ModelsHoldFit, CompareFitsEveryHoldWithEveryModelAndTabulatesThem) {
  // Burgers under two 8-h holds (5 and 10 MPa) sampled every 120 s with 1e-7 strain noise.
  const PiecewiseLinear hist({0, 60, 60 + 8 * kH, 120 + 8 * kH, 120 + 16 * kH},
                             {0, 5e6, 5e6, 10e6, 10e6});
  VirtualLabSettings lab;
  lab.sampling_interval = 120.0;
  lab.ramp_sampling_interval = 5.0;
  lab.white_noise = 1e-7;
  lab.stress_noise = 1e3;
  lab.seed = 5;
  const BurgersParams truth{kEM, kEtaM, kEK, kEtaK};
  const auto v = run_virtual_lab(BurgersModel{}, truth.to_vector(), LoadHistory{hist, {}}, lab);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("creepdem_hold_fit_compare_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  CompareOptions o;
  o.out_dir = (dir / "out").string();
  o.plots = false;
  o.max_fit_points = 300;
  o.max_iterations = 30;
  o.max_hold_points = 80;
  const CompareSummary sum = run_compare(RecordReader(v.record), o);
  const auto names = model_names();
  ASSERT_EQ(sum.holds.size(), 2u);
  for (const auto& h : sum.holds) {
    ASSERT_EQ(h.fits.size(), names.size());
    for (std::size_t m = 0; m < names.size(); ++m) {
      EXPECT_EQ(h.fits[m].model, names[m]);
      EXPECT_EQ(sum.models[m].fit.model, names[m]);  // same order as the whole-record fits
    }
    // The models with Kelvin units represent a Burgers hold: per-hold RMSE at the noise
    // (1e-7). A power-law or logarithmic transient is another shape: a few % of the creep.
    for (const auto& f : h.fits) {
      const bool kelvin = f.model != "power_transient" && f.model != "log_transient";
      EXPECT_LT(f.rmse, kelvin ? 3e-7 : 0.1 * h.creep_strain) << f.model << " stage " << h.stage;
    }
  }
  // hold_fits.csv: each model in each hold; model_ranking.csv: the per-hold column for each.
  std::ifstream csv(dir / "out" / "hold_fits.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_NE(line.find(",model,parameter,"), std::string::npos) << line;
  std::set<std::string> seen;
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), 18u) << line;
    seen.insert(c[1] + " " + c[8]);
  }
  for (const auto& h : sum.holds)
    for (const auto& n : names) EXPECT_EQ(seen.count(std::to_string(h.stage) + " " + n), 1u) << n;
  std::ifstream rank(dir / "out" / "model_ranking.csv");
  std::getline(rank, line);
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "hold_fit_rmse_rel_max");
  int rows = 0;
  while (std::getline(rank, line)) {
    EXPECT_TRUE(std::isfinite(std::stod(line.substr(line.rfind(',') + 1)))) << line;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(names.size()));
  std::ifstream md(dir / "out" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const auto table = report.find("### Axial strain");
  ASSERT_NE(table, std::string::npos);
  for (const auto& n : names)
    EXPECT_NE(report.find(" " + n + " RMSE / creep |", table), std::string::npos) << n;
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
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
