// CSV ingestion of lab creep tests (own parser: comma-separated, optional double quotes, '#'
// comment lines, blank lines skipped). Every error names file, line and column.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "models/errors.hpp"
#include "models/lab/lab_record.hpp"
#include "models/lab/units.hpp"

namespace creepdem::models {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

struct Header {
  std::vector<std::string> names;
  std::size_t line = 0;
};

// Reads the first non-blank, non-comment line.
Header read_header(std::ifstream& in, const std::string& path, std::size_t& line_no) {
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    return {split_csv_line(line), line_no};
  }
  throw InputError(path + ": no header line (file empty or unreadable)");
}

std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

std::size_t find_column(const Header& h, const std::string& name, const std::string& role,
                        const std::string& path) {
  for (std::size_t i = 0; i < h.names.size(); ++i)
    if (h.names[i] == name) return i;
  std::string have;
  for (const auto& n : h.names) have += (have.empty() ? "'" : ", '") + n + "'";
  throw InputError(where(path, h.line) + "missing column '" + name + "' for " + role +
                   " (header has " + have + ")");
}

// One mapped column: where it is, and its linear conversion to SI.
struct Mapped {
  std::size_t index = 0;
  std::string name;
  double factor = 1.0;
  double offset = 0.0;
};

Mapped map_column(const Header& h, const ColumnMapping& c, Quantity q, const std::string& role,
                  bool flip, const std::string& path, const std::string& mapping_file) {
  Mapped m;
  m.index = find_column(h, c.column, role, path);
  m.name = c.column;
  try {
    m.factor = unit_factor(q, c.unit);
  } catch (const InputError& e) {
    throw InputError((mapping_file.empty() ? where(path, h.line) : mapping_file + ": ") +
                     role + " column '" + c.column + "': " + e.what());
  }
  if (q == Quantity::temperature) m.offset = to_kelvin(0.0, c.unit);
  if (c.negate != flip) m.factor = -m.factor;
  return m;
}

}  // namespace

std::vector<double> LabRecord::deviator() const {
  std::vector<double> q = axial_stress;
  if (has_confining())
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= confining_stress[i];
  return q;
}

