// Hidden-effect tests of the discrepancy workflow: virtual-lab records of the seed's multistage
// schedules (sample1/sample2) with exactly one effect switched on, white + AR(1) gauge noise and
// logger sampling. The workflow is not told the effect; it must name it, recover its parameter
// within the stated tolerance and shrink the model-error gap (RMS distance to the noise-free
// truth) by the stated factor. Negative controls must name nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "discovery/discover.hpp"
#include "models/arrhenius.hpp"
#include "models/burgers.hpp"
#include "models/damage_burgers.hpp"
#include "models/effect_burgers.hpp"
#include "models/lab/schedule.hpp"
#include "models/random.hpp"
#include "models/transient.hpp"
#include "models/virtual_lab.hpp"

namespace {

namespace m = creepdem::models;
namespace d = creepdem::discovery;

// Base Burgers parameters of the synthetic specimen: elastic 2.5e-3 at 20 MPa, Kelvin strain
// 1e-3 with tau_K = 1.4 h, secondary rate 1e-8 /s at 20 MPa.
constexpr double kEm = 8e9, kEtaM = 2e15, kEk = 2e10, kEtaK = 1e14;
constexpr double kWhite = 2e-6, kAr1 = 2e-6, kAr1Time = 1800.0;

m::LoadHistory schedule_history(const std::string& sample) {
  const auto s = m::read_schedule(std::string(CREEPDEM_SOURCE_DIR) + "/studies/lab/" + sample +
                                  "_schedule.toml");
  return {s.to_history(), {}};
}

struct Hidden {
  std::string name;    // test name
  std::string sample;  // schedule
  std::string effect;  // expected key
  double value;        // true value of the effect's reported parameter
  double tolerance;    // |log(fit/true)| for log parameters, |fit - true| otherwise
  bool log_tolerance;
  double gap_factor;  // required gap(before)/gap(after)
};

void PrintTo(const Hidden& h, std::ostream* os) { *os << h.name; }

struct Record {
  m::LabRecord record;
  std::vector<double> truth;  // noise-free model strain at the record times
};

// The logger of every hidden-effect record: 60 s in holds, 1 s on ramps, white + AR(1) strain
// noise, 5 kPa stress noise.
m::VirtualLabSettings hidden_lab(std::uint64_t seed) {
  m::VirtualLabSettings lab;
  lab.sampling_interval = 60.0;
  lab.ramp_sampling_interval = 1.0;
  lab.white_noise = kWhite;
  lab.ar1_noise = kAr1;
  lab.ar1_correlation_time = kAr1Time;
  lab.stress_noise = 0.005e6;
  lab.seed = seed;
  return lab;
}

Record make_record(const Hidden& h, std::uint64_t seed) {
  m::LoadHistory hist = schedule_history(h.sample);
  m::VirtualLabSettings lab = hidden_lab(seed);
  m::SimulationSettings sim;
  std::unique_ptr<m::CreepModel> model;
  std::vector<double> p{kEm, kEtaM, kEk, kEtaK};
  // Independent generators where models/ has one (Norton, damage, Arrhenius, virtual-lab drift),
  // the effect model itself for seating and degradation.
  if (h.effect == "norton") {
    model = std::make_unique<m::BurgersModel>(m::MaxwellDashpot::norton);
    const double sref = 15e6;  // same secondary rate as the linear specimen at 15 MPa
    p = {kEm, (sref / kEtaM) / std::pow(sref / m::kReferenceStress, h.value), h.value, kEk, kEtaK};
  } else if (h.effect == "damage") {
    model = std::make_unique<m::DamageBurgersModel>();
    p = {kEm, kEtaM, kEk, kEtaK, h.value, 4.0};
  } else if (h.effect == "arrhenius") {
    model = std::make_unique<m::BurgersModel>();
    sim.arrhenius = m::ArrheniusLaw{h.value, 293.15};
    // Lab temperature: a +-2 K daily cycle about 20 degC, piecewise linear every 2 h.
    std::vector<double> tt, tv;
    for (double t = 0.0; t <= hist.stress.end_time() + 7200.0; t += 7200.0) {
      tt.push_back(t);
      tv.push_back(293.15 + 2.0 * std::sin(2.0 * M_PI * t / 86400.0));
    }
    hist.temperature = m::PiecewiseLinear(tt, tv);
  } else if (h.effect == "seating") {
    m::EffectSwitches on;
    on.seating = true;
    model = std::make_unique<m::EffectBurgersModel>(on, m::EffectSettings{});
    p = {kEm, kEtaM, kEk, kEtaK, h.value, 5e6};
  } else if (h.effect == "degradation") {
    m::EffectSwitches on;
    on.degradation = true;
    model = std::make_unique<m::EffectBurgersModel>(on, m::EffectSettings{});
    p = {kEm, kEtaM, kEk, kEtaK, h.value};
  } else if (h.effect == "drift") {
    model = std::make_unique<m::BurgersModel>();
    lab.drift_rate = h.value;
  } else if (h.effect == "power_transient") {
    // models' power_transient model: elastic + linear steady dashpot (Norton n = 1) + the
    // strain-hardening power-law transient A (s/1 MPa) (t/1 h)^0.3; no Kelvin unit. h.value is
    // the transient strain after 1 h at 1 MPa.
    model = std::make_unique<m::PowerTransientModel>();
    p = {kEm, m::kReferenceStress / kEtaM, 1.0, h.value, 1.0, 0.3};
  } else if (h.effect == "stress_transient") {
    // models' lubby2 model with a constant Maxwell viscosity and the Kelvin modulus
    // E_K exp(k (s - 15 MPa)/1 MPa), k = h.value (the LUBBY2 modulus law about 15 MPa).
    model = std::make_unique<m::Lubby2Model>();
    p = {kEm, kEtaM, 0.0, kEk * std::exp(-15.0 * h.value), h.value, kEtaK, 0.0};
  } else {
    model = std::make_unique<m::BurgersModel>();
  }
  const auto v = m::run_virtual_lab(*model, p, hist, lab, sim);
  // The truth is the noise-free measured signal: for the gauge drift, the model plus the drift.
  Record out{v.record, v.model.strain};
  for (std::size_t i = 0; i < out.truth.size(); ++i)
    out.truth[i] += lab.drift_rate * (v.record.time[i] - v.record.time.front());
  return out;
}

double rms_gap(const std::vector<double>& a, const std::vector<double>& truth) {
  double s = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) s += (a[i] - truth[i]) * (a[i] - truth[i]);
  return std::sqrt(s / static_cast<double>(truth.size()));
}

