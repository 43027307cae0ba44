#include <gtest/gtest.h>

#include <cmath>

#include "dem/rng.hpp"

using creepdem::dem::Rng;

TEST(Rng, SameSeedSameSequenceAndStateRoundTrip) {
  Rng a(42, "genesis"), b(42, "genesis"), c(42, "other");
  for (int k = 0; k < 100; ++k) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  EXPECT_NE(a.uniform(), c.uniform());
  const std::string s = a.state();
  const double next = a.uniform();
  Rng d(7);
  d.set_state(s);
  EXPECT_EQ(d.uniform(), next);
}

TEST(Rng, UniformAndNormalMoments) {
  // Sample moments of 2e5 draws: mean within 5 standard errors of the exact value.
  Rng r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int k = 0; k < n; ++k) {
    su += r.uniform();
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(sn / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}
