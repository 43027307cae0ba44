// Implausible studies are refused before any work, naming the keys: ball counts outside
// [20, 1e7] (a radius in the wrong unit, a width of 1e300 mm, no ball at all), more balls than
// memory, holds shorter than one control chunk, schedules of more than 1e10 steps, non-finite
// numbers, and input "files" that are devices or too large.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "study/study_file.hpp"

using namespace creepdem::study;
using creepdem::study::testing::read_text;
using creepdem::study::testing::replace;
using creepdem::study::testing::temp_dir;

namespace {

std::string errors_of(const std::string& text) {
  try {
    (void)parse_study(text, "bad.toml", "studies");
  } catch (const StudyError& e) {
    return e.what();
  }
  return "";
}

std::string quick_with(const std::string& a, const std::string& b) {
  std::string t = read_text("studies/quick.toml");
  replace(t, a, b);
  return t;
}

}  // namespace

TEST(StudyScale, BallCountsOutsideTheStatedRangeAreRefused) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"radius_min_mm = 0.6", "radius_min_mm = 1e-9", "balls: must be between 20 and 10000000"},
      {"width_mm = 20.0", "width_mm = 1e300", "balls: must be between 20 and 10000000"},
      {"radius_min_mm = 0.6", "radius_min_mm = 30", "gives about 0."},  // no ball fits: "0 balls"
      {"radius_min_mm = 0.6", "radius_min_mm = 0.001", "balls: must be between"},
  };
  for (const auto& c : cases) {
    const std::string e = errors_of(quick_with(c.from, c.to));
    EXPECT_NE(e.find("bad.toml: key 'sample' ("), std::string::npos) << c.to << "\n" << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.to << "\n" << e;
  }
  // Within the range but too thin for a specimen: 20 balls in a 1e4 x 20 mm strip is fine by
  // count, not by shape.
  std::string t = quick_with("width_mm = 20.0", "width_mm = 20000.0");
  replace(t, "height_mm = 40.0", "height_mm = 0.5");
  EXPECT_NE(errors_of(t).find("mean ball radii: must be between 3 and 100000"), std::string::npos)
      << errors_of(t);
}

TEST(StudyScale, RunawayOrVanishingDurationsAreRefused) {
  const std::string given = "mode = \"given\"\nt_dem_per_t_lab = ";
  // 1e-300: every 100 h hold is over before the first control chunk.
  std::string e = errors_of(quick_with(
      "mode = \"friction_rate_scale\"   # t_DEM / t_lab = 1 / rate_scale", given + "1e-300"));
  EXPECT_NE(e.find("key 'test.time_scale.t_dem_per_t_lab' = 1e-300: stage 1's hold of 100 h lasts"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("less than one control chunk"), std::string::npos) << e;
  // 1e3: 300 h of lab time become 1e9 s of DEM time.
  e = errors_of(quick_with("mode = \"friction_rate_scale\"   # t_DEM / t_lab = 1 / rate_scale",
                           given + "1e3"));
  EXPECT_NE(e.find("DEM steps"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 1e+10"), std::string::npos) << e;
  // The shipped time scale passes (EveryShippedStudyValidates covers the rest).
  EXPECT_EQ(
      errors_of(quick_with("mode = \"friction_rate_scale\"   # t_DEM / t_lab = 1 / rate_scale",
                           given + "1e-8")),
      "");
}

TEST(StudyScale, NonFiniteNumbersNameFileLineAndKey) {
  for (const std::string v : {"nan", "inf", "-inf", "+nan"}) {
    const std::string e = errors_of(quick_with("radius_min_mm = 0.6", "radius_min_mm = " + v));
    EXPECT_NE(e.find("bad.toml:15:17: key 'sample.radius_min_mm'"), std::string::npos) << v << "\n"
                                                                                       << e;
    EXPECT_NE(e.find("must be finite"), std::string::npos) << v << "\n" << e;
  }
}

TEST(StudyScale, DevicesAndHugeFilesAreNotRead) {
  const std::string dir = temp_dir("scale-files");
  std::string t = read_text("studies/quick.toml");
  const auto a = t.find("[[test.stage]]"), b = t.find("[test.time_scale]");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  t.replace(a, b - a, "");
  replace(t, "[test]\n", "[test]\nschedule_file = \"/dev/zero\"\n");
  std::ofstream(dir + "/s.toml") << t;
  try {
    (void)load_study(dir + "/s.toml");
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: the schedule file is not a regular file"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)load_study("/dev/zero");
    ADD_FAILURE() << "/dev/zero accepted as a study";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("the study file is not a regular file"), std::string::npos)
        << e.what();
  }
  {
    std::ofstream big(dir + "/big.toml");
    const std::string line(1023, '#');
    for (int k = 0; k < 17 * 1024; ++k) big << line << '\n';
  }
  try {
    (void)load_study(dir + "/big.toml");
    ADD_FAILURE() << "a 17 MB study accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(
        std::string(e.what()).find("more than the 16777216 a study or schedule file may have"),
        std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}
