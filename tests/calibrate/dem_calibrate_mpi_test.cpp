// `calibrate` on the real DEM (studies/quick_calibrate.toml, the quick specimen, targets that are
// not the seed's): one process with two workers and `mpirun -n 2` (rank 0 drives, rank 1
// evaluates, fresh caches each, so no result is reused) must produce the same evaluation
// sequence bit for bit: trace.csv (parameters, responses, misfits of every evaluation; only the
// measured wall_seconds column is left out) and
// the calibrated values in calibration.json. A budget of 6 evaluations keeps it CI-sized
// (2 noise specimens, the Jacobian, Newton steps); the full calibration is in docs/calibrate.md.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace fs = std::filesystem;
using creepdem::calibrate::testing::read;
using creepdem::calibrate::testing::temp_dir;

namespace {

// calibration.json without the lines that differ by construction (wall time, rank count).
std::string stable_json(const fs::path& p) {
  std::string in = read(p), out;
  std::size_t pos = 0;
  while (pos < in.size()) {
    const std::size_t end = std::min(in.find('\n', pos), in.size());
    const std::string line = in.substr(pos, end - pos);
    if (line.find("wall") == std::string::npos && line.find("seconds") == std::string::npos &&
        line.find("mpi") == std::string::npos && line.find("started") == std::string::npos)
      out += line + "\n";
    pos = end + 1;
  }
  return out;
}

// The CSV without one column (the evaluations' wall_seconds response is a measured time).
std::string drop_column(const std::string& csv, const std::string& name) {
  std::string out;
  long col = -1;
  std::size_t pos = 0;
  while (pos < csv.size()) {
    const std::size_t end = std::min(csv.find('\n', pos), csv.size());
    const std::string line = csv.substr(pos, end - pos);
    std::vector<std::string> f;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1)
      f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    if (col < 0)
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i] == name) col = static_cast<long>(i);
    for (std::size_t i = 0; i < f.size(); ++i)
      if (static_cast<long>(i) != col) out += f[i] + (i + 1 < f.size() ? "," : "");
    out += "\n";
    pos = end + 1;
  }
  return col < 0 ? std::string("column ") + name + " not found" : out;
}

}  // namespace

TEST(DemCalibrateMpi, TwoRanksGiveTheSameEvaluationsAsOneProcess) {
  const fs::path dir = temp_dir("calibrate-mpi");
  const std::string common = " studies/quick_calibrate.toml --max-evaluations 6 --threads 1";
  const std::string one = std::string(CALIBRATE_EXE) + common + " --workers 2 --cache " +
                          (dir / "cache-one").string() + " --out " + (dir / "one").string() +
                          " 2> " + (dir / "one.log").string();
  const std::string two = std::string(CALIBRATE_MPIEXEC) +
                          " --allow-run-as-root --oversubscribe -n 2 " + CALIBRATE_EXE + common +
                          " --cache " + (dir / "cache-two").string() + " --out " +
                          (dir / "two").string() + " 2> " + (dir / "two.log").string();
  // Exit 0 (converged) or 3 (budget spent): both are finished runs.
  for (const auto& cmd : {one, two}) {
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc) && (WEXITSTATUS(rc) == 0 || WEXITSTATUS(rc) == 3)) << cmd;
  }
  const std::string a = drop_column(read(dir / "one" / "trace.csv"), "wall_seconds_s");
  const std::string b = drop_column(read(dir / "two" / "trace.csv"), "wall_seconds_s");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "trace.csv differs between one process and mpirun -n 2";
  // Every evaluation ran (fresh caches) and at least the noise pair and one more were usable.
  std::size_t rows = 0, cached = 0;
  for (std::size_t p = a.find('\n'); p != std::string::npos && p + 1 < a.size();
       p = a.find('\n', p + 1)) {
    ++rows;
    const std::size_t c1 = a.find(',', a.find(',', a.find(',', p + 1) + 1) + 1);
    cached += a.compare(c1 + 1, 1, "1") == 0;
  }
  EXPECT_GE(rows, 3u);
  EXPECT_EQ(cached, 0u);
  EXPECT_EQ(stable_json(dir / "one" / "calibration.json"),
            stable_json(dir / "two" / "calibration.json"));
  // The report says when the roughness was not probed (the study does not ask for it).
  const std::string md = read(dir / "one" / "calibration.md");
  EXPECT_NE(md.find("## Roughness on the calibration specimen\n\nNot probed "
                    "(calibration.roughness_probes = 0)."),
            std::string::npos)
      << md;
  // A tied parameter's row names its reference instead of its own fixed bounds.
  EXPECT_NE(md.find("| tied to cohesion | no |"), std::string::npos) << md;
  fs::remove_all(dir);
}
