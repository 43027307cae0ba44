// `compare --study` (apps/compare.cpp + study/run_cache.hpp) end to end on the tiny
// study (~90 balls, a DEM run of a few seconds): the first call runs the DEM and stores it,
// the second reuses it (asserted on the cache log line and on the cache's content, not on
// timing) and gives the same table; the table lists every model and every creep hold; a
// tertiary hold (a DEM-format record whose last hold accelerates) is named and Burgers, whose
// rate can only fall in a hold, fails there; bad input exits 1 naming file:line:key and leaves
// an existing result untouched.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "study/results.hpp"
#include "tests/study/helpers.hpp"
#include "tests/study_results/synthetic_record.hpp"

namespace {

namespace fs = std::filesystem;
namespace st = creepdem::study;
using st::testing::read_text;

const std::vector<std::string> kModels{
    "burgers",       "norton_burgers", "damage_burgers", "power_transient",
    "log_transient", "lubby2",         "prony"};
// Few fit points and iterations: the table's completeness is tested here, not fit quality.
const std::string kFast =
    " --no-plots --no-per-hold --no-lateral --max-fit-points 300 --max-iterations 30";

struct CliResult {
  int rc = -1;
  std::string out, err;
};

CliResult compare(const std::string& args, const std::string& dir) {
  const std::string o = dir + "/stdout", e = dir + "/stderr";
  const int rc =
      std::system((std::string(COMPARE_EXE) + " " + args + " > " + o + " 2> " + e).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_text(o), read_text(e)};
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::vector<std::vector<std::string>> rows;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::size_t cached_runs(const fs::path& cache) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(cache))
    n += e.path().filename().string().rfind("run-", 0) == 0 && e.path().extension() == ".h5";
  return n;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(CompareStudy, RunsTheDemOnceThenReusesIt) {
  const fs::path dir = st::testing::temp_dir("compare-study");
  const std::string study = write((dir / "tiny.toml").string(), st::testing::tiny_text());
  const fs::path cache = dir / "cache";
  const std::string base = "--study " + study + " --cache " + cache.string() + kFast;

  const auto first = compare(base + " --out " + (dir / "a").string(), dir.string());
  ASSERT_EQ(first.rc, 0) << first.err;
  EXPECT_EQ(count(first.err, "not in the cache, running the DEM"), 1u) << first.err;
  EXPECT_EQ(count(first.err, "from the cache ("), 0u) << first.err;
  EXPECT_NE(first.out.find(": run ("), std::string::npos) << first.out;
  ASSERT_EQ(cached_runs(cache), 1u);
  const auto run_file = [&] {
    for (const auto& e : fs::directory_iterator(cache))
      if (e.path().filename().string().rfind("run-", 0) == 0) return e.path();
    return fs::path();
  }();
  const auto written = fs::last_write_time(run_file);

  // Every model once in the ranking, ranks 1..7; every model with every creep hold.
  const auto ranking = csv_rows((dir / "a" / "model_ranking.csv").string());
  ASSERT_EQ(ranking.size(), kModels.size());
  std::set<std::string> ranked;
  for (std::size_t i = 0; i < ranking.size(); ++i) {
    ASSERT_EQ(ranking[i].size(), 12u);
    EXPECT_EQ(ranking[i][0], std::to_string(i + 1));
    ranked.insert(ranking[i][1]);
    EXPECT_TRUE(std::isfinite(std::stod(ranking[i][5]))) << "BIC of " << ranking[i][1];
    EXPECT_TRUE(std::isfinite(std::stod(ranking[i][7]))) << "rate error of " << ranking[i][1];
    EXPECT_EQ(ranking[i][8], "3") << "the tiny study has three creep holds";
    if (i) {  // ranked by the number of failing holds, then the rate error
      const auto fails = [](const std::string& list) {
        return list.empty() ? 0 : 1 + std::count(list.begin(), list.end(), ';');
      };
      const long f0 = fails(ranking[i - 1][9]), f1 = fails(ranking[i][9]);
      EXPECT_LE(f0, f1);
      if (f0 == f1) {
        EXPECT_LE(std::stod(ranking[i - 1][7]), std::stod(ranking[i][7]));
      }
    }
  }
  EXPECT_EQ(ranked, std::set<std::string>(kModels.begin(), kModels.end()));
  const auto holds = csv_rows((dir / "a" / "model_holds.csv").string());
  std::map<std::string, std::set<std::string>> stages;
  for (const auto& h : holds) stages[h[0]].insert(h[1]);
  ASSERT_EQ(stages.size(), kModels.size());
  for (const auto& [model, s] : stages)
    EXPECT_EQ(s, (std::set<std::string>{"3", "5", "7"})) << model;
  const std::string report = read_text((dir / "a" / "report.md").string());
  EXPECT_NE(report.find("## Which model represents the reference best"), std::string::npos);
  EXPECT_NE(report.find("kind: dem"), std::string::npos);

  // Second call: the run comes from the cache file, which is not rewritten, and the same
  // table follows (the fits are deterministic).
  const auto second = compare(base + " --out " + (dir / "b").string(), dir.string());
  ASSERT_EQ(second.rc, 0) << second.err;
  EXPECT_EQ(count(second.err, "running the DEM"), 0u) << second.err;
  EXPECT_EQ(count(second.err, "from the cache ("), 1u) << second.err;
  EXPECT_NE(second.out.find("reused from the cache"), std::string::npos) << second.out;
  EXPECT_EQ(count(second.err, "genesis"), 0u) << "a cache hit needs no specimen: " << second.err;
  EXPECT_EQ(cached_runs(cache), 1u);
  EXPECT_EQ(fs::last_write_time(run_file), written);
  EXPECT_EQ(read_text((dir / "b" / "model_ranking.csv").string()),
            read_text((dir / "a" / "model_ranking.csv").string()));

  // A changed study is a new key, so another run: study_run_cache_test.
  fs::remove_all(dir);
}

TEST(CompareStudy, TertiaryHoldIsNamedAndBurgersFailsThere) {
  // The synthetic DEM record (two Burgers holds) with a Kachanov-like tertiary term on its last
  // hold: strain A ln(t_r / (t_r - tau)), rate A / (t_r - tau) rising 40x over the hold.
  st::RunRecord r = st::testing::synthetic_record();
  const double t2 = 1.2, tr = 0.82, A = 2e-4;
  for (auto& row : r.series)
    if (row.stage == 2 && row.t_dem > t2 && row.sigma1 == 20e6)
      row.eps1 += A * std::log(tr / (tr - (row.t_dem - t2)));
  const fs::path dir = st::testing::temp_dir("compare-tertiary");
  const std::string h5 = (dir / "tertiary.h5").string();
  st::write_results(h5, r);
  const auto res = compare(
      "--reference-kind dem --data " + h5 + kFast + " --out " + (dir / "o").string(), dir.string());
  ASSERT_EQ(res.rc, 0) << res.err;
  const auto holds = csv_rows((dir / "o" / "model_holds.csv").string());
  std::set<std::string> models;
  bool burgers_fails = false;
  for (const auto& h : holds) {
    ASSERT_EQ(h.size(), 9u);
    models.insert(h[0]);
    const bool last = h[1] == "4";
    EXPECT_EQ(h[5], last ? "yes" : "no") << "data_accelerates of " << h[0] << " stage " << h[1];
    // A model that does not accelerate in the tertiary hold fails there, whatever its rate error.
    if (last && h[6] == "no") {
      EXPECT_EQ(h[7], "yes") << h[0];
      EXPECT_NE(h[8].find("tertiary"), std::string::npos) << h[0];
    }
    if (last && h[0] == "burgers") {
      EXPECT_EQ(h[6], "no") << "a Burgers rate cannot rise in a hold";
      burgers_fails = h[7] == "yes";
    }
  }
  EXPECT_EQ(models, std::set<std::string>(kModels.begin(), kModels.end()));
  EXPECT_TRUE(burgers_fails);
  const std::string report = read_text((dir / "o" / "report.md").string());
  EXPECT_NE(report.find("Tertiary holds of the reference: 4."), std::string::npos);
  EXPECT_NE(report.find("4 (tertiary"), std::string::npos);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(CompareStudy, BadInputExits1NamingFileLineKeyAndKeepsTheOldResult) {
  const fs::path dir = st::testing::temp_dir("compare-study-bad");
  // An existing result of compare (on a synthetic DEM record) that a refused call must keep.
  const std::string h5 = (dir / "synthetic.h5").string();
  st::write_results(h5, st::testing::synthetic_record());
  const fs::path old = dir / "old";
  ASSERT_EQ(compare("--reference-kind dem --data " + h5 + " --models burgers" + kFast + " --out " +
                        old.string(),
                    dir.string())
                .rc,
            0);
  const std::string old_report = read_text((old / "report.md").string());

  std::string text = st::testing::tiny_text();
  st::testing::replace(text, "stress_MPa = 6.6", "stress_MPa = -6.6");
  const std::string bad = write((dir / "bad.toml").string(), text);
  std::size_t line = 1;
  for (std::size_t p = 0; p < text.find("stress_MPa = -6.6"); ++p) line += text[p] == '\n';
  const auto r = compare(
      "--study " + bad + " --cache " + (dir / "cache").string() + " --force --out " + old.string(),
      dir.string());
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("bad.toml:" + std::to_string(line) + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stress_MPa"), std::string::npos) << r.err;
  EXPECT_EQ(read_text((old / "report.md").string()), old_report);
  EXPECT_FALSE(fs::exists(dir / "cache")) << "no DEM run, no genesis";

  // An unknown key, a missing study, and --study mixed with another reference: exit 1, no output.
  std::string unknown = st::testing::tiny_text() + "\n[test.bogus]\nx = 1\n";
  const std::string unk = write((dir / "unknown.toml").string(), unknown);
  const auto u = compare("--study " + unk + " --out " + (dir / "u").string(), dir.string());
  EXPECT_EQ(u.rc, 1) << u.err;
  EXPECT_NE(u.err.find("unknown.toml:"), std::string::npos) << u.err;
  EXPECT_NE(u.err.find("bogus"), std::string::npos) << u.err;
  EXPECT_FALSE(fs::exists(dir / "u"));
  EXPECT_EQ(compare("--study " + (dir / "missing.toml").string() + " --out " + (dir / "m").string(),
                    dir.string())
                .rc,
            1);
  EXPECT_FALSE(fs::exists(dir / "m"));
  const auto mixed = compare(
      "--study " + bad + " --mapping studies/lab/z3leine.toml --out " + (dir / "x").string(),
      dir.string());
  EXPECT_EQ(mixed.rc, 1);
  EXPECT_NE(mixed.err.find("--study"), std::string::npos) << mixed.err;
  EXPECT_FALSE(fs::exists(dir / "x"));

  // Valid values the DEM cannot meet (genesis cannot hold the isotropic stress within 1e-12):
  // a solver failure, exit 2, naming the study and genesis' reason; the old result stays.
  std::string strict = st::testing::tiny_text();
  st::testing::replace(strict, "isotropic_stress_tolerance = 0.5",
                       "isotropic_stress_tolerance = 1e-12");
  const std::string unreachable = write((dir / "unreachable.toml").string(), strict);
  const auto g = compare("--study " + unreachable + " --cache " + (dir / "cache-g").string() +
                             " --force --out " + old.string(),
                         dir.string());
  EXPECT_EQ(g.rc, 2) << g.err;
  EXPECT_NE(
      g.err.find("the DEM creep test of " + unreachable + " failed: genesis: isotropic stress"),
      std::string::npos)
      << g.err;
  EXPECT_EQ(read_text((old / "report.md").string()), old_report);
  fs::remove_all(dir);
}

}  // namespace
