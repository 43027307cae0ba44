// read_trace_csv is the inverse of write_trace_csv: every number back bit for bit (extremes,
// NaN, infinities, empty fields for missing values), texts with commas, quotes and line breaks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "calibrate/calibration.hpp"
#include "calibrate/trace_io.hpp"

using namespace creepdem::calibrate;

namespace {

std::size_t column(const TraceTable& t, const std::string& name) {
  for (std::size_t c = 0; c < t.numeric_names.size(); ++c)
    if (t.numeric_names[c] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

}  // namespace

TEST(TraceIo, RoundTripsWriteTraceCsv) {
  CalibrationResult r;
  r.parameter_units = {{"cohesion", "Pa"}, {"control_gap", "m"}};
  r.response_units = {{"peak_stress", "Pa"}, {"lm_to_fj_ratio", ""}};
  const double values[] = {
      49.48e6, std::nextafter(1.0, 2.0), 5e-324,
      -0.0,    1.7976931348623157e308,   std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < 6; ++i) {
    TraceEntry e;
    e.index = i;
    e.stage = i % 2 ? "staged:cohesion" : "noise";
    e.specimen_seed = 100 + i;
    e.from_cache = i % 3 == 0;
    e.parameters["cohesion"] = values[i];
    if (i != 2) e.parameters["control_gap"] = -values[(i + 1) % 6] * 1e-9;
    e.evaluation.responses["peak_stress"] = values[5 - i];
    if (i != 4) e.evaluation.responses["lm_to_fj_ratio"] = 0.1 * static_cast<double>(i);
    e.evaluation.feasible = i != 4;
    e.evaluation.note = i == 4 ? "collapsed, \"badly\"\nsecond line" : "";
    e.usable = i != 4;
    e.misfit = i == 1 ? std::numeric_limits<double>::quiet_NaN() : 0.5 * static_cast<double>(i);
    r.trace.push_back(e);
  }
  const auto path =
      (std::filesystem::temp_directory_path() / "creepdem_trace_io_test.csv").string();
  write_trace_csv(path, r);
  const TraceTable t = read_trace_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(t.rows(), 6u);
  const std::size_t coh = column(t, "cohesion_Pa"), gap = column(t, "control_gap_m"),
                    peak = column(t, "peak_stress_Pa"), ratio = column(t, "lm_to_fj_ratio"),
                    misfit = column(t, "misfit"), seed = column(t, "specimen_seed");
  for (std::size_t i = 0; i < 6; ++i) {
    const TraceEntry& e = r.trace[i];
    SCOPED_TRACE(i);
    EXPECT_EQ(t.stage[i], e.stage);
    EXPECT_EQ(t.note[i], e.evaluation.note);
    EXPECT_EQ(t.numeric[seed][i], static_cast<double>(e.specimen_seed));
    EXPECT_EQ(std::signbit(t.numeric[coh][i]), std::signbit(values[i]));
    EXPECT_EQ(t.numeric[coh][i], values[i]);
    if (i == 2)
      EXPECT_TRUE(std::isnan(t.numeric[gap][i]));
    else
      EXPECT_EQ(t.numeric[gap][i], e.parameters.at("control_gap"));
    EXPECT_EQ(t.numeric[peak][i], values[5 - i]);
    if (i == 4) {
      EXPECT_TRUE(std::isnan(t.numeric[ratio][i]));
      EXPECT_TRUE(std::isnan(t.numeric[misfit][i]));  // unusable: written empty
    } else {
      EXPECT_EQ(t.numeric[ratio][i], 0.1 * static_cast<double>(i));
    }
  }
  EXPECT_TRUE(std::isnan(t.numeric[misfit][1]));
  EXPECT_EQ(t.numeric[misfit][3], 1.5);
}

TEST(TraceIo, ErrorsNameLineAndColumn) {
  const std::string header = "index,stage,feasible,misfit,note\n";
  EXPECT_THROW((void)parse_trace_csv("", "t.csv"), std::runtime_error);
  try {
    (void)parse_trace_csv(header + "0,noise,1,0.5,\n1,noise,1,abc,\n", "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv:3: column 'misfit' = 'abc' is not a number");
  }
  try {
    (void)parse_trace_csv(header + "0,\"multi\nline\",1,0.5,\n1,noise,1\n", "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv:4: 3 fields, the header has 5");
  }
  try {
    (void)parse_trace_csv("a,b\n1,2\n", "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a calibration trace"), std::string::npos);
  }
  EXPECT_THROW((void)parse_trace_csv(header + "0,\"open,1,2,\n", "t.csv"), std::runtime_error);
  EXPECT_THROW((void)read_trace_csv("no/such/trace.csv"), std::runtime_error);
}