// Default options except a smaller fit grid (400 of ~5000 samples) to stay CI-fast, and a
// single step (one effect is hidden; DiscoveryTwoEffects covers the iteration).
d::DiscoveryResult run(const m::LabRecord& rec) {
  d::DiscoveryOptions o;
  o.max_fit_points = 400;
  o.max_effects = 1;
  return d::discover(rec, m::SegmentationSettings{}, o);
}

// The workflow's reference stress (median creep-hold level), which the power-law transient's
// amplitude is written about.
double reference_stress(const d::DiscoveryResult& res) {
  std::vector<double> levels;
  for (const auto& s : res.stages)
    if (s.kind == m::StageKind::creep_hold) levels.push_back(s.level);
  return d::median(levels);
}

class DiscoveryHiddenEffect : public ::testing::TestWithParam<Hidden> {};

TEST_P(DiscoveryHiddenEffect, NamedRecoveredAndGapShrinks) {
  const Hidden& h = GetParam();
  const Record r = make_record(h, 20251213);
  const d::DiscoveryResult res = run(r.record);
  for (const auto& c : res.candidates)
    std::printf("  %-12s dBIC %10.2f  %s\n", d::info(c.effect).key, c.delta_bic,
                c.verdict().c_str());
  ASSERT_TRUE(res.named.has_value()) << "nothing named, expected " << h.effect;
  EXPECT_EQ(std::string(d::info(*res.named).key), h.effect);
  if (!res.named || std::string(d::info(*res.named).key) != h.effect) return;
  const auto& inf = d::info(*res.named);
  const double fitted = res.final_fit.value(inf.parameter);
  // The generator's transient is A (s/1 MPa)(t/1 h)^m, the effect's A' (s/s_ref)(t/1 h)^m.
  const double truth = h.effect == "power_transient"
                           ? h.value * reference_stress(res) / m::kReferenceStress
                           : h.value;
  const double err =
      h.log_tolerance ? std::abs(std::log(fitted / truth)) : std::abs(fitted - truth);
  const double before = rms_gap(res.prediction_before, r.truth);
  const double after = rms_gap(res.prediction_after, r.truth);
  std::printf(
      "  %s: true %.6g fitted %.6g (err %.3g, tol %.3g); gap %.3g -> %.3g (x%.2f); %.1f s\n",
      inf.parameter, truth, fitted, err, h.tolerance, before, after, before / after, res.seconds);
  EXPECT_LT(err, h.tolerance) << inf.parameter;
  EXPECT_GT(before / after, h.gap_factor);
}

