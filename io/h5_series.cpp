#include "io/h5_series.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "io/h5_path.hpp"

namespace creepdem::io {

namespace {

constexpr const char* kColumnsAttr = "columns";
constexpr const char* kRowsAttr = "rows";
constexpr const char* kUnitsAttr = "units";

std::string column_list(const std::vector<SeriesColumn>& c) {
  std::string s = "[";
  for (std::size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + c[i].name + " [" + c[i].unit + "]";
  return s + "]";
}

std::string checked_group(const std::string& who, const std::string& file,
                          const std::string& group) {
  if (auto why = detail::group_problem(group)) {
    throw std::invalid_argument(who + "('" + file + "'): group '" + group + "': " + *why);
  }
  return detail::normalize_group(group);
}

// Unlocked, so a run still writing in another process can be inspected. HDF5 refuses a
// second open within one process under a different locking setting, which is the case while
// this process's own SeriesWriter holds the file; then the locked open shares that handle.
h5::File open_for_reading(const std::string& file) {
  try {
    return h5::File::open_read(file, /*file_locking=*/false);
  } catch (const H5Error& unlocked) {
    try {
      return h5::File::open_read(file, /*file_locking=*/true);
    } catch (const H5Error&) {
      throw unlocked;
    }
  }
}

}  // namespace

std::vector<std::string> validate_series_columns(const std::vector<SeriesColumn>& columns) {
  std::vector<std::string> errors;
  if (columns.empty()) errors.push_back("a series needs at least one column");
  std::set<std::string> seen;
  for (const auto& c : columns) {
    if (auto why = detail::path_problem(c.name)) {
      errors.push_back("column '" + c.name + "': " + *why);
    } else if (c.name.find('/') != std::string::npos) {
      errors.push_back("column '" + c.name + "': must not contain '/'");
    }
    if (!seen.insert(c.name).second) errors.push_back("column '" + c.name + "' given twice");
    if (c.unit.find('\0') != std::string::npos) {
      errors.push_back("unit of column '" + c.name + "' contains a NUL byte");
    }
  }
  return errors;
}

SeriesWriter::SeriesWriter(const std::string& file, const std::string& group,
                           std::vector<SeriesColumn> columns, std::size_t chunk_rows)
    : columns_(std::move(columns)), pending_(columns_.size()) {
  const std::string name = checked_group("SeriesWriter", file, group);
  if (auto errors = validate_series_columns(columns_); !errors.empty()) {
    std::string m = "SeriesWriter('" + file + "', '" + name + "'): ";
    for (std::size_t i = 0; i < errors.size(); ++i) m += (i ? "; " : "") + errors[i];
    throw std::invalid_argument(m);
  }
  if (chunk_rows == 0) throw std::invalid_argument("SeriesWriter: chunk_rows must be > 0");

  // Default close degree: a reader in this process may open the same file meanwhile.
  file_ = std::filesystem::exists(file) ? h5::File::open_read_write(file)
                                        : h5::File::create(file, /*strict_close=*/false);
  h5::Group root = file_.root();
  const std::string rel = name.substr(1);
  group_ = rel.empty() || root.exists(rel) ? root.open_group(rel) : root.create_group(rel);

  if (group_.has_attribute(kColumnsAttr)) {
    std::vector<SeriesColumn> on_file;
    for (auto& n : group_.read_texts_attribute(kColumnsAttr)) {
      h5::Dataset d = group_.open_dataset(n);
      std::string unit = d.has_attribute(kUnitsAttr) ? d.read_text_attribute(kUnitsAttr) : "";
      on_file.push_back({std::move(n), std::move(unit)});
      datasets_.push_back(std::move(d));
    }
    const bool same = on_file.size() == columns_.size() &&
                      std::equal(on_file.begin(), on_file.end(), columns_.begin(),
                                 [](const SeriesColumn& a, const SeriesColumn& b) {
                                   return a.name == b.name && a.unit == b.unit;
                                 });
    if (!same) {
      throw H5Error(file, name, "reopen series",
                    "columns differ: file has " + column_list(on_file) + ", requested " +
                        column_list(columns_));
    }
    const std::int64_t committed = group_.read_int64_attribute(kRowsAttr);
    if (committed < 0) throw H5Error(file, name, "reopen series", "negative row count");
    rows_ = static_cast<std::size_t>(committed);
    // Rows beyond the committed count belong to a flush that never finished: drop them.
    for (auto& d : datasets_) {
      if (d.space().element_count() < rows_) {
        throw H5Error(file, d.path(), "reopen series",
                      "column shorter than the committed row count " + std::to_string(rows_));
      }
      d.set_size(rows_);
    }
  } else {
    if (!group_.members().empty()) {
      throw H5Error(file, name, "create series", "group exists and is not a series");
    }
    std::vector<std::string> names;
    for (const auto& c : columns_) {
      h5::Dataset d = group_.create_extendible_reals(c.name, chunk_rows);
      d.write_text_attribute(kUnitsAttr, c.unit);
      datasets_.push_back(std::move(d));
      names.push_back(c.name);
    }
    group_.write_texts_attribute(kColumnsAttr, names);
    group_.write_int64_attribute(kRowsAttr, 0);
  }
  file_.flush();
}

SeriesWriter::~SeriesWriter() {
  try {
    if (file_.is_open()) flush();
  } catch (...) {
    // Destructors must not throw; close() reports the same failure.
  }
}

std::size_t SeriesWriter::rows_buffered() const noexcept {
  return pending_.empty() ? 0 : pending_[0].size();
}

void SeriesWriter::append(std::span<const double> row) {
  if (!file_.is_open()) throw std::logic_error("SeriesWriter::append after close()");
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("SeriesWriter::append: row has " + std::to_string(row.size()) +
                                " values, the series has " + std::to_string(columns_.size()) +
                                " columns");
  }
  for (std::size_t i = 0; i < row.size(); ++i) pending_[i].push_back(row[i]);
}

void SeriesWriter::flush() {
  if (!file_.is_open()) return;
  const std::size_t n = rows_buffered();
  if (n > 0) {
    const std::size_t total = rows_ + n;
    // Data first, count last: a reader (or a reopen) trusts only `rows`.
    for (std::size_t i = 0; i < datasets_.size(); ++i) {
      datasets_[i].set_size(total);
      datasets_[i].write_reals_at(rows_, pending_[i]);
    }
    group_.write_int64_attribute(kRowsAttr, static_cast<std::int64_t>(total));
    file_.flush();
    rows_ = total;
    for (auto& p : pending_) p.clear();
  }
}

void SeriesWriter::close() {
  if (!file_.is_open()) return;
  flush();
  for (auto& d : datasets_) d.close();
  datasets_.clear();
  group_.close();
  file_.close();
}

const std::vector<double>& Series::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == name) return values[i];
  }
  throw std::out_of_range("series: no column '" + name + "'");
}

