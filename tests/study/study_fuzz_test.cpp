// Fuzzed study files: a few hundred deterministic mutations of every shipped study either parse
// or throw StudyError with a message that names the file; nothing else escapes, nothing
// crashes. Under scripts/test.sh --sanitize the same inputs run with ASan and UBSan.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "study/genesis.hpp"
#include "study/study_file.hpp"
#include "tests/fuzz_mutate.hpp"

using namespace creepdem::study;

TEST(StudyFuzz, MutatedStudiesParseOrThrowStudyError) {
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator("studies"))
    if (e.path().extension() == ".toml") seeds.push_back(e.path().string());
  std::sort(seeds.begin(), seeds.end());
  ASSERT_FALSE(seeds.empty());
  std::mt19937_64 rng(20261218);
  int parsed = 0, refused = 0;
  constexpr int kInputs = 400;
  for (int k = 0; k < kInputs; ++k) {
    const std::string& path = seeds[static_cast<std::size_t>(k) % seeds.size()];
    const std::string text =
        creepdem::testing::mutate(creepdem::study::testing::read_text(path), rng);
    try {
      const Study s = parse_study(text, "fuzz.toml", "studies");
      (void)genesis_particle_count(s.sample);
      ++parsed;
    } catch (const StudyError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.toml", 0), 0u)
          << "input " << k << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "input " << k << " (from " << path << "): " << typeid(e).name() << ": "
                    << e.what() << "\n"
                    << text;
    }
  }
  std::printf("{\"inputs\": %d, \"parsed\": %d, \"refused\": %d}\n", kInputs, parsed, refused);
  EXPECT_GT(refused, kInputs / 4);
  EXPECT_GT(parsed, 0);
}
