#pragma once
// Appendable time series for long runs: one extendible, chunked float64 dataset per column in
// a group, the column order in the group's `columns` attribute and the committed row count in
// its `rows` attribute (written after the data on every flush, so rows of an interrupted flush
// are not counted). Layout: docs/io.md.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "io/h5_handles.hpp"

namespace creepdem::io {

struct SeriesColumn {
  std::string name;  // one HDF5 link name: non-empty, no '/', not "." or ".."
  std::string unit;  // SI unit string, stored as the dataset's `units` attribute
};

// Every reason `columns` cannot define a series (none, bad or repeated names, NUL bytes).
[[nodiscard]] std::vector<std::string> validate_series_columns(
    const std::vector<SeriesColumn>& columns);

class SeriesWriter {
 public:
  // Creates `file` if missing and the series group if it holds no series yet; an existing
  // series is reopened for appending, after checking that its columns (names, order, units)
  // equal `columns`, and cut back to its committed row count. Throws std::invalid_argument
  // for invalid columns or group, H5Error for file problems and column mismatches.
  SeriesWriter(const std::string& file, const std::string& group,
               std::vector<SeriesColumn> columns, std::size_t chunk_rows = 1024);
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;
  SeriesWriter(SeriesWriter&&) noexcept = default;
  SeriesWriter& operator=(SeriesWriter&&) = delete;
  // Flushes buffered rows; a failure here is lost, so call close() to see it.
  ~SeriesWriter();

  // Buffers one row (one value per column, in column order); nothing touches the file.
  void append(std::span<const double> row);
  // Writes buffered rows, updates `rows` and flushes HDF5 to the OS, so another process can
  // read every row appended so far. On failure the rows stay buffered for a retry.
  void flush();
  // flush() and release the file; further append() throws std::logic_error.
  void close();

  [[nodiscard]] const std::vector<SeriesColumn>& columns() const noexcept { return columns_; }
  [[nodiscard]] std::size_t rows_flushed() const noexcept { return rows_; }
  [[nodiscard]] std::size_t rows_buffered() const noexcept;

 private:
  std::vector<SeriesColumn> columns_;
  std::vector<std::vector<double>> pending_;  // one buffer per column
  std::size_t rows_ = 0;
  h5::File file_;
  h5::Group group_;
  std::vector<h5::Dataset> datasets_;  // declared last: closed before group_ and file_
};

struct Series {
  std::vector<SeriesColumn> columns;
  std::vector<std::vector<double>> values;  // values[i] is column columns[i], rows() long

  [[nodiscard]] std::size_t rows() const noexcept { return values.empty() ? 0 : values[0].size(); }
  // Throws std::out_of_range naming the column.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
  [[nodiscard]] const std::string& unit(const std::string& name) const;
};

// Reads the committed rows. The file is opened without the OS file lock so a run still being
// written can be inspected between its flushes (a read overlapping a flush may fail; retry).
[[nodiscard]] Series read_series(const std::string& file, const std::string& group);

}  // namespace creepdem::io
