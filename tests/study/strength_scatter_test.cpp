// Strength heterogeneity (contacts.flat_joint.*_sd_MPa): the per-contact strengths drawn at
// bonding have the stated mean and standard deviation, reproducibly from the seed; off by default.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "study/genesis.hpp"
#include "study/study_file.hpp"

using namespace creepdem;
using namespace creepdem::study;

namespace {
Study scattered(const std::string& sd_t, const std::string& sd_c) {
  std::string t = study::testing::read_text("studies/quick.toml");
  study::testing::replace(t, "cohesion_MPa = 49.48 ",
                          "cohesion_MPa = 49.48\ntensile_strength_sd_MPa = " + sd_t +
                              "\ncohesion_sd_MPa = " + sd_c + " ");
  return parse_study(t, "scatter.toml", "studies");
}

struct Moments {
  double mean_t, sd_t, mean_c, sd_c;
  std::size_t n;
};

// The packing is cached in `cache` (its key does not depend on strengths); the bonding is
// redone for each new sample key.
Moments strengths(const Study& s, const std::string& cache) {
  const Sample sample = make_sample(s, {cache, {}});
  dem::Simulation sim = make_simulation(s);
  sim.restore(sample.checkpoint);
  double st = 0, st2 = 0, sc = 0, sc2 = 0;
  const auto& fj = sim.flat_joints();
  for (const auto& j : fj) {
    st += j.tensile_strength;
    st2 += j.tensile_strength * j.tensile_strength;
    sc += j.cohesion;
    sc2 += j.cohesion * j.cohesion;
  }
  const double n = static_cast<double>(fj.size());
  auto sd = [n](double s1, double s2) {
    return std::sqrt(std::max(0.0, (s2 - s1 * s1 / n) / (n - 1)));
  };
  return {st / n, sd(st, st2), sc / n, sd(sc, sc2), fj.size()};
}
}  // namespace

TEST(StrengthScatter, DrawnStrengthsHaveTheStatedMeanAndSd) {
  const std::string cache = study::testing::temp_dir("scatter");
  const Study s = scattered("5.0", "10.0");
  EXPECT_DOUBLE_EQ(s.contacts.tensile_strength_sd, 5e6);
  const Moments m = strengths(s, cache);
  ASSERT_GT(m.n, 300u);
  const double n = static_cast<double>(m.n);
  // Sampling error: mean +- 4 sd/sqrt(n), sd +- 4 sd/sqrt(2(n-1)) (normal population).
  EXPECT_NEAR(m.mean_t, 26.85e6, 4 * 5e6 / std::sqrt(n));
  EXPECT_NEAR(m.sd_t, 5e6, 4 * 5e6 / std::sqrt(2 * (n - 1)));
  EXPECT_NEAR(m.mean_c, 49.48e6, 4 * 10e6 / std::sqrt(n));
  EXPECT_NEAR(m.sd_c, 10e6, 4 * 10e6 / std::sqrt(2 * (n - 1)));
  // Same seed, same draws: a second genesis without the cache.
  const Moments again = strengths(s, "");
  EXPECT_EQ(again.mean_t, m.mean_t);
  EXPECT_EQ(again.sd_c, m.sd_c);
}

TEST(StrengthScatter, OffByDefaultAndKeysUnchanged) {
  const Study plain = load_study("studies/quick.toml");
  EXPECT_EQ(plain.contacts.tensile_strength_sd, 0.0);
  EXPECT_EQ(plain.contacts.cohesion_sd, 0.0);
  const Study zero = scattered("0", "0");
  EXPECT_EQ(sample_cache_key(zero), sample_cache_key(plain));
  EXPECT_NE(sample_cache_key(scattered("1", "0")), sample_cache_key(plain));
  const Moments m = strengths(plain, study::testing::temp_dir("scatter-plain"));
  EXPECT_EQ(m.sd_t, 0.0);
  EXPECT_DOUBLE_EQ(m.mean_t, 26.85e6);
}

TEST(StrengthScatter, NegativeSdIsAFileLineKeyError) {
  try {
    (void)scattered("-1", "0");
    FAIL() << "negative sd accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("scatter.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tensile_strength_sd_MPa"), std::string::npos) << e.what();
  }
}
