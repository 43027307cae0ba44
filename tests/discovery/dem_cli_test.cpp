// discover --study (DEM base) input errors: each exits 1 before any DEM run and leaves no
// output directory. A second discover on the same study reuses the first one's DEM run from
// the disk cache (drift only: one DEM run of the tiny study, seconds). The end-to-end DEM
// workflow is the slow hidden-effect test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/study/helpers.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const std::string kExe = DISCOVERY_DISCOVER_EXE;
const std::string kSrc = CREEPDEM_SOURCE_DIR;

fs::path out_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("creepdem-dem-cli-" + name);
  fs::remove_all(p);
  return p;
}

std::string salt() { return " --mapping " + kSrc + "/studies/lab/z3leine.toml"; }

TEST(DiscoveryDemCli, BaseDemWithoutStudyExits1) {
  const fs::path out = out_dir("nostudy");
  EXPECT_EQ(run(kExe + salt() + " --base dem --out " + out.string()), 1);
  EXPECT_FALSE(fs::exists(out));
}

TEST(DiscoveryDemCli, StudyWithContinuumBaseExits1) {
  const fs::path out = out_dir("mixed");
  EXPECT_EQ(run(kExe + salt() + " --study " + kSrc + "/studies/quick.toml --base norton_burgers --out " +
                out.string()),
            1);
  EXPECT_FALSE(fs::exists(out));
}

TEST(DiscoveryDemCli, InvalidStudyExits1) {
  const fs::path bad = fs::temp_directory_path() / "creepdem-dem-cli-bad.toml";
  {
    std::ofstream f(bad);
    f << "schema_version = 1\nname = \"bad\"\nseed = 1\nbogus = 3\n";
  }
  const fs::path out = out_dir("badstudy");
  EXPECT_EQ(run(kExe + salt() + " --study " + bad.string() + " --out " + out.string()), 1);
  EXPECT_FALSE(fs::exists(out));
  fs::remove(bad);
}

TEST(DiscoveryDemCli, ASecondRunReusesTheDemRunFromTheDiskCache) {
  const fs::path dir = creepdem::study::testing::temp_dir("dem-cli-cache");
  const fs::path study = dir / "tiny.toml";
  std::ofstream(study) << creepdem::study::testing::tiny_text();
  const auto discover = [&](const std::string& out) {
    const std::string err = (dir / (out + ".err")).string(), so = (dir / (out + ".out")).string();
    const int rc = std::system((kExe + salt() + " --study " + study.string() + " --effects drift --no-plots --cache " +
                                (dir / "cache").string() + " --out " + (dir / out).string() + " > " + so + " 2> " + err)
                                   .c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << creepdem::study::testing::read_text(err);
    return std::make_pair(creepdem::study::testing::read_text(so), creepdem::study::testing::read_text(err));
  };
  const auto [out1, err1] = discover("a");
  EXPECT_NE(err1.find("discover: 1 DEM runs, 0 from the disk cache"), std::string::npos) << err1;
  const auto [out2, err2] = discover("b");
  EXPECT_NE(err2.find("discover: 0 DEM runs, 1 from the disk cache"), std::string::npos) << err2;
  EXPECT_NE(err2.find("dem base: base from the disk cache"), std::string::npos) << err2;
  // The same named effect and gap (stdout's first line up to the run time).
  const auto head = [](const std::string& s) { return s.substr(0, s.find(" report ")); };
  EXPECT_EQ(head(out2.substr(0, out2.find('\n'))), head(out1.substr(0, out1.find('\n'))));
  fs::remove_all(dir);
}

}  // namespace
