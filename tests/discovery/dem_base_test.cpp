// DemBase wiring on the tiny study (tests/study/helpers.hpp, ~90 balls, a few seconds per
// run): the UCMCT applies stress corrosion from the base's candidate, the drift fit is exact
// on base + line, the virtual lab without noise reproduces the run, and the effect mapping.
// A few DEM runs per test process (each ctest entry is its own process); label `studies`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "discovery/dem_base.hpp"
#include "tests/study/helpers.hpp"

namespace {

namespace d = creepdem::discovery;
namespace m = creepdem::models;
namespace st = creepdem::study;

class DemBaseTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    d::DemBaseOptions o;
    o.cache_dir = st::testing::temp_dir("dem-base-tiny");
    // A bracket of one point per end: the coarse grid is {1e4, 1e6, 1e8} Pa/s.
    o.rate_lower = 1e4;
    o.rate_upper = 1e8;
    o.rate_coarse_points = 3;
    o.rate_refine_levels = 0;
    base_ = std::make_unique<d::DemBase>(st::testing::tiny_study(), o);
  }
  static void TearDownTestSuite() { base_.reset(); }
  static d::EffectFit base_fit() {
    return base_->fit(std::nullopt, std::vector<double>{0.0}, std::vector<double>{0.0}, nullptr);
  }
  static std::unique_ptr<d::DemBase> base_;
};
std::unique_ptr<d::DemBase> DemBaseTiny::base_;

TEST_F(DemBaseTiny, EffectMapping) {
  for (const auto& [e, why] : base_->effects()) {
    const bool applicable =
        e == d::Effect::degradation || e == d::Effect::arrhenius || e == d::Effect::drift;
    EXPECT_EQ(why.empty(), applicable) << d::info(e).key << ": " << why;
  }
  EXPECT_STREQ(base_->effect_info(d::Effect::degradation).parameter, "stress_corrosion_rate");
  EXPECT_STREQ(base_->effect_info(d::Effect::arrhenius).parameter, "temperature");
  EXPECT_DOUBLE_EQ(base_->effect_info(d::Effect::arrhenius).neutral,
                   base_->study().contacts.friction.eyring.temperature);
  EXPECT_NEAR(base_->corrosion_rate_at(0), 1e4, 1e-8);
  EXPECT_NEAR(base_->corrosion_rate_at(2), 1e8, 1e-6);
}

TEST_F(DemBaseTiny, DriftFitIsExactOnBasePlusLine) {
  const d::EffectFit b = base_fit();
  const auto& rec = base_->run_for(b);
  std::vector<double> t;
  for (std::size_t i = 0; i < rec.series.size(); i += 3) t.push_back(rec.series[i].t_lab);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  const double drift = 2e-11, offset = -3e-6;
  std::vector<double> y = base_->predict(b, t);
  for (std::size_t i = 0; i < t.size(); ++i) y[i] += drift * t[i] + offset;
  const d::EffectFit f = base_->fit(d::Effect::drift, t, y, &b);
  EXPECT_NEAR(f.value("drift_rate"), drift, 1e-9 * drift);
  EXPECT_NEAR(f.value("strain_offset"), offset, 1e-9 * std::abs(offset));
  EXPECT_LT(f.sse, 1e-24);
}

TEST_F(DemBaseTiny, VirtualLabWithoutNoiseReproducesTheRun) {
  const d::EffectFit b = base_fit();
  m::VirtualLabSettings lab;
  lab.sampling_interval = 3600.0;
  const m::VirtualLabResult v = d::dem_virtual_lab(base_->run_for(b), lab);
  ASSERT_GT(v.record.size(), 100u);
  const std::vector<double> p = base_->predict(b, v.record.time);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_NEAR(v.record.axial_strain[i], p[i], 1e-15);
  // Stress follows the run: the last hold's level.
  const double target = base_->study().test.stages.back().stress;
  EXPECT_NEAR(v.record.axial_stress.back(), target, 0.02 * target);
}

TEST_F(DemBaseTiny, TheTestAppliesStressCorrosion) {
  // Fitting the corrosion candidate to the base's own curve visits the whole coarse grid;
  // at 1e8 Pa/s (beta_2 = 10, sigma_a = 0.3 sigma_t) bonds break that the base keeps.
  const d::EffectFit b = base_fit();
  const auto& rec = base_->run_for(b);
  std::vector<double> t, y;
  for (const auto& row : rec.series)
    if (t.empty() || row.t_lab > t.back()) {
      t.push_back(row.t_lab);
      y.push_back(row.eps1);
    }
  const d::EffectFit f = base_->fit(d::Effect::degradation, t, y, &b);
  EXPECT_LT(f.sse, 1e-20);  // the base's curve is best explained by (almost) no corrosion
  d::EffectFit strong = f;
  strong.values = {base_->corrosion_rate_at(2)};
  const auto& rs = base_->run_for(strong);
  EXPECT_GT(rs.cracks.size(), rec.cracks.size());
  EXPECT_GE(base_->dem_runs(), 3u);
}

}  // namespace

namespace {

// The runs are on disk (study/run_cache.hpp): a second DemBase on the same cache directory,
// as a second `discover --study` process would make, runs no DEM for the runs the first made
// and gets the same curves bit for bit.
TEST(DemBaseDiskCache, ASecondBaseReusesTheRunsOnDisk) {
  d::DemBaseOptions o;
  o.cache_dir = st::testing::temp_dir("dem-base-disk");
  o.rate_coarse_points = 3;
  o.rate_refine_levels = 0;
  std::vector<std::string> log;
  o.log = [&](const std::string& l) { log.push_back(l); };
  const auto series = [](const st::RunRecord& r) {
    std::vector<double> v;
    for (const auto& row : r.series) v.push_back(row.eps1);
    return v;
  };
  std::vector<double> base_eps, strong_eps;
  d::EffectFit strong;
  {
    const d::DemBase a(st::testing::tiny_study(), o);
    const d::EffectFit b =
        a.fit(std::nullopt, std::vector<double>{0.0}, std::vector<double>{0.0}, nullptr);
    base_eps = series(a.run_for(b));
    strong.effect = d::Effect::degradation;
    strong.values = {a.corrosion_rate_at(2)};
    strong_eps = series(a.run_for(strong));
    EXPECT_EQ(a.dem_runs(), 2u);
    EXPECT_EQ(a.dem_runs_from_disk(), 0u);
  }
  log.clear();
  const d::DemBase b(st::testing::tiny_study(), o);
  const d::EffectFit f =
      b.fit(std::nullopt, std::vector<double>{0.0}, std::vector<double>{0.0}, nullptr);
  EXPECT_EQ(series(b.run_for(f)), base_eps);
  EXPECT_EQ(series(b.run_for(strong)), strong_eps);
  EXPECT_EQ(b.dem_runs(), 0u);
  EXPECT_EQ(b.dem_runs_from_disk(), 2u);
  std::size_t from_disk = 0;
  for (const auto& l : log) from_disk += l.find("from the disk cache") != std::string::npos;
  EXPECT_EQ(from_disk, 2u);
  // The stored runs are ordinary results files, one per run.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(o.cache_dir))
    files += e.path().filename().string().rfind("run-", 0) == 0;
  EXPECT_EQ(files, 2u);
  std::filesystem::remove_all(o.cache_dir);
}

}  // namespace
