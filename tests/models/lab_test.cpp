// Lab-data ingestion, malformed-input errors, and stage segmentation on the real Z3 Leine salt
// test (SOURCE.md: deviator holds 11.3, 13.9, 16.4, 18.8, 21.3 MPa).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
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

ColumnMapping col(std::string name, std::string unit, int occurrence = 0, int index = 0) {
  ColumnMapping c;
  c.column = std::move(name);
  c.unit = std::move(unit);
  c.occurrence = occurrence;
  c.index = index;
  return c;
}

LabMapping simple_mapping() {
  LabMapping m;
  m.time = col("t", "s");
  m.axial_stress = col("s1", "MPa");
  m.axial_strain = col("e1", "%");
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
  EXPECT_NE(e.find("column 'e1' (3) is missing"), std::string::npos) << e;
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

// Every row's field count is checked against the header: a decimal comma in the last column
// of a ','-separated file once read "-0,0432" as -0.
TEST(ModelsLabCsv, FieldCountMismatchNamesLineAndColumn) {
  TempDir d;
  const auto p = d.write("fc.csv", "t,s1,e1\n0,1,0\n60,2,-0,0432\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("row has 4 fields but the header (line 1) has 3"), std::string::npos) << e;
  EXPECT_NE(e.find("decimal comma"), std::string::npos) << e;
  const auto q = d.write("fc2.csv", "t,s1,e1,note\n0,1,0,a\n60,2,0.1\n");
  const auto e2 = error_of(q, simple_mapping());
  EXPECT_NE(e2.find(q + ":3:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("column 'note' (4) is missing"), std::string::npos) << e2;
  // Trailing empty fields (spreadsheet padding) are not data.
  const auto r = d.write("fc3.csv", "t,s1,e1\n0,1,0,,\n60,2,0.1,\n");
  EXPECT_EQ(read_lab_csv(r, simple_mapping()).size(), 2u);
}

TEST(ModelsLabCsv, TwoRolesOnOneColumnAreAnError) {
  TempDir d;
  const auto p = d.write("two.csv", "t,s1,e1\n0,1,0\n60,2,0.1\n");
  auto m = simple_mapping();
  m.lateral_strain = col("e1", "%");
  const auto e = error_of(p, m);
  EXPECT_NE(e.find("roles 'axial_strain' and 'lateral_strain' are both mapped to column 'e1' (3)"),
            std::string::npos)
      << e;
  m = simple_mapping();
  m.axial_strain = col("", "%", 0, 2);  // by index: the stress column
  EXPECT_NE(error_of(p, m).find("both mapped"), std::string::npos);
}

// Spreadsheet dialects give the same record: BOM, CRLF, ';' and tab separators, decimal commas
// (declared or detected), read by a mapping and by header conventions.
TEST(ModelsLabCsv, SpreadsheetDialectsReadTheSameRecord) {
  TempDir d;
  const std::string rows[3][3] = {
      {"0", "1.5", "0.1"}, {"60", "2.5", "-0.0432"}, {"120", "2.5", "0.25"}};
  int n = 0;
  for (const char* sep : {",", ";", "\t"})
    for (const char dec : {'.', ','})
      for (const bool bom : {false, true})
        for (const bool crlf : {false, true}) {
          if (*sep == ',' && dec == ',') continue;
          std::string text = bom ? "\xEF\xBB\xBF" : "";
          const std::string nl = crlf ? "\r\n" : "\n";
          text += "time_s" + std::string(sep) + "axial_stress_MPa" + sep + "axial_strain_%" + nl;
          for (const auto& r : rows) {
            std::string f[3] = {r[0], r[1], r[2]};
            if (dec == ',')
              for (auto& x : f) std::replace(x.begin(), x.end(), '.', ',');
            text += f[0] + sep + f[1] + sep + f[2] + nl;
          }
          const auto p = d.write("d" + std::to_string(n++) + ".csv", text);
          const auto rec = read_lab_csv(p, mapping_from_header(p));
          ASSERT_EQ(rec.size(), 3u) << p;
          EXPECT_DOUBLE_EQ(rec.axial_stress[0], 1.5e6) << p;
          EXPECT_DOUBLE_EQ(rec.axial_strain[1], -0.000432) << p;
          EXPECT_DOUBLE_EQ(rec.time[2], 120.0) << p;
          EXPECT_NE(rec.dialect.find(dec == ',' ? "decimal comma" : "decimal point"),
                    std::string::npos)
              << rec.dialect;
        }
  EXPECT_EQ(n, 20);
}

TEST(ModelsLabCsv, AmbiguousOrMixedDialectIsAnError) {
  TempDir d;
  // A decimal point and a decimal comma in one ';' file: not guessed.
  const auto p = d.write("mix.csv", "t;s1;e1\n0;1.5;0\n60;2,5;0\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find("mixed decimal separators"), std::string::npos) << e;
  EXPECT_NE(e.find(p + ":3:"), std::string::npos) << e;
  // Declared decimal comma, then a point: the cell is named.
  auto m = simple_mapping();
  m.format.decimal = ',';
  const auto e2 = error_of(d.write("pt.csv", "t;s1;e1\n0;1,5;0\n60;2.5;0\n"), m);
  EXPECT_NE(e2.find(":3: column 's1' (2)"), std::string::npos) << e2;
  // Thousands separators.
  const auto e3 = error_of(d.write("th.csv", "t;s1;e1\n0;1.500,5;0\n60;2;0\n"), simple_mapping());
  EXPECT_NE(e3.find("thousands"), std::string::npos) << e3;
  // Separator that two candidates split consistently.
  const auto e4 =
      error_of(d.write("amb.csv", "t,a;s1,b;e1\n0,1;2,3;4\n1,1;2,3;4\n"), simple_mapping());
  EXPECT_NE(e4.find("separator is ambiguous"), std::string::npos) << e4;
  // UTF-16 is refused, not misread.
  const auto e5 =
      error_of(d.write("u16.csv", std::string("\xFF\xFE", 2) + "t,s1,e1\n"), simple_mapping());
  EXPECT_NE(e5.find("UTF-16"), std::string::npos) << e5;
}

// Values outside the plausible range are errors naming file, line and column: a strain of
// 1e308 once gave "RMSE inf %" with exit 0, a time offset of 1e250 h a crash in the fit.
TEST(ModelsLabCsv, ImplausibleValuesAreErrors) {
  TempDir d;
  const auto p = d.write("big.csv", "t,s1,e1\n0,1,0\n60,2,1e308\n120,2,0.2\n");
  const auto e = error_of(p, simple_mapping());
  EXPECT_NE(e.find(p + ":3: column 'e1' (3)"), std::string::npos) << e;
  EXPECT_NE(e.find("plausible strain range"), std::string::npos) << e;
  auto m = simple_mapping();
  m.time.unit = "h";
  const auto q = d.write("off.csv", "t,s1,e1\n1e250,1,0\n1.0000000001e250,2,0.1\n");
  const auto e2 = error_of(q, m);
  EXPECT_NE(e2.find(q + ":2: column 't' (1)"), std::string::npos) << e2;
  EXPECT_NE(e2.find("time offset"), std::string::npos) << e2;
  const auto e3 = error_of(d.write("r.csv", "t,s1,e1\n0,1,0\n1,1e300,0\n"), simple_mapping());
  EXPECT_NE(e3.find("plausible stress range"), std::string::npos) << e3;
  for (const char* v : {"inf", "-inf", "nan", "NaN", "0x1p3", "1e", "--1", "1e99999"}) {
    const auto f = d.write("v.csv", std::string("t,s1,e1\n0,1,0\n1,1,") + v + "\n");
    const auto ev = error_of(f, simple_mapping());
    EXPECT_NE(ev.find(f + ":3: column 'e1' (3)"), std::string::npos) << v << ": " << ev;
  }
  // Temperatures at or below 0 K (a degC column declared K).
  m = simple_mapping();
  m.temperature = col("T", "K");
  const auto e4 = error_of(d.write("k.csv", "t,s1,e1,T\n0,1,0,21\n1,1,0,-3\n"), m);
  EXPECT_NE(e4.find(":3: column 'T' (4)"), std::string::npos) << e4;
}

// A lab export: specimen block, three header rows (German, English, units), the same name
// twice, units from the unit row, date plus 12-hour clock columns.
TEST(ModelsLabCsv, LabExportWithMetadataHeaderRowsAndClock) {
  TempDir d;
  const auto p = d.write("lab.csv",
                         "Pr\u00fcfbericht\nHeight;100;mm\nDiameter;50;mm\nOperator: A. Smith\n\n"
                         "Datum;Uhrzeit;Zeit;Zeit;Spannung;Dehnung;Temperatur;Temperatur\n"
                         "Date;Time;time;time;stress;strain;T;T\n"
                         ";;[h];[d];[MPa];[\u00b5\u03b5];[\u00b0C];[\u00b0C]\n"
                         "02/28/2024;11:59:00 PM;0;0;1,5;100;30,5;21\n"
                         "02/29/2024;12:00:30 AM;0,025;0,00104;2,5;200;30,6;21\n"
                         "02/29/2024;12:30:00 PM;12,5;0,52;2,5;300;30,7;21\n");
  LabMapping m;
  m.format.header_row = 7;
  m.format.unit_row = 8;
  m.time = col("time", "", 1);
  m.axial_stress = col("stress", "");
  m.axial_strain = col("strain", "");
  m.temperature = col("T", "", 1);
  const auto r = read_lab_csv(p, m);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r.time[1], 90.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.axial_stress[0], 1.5e6);
  EXPECT_NEAR(r.axial_strain[2], 300e-6, 1e-18);
  EXPECT_NEAR(r.temperature[0], 303.65, 1e-9);
  ASSERT_EQ(r.metadata.size(), 3u);
  EXPECT_EQ(r.metadata[0], (std::pair<std::string, std::string>{"Height", "100 mm"}));
  EXPECT_EQ(r.metadata[2], (std::pair<std::string, std::string>{"Operator", "A. Smith"}));
  // The same times from the date and clock columns (across midnight, a leap day and noon).
  auto c = m;
  c.date = col("Date", "");
  c.date->format = "MM/DD/YYYY";
  c.clock = col("", "", 0, 2);
  const auto rc = read_lab_csv(p, c);
  EXPECT_NEAR(rc.time[1], 90.0, 1e-9);
  EXPECT_NEAR(rc.time[2], 12.5 * 3600 + 60.0, 1e-9);
  EXPECT_EQ(rc.metadata.back().first, "record start");
  // The repeated name without an occurrence is refused; occurrence 2 is the room temperature.
  auto amb = m;
  amb.temperature = col("T", "");
  EXPECT_NE(error_of(p, amb).find("column 'T' appears 2 times (columns 7, 8)"), std::string::npos);
  amb.temperature->occurrence = 2;
  EXPECT_NEAR(read_lab_csv(p, amb).temperature[0], 294.15, 1e-9);
  // No unit row and no unit: an error naming the column, not a silent default.
  auto nou = m;
  nou.format.unit_row = 0;
  EXPECT_NE(error_of(p, nou).find("no unit"), std::string::npos);
  // Bad clock and date cells name line and column.
  const auto q = d.write(
      "bad.csv",
      "Date;Time;t;s;e\n;;[s];[MPa];[%]\n02/30/2024;1:00 PM;0;1;0\n03/01/2024;1:00 PM;0;1;0\n");
  auto b = c;
  b.format.delimiter = ';';
  b.format.header_row = 1;
  b.format.unit_row = 2;
  b.time = col("t", "");
  b.axial_stress = col("s", "");
  b.axial_strain = col("e", "");
  b.temperature.reset();
  EXPECT_NE(error_of(q, b).find(":3: column 'Date' (1)"), std::string::npos) << error_of(q, b);
}

TEST(ModelsLabMapping, TableAndColumnKeys) {
  TempDir d;
  (void)d.write("x.csv", "meta;1\nt;s;e;e\n[s];[MPa];[%];[%]\n0;1,5;0,1;0\n60;2;0,2;0\n");
  const auto t = d.write("x.toml",
                         "schema_version = 1\n[source]\ncsv = 'x.csv'\n[table]\ndelimiter = ';'\n"
                         "decimal = ','\nheader_row = 2\nunit_row = 3\n[columns.time]\nname = 't'\n"
                         "[columns.axial_stress]\nindex = 2\n[columns.axial_strain]\nname = 'e'\n"
                         "occurrence = 1\n");
  const auto m = read_lab_mapping(t);
  EXPECT_EQ(m.format.delimiter, ';');
  EXPECT_EQ(m.format.decimal, ',');
  EXPECT_EQ(m.axial_stress.index, 2);
  const auto r = read_lab_csv(m.csv_file, m);
  EXPECT_DOUBLE_EQ(r.axial_stress[0], 1.5e6);
  EXPECT_DOUBLE_EQ(r.axial_strain[1], 2e-3);
  EXPECT_EQ(r.metadata.size(), 1u);
  const auto bad = [&](const std::string& body) {
    try {
      (void)read_lab_mapping(d.write("b.toml", "schema_version = 1\n" + body));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(bad("[table]\ndelimiter = '|'\n[columns]\n").find("b.toml:3:"), std::string::npos);
  EXPECT_NE(bad("[table]\nheader_row = 0\n").find("positive integer"), std::string::npos);
  EXPECT_NE(bad("[columns.time]\nunit = 's'\n").find("needs name or index"), std::string::npos);
  EXPECT_NE(bad("[columns.time]\nname = 't'\nindex = 1\noccurrence = 1\n").find("give one"),
            std::string::npos);
  EXPECT_NE(bad("[columns.date]\nname = 'd'\nformat = 'DD.MM.YYYY'\n[columns.axial_stress]\n"
                "name='s'\n[columns.axial_strain]\nname='e'\n")
                .find("go together"),
            std::string::npos);
  EXPECT_NE(bad("[columns.time]\nname='t'\n[columns.axial_stress]\nname='s'\n"
                "[columns.axial_strain]\nname='e'\n[segmentation]\nwindow_s = nan\n")
                .find("b.toml:9: key 'window_s' must be finite"),
            std::string::npos);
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
    EXPECT_GT(
        (creep[static_cast<std::size_t>(i)].t_end - creep[static_cast<std::size_t>(i)].t_begin) /
            3600,
        90.0);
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
