// Hidden-effect test of the DEM path (docs/discovery.md "DEM path"): a 'measured' record from
// the quick study (375 balls, phi_B = 1) with four creep holds with flat-joint stress corrosion
// switched on through the study file's [contacts.stress_corrosion] table, sampled and perturbed
// by models' virtual lab. The workflow runs with the DEM base without stress corrosion and is
// not told what is hidden: it must localise the gap in the last creep stage, name the
// stress-corrosion effect (key `degradation`), recover the rate and shrink the gap to the
// noise-free truth. The negative control, a record of the base run plus white noise, must name
// nothing. Both share one DemBase, so its cached runs serve both. Label `slow` (minutes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "discovery/dem_base.hpp"
#include "discovery/discover.hpp"
#include "study/ucmct.hpp"

namespace {

namespace d = creepdem::discovery;
namespace m = creepdem::models;
namespace st = creepdem::study;

// The hidden physics (Potyondy 2007 form): beta_1 = 80 MPa per DEM second, beta_2 = 10,
// sigma_a = 0.3 sigma_t. The rate lies between lattice points of the base's search.
constexpr double kRate = 8e7;
constexpr double kExponent = 10.0, kActivation = 0.3;
// Gauge: white 3e-7 plus AR(1) 3e-7 with a 10-h correlation time, 10-min logger, 5 kPa stress.
constexpr double kWhite = 3e-7, kAr1 = 3e-7, kAr1Time = 36000.0, kInterval = 600.0;

std::string source(const std::string& rel) { return std::string(CREEPDEM_SOURCE_DIR) + "/" + rel; }

std::string cache_dir() {
  static const std::string dir = [] {
    const auto p = std::filesystem::temp_directory_path() / "creepdem-dem-discovery-cache";
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return dir;
}

double rms_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

// quick.toml with a fourth creep stage at 11.55 MPa. The hidden corrosion shows from the
// 9.9-MPa hold on (the lower holds stay below its activation), and the held-out check needs
// the effect in both folds (odd and even holds): holds 3 and 4 carry it.
st::Study four_stage_quick() {
  std::string text = st::load_study(source("studies/quick.toml")).text;
  const auto pos = text.find("\n[test.time_scale]");
  if (pos == std::string::npos) throw std::runtime_error("quick.toml has no [test.time_scale]");
  text.insert(pos, "\n[[test.stage]]\nstress_MPa = 11.55\nduration_h = 100.0\n");
  return st::parse_study(text, "quick4.toml", source("studies"));
}

d::DiscoveryOptions options() {
  d::DiscoveryOptions o;
  o.base = "dem";
  o.max_fit_points = 400;
  o.bootstrap_resamples = 5;  // each resample is a DEM fit; the cache makes most of them free
  return o;
}

class DemDiscovery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    d::DemBaseOptions bo;
    bo.cache_dir = cache_dir();
    bo.corrosion_exponent = kExponent;  // held at the truth: only the rate is recovered
    bo.corrosion_activation_ratio = kActivation;
    bo.rate_lower = 1e5;
    bo.rate_upper = 1e9;
    bo.log = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    base_ = std::make_unique<d::DemBase>(four_stage_quick(), bo);
  }
  static void TearDownTestSuite() { base_.reset(); }
  static std::unique_ptr<d::DemBase> base_;
};
std::unique_ptr<d::DemBase> DemDiscovery::base_;

