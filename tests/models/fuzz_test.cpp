// Fuzz tests of the lab CSV reader and the mapping reader: a seed corpus of valid files
// (plain, ';' with decimal commas, lab export with metadata, header rows and a clock), mutated
// deterministically (byte flips, deletions, insertions of separators, quotes, digits, line
// ends, NUL and BOM bytes, duplicated and dropped lines, truncation). Every input must either
// read or be refused with models::InputError naming the file and a line ("path:N:"); any other
// exception, or a crash, fails. Run under scripts/test.sh --sanitize for memory errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "models/errors.hpp"
#include "models/lab/lab_record.hpp"
#include "models/random.hpp"

namespace creepdem::models {
namespace {

namespace fs = std::filesystem;

class Dir {
 public:
  Dir() : path_(fs::temp_directory_path() / ("creepdem_fuzz_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return (path_ / name).string();
  }

 private:
  fs::path path_;
};

std::string mutate(const std::string& seed, Rng& rng) {
  std::string s = seed;
  static const char* inserts[] = {",", ";", "\t", "\"",    "\n",          "\r\n", "-",
                                  ".", "e", "9",  "1e308", "nan",         "#",    "[",
                                  "]", ":", " ",  "PM",    "\xEF\xBB\xBF"};
  const auto pick = [&rng](std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
  };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int k = 0; k < edits && !s.empty(); ++k) {
    const std::size_t at = pick(s.size());
    switch (pick(8)) {
      case 0:
        s[at] = static_cast<char>(s[at] ^ (1 << pick(8)));
        break;
      case 1:
        s.erase(at, 1 + pick(5));
        break;
      case 2:
        s.insert(at, inserts[pick(sizeof inserts / sizeof *inserts)]);
        break;
      case 3:
        s.insert(at, 1, '\0');
        break;
      case 4: {  // duplicate a line
        const auto b = s.rfind('\n', at);
        const auto e = s.find('\n', at);
        const std::size_t lb = b == std::string::npos ? 0 : b + 1;
        s.insert(lb, s.substr(lb, (e == std::string::npos ? s.size() : e + 1) - lb));
        break;
      }
      case 5:
        s.resize(at);
        break;   // truncation
      case 6: {  // drop a line
        const auto e = s.find('\n', at);
        s.erase(at, e == std::string::npos ? std::string::npos : e - at + 1);
        break;
      }
      default:
        s.insert(at, std::to_string(pick(100000)));
        break;
    }
  }
  return s;
}

// "path:N:" with N a positive line number.
bool names_a_line(const std::string& msg, const std::string& path) {
  const auto p = msg.find(path + ":");
  if (p == std::string::npos) return false;
  std::size_t i = p + path.size() + 1, digits = 0;
  while (i < msg.size() && std::isdigit(static_cast<unsigned char>(msg[i]))) ++i, ++digits;
  return digits > 0 && i < msg.size() && msg[i] == ':';
}

const char* kPlain =
    "# logger export\ntime_s,axial_stress_MPa,axial_strain_%\n0,0,0\n60,5,0.0625\n"
    "120,5,0.0701\n180,10,0.131\n240,10,0.139\n300,10,0.143\n";
const char* kSemicolon =
    "\xEF\xBB\xBFtime (h);axial_stress [MPa];axial_strain (microstrain);temperature_C\r\n"
    "0;0;0;21,5\r\n0,5;5;625,1;21,4\r\n1;5;700,2;21,3\r\n1,5;10;1310;21,2\r\n"
    "2;10;1390,5;21,1\r\n";
const char* kLab =
    "Report\nHeight;100;mm\nOperator: A. Smith\n\n"
    "Datum;Uhrzeit;Zeit;Zeit;Spannung;Dehnung;T;T\n"
    "Date;Time;time;time;stress;strain;T;T\n;;[h];[d];[MPa];[%];[\u00b0C];[\u00b0C]\n"
    "02/28/2024;11:59:00 PM;0;0;1,5;0,01;30;21\n"
    "02/29/2024;12:00:30 AM;0,025;0,001;2,5;0,02;30;21\n"
    "02/29/2024;1:00:30 AM;1,025;0,04;2,5;0,03;30;21\n";

LabMapping lab_mapping(bool by_clock) {
  LabMapping m;
  m.format.header_row = 6;
  m.format.unit_row = 7;
  m.time.column = "time";
  m.time.occurrence = 1;
  m.axial_stress.column = "stress";
  m.axial_strain.column = "strain";
  m.temperature = ColumnMapping{};
  m.temperature->column = "T";
  m.temperature->occurrence = 2;
  if (by_clock) {
    m.date = ColumnMapping{};
    m.date->column = "Date";
    m.date->format = "MM/DD/YYYY";
    m.clock = ColumnMapping{};
    m.clock->index = 2;
  }
  return m;
}

TEST(ModelsReaderFuzz, CsvReaderParsesOrNamesTheLine) {
  Dir dir;
  Rng rng(20261218);
  std::size_t inputs = 0, parsed = 0, refused = 0;
  for (int seed = 0; seed < 3; ++seed) {
    const std::string base = seed == 0 ? kPlain : seed == 1 ? kSemicolon : kLab;
    for (int k = 0; k < 150; ++k) {
      const std::string path = dir.write("f.csv", mutate(base, rng));
      ++inputs;
      for (int variant = 0; variant < (seed == 2 ? 2 : 1); ++variant) {
        try {
          const LabMapping m = seed == 2 ? lab_mapping(variant == 1) : mapping_from_header(path);
          const LabRecord r = read_lab_csv(path, m);
          ASSERT_GE(r.size(), 2u);
          for (std::size_t i = 1; i < r.size(); ++i) ASSERT_GT(r.time[i], r.time[i - 1]);
          ++parsed;
        } catch (const InputError& e) {
          ++refused;
          const std::string msg = e.what();
          // Whole-file refusals have no line; everything else names one.
          const bool file_level = msg.find("no header line") != std::string::npos;
          EXPECT_TRUE(file_level || names_a_line(msg, path)) << msg;
        }
      }
    }
  }
  std::printf("{\"csv_fuzz_inputs\": %zu, \"parsed\": %zu, \"refused\": %zu}\n", inputs, parsed,
              refused);
  EXPECT_EQ(inputs, 450u);
  EXPECT_GT(parsed, 0u);
  EXPECT_GT(refused, 0u);
}

TEST(ModelsReaderFuzz, MappingReaderParsesOrNamesTheLine) {
  Dir dir;
  Rng rng(20261219);
  const std::string seeds[2] = {
      "schema_version = 1\n[source]\ncsv = \"x.csv\"\ndescription = \"a test\"\n"
      "[table]\ndelimiter = \";\"\ndecimal = \",\"\nheader_row = 6\nunit_row = 7\n"
      "[columns.time]\nname = \"time\"\noccurrence = 1\n[columns.axial_stress]\nname = "
      "\"stress\"\n[columns.axial_strain]\nindex = 6\nunit = \"%\"\nnegate = true\n"
      "[conventions]\ncompression_positive = true\n[duplicates]\nconflicting = \"mean\"\n"
      "[segmentation]\nwindow_h = 0.5\nmin_hold_h = 2\n",
      "schema_version = 1\n[columns.date]\nname = \"Date\"\nformat = \"DD.MM.YYYY\"\n"
      "[columns.clock]\nname = \"Time\"\n[columns.axial_stress]\nname = \"s\"\nunit = \"MPa\"\n"
      "[columns.axial_strain]\nname = \"e\"\nunit = \"microstrain\"\n"
      "[columns.temperature]\nname = \"T\"\nunit = \"C\"\n"};
  std::size_t inputs = 0, parsed = 0, refused = 0;
  for (const auto& seed : seeds)
    for (int k = 0; k < 200; ++k) {
      const std::string path = dir.write("m.toml", mutate(seed, rng));
      ++inputs;
      try {
        (void)read_lab_mapping(path);
        ++parsed;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_TRUE(names_a_line(e.what(), path)) << e.what();
      }
    }
  std::printf("{\"mapping_fuzz_inputs\": %zu, \"parsed\": %zu, \"refused\": %zu}\n", inputs, parsed,
              refused);
  EXPECT_EQ(inputs, 400u);
  EXPECT_GT(parsed, 0u);
  EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace creepdem::models
