// Property: any archive, whatever its doubles and key tree, reads back exactly.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io/h5_archive.hpp"
#include "io_test_support.hpp"

namespace {

using creepdem::dem::Archive;
using creepdem::io::read_archive;
using creepdem::io::write_archive;
using creepdem::io::testing::expect_identical;
using creepdem::io::testing::ScratchDir;

// Random bit patterns cover every class of double (NaNs with any payload, subnormals, both
// zeros) and every int64; random key trees exercise group creation.
TEST(IoArchiveProperty, RandomArchivesRoundTripBitExactly) {
  ScratchDir dir;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    Archive a;
    const auto key = [&](const char* kind, int i) {
      std::string k;
      const int depth = 1 + static_cast<int>(rng() % 4);
      for (int d = 0; d < depth; ++d) {
        k += 'g';
        k += std::to_string(rng() % 3);
        k += '/';
      }
      k += kind;
      k += std::to_string(i);
      return k;
    };
    for (int i = 0; i < 6; ++i) {
      std::vector<double> v(rng() % 300);
      for (auto& x : v) x = std::bit_cast<double>(rng());
      const std::string k = key("r", i);
      a.reals[k] = v;
      if (rng() % 2) a.units[k] = "Pa";
    }
    for (int i = 0; i < 4; ++i) {
      std::vector<std::int64_t> v(rng() % 300);
      for (auto& x : v) x = static_cast<std::int64_t>(rng());
      a.ints[key("i", i)] = v;
    }
    a.texts[key("t", 0)] = "seed " + std::to_string(seed);
    const std::string f = dir.file("random-" + std::to_string(seed) + ".h5");
    write_archive(f, a, "/state");
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_identical(a, read_archive(f, "/state"));
  }
}

}  // namespace
