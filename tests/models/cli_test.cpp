// End-to-end: the virtual lab on the reconstructed UCMCT schedules, and the compare / virtual-lab
// CLIs on the real salt test and on bad input (non-zero exit, existing outputs untouched).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "models/damage_burgers.hpp"
#include "models/lab/schedule.hpp"
#include "models/lab/segmentation.hpp"
#include "models/virtual_lab.hpp"

namespace creepdem::models {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = CREEPDEM_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const auto p = fs::temp_directory_path() /
                 ("creepdem_models_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Damage law tuned so UCMCT sample 2 fails late in its last (31.35 MPa) stage: the damage
// integral sum (r+1) A sigma^r dt reaches 1 at ~97 % of that stage for r = 5, A = 8.5e-14 1/s.
const DamageBurgersParams kUcmct{2.0e10, 5.0e16, 3.0e10, 3.0e14, 8.5e-14, 5.0};

VirtualLabSettings noisy_logger() {
  VirtualLabSettings lab;
  lab.sampling_interval = 60.0;
  lab.ramp_sampling_interval = 1.0;
  lab.white_noise = 2e-6;
  lab.ar1_noise = 1e-6;
  lab.ar1_correlation_time = 1800.0;
  lab.drift_rate = 1e-12;
  lab.stress_noise = 0.01e6;
  lab.seed = 99;
  return lab;
}

TEST(ModelsVirtualLab, Sample2FailsInTertiaryCreepAndSegmentsIntoTenHolds) {
  const auto sch = read_schedule(kRoot + "/studies/lab/sample2_schedule.toml");
  const DamageBurgersModel model;
  const auto v = run_virtual_lab(model, kUcmct.to_vector(), {sch.to_history(), {}}, noisy_logger());
  ASSERT_TRUE(v.model.failed);
  const double last_start = sch.total_duration() - sch.steps.back().hold;
  EXPECT_GT(v.model.failure_time, last_start);
  const auto seg = segment_stress(v.record.time, v.record.axial_stress, SegmentationSettings{});
  const auto st = analyse_stages(v.record, seg, SegmentationSettings{});
  std::vector<StageSummary> holds;
  for (const auto& s : st)
    if (s.kind == StageKind::creep_hold) holds.push_back(s);
  ASSERT_EQ(holds.size(), 10u);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_NEAR(holds[k].level / 1e6, 3.3 * (k + 1), 0.05) << k;
  EXPECT_NEAR(holds[9].level / 1e6, 31.35, 0.05);
  // Tertiary creep in the model: its noise-free rate rises again before failure. With a linear
  // Maxwell dashpot the rise is mild, rate ~ (1-D)^-1 = (1 - t/t_f)^(-1/(r+1)), so at the last
  // 60-s sample it is ~2x the stage minimum; it diverges only inside that last minute.
  const auto& rate = v.model.strain_rate;
  double rmin = rate.back();
  for (std::size_t i = 0; i < rate.size(); ++i)
    if (v.model.times[i] > last_start + 60.0) rmin = std::min(rmin, rate[i]);
  EXPECT_GT(rate.back(), 1.5 * rmin);
  // Loading-ramp modulus: stress vs strain over a ramp is elastic plus ~9 s of creep, so it
  // recovers E_M to within a few per cent.
  EXPECT_NEAR(holds[4].modulus / kUcmct.maxwell_modulus, 1.0, 0.05);
}

TEST(ModelsVirtualLab, DeterministicForASeed) {
  const auto sch = read_schedule(kRoot + "/studies/lab/sample1_schedule.toml");
  const DamageBurgersModel model;
  const auto a = run_virtual_lab(model, kUcmct.to_vector(), {sch.to_history(), {}}, noisy_logger());
  const auto b = run_virtual_lab(model, kUcmct.to_vector(), {sch.to_history(), {}}, noisy_logger());
  EXPECT_EQ(lab_record_csv(a.record), lab_record_csv(b.record));
  // The sample-1 reconstruction with this damage law fails before the final 36.3 MPa increment.
  ASSERT_TRUE(a.model.failed);
  const auto seg = segment_stress(a.record.time, a.record.axial_stress, SegmentationSettings{});
  int holds = 0;
  for (const auto& s : seg.stages) {
    if (s.kind != StageKind::creep_hold) continue;
    ++holds;
    EXPECT_NEAR(s.level / 1e6, 3.3 * holds, 0.05) << holds;
  }
  EXPECT_GE(holds, 9);
}

TEST(ModelsCli, VirtualLabCsvRoundTripsThroughHeaderConventions) {
  const auto dir = scratch("vlab");
  const auto csv = (dir / "s2.csv").string();
  const std::string cmd = std::string(MODELS_VIRTUAL_LAB_EXE) + " --schedule " + kRoot +
                          "/studies/lab/sample2_schedule.toml --model burgers --param "
                          "maxwell_modulus=2e10 --white-noise 1e-6 --seed 3 --out " +
                          csv;
  ASSERT_EQ(run(cmd), 0);
  const auto rec = read_lab_csv(csv, mapping_from_header(csv));
  EXPECT_GT(rec.size(), 4000u);
  EXPECT_NEAR(rec.time.back() / 3600, 71.0, 0.02);
  EXPECT_NE(run(std::string(MODELS_VIRTUAL_LAB_EXE) + " --schedule " + kRoot +
                "/studies/lab/sample2_schedule.toml --param nonsense=1 --out " + csv),
            0);
  fs::remove_all(dir);
}

TEST(ModelsCli, CompareOnSaltWritesFiniteReport) {
  const auto dir = scratch("salt");
  const auto out = dir / "report";
  const std::string cmd = std::string(MODELS_COMPARE_EXE) + " --mapping " + kRoot +
                          "/studies/lab/z3leine.toml --max-fit-points 1000 --max-iterations 25 "
                          "--models burgers norton_burgers damage_burgers power_transient --out " +
                          out.string();
  ASSERT_EQ(run(cmd), 0);
  for (const char* f : {"report.md", "fit_parameters.csv", "stage_errors.csv", "stage_errors.md",
                        "stages.csv", "stages.md", "strain_vs_time.png", "log_rate_vs_log_time.png",
                        "hold_rate_errors.csv", "hold_rates.png", ".creepdem-result"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "fit_parameters.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string model, name, value, se;
    std::getline(ss, model, ',');
    std::getline(ss, name, ',');
    std::getline(ss, value, ',');
    std::getline(ss, se, ',');
    EXPECT_TRUE(std::isfinite(std::stod(value))) << line;
    EXPECT_GT(std::stod(value), 0.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4 + 5 + 6 + 6);  // burgers, norton_burgers, damage_burgers, power_transient
  // Per-hold rate errors: 5 creep holds and the whole-record row per model, all finite.
  std::ifstream hr(out / "hold_rate_errors.csv");
  std::getline(hr, line);
  int hold_rows = 0;
  while (std::getline(hr, line)) {
    EXPECT_TRUE(std::isfinite(std::stod(line.substr(line.rfind(',') + 1)))) << line;
    ++hold_rows;
  }
  EXPECT_EQ(hold_rows, 4 * (5 + 1));
  std::ifstream e(out / "stage_errors.csv");
  std::getline(e, line);
  while (std::getline(e, line)) {
    if (line.find(",creep_hold,") == std::string::npos) continue;
    const auto rmse = line.substr(0, line.rfind(',', line.rfind(',', line.rfind(',') - 1) - 1));
    EXPECT_TRUE(std::isfinite(std::stod(rmse.substr(rmse.rfind(',') + 1)))) << line;
  }
  std::ifstream r(out / "report.md");
  const std::string report((std::istreambuf_iterator<char>(r)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("data_processed.csv"), std::string::npos);
  EXPECT_NE(report.find("z3leine.toml"), std::string::npos);
  // Per-hold fits: the five creep holds for the axial strain and for the lateral extension,
  // each followed by the Burgers hold form (R^2 > 0.95 on this record; measured 0.96-0.997).
  for (const char* f :
       {"hold_fits.csv", "hold_fits_axial.png", "hold_fits_lateral.png", "lateral_vs_time.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream h(out / "hold_fits.csv");
  std::getline(h, line);
  int axial = 0, lateral = 0;
  while (std::getline(h, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    ASSERT_EQ(c.size(), 18u) << line;
    if (c[8] != "burgers" || c[9] != "eta_M") continue;
    (c[0] == "axial" ? axial : lateral) += 1;
    EXPECT_GT(std::stod(c[10]), 0.0) << line;
    EXPECT_GT(std::stod(c[14]), 0.95) << line;
  }
  EXPECT_EQ(axial, 5);
  EXPECT_EQ(lateral, 5);
  EXPECT_NE(report.find("## Lateral strain"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ModelsCli, BadInputExitsNonZeroAndLeavesOutputUntouched) {
  const auto dir = scratch("bad");
  const auto out = dir / "report";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "old";
  std::ofstream(dir / "bad.csv") << "time_s,axial_stress_MPa,axial_strain_pct\n0,1,0\n1,x,0\n";
  EXPECT_EQ(run(std::string(MODELS_COMPARE_EXE) + " --data " + (dir / "bad.csv").string() +
                " --out " + out.string()),
            1);
  EXPECT_EQ(run(std::string(MODELS_COMPARE_EXE) + " --mapping " + (dir / "missing.toml").string() +
                " --out " + out.string()),
            1);
  EXPECT_NE(run(std::string(MODELS_COMPARE_EXE) + " --data x.csv"), 0);  // --out missing
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  std::size_t entries = 0;
  for (const auto& p : fs::directory_iterator(dir)) entries += p.is_directory();
  EXPECT_EQ(entries, 1u);  // no temporary directory left behind
  fs::remove_all(dir);
}

// The output rules of io/output_dir.hpp: an unrelated directory or a file at --out is refused
// before any work and left as it was; --force replaces it.
TEST(ModelsCli, CompareRefusesToReplaceWhatIsNotACreepdemResult) {
  const auto dir = scratch("refuse");
  const auto out = dir / "notes";
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "mine";
  std::ofstream(dir / "file.txt") << "mine too";
  const std::string base = std::string(MODELS_COMPARE_EXE) + " --mapping " + kRoot +
                           "/studies/lab/z3leine.toml --no-plots --out ";
  EXPECT_EQ(run(base + out.string()), 1);
  EXPECT_EQ(run(base + (dir / "file.txt").string()), 1);
  std::ifstream in(out / "thesis.tex");
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "mine");
  EXPECT_TRUE(fs::is_regular_file(dir / "file.txt"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace creepdem::models
