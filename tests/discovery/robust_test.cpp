// Discovery on records as real loggers write them: a fixed logging interval (1 to 5 min) so
// that the 10-s loading ramps fall between two samples, with and without extra ramp samples.
// Every run must finish (it once crashed in the covariance after a failed solve), name nothing
// on plain Burgers records and name the hidden damage of a damage-Burgers record. Extreme
// inputs given to the library directly (a time offset of 1e250 h, strains of 1e308, NaN) are
// refused with an error, not a crash or a non-finite report.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../models/record_corpus.hpp"
#include "discovery/discover.hpp"
#include "models/burgers.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/lab/schedule.hpp"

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

// The reconstructed UCMCT sample 1 schedule (11 stages to 36.3 MPa, 94 h): the hidden damage
// case of hidden_effect_test, here logged at a fixed interval without ramp samples.
m::LoadHistory sample1() {
  return {m::read_schedule(std::string(CREEPDEM_SOURCE_DIR) + "/studies/lab/sample1_schedule.toml")
              .to_history(),
          {}};
}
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
    // A_D = 1e-12 /s, r = 4 on sample 1 (hidden_effect_test's damage_1e12_sample1). On the
    // four 5-h stages to 16 MPa the damage shows in the last hold only, and the two-fold
    // held-out check (odd/even holds) cannot confirm it.
    const m::DamageBurgersModel model;
    g = ct::generate(model, {8e9, 2e15, 2e10, 1e14, 1e-12, 4.0}, sample1(), s);
  } else {
    const m::BurgersModel model;
    g = ct::generate(model, {8e9, 2e15, 2e10, 1e14}, history(), s);
    if (c.effect == "drift")
      for (std::size_t i = 0; i < g.record.size(); ++i)
        g.record.axial_strain[i] += 3e-9 * g.record.time[i];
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
    std::printf("  %-12s dBIC %10.2f  %s\n", d::info(x.effect).key, x.delta_bic,
                x.verdict().c_str());
  std::printf("  %s: RMSE %.3g -> %.3g, %.1f s\n", c.name.c_str(), r.rmse_before, r.rmse_after,
              r.seconds);
  EXPECT_TRUE(std::isfinite(r.rmse_before) && std::isfinite(r.rmse_after));
  if (c.effect.empty()) {
    EXPECT_FALSE(r.named.has_value()) << "named " << d::info(*r.named).key;
  } else {
    ASSERT_TRUE(r.named.has_value()) << "expected " << c.effect;
    EXPECT_EQ(std::string(d::info(*r.named).key), c.effect);
  }
}

INSTANTIATE_TEST_SUITE_P(Logging, DiscoveryFixedInterval,
                         ::testing::Values(Case{"burgers_60s", 60, 0, ""},
                                           Case{"burgers_60s_ramp_samples", 60, 1, ""},
                                           Case{"burgers_300s", 300, 0, ""},
                                           Case{"damage_sample1_120s", 120, 0, "damage"}),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

// The library refuses what the CSV reader would refuse when a caller builds the record itself.
TEST(DiscoveryExtremeInputs, HugeTimeOffsetAndOverflowingStrainsAreErrors) {
  ct::Sampling s;
  s.interval = 60;
  const m::BurgersModel model;
  const auto g = ct::generate(model, {8e9, 2e15, 2e10, 1e14}, history(), s);
  const auto expect_error = [](const m::LabRecord& rec, const char* what) {
    try {
      (void)d::discover(rec, m::SegmentationSettings{}, d::DiscoveryOptions{});
      ADD_FAILURE() << what << ": accepted";
    } catch (const m::InputError& e) {
      std::printf("  %s: %s\n", what, e.what());
    } catch (const m::SolverError& e) {
      std::printf("  %s: %s\n", what, e.what());
    }
  };
  m::LabRecord off = g.record;
  for (auto& t : off.time) t = 3.6e253 * (1.0 + 1e-12 * t);  // finite and increasing
  expect_error(off, "1e250 h offset");
  m::LabRecord big = g.record;
  for (std::size_t i = 0; i < big.size(); i += 7) big.axial_strain[i] = 1e308;
  expect_error(big, "strain 1e308");
  m::LabRecord nan = g.record;
  nan.axial_strain[100] = std::nan("");
  expect_error(nan, "NaN strain");
}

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
