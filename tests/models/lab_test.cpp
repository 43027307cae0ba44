// Lab-data ingestion, malformed-input errors, and stage segmentation on the real Z3 Leine salt
// test (SOURCE.md: deviator holds 11.3, 13.9, 16.4, 18.8, 21.3 MPa).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "models/errors.hpp"
#include "models/lab/lab_record.hpp"
#include "models/lab/schedule.hpp"
#include "models/lab/segmentation.hpp"

namespace creepdem::models {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = CREEPDEM_SOURCE_DIR;

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("creepdem_models_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

LabMapping simple_mapping() {
  LabMapping m;
  m.time = {"t", "s", false};
  m.axial_stress = {"s1", "MPa", false};
  m.axial_strain = {"e1", "%", false};
  return m;
}

std::string error_of(const std::string& path, const LabMapping& m) {
  try {
    (void)read_lab_csv(path, m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelsLabCsv, ConvertsUnitsAndSigns) {
  TempDir d;
  const auto p = d.write("a.csv", "t,s1,e1\n0,1.5,0.1\n60,2.5,0.2\n");
  auto m = simple_mapping();
  m.time.unit = "min";
  const auto r = read_lab_csv(p, m);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r.time[1], 3600.0);
  EXPECT_DOUBLE_EQ(r.axial_stress[0], 1.5e6);
  EXPECT_DOUBLE_EQ(r.axial_strain[1], 2e-3);
  m.compression_positive = false;
  const auto f = read_lab_csv(p, m);
  EXPECT_DOUBLE_EQ(f.axial_stress[0], -1.5e6);
  EXPECT_DOUBLE_EQ(f.time[1], 3600.0);  // time is never flipped
}

TEST(ModelsLabCsv, NonNumericValueNamesLineAndColumn) {
  TempDir d;
  const auto p = d.write("b.csv", "t,s1,e1\n0,1,0\n1,abc,0\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("column 's1' (2)"), std::string::npos) << e;
  EXPECT_NE(e.find("non-numeric"), std::string::npos) << e;
}

TEST(ModelsLabCsv, NanNamesLine) {
  TempDir d;
  const auto p = d.write("c.csv", "t,s1,e1\n0,1,0\n1,2,0\n2,2,nan\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(ModelsLabCsv, NonMonotonicTimeNamesLine) {
  TempDir d;
  const auto p = d.write("d.csv", "# comment\nt,s1,e1\n0,1,0\n5,2,0\n\n4,2,0\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":6:"), std::string::npos) << e;
  EXPECT_NE(e.find("time decreases"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
}

TEST(ModelsLabCsv, MissingColumnNamesHeaderLine) {
  TempDir d;
  const auto p = d.write("e.csv", "t,sigma,e1\n0,1,0\n1,2,0\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":1:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing column 's1'"), std::string::npos) << e;
}

TEST(ModelsLabCsv, ShortRowNamesLine) {
  TempDir d;
  const auto p = d.write("f.csv", "t,s1,e1\n0,1,0\n1,2\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing value"), std::string::npos) << e;
}

TEST(ModelsLabCsv, UnknownUnitIsNamed) {
  TempDir d;
  const auto p = d.write("g.csv", "t,s1,e1\n0,1,0\n1,2,0\n");
  auto m = simple_mapping();
  m.axial_stress.unit = "psi";
  const auto e = error_of(p, m);
  EXPECT_NE(e.find("unknown stress unit 'psi'"), std::string::npos) << e;
}

TEST(ModelsLabCsv, DuplicatePolicy) {
  TempDir d;
  const auto p = d.write("h.csv", "t,s1,e1\n0,1,0\n1,2,0.1\n1,2,0.1\n1,2,0.1\n2,2,0.2\n");
  const auto r = read_lab_csv(p, simple_mapping());
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.dropped_duplicates, 2u);
  const auto q = d.write("i.csv", "t,s1,e1\n0,1,0\n1,2,0.1\n1,2,0.3\n2,2,0.2\n");
  const auto e = error_of(q, simple_mapping());
  EXPECT_NE(e.find(q + ":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("column 'e1'"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  auto m = simple_mapping();
  m.duplicates = DuplicatePolicy::mean;
  const auto r2 = read_lab_csv(q, m);
  ASSERT_EQ(r2.size(), 3u);
  EXPECT_NEAR(r2.axial_strain[1], 2e-3, 1e-15);
  EXPECT_EQ(r2.merged_conflicts, 1u);
}

TEST(ModelsLabCsv, HeaderConventions) {
  TempDir d;
  const auto p = d.write("j.csv",
                         "time_h,axial_stress_MPa,confining_stress (kPa),axial_strain_microstrain\n"
                         "0,10,500,0\n1,11,500,100\n");
  const auto m = mapping_from_header(p);
  const auto r = read_lab_csv(p, m);
  EXPECT_DOUBLE_EQ(r.time[1], 3600.0);
  EXPECT_DOUBLE_EQ(r.deviator()[1], 11e6 - 0.5e6);
  EXPECT_DOUBLE_EQ(r.axial_strain[1], 1e-4);
  const auto bad = d.write("k.csv", "foo,bar\n1,2\n");
  EXPECT_THROW((void)mapping_from_header(bad), InputError);
}

TEST(ModelsLabMapping, UnknownKeyAndUnitInTomlAreErrors) {
  TempDir d;
  const auto t = d.write("m.toml",
                         "schema_version = 1\n[columns.time]\nname='t'\nunit='s'\n"
                         "[columns.axial_stress]\nname='s1'\nunit='MPa'\nfoo=1\n"
                         "[columns.axial_strain]\nname='e1'\nunit='%'\n");
  try {
    (void)read_lab_mapping(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'foo'"), std::string::npos) << e.what();
  }
  const auto csv = d.write("n.csv", "t,s1,e1\n0,1,0\n1,2,0\n");
  const auto u = d.write("u.toml",
                         "schema_version = 1\n[source]\ncsv='n.csv'\n[columns.time]\nname='t'\n"
                         "unit='fortnight'\n[columns.axial_stress]\nname='s1'\nunit='MPa'\n"
                         "[columns.axial_strain]\nname='e1'\nunit='%'\n");
  const auto m = read_lab_mapping(u);
  EXPECT_EQ(m.csv_file, csv);
  const auto e = error_of(m.csv_file, m);
  EXPECT_NE(e.find("unknown time unit 'fortnight'"), std::string::npos) << e;
  EXPECT_NE(e.find(u), std::string::npos) << e;
}

TEST(ModelsLabSalt, ReadsRealRecordWithDuplicatePolicy) {
  const auto m = read_lab_mapping(kRoot + "/studies/lab/z3leine.toml");
  const auto r = read_lab_csv(m.csv_file, m);
  // SOURCE.md: 30 700 rows. A separate scan of the file (Python groupby on the time column)
  // gives 30 625 distinct timestamps: 6 groups with differing strains (two of 3 rows) and 67
  // further rows that repeat their predecessor exactly.
  EXPECT_EQ(r.dropped_duplicates, 67u);
  EXPECT_EQ(r.merged_conflicts, 6u);
  EXPECT_EQ(r.size(), 30625u);
  EXPECT_TRUE(r.has_confining());
  EXPECT_NEAR(r.axial_strain.back(), 0.0152, 0.0005);  // "axial strain at end ~ 1.52 %"
}

TEST(ModelsLabSalt, SegmentationFindsFiveCreepHolds) {
  const auto m = read_lab_mapping(kRoot + "/studies/lab/z3leine.toml");
  const auto r = read_lab_csv(m.csv_file, m);
  const auto seg = segment_stress(r.time, r.deviator(), m.segmentation);
  std::vector<Stage> creep;
  for (const auto& s : seg.stages)
    if (s.kind == StageKind::creep_hold) creep.push_back(s);
  ASSERT_EQ(creep.size(), 5u);
  const double expect[5] = {11.3, 13.9, 16.4, 18.8, 21.3};  // SOURCE.md stage list
  const double start_h[5] = {7, 164, 321, 481, 644};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(creep[static_cast<std::size_t>(i)].level / 1e6, expect[i], 0.3) << i;
    EXPECT_NEAR(creep[static_cast<std::size_t>(i)].t_begin / 3600, start_h[i], 2.0) << i;
    EXPECT_GT((creep[static_cast<std::size_t>(i)].t_end - creep[static_cast<std::size_t>(i)].t_begin) / 3600, 90.0);
  }
  int recovery = 0;
  for (const auto& s : seg.stages) recovery += s.kind == StageKind::recovery_hold;
  EXPECT_EQ(recovery, 5);
  // Same answer with all thresholds automatic.
  const auto seg_auto = segment_stress(r.time, r.deviator(), SegmentationSettings{});
  int n_auto = 0;
  for (const auto& s : seg_auto.stages) n_auto += s.kind == StageKind::creep_hold;
  EXPECT_EQ(n_auto, 5);
}

TEST(ModelsLabSalt, StageAnalysisGivesPlausibleModulusAndRates) {
  const auto m = read_lab_mapping(kRoot + "/studies/lab/z3leine.toml");
  const auto r = read_lab_csv(m.csv_file, m);
  const auto seg = segment_stress(r.time, r.deviator(), m.segmentation);
  const auto table = analyse_stages(r, seg, m.segmentation);
  int creep = 0;
  for (const auto& s : table) {
    if (s.kind != StageKind::creep_hold) continue;
    ++creep;
    // Loading-ramp modulus of salt with creep during a 2 MPa/h ramp: a few GPa to ~40 GPa.
    EXPECT_GT(s.modulus, 1e9);
    EXPECT_LT(s.modulus, 6e10);
    EXPECT_GT(s.creep_strain, 0.0);
    EXPECT_GT(s.rate_initial, 3.0 * s.rate_final);  // primary creep decelerates
    // (The final rate of hold 1 is slightly negative: the record's strain dips by 0.0016 %
    // between 93 and 98 h at constant stress, a lab fluctuation.)
    EXPECT_FALSE(s.accelerating);  // SOURCE.md: no tertiary creep
  }
  EXPECT_EQ(creep, 5);
  const auto csv = stage_table_csv(table);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(table.size() + 1));
}

TEST(ModelsSchedule, ReconstructedUcmctSchedulesAddUp) {
  const auto s1 = read_schedule(kRoot + "/studies/lab/sample1_schedule.toml");
  ASSERT_EQ(s1.steps.size(), 11u);
  EXPECT_NEAR(s1.steps[9].stress, 33.0e6, 1.0);
  EXPECT_NEAR(s1.steps[10].stress, 36.3e6, 1.0);
  EXPECT_TRUE(s1.steps[10].ends_in_failure);
  EXPECT_NEAR(s1.steps[0].hold, 43120.0, 1e-9);
  EXPECT_NEAR(s1.total_duration() / 3600, 94.0, 0.01);
  const auto s2 = read_schedule(kRoot + "/studies/lab/sample2_schedule.toml");
  ASSERT_EQ(s2.steps.size(), 10u);
  EXPECT_NEAR(s2.steps[8].stress, 29.7e6, 1.0);
  EXPECT_NEAR(s2.steps[9].stress, 31.35e6, 1.0);
  EXPECT_NEAR(s2.total_duration() / 3600, 71.0, 0.01);
  // Ramps at 0.35 MPa/s: 3.3 MPa takes 9.43 s.
  const auto h = s1.to_history();
  EXPECT_NEAR(h.times()[1], 3.3 / 0.35, 1e-9);
}

}  // namespace
}  // namespace creepdem::models
