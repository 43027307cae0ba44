// io/output_dir: path normalisation, the replace rules, the swap and the lock on --out.
#include "io/output_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace creepdem::io;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("creepdem-outdir-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string get(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(IoOutputDir, NormalisationDropsTrailingSeparatorsAndDots) {
  const fs::path d = fresh_dir("norm");
  EXPECT_EQ(normalize_output_path(d.string() + "/out/"), d / "out");
  EXPECT_EQ(normalize_output_path(d.string() + "/out/."), d / "out");
  EXPECT_EQ(normalize_output_path(d.string() + "/x/../out//"), d / "out");
  EXPECT_EQ(normalize_output_path("."), fs::current_path());
  EXPECT_EQ(normalize_output_path("./"), fs::current_path());
  // The sibling work directory lies beside the output, never inside it.
  EXPECT_EQ(normalize_output_path(d.string() + "/out/").string() + ".partial",
            (d / "out.partial").string());
  EXPECT_THROW((void)normalize_output_path(""), OutputError);
  EXPECT_THROW((void)normalize_output_path("/"), OutputError);
  EXPECT_THROW((void)normalize_output_path("/.."), OutputError);
  fs::remove_all(d);
}

TEST(IoOutputDir, OnlyAbsentEmptyOrMarkedDirectoriesMayBeReplaced) {
  const fs::path d = fresh_dir("rules");
  EXPECT_EQ(replace_refusal(d / "absent"), "");
  fs::create_directories(d / "empty");
  EXPECT_EQ(replace_refusal(d / "empty"), "");
  put(d / "file", "precious\n");
  EXPECT_NE(replace_refusal(d / "file").find("existing file"), std::string::npos);
  fs::create_directories(d / "unrelated");
  put(d / "unrelated" / "thesis.tex", "precious\n");
  EXPECT_NE(replace_refusal(d / "unrelated").find("does not hold a creepdem result"),
            std::string::npos);
  fs::create_symlink(d / "empty", d / "link");
  EXPECT_NE(replace_refusal(d / "link").find("symbolic link"), std::string::npos);
  write_result_marker(d / "unrelated", "test");
  EXPECT_EQ(replace_refusal(d / "unrelated"), "");
  try {
    check_replaceable(d / "file", false);
    ADD_FAILURE() << "a regular file was accepted";
  } catch (const OutputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--out " + (d / "file").string() + " is an existing file"), std::string::npos)
        << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_replaceable(d / "file", true));
  EXPECT_EQ(get(d / "file"), "precious\n");  // checking never touches anything
  fs::remove_all(d);
}

TEST(IoOutputDir, PublishSwapsTheNewResultInAndMarksIt) {
  const fs::path d = fresh_dir("publish");
  fs::create_directories(d / "out");
  put(d / "out" / "old.txt", "old\n");
  fs::create_directories(d / "staged");
  put(d / "staged" / "new.txt", "new\n");
  publish_result_dir(d / "staged", d / "out", "test");
  EXPECT_FALSE(fs::exists(d / "staged"));
  EXPECT_FALSE(fs::exists(d / "out" / "old.txt"));
  EXPECT_EQ(get(d / "out" / "new.txt"), "new\n");
  EXPECT_TRUE(fs::exists(d / "out" / kResultMarker));
  EXPECT_EQ(replace_refusal(d / "out"), "");
  // Nothing is left beside it.
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) n += e.path().filename() == "out" ? 0 : 1;
  EXPECT_EQ(n, 0u);
  // A failed swap (missing staged directory) keeps the previous result.
  EXPECT_THROW(publish_result_dir(d / "missing", d / "out", "test"), OutputError);
  EXPECT_EQ(get(d / "out" / "new.txt"), "new\n");
  fs::remove_all(d);
}

TEST(IoOutputDir, ASecondLockOnTheSameOutputIsRefusedUntilTheFirstIsReleased) {
  const fs::path d = fresh_dir("lock");
  {
    const OutputLock first(d / "out");
    EXPECT_TRUE(fs::exists(d / "out.lock"));
    try {
      const OutputLock second(d /
                              "out/");  // flock conflicts between open files, even in one process
      ADD_FAILURE() << "second lock granted";
    } catch (const OutputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("is in use by another run (pid " + std::to_string(::getpid()) + ")"),
                std::string::npos)
          << m;
    }
    // Another output is independent.
    EXPECT_NO_THROW(OutputLock(d / "other"));
  }
  EXPECT_FALSE(fs::exists(d / "out.lock"));
  EXPECT_NO_THROW(OutputLock(d / "out"));
  fs::remove_all(d);
}
