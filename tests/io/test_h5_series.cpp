// Appendable HDF5 time series: order across flushes and reopen, readability after flush,
// column checks.
#include "io/h5_series.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/h5_archive.hpp"
#include "io_test_support.hpp"

namespace {

using creepdem::io::H5Error;
using creepdem::io::read_series;
using creepdem::io::SeriesColumn;
using creepdem::io::SeriesWriter;
using creepdem::io::testing::ScratchDir;
namespace fs = std::filesystem;

const std::vector<SeriesColumn> kColumns = {{"t", "s"}, {"strain", "1"}, {"stress", "Pa"}};

// Row i has a distinct, exactly representable value in every column.
std::vector<double> row(std::size_t i) {
  const double t = 0.5 * static_cast<double>(i);
  return {t, 1e-6 * static_cast<double>(i), -1e6 * static_cast<double>(i * i)};
}

void expect_rows(const creepdem::io::Series& s, std::size_t n) {
  ASSERT_EQ(s.rows(), n);
  ASSERT_EQ(s.columns.size(), kColumns.size());
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    EXPECT_EQ(s.columns[c].name, kColumns[c].name);
    EXPECT_EQ(s.columns[c].unit, kColumns[c].unit);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(s.values[c][i], row(i)[c]) << "column " << kColumns[c].name << " row " << i;
    }
  }
}

TEST(IoSeries, AppendFlushReopenAppendKeepsAllRowsInOrder) {
  ScratchDir dir;
  const std::string f = dir.file("series.h5");
  std::size_t i = 0;
  {
    // Small chunks so the rows cross many chunk boundaries.
    SeriesWriter w(f, "/time_series", kColumns, 4);
    for (; i < 10; ++i) w.append(row(i));
    w.flush();
    EXPECT_EQ(w.rows_flushed(), 10u);
    for (; i < 23; ++i) w.append(row(i));
    EXPECT_EQ(w.rows_buffered(), 13u);
    w.close();
  }
  expect_rows(read_series(f, "/time_series"), 23);
  {
    SeriesWriter w(f, "/time_series", kColumns, 4);
    EXPECT_EQ(w.rows_flushed(), 23u);
    for (; i < 40; ++i) {
      w.append(row(i));
      if (i % 7 == 0) w.flush();
    }
    w.close();
  }
  const auto s = read_series(f, "time_series");
  expect_rows(s, 40);
  EXPECT_EQ(s.column("stress")[39], row(39)[2]);
  EXPECT_EQ(s.unit("stress"), "Pa");
  EXPECT_THROW((void)s.column("nope"), std::out_of_range);
}

TEST(IoSeries, FlushedFileIsCompleteOnDiskWhileWriterIsOpen) {
  ScratchDir dir;
  const std::string f = dir.file("live.h5");
  SeriesWriter w(f, "/run/series", kColumns);
  for (std::size_t i = 0; i < 5; ++i) w.append(row(i));
  w.flush();
  w.append(row(5));  // buffered only
  // A byte copy is what another process would read now; as a different file it cannot
  // share this process's open HDF5 state.
  const std::string snapshot = dir.file("snapshot.h5");
  fs::copy_file(f, snapshot);
  expect_rows(read_series(snapshot, "/run/series"), 5);
  // The same file can also be read in this process while the writer holds it.
  expect_rows(read_series(f, "/run/series"), 5);
  w.flush();
  fs::copy_file(f, snapshot, fs::copy_options::overwrite_existing);
  expect_rows(read_series(snapshot, "/run/series"), 6);
}

TEST(IoSeries, DestructorFlushesBufferedRows) {
  ScratchDir dir;
  const std::string f = dir.file("dtor.h5");
  {
    SeriesWriter w(f, "/s", kColumns);
    for (std::size_t i = 0; i < 3; ++i) w.append(row(i));
  }
  expect_rows(read_series(f, "/s"), 3);
}

TEST(IoSeries, EmptySeriesHasColumnsAndNoRows) {
  ScratchDir dir;
  const std::string f = dir.file("empty.h5");
  SeriesWriter(f, "/s", kColumns).close();
  expect_rows(read_series(f, "/s"), 0);
}

