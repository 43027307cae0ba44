#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dem/conventions.hpp"
#include "dem/packing_io.hpp"
#include "test_util.hpp"

using namespace creepdem::dem;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "creepdem_packing_test";
  std::filesystem::create_directories(dir);
  const auto p = (dir / name).string();
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::string& path) {
  try {
    (void)read_packing_csv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PackingCsv, ReadsHeaderInAnyOrder) {
  const auto p = write_tmp("ok.csv", "r,x,y\n0.001,0.0,0.0\n0.002, 0.01 ,0.02\n");
  const auto d = read_packing_csv(p);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[1].x, 0.01);
  EXPECT_DOUBLE_EQ(d[1].r, 0.002);
}

TEST(PackingCsv, MalformedInputNamesTheLine) {
  EXPECT_NE(error_of(write_tmp("nocol.csv", "x,y\n1,2\n"))
                .find("nocol.csv:1: header 'x,y' has no column 'r'"),
            std::string::npos);
  EXPECT_NE(error_of(write_tmp("nan.csv", "x,y,r\n0,0,0.001\n0.01,nan,0.001\n"))
                .find("nan.csv:3: column 'y'"),
            std::string::npos);
  EXPECT_NE(error_of(write_tmp("neg.csv", "x,y,r\n0,0,0.001\n0.01,0,-0.001\n"))
                .find("neg.csv:3: column 'r' value -0.001 must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(write_tmp("dup.csv", "x,y,r\n0,0,0.001\n0.01,0,0.001\n0.0,0.0,0.001\n"))
                .find("dup.csv:4: disk duplicates the disk of line 2"),
            std::string::npos);
  EXPECT_NE(error_of(write_tmp("short.csv", "x,y,r\n0,0\n")).find("short.csv:2: 2 columns"),
            std::string::npos);
  EXPECT_NE(error_of(write_tmp("text.csv", "x,y,r\n0,0,abc\n"))
                .find("text.csv:2: column 'r' value 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("/nonexistent/creepdem.csv").find("cannot open"), std::string::npos);
}

TEST(PackingCsv, ExportRoundTripsExactly) {
  auto sim = test::make_sim(test::explicit_lm(1e6, 1e6), 0.5);
  sim.add_particle(0.1 / 3.0, 0.2, 1e-3 / 7.0, 2700);
  sim.add_particle(1.0, 2.0, 3e-3, 2700);
  const auto dir = std::filesystem::temp_directory_path() / "creepdem_packing_test";
  std::filesystem::create_directories(dir);
  const auto p = (dir / "export.csv").string();
  write_packing_csv(p, sim);
  const auto d = read_packing_csv(p);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].x, sim.particles().x[0]);
  EXPECT_EQ(d[0].r, sim.particles().r[0]);
  write_state_csv((dir / "state.csv").string(), sim);
  std::ifstream in((dir / "state.csv").string());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,r,vx,vy,omega");
}
