// Robustness corpus: generated Burgers creep records (3 creep stages of 3 h at 5, 10, 15 MPa,
// loaded at 0.35 MPa/s) logged every 1 s to 10 min, with and without extra samples on the
// ramps, with jitter, a gap and outliers, exported in spreadsheet dialects, units, sign
// conventions and a lab layout (record_corpus.hpp). Every file must read back to the generated
// record (or be refused with file, line and column), and `compare`'s Burgers fit must recover
// the generating parameters within the tolerances stated below.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "models/burgers.hpp"
#include "models/errors.hpp"
#include "models/report/compare.hpp"
#include "models/report/reference.hpp"
#include "record_corpus.hpp"

namespace creepdem::models {
namespace {

namespace fs = std::filesystem;
namespace ct = creepdem::testing;

// Generating parameters: E_M 8 GPa, eta_M 2e15 Pa s, E_K 20 GPa, eta_K 1e14 Pa s (tau_K 1.4 h).
const std::vector<double> kTruth{8e9, 2e15, 2e10, 1e14};

LoadHistory corpus_history() {
  return {ct::step_history({5e6, 10e6, 15e6}, 3 * 3600.0, 0.35e6), {}};
}

class Dir {
 public:
  explicit Dir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("creepdem_corpus_" + tag + "_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return (path_ / name).string();
  }
  [[nodiscard]] std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Every dialect, unit, sign and layout in a deterministic mixed design (each value of every
// dimension occurs; 96 files per logging interval, 16 at 1 s), read back through the mapping and,
// for the plain layout, through header conventions as well.
TEST(ModelsRecordCorpus, EveryExportReadsBackToTheGeneratedRecord) {
  const auto t0 = std::chrono::steady_clock::now();
  Dir dir("read");
  const BurgersModel model;
  const char dialects[4][2] = {{',', '.'}, {';', ','}, {'\t', '.'}, {';', '.'}};
  const std::string time_units[4] = {"s", "min", "h", "d"};
  const std::string strain_units[3] = {"%", "microstrain", "absolute"};
  const std::string stress_units[3] = {"MPa", "kPa", "Pa"};
  const std::string temps[3] = {"", "C", "K"};
  std::size_t files = 0;
  for (const double interval : {1.0, 10.0, 60.0, 600.0}) {
    ct::Sampling s;
    s.interval = interval;
    s.jitter = interval >= 10 ? 0.2 : 0.0;
    s.white_noise = 2e-6;
    s.seed = static_cast<std::uint64_t>(interval);
    auto g = ct::generate(model, kTruth, corpus_history(), s);
    for (std::size_t i = 0; i < g.record.size(); ++i)
      g.record.temperature.push_back(293.15 + 2.0 * std::sin(g.record.time[i] / 7200.0));
    // 1-s logging gives 32 000 rows a file: 16 of the combinations there, 96 elsewhere.
    for (int c = 0; c < (interval < 10 ? 16 : 96); ++c) {
      ct::Export e;
      e.delimiter = dialects[c % 4][0];
      e.decimal = dialects[c % 4][1];
      e.bom = (c / 4) % 2 == 1;
      e.crlf = (c / 8) % 2 == 1;
      e.time_unit = time_units[(c * 7) % 4];
      e.strain_unit = strain_units[(c * 5) % 3];
      e.stress_unit = stress_units[(c / 3) % 3];
      e.extension_positive = (c / 2) % 2 == 1;
      e.temperature_unit = temps[(c / 5) % 3];
      const int layout = (c / 16) % 3;  // plain, lab by numeric time, lab by date and clock
      e.lab_layout = layout > 0;
      e.declare_decimal = c % 3 != 0;
      const std::string stem =
          "r" + std::to_string(static_cast<int>(interval)) + "_" + std::to_string(c);
      const std::string csv = dir.write(stem + ".csv", ct::write_csv(g.record, e));
      const std::string map =
          dir.write(stem + ".toml", ct::write_mapping(e, stem + ".csv", layout == 2));
      ++files;
      std::vector<ReferenceRecord> reads{LabCsvReader("", map).read()};
      // Header conventions carry no sign convention: only files with compression positive.
      if (!e.lab_layout && !e.extension_positive) reads.push_back(LabCsvReader(csv, "").read());
      for (const auto& ref : reads) {
        const LabRecord& r = ref.record;
        ASSERT_EQ(r.size(), g.record.size()) << csv;
        const double t_tol = layout == 2 ? 1e-3 : 1e-9 * std::max(1.0, r.time.back());
        for (std::size_t i = 0; i < r.size(); i += 97) {
          ASSERT_NEAR(r.time[i], g.record.time[i], t_tol) << csv << " row " << i;
          ASSERT_NEAR(r.axial_stress[i], g.record.axial_stress[i], 1e-9 * 15e6) << csv;
          ASSERT_NEAR(r.axial_strain[i], g.record.axial_strain[i], 1e-10) << csv;
          if (!e.temperature_unit.empty() && ref.mapping.size())
            ASSERT_NEAR(r.temperature[i], g.record.temperature[i], 1e-8) << csv;
        }
        if (e.lab_layout) EXPECT_GE(r.metadata.size(), 4u) << csv;
        EXPECT_NE(r.dialect.find(e.decimal == ',' ? "decimal comma" : "decimal point"),
                  std::string::npos)
            << csv << ": " << r.dialect;
      }
    }
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"corpus_files\": %zu, \"seconds\": %.2f}\n", files, sec);
  EXPECT_EQ(files, 304u);
}

struct FitCase {
  std::string name;
  double interval;       // [s]
  double ramp_interval;  // [s] 0 = no extra ramp samples
  double jitter;         // fraction of the interval
  double gap;            // [s] a logging gap inside the second hold
  std::size_t outliers;
};

void PrintTo(const FitCase& c, std::ostream* os) { *os << c.name; }

class ModelsFitCorpus : public ::testing::TestWithParam<FitCase> {};

// compare's Burgers fit on each logging pattern recovers the generating parameters. Tolerances
// (|log(fit/true)|): E_M 0.03, eta_M 0.20, E_K 0.10, eta_K 0.15, with white noise 2e-6 and
// 3-h holds at 5, 10, 15 MPa (eta_M is the least determined: its creep over a hold, 2.7e-5 at
// 5 MPa, competes with the Kelvin element of tau_K = 1.4 h); outliers use the Huber loss.
TEST_P(ModelsFitCorpus, CompareRecoversBurgersParameters) {
  const FitCase& fc = GetParam();
  Dir dir(fc.name);
  ct::Sampling s;
  s.interval = fc.interval;
  s.ramp_interval = fc.ramp_interval;
  s.jitter = fc.jitter;
  s.gap_start = 3 * 3600.0 + 40 + 3600.0;
  s.gap_length = fc.gap;
  s.white_noise = 2e-6;
  s.stress_noise = 0.005e6;
  s.outliers = fc.outliers;
  s.seed = 7;
  const BurgersModel model;
  const auto g = ct::generate(model, kTruth, corpus_history(), s);
  ct::Export e;
  e.delimiter = ';';
  e.decimal = ',';
  const std::string csv = dir.write("r.csv", ct::write_csv(g.record, e));
  CompareOptions o;
  o.out_dir = dir.path("out");
  o.models = {"burgers"};
  o.plots = false;
  o.per_hold = false;
  if (fc.outliers > 0) o.loss = RobustLoss::huber;
  const LabCsvReader reader(csv, "");
  const CompareSummary sum = run_compare(reader, o);
  ASSERT_EQ(sum.models.size(), 1u);
  const auto& v = sum.models[0].fit.values;
  const double tol[4] = {0.03, 0.20, 0.10, 0.15};
  for (std::size_t i = 0; i < 4; ++i) {
    const double err = std::abs(std::log(v[i] / kTruth[i]));
    std::printf("  %s: %-18s true %.4g fitted %.4g (|log| %.3g, tol %.2g)\n", fc.name.c_str(),
                sum.models[0].fit.names[i].c_str(), kTruth[i], v[i], err, tol[i]);
    EXPECT_LT(err, tol[i]) << sum.models[0].fit.names[i];
  }
  EXPECT_TRUE(std::isfinite(sum.models[0].overall.rmse));
}

INSTANTIATE_TEST_SUITE_P(Logging, ModelsFitCorpus,
                         ::testing::Values(FitCase{"every_1s", 1, 0, 0, 0, 0},
                                           FitCase{"every_10s_jitter", 10, 0, 0.3, 0, 0},
                                           FitCase{"every_60s_no_ramp_samples", 60, 0, 0, 0, 0},
                                           FitCase{"every_60s_ramp_samples", 60, 1, 0, 0, 0},
                                           FitCase{"every_60s_jitter_gap", 60, 0, 0.3, 1800, 0},
                                           FitCase{"every_60s_outliers", 60, 0, 0, 0, 5},
                                           FitCase{"every_600s_no_ramp_samples", 600, 0, 0, 0, 0},
                                           FitCase{"every_600s_ramp_samples", 600, 2, 0, 0, 0}),
                         [](const ::testing::TestParamInfo<FitCase>& i) { return i.param.name; });

}  // namespace
}  // namespace creepdem::models