LabRecord read_lab_csv(const std::string& path, const LabMapping& mapping) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::size_t line_no = 0;
  const Header header = read_header(in, path, line_no);

  const bool flip = !mapping.compression_positive;
  const std::string& mf = mapping.mapping_file;
  // Order of the mapped columns: time, sigma1, eps1, then the optional ones.
  std::vector<Mapped> cols;
  cols.push_back(map_column(header, mapping.time, Quantity::time, "time", false, path, mf));
  cols.push_back(
      map_column(header, mapping.axial_stress, Quantity::stress, "axial_stress", flip, path, mf));
  cols.push_back(
      map_column(header, mapping.axial_strain, Quantity::strain, "axial_strain", flip, path, mf));
  int i_lat = -1, i_conf = -1, i_temp = -1;
  if (mapping.lateral_strain) {
    i_lat = static_cast<int>(cols.size());
    cols.push_back(map_column(header, *mapping.lateral_strain, Quantity::strain, "lateral_strain",
                              flip, path, mf));
  }
  if (mapping.confining_stress) {
    i_conf = static_cast<int>(cols.size());
    cols.push_back(map_column(header, *mapping.confining_stress, Quantity::stress,
                              "confining_stress", flip, path, mf));
  }
  if (mapping.temperature) {
    i_temp = static_cast<int>(cols.size());
    cols.push_back(map_column(header, *mapping.temperature, Quantity::temperature, "temperature",
                              false, path, mf));
  }

  // Raw rows (SI values) grouped by timestamp before the duplicate policy is applied.
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> lines;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = split_csv_line(line);
    std::vector<double> row(cols.size());
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const Mapped& c = cols[k];
      const std::string col_desc =
          "column '" + c.name + "' (" + std::to_string(c.index + 1) + ")";
      if (c.index >= fields.size())
        throw InputError(where(path, line_no) + col_desc + ": missing value (row has " +
                         std::to_string(fields.size()) + " fields)");
      const std::string& f = fields[c.index];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE)
        throw InputError(where(path, line_no) + col_desc + ": non-numeric value '" + f + "'");
      if (!std::isfinite(v))
        throw InputError(where(path, line_no) + col_desc + ": value '" + f + "' is not finite");
      row[k] = v * c.factor + c.offset;
    }
    if (!rows.empty() && row[0] < rows.back()[0]) {
      std::ostringstream m;
      m << where(path, line_no) << "column '" << cols[0].name << "' (" << cols[0].index + 1
        << "): time decreases (" << row[0] << " s after " << rows.back()[0] << " s on line "
        << lines.back() << ")";
      throw InputError(m.str());
    }
    rows.push_back(std::move(row));
    lines.push_back(line_no);
  }
  if (rows.size() < 2) throw InputError(path + ": fewer than two data rows");

  LabRecord rec;
  rec.source = path;
  const auto push = [&](const std::vector<double>& r, std::size_t ln) {
    rec.time.push_back(r[0]);
    rec.axial_stress.push_back(r[1]);
    rec.axial_strain.push_back(r[2]);
    if (i_lat >= 0) rec.lateral_strain.push_back(r[static_cast<std::size_t>(i_lat)]);
    if (i_conf >= 0) rec.confining_stress.push_back(r[static_cast<std::size_t>(i_conf)]);
    if (i_temp >= 0) rec.temperature.push_back(r[static_cast<std::size_t>(i_temp)]);
    rec.line.push_back(ln);
  };
  for (std::size_t a = 0; a < rows.size();) {
    std::size_t b = a + 1;
    while (b < rows.size() && rows[b][0] == rows[a][0]) ++b;
    // Group [a, b) shares one timestamp.
    std::size_t conflict = 0;
    for (std::size_t j = a + 1; j < b && conflict == 0; ++j)
      if (rows[j] != rows[a]) conflict = j;
    if (conflict == 0) {
      push(rows[a], lines[a]);
      rec.dropped_duplicates += b - a - 1;
    } else if (mapping.duplicates == DuplicatePolicy::error) {
      std::size_t k = 1;
      while (rows[conflict][k] == rows[a][k]) ++k;
      std::ostringstream m;
      m << where(path, lines[conflict]) << "column '" << cols[k].name << "' ("
        << cols[k].index + 1 << "): same time as line " << lines[a]
        << " but a different value (conflicting duplicate; set [duplicates] conflicting = "
           "\"mean\" in the mapping to average such rows)";
      throw InputError(m.str());
    } else {
      std::vector<double> mean(rows[a].size(), 0.0);
      for (std::size_t j = a; j < b; ++j)
        for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += rows[j][k];
      for (auto& v : mean) v /= static_cast<double>(b - a);
      push(mean, lines[a]);
      ++rec.merged_conflicts;
    }
    a = b;
  }
  return rec;
}

LabMapping mapping_from_header(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw InputError(csv_path + ": cannot open file");
  std::size_t line_no = 0;
  const Header h = read_header(in, csv_path, line_no);
  LabMapping m;
  m.csv_file = csv_path;
  bool has_time = false, has_stress = false, has_strain = false;
  for (const auto& raw : h.names) {
    std::string base, unit;
    if (const auto p = raw.find(" ("); p != std::string::npos && raw.back() == ')') {
      base = raw.substr(0, p);
      unit = raw.substr(p + 2, raw.size() - p - 3);
    } else if (const auto u = raw.rfind('_'); u != std::string::npos) {
      base = raw.substr(0, u);
      unit = raw.substr(u + 1);
    } else {
      continue;
    }
    const ColumnMapping c{raw, unit, false};
    if (base == "time") { m.time = c; has_time = true; }
    else if (base == "axial_stress") { m.axial_stress = c; has_stress = true; }
    else if (base == "axial_strain") { m.axial_strain = c; has_strain = true; }
    else if (base == "lateral_strain") m.lateral_strain = c;
    else if (base == "confining_stress") m.confining_stress = c;
    else if (base == "temperature") m.temperature = c;
  }
  std::string missing;
  if (!has_time) missing += " time_<unit>";
  if (!has_stress) missing += " axial_stress_<unit>";
  if (!has_strain) missing += " axial_strain_<unit>";
  if (!missing.empty())
    throw InputError(csv_path + ":" + std::to_string(h.line) +
                     ": header lacks conventional column(s)" + missing +
                     " (give a mapping TOML instead)");
  return m;
}

}  // namespace creepdem::models
