#pragma once
// Shared by the io tests: scratch directories, file bytes, bitwise archive comparison.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "dem/archive.hpp"

namespace creepdem::io::testing {

// A fresh directory per test under the system temp dir, removed afterwards. gtest_discover_tests
// runs every test in its own process, so pid plus test name is unique even in parallel ctest.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("creepdem-io-") + std::to_string(::getpid()) + "-" +
                       info->test_suite_name() + "-" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Bitwise equality of every real array (so NaN payloads and -0.0 count), plus ints, texts and
// units compared by value.
inline void expect_identical(const dem::Archive& want, const dem::Archive& got) {
  ASSERT_EQ(want.reals.size(), got.reals.size());
  for (const auto& [key, v] : want.reals) {
    ASSERT_TRUE(got.reals.count(key)) << key;
    const auto& g = got.reals.at(key);
    ASSERT_EQ(v.size(), g.size()) << key;
    EXPECT_EQ(0, v.empty() ? 0 : std::memcmp(v.data(), g.data(), v.size() * sizeof(double))) << key;
  }
  EXPECT_EQ(want.ints, got.ints);
  EXPECT_EQ(want.texts, got.texts);
  EXPECT_EQ(want.units, got.units);
}

}  // namespace creepdem::io::testing
