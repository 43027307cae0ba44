// discover --study (DEM base) input errors: each exits 1 before any DEM run and leaves no
// output directory. The end-to-end DEM workflow is the slow hidden-effect test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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

}  // namespace
