// discover --study (DEM base) input errors: each exits 1 before any DEM run and leaves no
// output directory. A second discover on the same study reuses the first one's DEM run from
// the disk cache (drift only, the base fit on a budget of 3 points: 4 DEM runs of the tiny
// study, ~15 s). The end-to-end DEM
// workflow is the slow hidden-effect test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "study/run_cache.hpp"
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
  EXPECT_EQ(run(kExe + salt() + " --study " + kSrc +
                "/studies/quick.toml --base norton_burgers --out " + out.string()),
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

// A bad budget is refused before any DEM run, naming the option; no output directory.
TEST(DiscoveryDemCli, BadBaseFitBudgetIsRefusedNamingTheOption) {
  const fs::path dir = creepdem::study::testing::temp_dir("dem-cli-budget");
  const fs::path study = dir / "tiny.toml";
  std::ofstream(study) << creepdem::study::testing::tiny_text();
  for (const std::string v : {"0", "2", "-5", "1001", "abc"}) {
    const fs::path out = dir / "out", err = dir / "err.txt";
    const int rc = std::system((kExe + salt() + " --study " + study.string() + " --base-fit-runs " +
                                v + " --no-plots --cache " + (dir / "cache").string() + " --out " +
                                out.string() + " > /dev/null 2> " + err.string())
                                   .c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    // Out of range: the library's message (exit 1); not a number: CLI11's (its own exit code).
    if (v != "abc") {
      EXPECT_EQ(WEXITSTATUS(rc), 1) << v;
    }
    EXPECT_NE(WEXITSTATUS(rc), 0) << v;
    const std::string e = creepdem::study::testing::read_text(err.string());
    EXPECT_NE(e.find("--base-fit-runs"), std::string::npos) << v << ": " << e;
    EXPECT_EQ(e.find("dem base fit: point"), std::string::npos)
        << v << ": a DEM run was made: " << e;
    EXPECT_FALSE(fs::exists(out)) << v;
  }
  fs::remove_all(dir);
}

TEST(DiscoveryDemCli, ASecondRunReusesTheDemRunFromTheDiskCache) {
  const fs::path dir = creepdem::study::testing::temp_dir("dem-cli-cache");
  const fs::path study = dir / "tiny.toml";
  std::ofstream(study) << creepdem::study::testing::tiny_text();
  // The record: the study's own run (the salt record's holds are not at the tiny study's
  // stresses, so the base fit would find no hold to fit), in a cache of its own.
  const std::string record = creepdem::study::cached_run(creepdem::study::testing::tiny_study(),
                                                         {(dir / "record").string(), {}, true})
                                 .file;
  const auto discover = [&](const std::string& out) {
    const std::string err = (dir / (out + ".err")).string(), so = (dir / (out + ".out")).string();
    const int rc = std::system(
        (kExe + " --reference-kind dem --data " + record + " --study " + study.string() +
         " --effects drift --no-plots --base-fit-runs 3 --cache " + (dir / "cache").string() +
         " --out " + (dir / out).string() + " > " + so + " 2> " + err)
            .c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << creepdem::study::testing::read_text(err);
    return std::make_pair(creepdem::study::testing::read_text(so),
                          creepdem::study::testing::read_text(err));
  };
  const auto [out1, err1] = discover("a");
  // The base fit evaluates 3 lattice points (the budget); the base is then its best point,
  // already on disk.
  EXPECT_NE(err1.find("discover: 3 DEM runs, 1 from the disk cache"), std::string::npos) << err1;
  const auto [out2, err2] = discover("b");
  EXPECT_NE(err2.find("discover: 0 DEM runs, 4 from the disk cache"), std::string::npos) << err2;
  EXPECT_NE(err2.find("dem base: base from the disk cache"), std::string::npos) << err2;
  const std::string report =
      creepdem::study::testing::read_text((dir / "b" / "report.md").string());
  EXPECT_NE(report.find("3 lattice points: 0 DEM runs, 3 from the disk cache"), std::string::npos)
      << report;
  EXPECT_NE(report.find("The budget (--base-fit-runs) was reached"), std::string::npos) << report;
  // The same named effect and gap (stdout's first line up to the run time).
  const auto head = [](const std::string& s) { return s.substr(0, s.find(" report ")); };
  EXPECT_EQ(head(out2.substr(0, out2.find('\n'))), head(out1.substr(0, out1.find('\n'))));
  fs::remove_all(dir);
}

}  // namespace