// Tolerances and gap factors are the ones stated in docs/discovery.md.
INSTANTIATE_TEST_SUITE_P(
    Library, DiscoveryHiddenEffect,
    ::testing::Values(
        Hidden{"seating_a03_sample1", "sample1", "seating", 0.3, 0.1, false, 3.0},
        Hidden{"seating_a06_sample2", "sample2", "seating", 0.6, 0.1, false, 3.0},
        Hidden{"norton_n2_sample1", "sample1", "norton", 2.0, 0.15, false, 3.0},
        Hidden{"norton_n3_sample2", "sample2", "norton", 3.0, 0.15, false, 3.0},
        Hidden{"damage_1e12_sample1", "sample1", "damage", 1.0e-12, 0.4, true, 3.0},
        Hidden{"damage_3e12_sample2", "sample2", "damage", 3.0e-12, 0.4, true, 3.0},
        Hidden{"arrhenius_Q60k_sample1", "sample1", "arrhenius", 60e3, 12e3, false, 3.0},
        Hidden{"arrhenius_Q100k_sample2", "sample2", "arrhenius", 100e3, 15e3, false, 3.0},
        Hidden{"degradation_100h_sample1", "sample1", "degradation", 100 * 3600.0, 0.25, true, 3.0},
        Hidden{"degradation_40h_sample2", "sample2", "degradation", 40 * 3600.0, 0.25, true, 3.0},
        Hidden{"drift_1e9_sample1", "sample1", "drift", 1e-9, 0.2e-9, false, 3.0},
        Hidden{"drift_3e9_sample2", "sample2", "drift", 3e-9, 0.3e-9, false, 3.0},
        Hidden{"power_transient_1e5_sample1", "sample1", "power_transient", 1e-5, 0.2, true, 3.0},
        Hidden{"power_transient_3e5_sample2", "sample2", "power_transient", 3e-5, 0.2, true, 3.0},
        Hidden{"stress_transient_k004_sample1", "sample1", "stress_transient", -0.04, 0.01, false,
               3.0},
        Hidden{"stress_transient_k010_sample2", "sample2", "stress_transient", -0.10, 0.02, false,
               3.0}),
    [](const ::testing::TestParamInfo<Hidden>& i) { return i.param.name; });

struct Control {
  std::string name, sample;
  double white, ar1;
  double scatter;  // lognormal sd of the base parameters, per record
  std::uint64_t seed;
};

void PrintTo(const Control& c, std::ostream* os) { *os << c.name; }

class DiscoveryNegativeControl : public ::testing::TestWithParam<Control> {};

m::LabRecord control_record(const Control& c) {
  m::LoadHistory hist = schedule_history(c.sample);
  m::VirtualLabSettings lab;
  lab.sampling_interval = 60.0;
  lab.ramp_sampling_interval = 1.0;
  lab.white_noise = c.white;
  lab.ar1_noise = c.ar1;
  lab.ar1_correlation_time = kAr1Time;
  lab.stress_noise = 0.005e6;
  lab.seed = c.seed;
  m::Rng rng(c.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<double> p{kEm, kEtaM, kEk, kEtaK};
  for (auto& v : p) v *= std::exp(c.scatter * rng.normal());
  const m::BurgersModel model;
  return m::run_virtual_lab(model, p, hist, lab).record;
}

TEST_P(DiscoveryNegativeControl, NamesNothing) {
  const Control& c = GetParam();
  const d::DiscoveryResult res = run(control_record(c));
  for (const auto& x : res.candidates)
    std::printf("  %-12s dBIC %10.2f  %s\n", d::info(x.effect).key, x.delta_bic,
                x.verdict().c_str());
  EXPECT_FALSE(res.named.has_value()) << "named " << d::info(*res.named).key;
}

INSTANTIATE_TEST_SUITE_P(
    Controls, DiscoveryNegativeControl,
    ::testing::Values(Control{"white_sample1", "sample1", 3e-6, 0.0, 0.0, 11},
                      Control{"ar1_sample2", "sample2", 2e-6, 3e-6, 0.0, 12},
                      Control{"scatter_sample1", "sample1", 2e-6, 2e-6, 0.3, 13},
                      Control{"scatter_sample2", "sample2", 2e-6, 2e-6, 0.3, 14}),
    [](const ::testing::TestParamInfo<Control>& i) { return i.param.name; });

}  // namespace

