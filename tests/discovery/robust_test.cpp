// Discovery on records as real loggers write them: a fixed logging interval (1 to 10 min) so
// that the 10-s loading ramps fall between two samples, with and without extra ramp samples.
// Every run must finish (it once crashed in the covariance after a failed solve), name nothing
// on plain Burgers records and name the hidden effect otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../models/record_corpus.hpp"
#include "discovery/discover.hpp"
#include "models/burgers.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"

namespace {

namespace m = creepdem::models;
namespace d = creepdem::discovery;
namespace ct = creepdem::testing;

// Burgers E_M 8 GPa, eta_M 2e15 Pa s, E_K 20 GPa, eta_K 1e14 Pa s; four 5-h creep stages.
m::LoadHistory history() {
  return {ct::step_history({4e6, 8e6, 12e6, 16e6}, 5 * 3600.0, 0.35e6), {}};
}

struct Case {
  std::string name;
  double interval, ramp_interval;
  std::string effect;  // "" = plain Burgers, "drift", "damage"
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

d::DiscoveryResult run(const Case& c) {
  ct::Sampling s;
  s.interval = c.interval;
  s.ramp_interval = c.ramp_interval;
  s.white_noise = 2e-6;
  s.stress_noise = 0.005e6;
  s.seed = 31;
  ct::Generated g;
  if (c.effect == "damage") {
    const m::DamageBurgersModel model;
    g = ct::generate(model, {8e9, 2e15, 2e10, 1e14, 2e-11, 4.0}, history(), s);
  } else {
    const m::BurgersModel model;
    g = ct::generate(model, {8e9, 2e15, 2e10, 1e14}, history(), s);
    if (c.effect == "drift")
      for (std::size_t i = 0; i < g.record.size(); ++i) g.record.axial_strain[i] += 3e-9 * g.record.time[i];
  }
  d::DiscoveryOptions o;
  o.max_fit_points = 200;
  o.bootstrap_resamples = 6;
  return d::discover(g.record, m::SegmentationSettings{}, o);
}

class DiscoveryFixedInterval : public ::testing::TestWithParam<Case> {};

TEST_P(DiscoveryFixedInterval, FinishesAndNamesTheHiddenEffect) {
  const Case& c = GetParam();
  const d::DiscoveryResult r = run(c);
  for (const auto& x : r.candidates)
    std::printf("  %-12s dBIC %10.2f  %s\n", d::info(x.effect).key, x.delta_bic, x.verdict().c_str());
  std::printf("  %s: RMSE %.3g -> %.3g, %.1f s\n", c.name.c_str(), r.rmse_before, r.rmse_after, r.seconds);
  EXPECT_TRUE(std::isfinite(r.rmse_before) && std::isfinite(r.rmse_after));
  if (c.effect.empty()) {
    EXPECT_FALSE(r.named.has_value()) << "named " << d::info(*r.named).key;
  } else {
    ASSERT_TRUE(r.named.has_value()) << "expected " << c.effect;
    EXPECT_EQ(std::string(d::info(*r.named).key), c.effect);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Logging, DiscoveryFixedInterval,
    ::testing::Values(Case{"burgers_60s", 60, 0, ""}, Case{"burgers_60s_ramp_samples", 60, 1, ""},
                      Case{"burgers_300s", 300, 0, ""}, Case{"damage_120s", 120, 0, "damage"}),
    [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace

namespace {
// The covariate regression keeps one entry per kept covariate even when it cannot be solved
// (too few samples, a singular design): the report indexes the result by its names.
TEST(DiscoveryStatistics, UndeterminedRegressionKeepsEntriesPerName) {
  const std::vector<double> y{1.0, 2.0, 3.0};
  const std::vector<std::vector<double>> cov{{1.0, 2.0, 4.0}, {0.5, 0.1, 0.2}};
  const auto r = d::gls_regression(y, cov, {"a", "b"}, 0.0);
  ASSERT_EQ(r.names.size(), 2u);
  EXPECT_EQ(r.coefficient.size(), 2u);
  EXPECT_EQ(r.std_error.size(), 2u);
  EXPECT_EQ(r.t.size(), 2u);
  EXPECT_EQ(r.p.size(), 2u);
  // Two identical covariates: singular.
  std::vector<double> yy(50), x(50);
  for (std::size_t i = 0; i < 50; ++i) {
    x[i] = static_cast<double>(i);
    yy[i] = std::sin(x[i]);
  }
  const auto s = d::gls_regression(yy, {x, x}, {"x1", "x2"}, 0.0);
  EXPECT_EQ(s.coefficient.size(), s.names.size());
  EXPECT_EQ(s.p.size(), s.names.size());
}
}  // namespace
