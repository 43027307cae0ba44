// The creep CLI end to end: exit codes, error text, existing results left alone on bad input,
// and `creep ucs --series` on the tiny study.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

using namespace creepdem::study::testing;
namespace fs = std::filesystem;

TEST(CreepCli, ValidateNamesFileLineAndKeyOfAnUnknownKey) {
  const std::string dir = temp_dir("cli-validate");
  std::string t = read_text("studies/quick.toml");
  replace(t, "width_mm = 20.0", "width_mm = 20.0\nwidht_mm = 3");
  const std::string bad = write(dir + "/bad.toml", t);
  const CliResult r = creep("validate " + bad, dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(bad + ":14:1: key 'sample.widht_mm' is not part of the schema"),
            std::string::npos)
      << r.err;
  const CliResult ok = creep("validate studies/quick.toml", dir);
  EXPECT_EQ(ok.rc, 0) << ok.err;
  EXPECT_NE(ok.out.find("valid study 'quick'"), std::string::npos) << ok.out;
  fs::remove_all(dir);
}

// A bad study must not touch the results of an earlier run in --out.
TEST(CreepCli, RunWithABadStudyLeavesTheOutputDirectoryAlone) {
  const std::string dir = temp_dir("cli-run");
  fs::create_directories(dir + "/out");
  write(dir + "/out/report.md", "earlier results\n");
  std::string t = read_text("studies/quick.toml");
  replace(t, "width_mm = 20.0", "width_mm = -20.0");
  const std::string bad = write(dir + "/bad.toml", t);
  const CliResult r = creep("run " + bad + " --out " + dir + "/out --cache " + dir + "/cache", dir);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("width_mm"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir + "/out/report.md"), "earlier results\n");
  EXPECT_FALSE(fs::exists(dir + "/out.partial"));
  EXPECT_FALSE(fs::exists(dir + "/cache"));
  fs::remove_all(dir);
}

TEST(CreepCli, UcsWritesTheSampledCurveAndRefusesAMissingDirectoryBeforeRunning) {
  const std::string dir = temp_dir("cli-ucs");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  const CliResult bad = creep(
      "ucs " + study + " --threads 1 --cache " + dir + "/cache --series " + dir + "/no/curve.csv",
      dir);
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("--series '" + dir + "/no/curve.csv': directory does not exist"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/cache"));  // refused before genesis
  const CliResult r = creep(
      "ucs " + study + " --threads 1 --cache " + dir + "/cache --series " + dir + "/curve.csv",
      dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"E_GPa\": ", 0), 0u) << r.out;
  const std::string csv = read_text(dir + "/curve.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(
      header,
      "t_dem_s,t_lab_s,stage,sigma1_Pa,eps1,eps3,eps1_platen,width_m,wall_top_y_m,wall_bottom_y_m,"
      "tension_cracks,shear_cracks,kinetic_J,strain_energy_J,slip_J,damping_J,boundary_work_J,"
      "sigma3_Pa");
  std::size_t rows = 0;
  double last_sigma = 0.0, max_sigma = 0.0;
  std::istringstream lines(csv.substr(header.size() + 1));
  for (std::string line; std::getline(lines, line); ++rows) {
    std::vector<double> v;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 18u) << line;
    last_sigma = v[3];  // sigma1_Pa
    max_sigma = std::max(max_sigma, last_sigma);
  }
  EXPECT_GT(rows, 10u);
  // The run goes past its peak (failure plus the post-peak margin); the JSON peak is that of
  // the sampled curve or above it (the true peak may fall between rows).
  EXPECT_LT(last_sigma, max_sigma);
  const double peak = std::stod(r.out.substr(r.out.find("\"peak_MPa\": ") + 12)) * 1e6;
  EXPECT_GE(peak, max_sigma * (1 - 1e-4));
  fs::remove_all(dir);
}
