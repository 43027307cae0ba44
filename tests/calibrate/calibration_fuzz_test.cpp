// Fuzzed [calibration] tables: deterministic mutations of the shipped calibration studies
// either read or throw CalibrationFileError naming the file; nothing else escapes.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "calibrate/dem/calibration_file.hpp"
#include "tests/fuzz_mutate.hpp"

using namespace creepdem::calibrate;

TEST(CalibrationFuzz, MutatedTablesReadOrThrowCalibrationFileError) {
  std::vector<std::string> seeds;
  for (const char* p :
       {"studies/quick_calibrate.toml", "studies/sample1.toml", "studies/sample2.toml"}) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find("[calibration]") != std::string::npos) seeds.push_back(ss.str());
  }
  ASSERT_FALSE(seeds.empty());
  std::mt19937_64 rng(20261218);
  int read = 0, refused = 0;
  constexpr int kInputs = 400;
  for (int k = 0; k < kInputs; ++k) {
    const std::string text =
        creepdem::testing::mutate(seeds[static_cast<std::size_t>(k) % seeds.size()], rng);
    try {
      (void)dem::read_calibration(text, "fuzz.toml");
      ++read;
    } catch (const dem::CalibrationFileError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.toml", 0), 0u)
          << "input " << k << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "input " << k << ": " << typeid(e).name() << ": " << e.what() << "\n"
                    << text;
    }
  }
  std::printf("{\"inputs\": %d, \"read\": %d, \"refused\": %d}\n", kInputs, read, refused);
  EXPECT_GT(refused, kInputs / 10);
  EXPECT_GT(read, 0);
}
