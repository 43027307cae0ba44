// study/run_cache.hpp: the run key follows every field that changes a creep test and nothing
// that does not (threads, checkpoint interval), and a cached entry is read back bit for bit
// without a DEM run (a record that no DEM could make stands in the cache file, so a run would
// show). The miss path (DEM run, then reuse) is compare_study_cli_test.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "study/genesis.hpp"
#include "study/results.hpp"
#include "study/run_cache.hpp"
#include "tests/study/helpers.hpp"
#include "tests/study_results/synthetic_record.hpp"

namespace {

namespace st = creepdem::study;

TEST(RunCache, KeyFollowsTheTestAndNotTheNumerics) {
  const st::Study base = st::testing::tiny_study();
  const std::string k0 = st::run_cache_key(base);
  EXPECT_EQ(k0.size(), 16u);
  EXPECT_EQ(k0, st::run_cache_key(base));
  EXPECT_EQ(k0, st::run_cache_key(base, st::sample_cache_key(base)));
  EXPECT_NE(k0, st::run_cache_key(base, "0123456789abcdef"));  // another specimen
  // Not part of the record: results are bit-identical for any thread count.
  st::Study same = base;
  same.engine.threads = 7;
  same.output.checkpoint_interval = 1.0;
  EXPECT_EQ(k0, st::run_cache_key(same));
  // Each change of the test, the specimen or the sampling gives a new key.
  std::vector<std::pair<std::string, st::Study>> changed;
  const auto with = [&](const std::string& what, auto edit) {
    st::Study s = base;
    edit(s);
    changed.emplace_back(what, s);
  };
  with("stage stress", [](st::Study& s) { s.test.stages.back().stress *= 1.0 + 1e-12; });
  with("hold duration", [](st::Study& s) { s.test.stages.front().lab_duration *= 2; });
  with("one stage fewer", [](st::Study& s) { s.test.stages.pop_back(); });
  with("confining stress", [](st::Study& s) { s.test.confining_stress = 1e5; });
  with("loading rate", [](st::Study& s) { s.test.loading_strain_rate *= 2; });
  with("time scale", [](st::Study& s) {
    s.test.time_scale.mode = st::TimeScaleMode::given;
    s.test.time_scale.t_dem_per_t_lab = 1e-8;
  });
  with("failure rule", [](st::Study& s) { s.test.failure.strain_limit = 0.02; });
  with("servo", [](st::Study& s) { s.test.servo_gain = 0.4; });
  with("rate window", [](st::Study& s) { s.test.failure.creep_rate_window = 1e-3; });
  with("stress-loss delay", [](st::Study& s) { s.test.failure.stress_loss_delay = 1e-3; });
  with("test time step", [](st::Study& s) { s.test.timestep_factor = 0.5; });
  with("test damping", [](st::Study& s) { s.test.local_damping = 0.3; });
  with("hold acceleration", [](st::Study& s) { s.test.hold_acceleration = 4; });
  with("stress corrosion", [](st::Study& s) {
    s.contacts.stress_corrosion.enabled = true;
    s.contacts.stress_corrosion.rate = 1e6;
  });
  with("temperature", [](st::Study& s) { s.contacts.friction.eyring.temperature += 1; });
  with("bond strength", [](st::Study& s) { s.contacts.flat_joint.tensile_strength *= 1.01; });
  with("seed", [](st::Study& s) { s.seed += 1; });
  with("sample interval", [](st::Study& s) { s.output.sample_interval *= 2; });
  with("snapshots", [](st::Study& s) { s.output.snapshots = !s.output.snapshots; });
  for (const auto& [what, s] : changed) EXPECT_NE(k0, st::run_cache_key(s)) << what;
  // And all keys differ from each other.
  for (std::size_t i = 0; i < changed.size(); ++i)
    for (std::size_t j = i + 1; j < changed.size(); ++j)
      EXPECT_NE(st::run_cache_key(changed[i].second), st::run_cache_key(changed[j].second))
          << changed[i].first << " / " << changed[j].first;
}

TEST(RunCache, HitReadsTheStoredRecordWithoutARun) {
  const st::Study s = st::testing::tiny_study();
  const std::string dir = st::testing::temp_dir("run-cache-hit");
  const std::string file = st::run_cache_file(dir, st::run_cache_key(s));
  EXPECT_EQ(std::filesystem::path(file).filename().string(), "run-" + st::run_cache_key(s) + ".h5");
  const st::RunRecord stored = st::testing::synthetic_record();
  st::write_results(file, stored);
  std::vector<std::string> lines;
  const st::CachedRun c =
      st::cached_run(s, {dir, [&](const std::string& l) { lines.push_back(l); }, true});
  EXPECT_TRUE(c.from_cache);
  EXPECT_EQ(c.file, file);
  EXPECT_EQ(c.key, st::run_cache_key(s));
  st::testing::expect_same_record(stored, c.record);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("from the cache"), std::string::npos) << lines[0];
  // No genesis happened: the cache directory holds only the run.
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1u);
  std::filesystem::remove_all(dir);
}

TEST(RunCache, EmptyCacheDirIsRefused) {
  EXPECT_THROW((void)st::cached_run(st::testing::tiny_study(), {}), std::invalid_argument);
}

}  // namespace