TEST(IoSeries, ValuesAreStoredBitExactly) {
  ScratchDir dir;
  const std::string f = dir.file("bits.h5");
  const std::vector<double> v = {-0.0, std::numeric_limits<double>::denorm_min(),
                                 std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beef}),
                                 -std::numeric_limits<double>::infinity()};
  {
    SeriesWriter w(f, "/s", {{"x", "m"}});
    for (double x : v) w.append(std::vector<double>{x});
  }
  const auto got = read_series(f, "/s").column("x");
  ASSERT_EQ(got.size(), v.size());
  EXPECT_EQ(0, std::memcmp(got.data(), v.data(), v.size() * sizeof(double)));
}

TEST(IoSeries, SeveralSeriesShareOneFile) {
  ScratchDir dir;
  const std::string f = dir.file("two.h5");
  SeriesWriter a(f, "/a", kColumns);
  a.append(row(0));
  a.close();
  SeriesWriter b(f, "/b", {{"x", "m"}});
  b.append(std::vector<double>{1.5});
  b.close();
  expect_rows(read_series(f, "/a"), 1);
  EXPECT_EQ(read_series(f, "/b").column("x"), std::vector<double>{1.5});
}

TEST(IoSeries, SeriesGroupReadsAsArchive) {
  ScratchDir dir;
  const std::string f = dir.file("as-archive.h5");
  {
    SeriesWriter w(f, "/s", kColumns);
    for (std::size_t i = 0; i < 4; ++i) w.append(row(i));
  }
  const auto a = creepdem::io::read_archive(f, "/s");
  EXPECT_EQ(a.real("stress").size(), 4u);
  EXPECT_EQ(a.units.at("stress"), "Pa");
}

TEST(IoSeries, ReopenWithDifferentColumnsNamesFileAndGroup) {
  ScratchDir dir;
  const std::string f = dir.file("mismatch.h5");
  SeriesWriter(f, "/s", kColumns).close();
  auto other = kColumns;
  other[2].unit = "MPa";
  try {
    SeriesWriter w(f, "/s", other);
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f), std::string::npos) << m;
    EXPECT_NE(m.find("/s"), std::string::npos) << m;
    EXPECT_NE(m.find("MPa"), std::string::npos) << m;
  }
}

TEST(IoSeries, RefusesGroupThatIsNotASeries) {
  ScratchDir dir;
  const std::string f = dir.file("archive.h5");
  creepdem::dem::Archive a;
  a.reals["x"] = {1.0};
  creepdem::io::write_archive(f, a, "/g");
  EXPECT_THROW(SeriesWriter(f, "/g", kColumns), H5Error);
}

TEST(IoSeries, RowWidthAndColumnsAreChecked) {
  ScratchDir dir;
  const std::string f = dir.file("checks.h5");
  EXPECT_THROW(SeriesWriter(f, "/s", {}), std::invalid_argument);
  const auto errors = creepdem::io::validate_series_columns(
      {{"a", "m"}, {"a", "m"}, {"b/c", "m"}, {"", "m"}, {".", "m"}});
  EXPECT_EQ(errors.size(), 4u);
  EXPECT_FALSE(fs::exists(f));
  SeriesWriter w(f, "/s", kColumns);
  EXPECT_THROW(w.append(std::vector<double>{1.0, 2.0}), std::invalid_argument);
  w.close();
  EXPECT_THROW(w.append(row(0)), std::logic_error);
}

TEST(IoSeries, MissingGroupErrorNamesFileAndGroup) {
  ScratchDir dir;
  const std::string f = dir.file("s.h5");
  SeriesWriter(f, "/s", kColumns).close();
  for (const std::string& file : {f, dir.file("absent.h5")}) {
    try {
      (void)read_series(file, "/elsewhere");
      ADD_FAILURE() << "expected H5Error for " << file;
    } catch (const H5Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file), std::string::npos) << m;
      EXPECT_NE(m.find("/elsewhere"), std::string::npos) << m;
    }
  }
}

}  // namespace