TEST_F(DemDiscovery, HiddenStressCorrosionIsNamedAndRecovered) {
  // The hidden run goes through the study schema and the UCMCT runner, as a user's would.
  char table[200];
  std::snprintf(table, sizeof table,
                "\n[contacts.stress_corrosion]\nrate_MPa_per_s = %.17g\nexponent = %.17g\n"
                "activation_ratio = %.17g\n",
                kRate / 1e6, kExponent, kActivation);
  std::string text = base_->study().text;
  // The table must sit before the next top-level table: append it to the [contacts.*] block by
  // inserting it ahead of [genesis].
  const auto pos = text.find("\n[genesis]");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos, table);
  const st::Study hidden = st::parse_study(text, "quick+corrosion.toml", source("studies"));
  ASSERT_TRUE(hidden.contacts.stress_corrosion.enabled);
  ASSERT_DOUBLE_EQ(hidden.contacts.stress_corrosion.rate, kRate);
  const st::RunRecord run = st::run_study(hidden, {cache_dir(), {}});

  m::VirtualLabSettings lab;
  lab.sampling_interval = kInterval;
  lab.white_noise = kWhite;
  lab.ar1_noise = kAr1;
  lab.ar1_correlation_time = kAr1Time;
  lab.stress_noise = 5e3;
  lab.seed = 20251213;
  const m::VirtualLabResult v = d::dem_virtual_lab(run, lab);
  const std::vector<double>& truth = v.model.strain;

  const d::DiscoveryResult r = d::discover_with(*base_, v.record, {}, options());
  ASSERT_EQ(truth.size(), r.times.size());

  // Localisation: the largest per-stage misfit is in the last creep hold.
  std::size_t worst = 0, last_hold = 0;
  double worst_rmse = -1.0;
  for (const auto& g : r.gap) {
    if (g.kind != m::StageKind::creep_hold) continue;
    last_hold = g.stage;
    if (g.rmse_before > worst_rmse) {
      worst_rmse = g.rmse_before;
      worst = g.stage;
    }
  }
  for (const auto& c : r.candidates) {
    std::printf("  %s: Delta BIC %.1f, held-out %.3g -> %.3g, %s", d::info(c.effect).key,
                c.delta_bic, c.heldout_base, c.heldout_candidate, c.verdict().c_str());
    if (c.bootstrap)
      std::printf("; bootstrap %zu/%zu stable, parameter 16-84 %% %.4g-%.4g", c.bootstrap->stable,
                  c.bootstrap->resamples, c.bootstrap->parameter_lo, c.bootstrap->parameter_hi);
    std::printf("\n");
  }
  for (const auto& g : r.gap)
    std::printf("  stage %zu (%s, %.1f-%.1f h): RMSE %.3g -> %.3g\n", g.stage,
                g.kind == m::StageKind::creep_hold ? "creep" : "other", g.t_begin / 3600.0,
                g.t_end / 3600.0, g.rmse_before, g.rmse_after);
  const double gap_before = rms_distance(r.prediction_before, truth);
  const double gap_after = rms_distance(r.prediction_after, truth);
  double fitted = NAN, dbic_sc = NAN, dbic_t = NAN, dbic_drift = NAN;
  for (const auto& c : r.candidates) {
    if (c.effect == d::Effect::degradation) {
      fitted = c.fit.value("stress_corrosion_rate");
      dbic_sc = c.delta_bic;
    }
    if (c.effect == d::Effect::arrhenius) dbic_t = c.delta_bic;
    if (c.effect == d::Effect::drift) dbic_drift = c.delta_bic;
  }
  std::printf(
      "DEM hidden stress corrosion: named %s; rate %.4g (true %.4g, ln ratio %+.3f); Delta BIC "
      "corrosion %.1f, temperature %.1f, drift %.1f; worst creep hold %zu of last %zu; gap to "
      "truth %.3g -> %.3g (factor %.1f); record RMSE %.3g -> %.3g; %zu DEM runs, %.0f s DEM, "
      "%.0f s workflow\n",
      r.named ? d::info(*r.named).key : "none", fitted, kRate, std::log(fitted / kRate), dbic_sc,
      dbic_t, dbic_drift, worst, last_hold, gap_before, gap_after, gap_before / gap_after,
      r.rmse_before, r.rmse_after, base_->dem_runs(), base_->dem_seconds(), r.seconds);

  EXPECT_EQ(worst, last_hold);
  ASSERT_TRUE(r.named.has_value());
  EXPECT_EQ(*r.named, d::Effect::degradation);
  // Tolerance: a factor 1.5 on the rate (the lattice step is a factor 1.10; the rest is the
  // discreteness of bond breakage, measured in docs/discovery.md).
  EXPECT_LT(std::abs(std::log(fitted / kRate)), std::log(1.5));
  EXPECT_GT(gap_before / gap_after, 3.0);
}

TEST_F(DemDiscovery, NegativeControlNamesNothing) {
  const d::EffectFit none =
      base_->fit(std::nullopt, std::vector<double>{0.0}, std::vector<double>{0.0}, nullptr);
  m::VirtualLabSettings lab;
  lab.sampling_interval = kInterval;
  lab.white_noise = kWhite;
  lab.stress_noise = 5e3;
  lab.seed = 4242;
  const m::VirtualLabResult v = d::dem_virtual_lab(base_->run_for(none), lab);
  const d::DiscoveryResult r = d::discover_with(*base_, v.record, {}, options());
  double max_bic = -1e300;
  for (const auto& c : r.candidates)
    if (c.not_applicable.empty()) max_bic = std::max(max_bic, c.delta_bic);
  for (const auto& c : r.candidates)
    std::printf("  %s: Delta BIC %.1f, %s\n", d::info(c.effect).key, c.delta_bic,
                c.verdict().c_str());
  std::printf("DEM negative control: named %s; largest Delta BIC %.1f; %zu DEM runs so far\n",
              r.named ? d::info(*r.named).key : "none", max_bic, base_->dem_runs());
  EXPECT_FALSE(r.named.has_value());
}

}  // namespace
