// LoadSplit (dem/load_split.hpp): the per-thread ranges cover [0, n) exactly once, and the
// shares move towards the thread that finishes its items faster.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <thread>
#include <vector>

#include "dem/load_split.hpp"

namespace creepdem::dem {
namespace {

TEST(LoadSplit, RangesCoverEveryItemOnce) {
  omp_set_num_threads(2);
  LoadSplit split;
  for (std::int64_t n : {0, 1, 7, 1000, 4097}) {
    std::vector<int> hits(static_cast<std::size_t>(n), 0);
    split.run(n, false, [&](std::int64_t lo, std::int64_t hi, int) {
      for (std::int64_t i = lo; i < hi; ++i)
        ++hits[static_cast<std::size_t>(i)];  // disjoint ranges
    });
    for (std::int64_t i = 0; i < n; ++i)
      EXPECT_EQ(hits[static_cast<std::size_t>(i)], 1) << n << " " << i;
  }
  std::vector<int> serial(10, 0);
  split.run(10, true, [&](std::int64_t lo, std::int64_t hi, int t) {
    EXPECT_EQ(t, 0);
    EXPECT_EQ(lo, 0);
    EXPECT_EQ(hi, 10);
  });
  omp_set_num_threads(1);
}

// Thread 1 takes 3x as long per item: the shares should approach 3/4 : 1/4 (equal busy time).
TEST(LoadSplit, SharesFollowThreadSpeed) {
  omp_set_num_threads(2);
  LoadSplit split;
  for (int cycle = 0; cycle < 40; ++cycle) {
    split.run(400, false, [&](std::int64_t lo, std::int64_t hi, int t) {
      const auto per_item = std::chrono::microseconds(t == 0 ? 5 : 15);
      std::this_thread::sleep_for(per_item * (hi - lo));
    });
    split.rebalance();
  }
  const auto s = split.shares();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0] + s[1], 1.0, 1e-12);
  EXPECT_GT(s[0], 0.65);  // even split: 0.5; equal busy time: 0.75 (sleep jitter allowed)
  EXPECT_LT(s[0], 0.85);
  omp_set_num_threads(1);
}

}  // namespace
}  // namespace creepdem::dem