const std::string& Series::unit(const std::string& name) const {
  for (const auto& c : columns) {
    if (c.name == name) return c.unit;
  }
  throw std::out_of_range("series: no column '" + name + "'");
}

Series read_series(const std::string& file, const std::string& group) {
  const std::string name = checked_group("read_series", file, group);
  try {
    const h5::File f = open_for_reading(file);
    const h5::Group g = f.root().open_group(name.substr(1));
    const std::int64_t rows = g.read_int64_attribute(kRowsAttr);
    if (rows < 0) throw H5Error(file, name, "read series", "negative row count");
    Series s;
    for (auto& n : g.read_texts_attribute(kColumnsAttr)) {
      const h5::Dataset d = g.open_dataset(n);
      std::vector<double> v = d.read_reals();
      if (v.size() < static_cast<std::size_t>(rows)) {
        throw H5Error(file, d.path(), "read series",
                      "column shorter than the committed row count " + std::to_string(rows));
      }
      v.resize(static_cast<std::size_t>(rows));
      std::string unit = d.has_attribute(kUnitsAttr) ? d.read_text_attribute(kUnitsAttr) : "";
      s.columns.push_back({std::move(n), std::move(unit)});
      s.values.push_back(std::move(v));
    }
    return s;
  } catch (const H5Error& e) {
    if (!e.object().empty()) throw;
    throw H5Error(e.file(), name, e.operation(), e.detail());
  }
}

}  // namespace creepdem::io
