// False-positive rate of the discrepancy workflow over seeds (label slow): records of the plain
// Burgers specimen, white or white + AR(1) gauge noise, with and without specimen-to-specimen
// scatter of the base parameters, on both UCMCT schedules. Nothing is hidden, so every named
// effect is a false positive. The measured rate is recorded in docs/discovery.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "discovery/discover.hpp"
#include "models/burgers.hpp"
#include "models/lab/schedule.hpp"
#include "models/random.hpp"
#include "models/virtual_lab.hpp"

namespace {

namespace m = creepdem::models;
namespace d = creepdem::discovery;

TEST(DiscoveryFalsePositive, RateOverSeeds) {
  const int seeds_per_case = 10;
  int runs = 0, named = 0;
  for (const char* sample : {"sample1", "sample2"}) {
    const auto sch = m::read_schedule(std::string(CREEPDEM_SOURCE_DIR) + "/studies/lab/" + sample +
                                      "_schedule.toml");
    const m::LoadHistory hist{sch.to_history(), {}};
    for (int kind = 0; kind < 3; ++kind) {  // 0 white, 1 white + AR(1), 2 AR(1) + scatter
      for (int s = 0; s < seeds_per_case; ++s) {
        const std::uint64_t seed = 1000 + 100 * static_cast<std::uint64_t>(kind) + s;
        m::VirtualLabSettings lab;
        lab.sampling_interval = 60.0;
        lab.ramp_sampling_interval = 1.0;
        lab.white_noise = kind == 0 ? 3e-6 : 2e-6;
        lab.ar1_noise = kind == 0 ? 0.0 : 3e-6;
        lab.ar1_correlation_time = 1800.0;
        lab.stress_noise = 0.005e6;
        lab.seed = seed;
        std::vector<double> p{8e9, 2e15, 2e10, 1e14};
        m::Rng rng(seed * 31 + 7);
        if (kind == 2)
          for (auto& v : p) v *= std::exp(0.3 * rng.normal());
        const auto rec = m::run_virtual_lab(m::BurgersModel{}, p, hist, lab).record;
        d::DiscoveryOptions o;
        o.max_fit_points = 400;
        const auto r = d::discover(rec, m::SegmentationSettings{}, o);
        ++runs;
        double best = -1e300;
        for (const auto& c : r.candidates) best = std::max(best, c.delta_bic);
        std::printf("%s kind %d seed %llu: named %s, max Delta BIC %.2f\n", sample, kind,
                    static_cast<unsigned long long>(seed), r.named ? d::info(*r.named).key : "none",
                    best);
        if (r.named) ++named;
      }
    }
  }
  const double rate = static_cast<double>(named) / runs;
  std::printf("false positives: %d of %d runs (%.1f %%)\n", named, runs, 100.0 * rate);
  // At most 2 of 60: the documented bound.
  EXPECT_LE(named, 2);
}

}  // namespace