namespace {

// Two effects hidden at once: the iterative workflow (default max_effects) must name both, in
// either order, and then stop (the third round names nothing); the gap to the truth shrinks.
struct TwoHidden {
  std::string name, sample, first, second;
};

void PrintTo(const TwoHidden& h, std::ostream* os) { *os << h.name; }

class DiscoveryTwoEffects : public ::testing::TestWithParam<TwoHidden> {};

TEST_P(DiscoveryTwoEffects, NamesBothAndStops) {
  const TwoHidden& h = GetParam();
  m::LoadHistory hist = schedule_history(h.sample);
  m::VirtualLabSettings lab = hidden_lab(20251218);
  std::unique_ptr<m::CreepModel> model;
  std::vector<double> p;
  const double sref = 15e6;  // the Norton laws have the linear specimen's rate at 15 MPa
  if (h.name.rfind("norton_drift", 0) == 0) {
    // Norton n = 3 (models' norton_burgers) plus gauge drift 3e-9 /s (the virtual lab's).
    model = std::make_unique<m::BurgersModel>(m::MaxwellDashpot::norton);
    p = {kEm, (sref / kEtaM) / std::pow(sref / m::kReferenceStress, 3.0), 3.0, kEk, kEtaK};
    lab.drift_rate = 3e-9;
  } else {
    // models' power_transient: Norton n = 2.5 steady state and a power-law transient
    // A = 3e-5 (s/1 MPa)(t/1 h)^0.3.
    model = std::make_unique<m::PowerTransientModel>();
    p = {kEm, (sref / kEtaM) / std::pow(sref / m::kReferenceStress, 2.5), 2.5, 3e-5, 1.0, 0.3};
  }
  const auto v = m::run_virtual_lab(*model, p, hist, lab, m::SimulationSettings{});
  std::vector<double> truth = v.model.strain;
  for (std::size_t i = 0; i < truth.size(); ++i)
    truth[i] += lab.drift_rate * (v.record.time[i] - v.record.time.front());
  d::DiscoveryOptions o;
  o.max_fit_points = 400;
  const d::DiscoveryResult res = d::discover(v.record, m::SegmentationSettings{}, o);
  for (const auto& r : res.rounds) {
    std::printf("  round on %s: named %s\n", r.base.c_str(),
                r.named ? d::info(*r.named).key : "none");
    for (const auto& c : r.candidates)
      std::printf("    %-16s dBIC %10.2f  %s\n", d::info(c.effect).key, c.delta_bic,
                  c.verdict().c_str());
  }
  std::vector<std::string> named;
  for (auto e : res.named_sequence) named.emplace_back(d::info(e).key);
  ASSERT_EQ(named.size(), 2u);
  EXPECT_TRUE((named[0] == h.first && named[1] == h.second) ||
              (named[0] == h.second && named[1] == h.first))
      << named[0] << ", " << named[1];
  EXPECT_EQ(res.rounds.size(), 3u);  // the third round names nothing
  const double before = rms_gap(res.prediction_before, truth);
  const double after = rms_gap(res.prediction_after, truth);
  const double after_first = [&] {
    double s = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < res.gap.size(); ++k) {
      s +=
          res.rounds[0].stage_rmse_after[k] * res.rounds[0].stage_rmse_after[k] * res.gap[k].points;
      n += res.gap[k].points;
    }
    return std::sqrt(s / static_cast<double>(n));
  }();
  std::printf("  gap to truth %.3g -> %.3g (x%.1f); record RMSE %.3g -> %.3g -> %.3g; %.1f s\n",
              before, after, before / after, res.rmse_before, after_first, res.rmse_after,
              res.seconds);
  EXPECT_GT(before / after, 3.0);
}

INSTANTIATE_TEST_SUITE_P(Iterative, DiscoveryTwoEffects,
                         ::testing::Values(TwoHidden{"norton_drift_sample2", "sample2", "norton",
                                                     "drift"},
                                           TwoHidden{"power_transient_norton_sample1", "sample1",
                                                     "power_transient", "norton"}),
                         [](const ::testing::TestParamInfo<TwoHidden>& i) { return i.param.name; });

}  // namespace
