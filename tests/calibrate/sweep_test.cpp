// Generic parameter sweep: values against the closed form, CSV layout, parallel and cached.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "calibrate/errors.hpp"
#include "calibrate/sweep.hpp"
#include "calibrate/synthetic_model.hpp"

namespace creepdem::calibrate {
namespace {

SweepSpec gap_sweep() {
  SweepSpec s;
  s.parameter = "control_gap";
  s.values = {0.0, 5e-6, 1e-5, 2e-5, 4e-5};
  s.base_parameters = {{"effective_modulus", 3e10}, {"cohesion", 1e7}, {"tensile_strength", 3e6}};
  s.specimen_seeds = {1, 2};
  return s;
}

TEST(CalibrateSweep, RatioFollowsTheClosedForm) {
  SyntheticRockModel model;
  ThreadPoolExecutor pool(2);
  const auto r = run_sweep(gap_sweep(), model, pool, nullptr);
  ASSERT_EQ(r.rows.size(), 10u);
  for (const auto& row : r.rows) {
    const double expected = 0.4 * (1.0 - std::exp(-row.value / 2e-5));  // synthetic_model.hpp
    EXPECT_NEAR(row.evaluation.responses.at("lm_to_fj_ratio"), expected, 4 * 0.002) << row.value;
  }
  EXPECT_EQ(r.rows[2].value, 5e-6);
  EXPECT_EQ(r.rows[2].specimen_seed, 1u);
  EXPECT_EQ(r.rows[3].specimen_seed, 2u);
}

TEST(CalibrateSweep, CsvParallelAndCacheAgree) {
  SyntheticRockModel model;
  const auto dir =
      std::filesystem::temp_directory_path() / ("creepdem-sweep-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "cache.jsonl");
  SerialExecutor serial;
  ThreadPoolExecutor pool(3);
  const auto a = run_sweep(gap_sweep(), model, serial, nullptr);
  EvaluationCache cache((dir / "cache.jsonl").string());
  const auto b = run_sweep(gap_sweep(), model, pool, &cache);
  const auto c = run_sweep(gap_sweep(), model, pool, &cache);
  EXPECT_EQ(b.model_runs, 10u);
  EXPECT_EQ(c.model_runs, 0u);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].evaluation.responses, b.rows[i].evaluation.responses);
    EXPECT_EQ(a.rows[i].evaluation.responses, c.rows[i].evaluation.responses);
  }
  write_sweep_csv((dir / "sweep.csv").string(), a);
  std::ifstream in(dir / "sweep.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "control_gap_m,specimen_seed,feasible,lm_to_fj_ratio,peak_stress_Pa,tensile_strength_"
            "macro_Pa,"
            "ucs_to_bts_ratio,youngs_modulus_Pa,note");
  std::size_t lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 10u);
}

TEST(CalibrateSweep, InvalidSweepIsRejectedBeforeRunning) {
  SyntheticRockModel model;
  SerialExecutor serial;
  SweepSpec s = gap_sweep();
  s.parameter = "porosity";
  s.values.clear();
  try {
    (void)run_sweep(s, model, serial, nullptr);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sweep.parameter = 'porosity' is not a model parameter"), std::string::npos)
        << m;
    EXPECT_NE(m.find("sweep.values: empty"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace creepdem::calibrate
