// CSV ingestion of lab creep tests (own parser). Reads spreadsheet and logger exports: UTF-8
// with or without BOM, LF or CRLF line ends, ',' ';' or tab separators, decimal point or
// comma, double quotes ("" inside quotes is a quote), '#' comment lines, blank lines, a block
// of specimen metadata above the table, several header rows (names, units), repeated column
// names, date plus time-of-day columns. Nothing is guessed silently: a detected dialect is
// reported in LabRecord::dialect, and an ambiguous one is an error. Every error names file,
// line and, for a cell, the column.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "models/errors.hpp"
#include "models/lab/lab_record.hpp"
#include "models/lab/units.hpp"

namespace creepdem::models {

namespace {

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;  // 1 GiB

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

std::string delimiter_name(char d) {
  return d == '\t' ? std::string("tab") : "'" + std::string(1, d) + "'";
}

struct Line {
  std::size_t number = 0;
  std::string text;
};

struct Text {
  std::vector<Line> lines;
  bool bom = false, crlf = false;
};

// The whole file as lines: BOM stripped, CR of CRLF dropped. Refuses what is not a text file.
Text read_text(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  if (std::filesystem::file_size(path, ec) > kMaxFileBytes)
    throw InputError(path + ": larger than 1 GiB (not a lab record)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Text t;
  if (all.size() >= 2 &&
      ((all[0] == '\xFF' && all[1] == '\xFE') || (all[0] == '\xFE' && all[1] == '\xFF')))
    throw InputError(path + ":1: the file is UTF-16 (save it as UTF-8 or CSV UTF-8)");
  if (all.rfind("\xEF\xBB\xBF", 0) == 0) {
    t.bom = true;
    all.erase(0, 3);
  }
  // Old Mac line ends (CR only): treat CR as the line end.
  const char eol =
      all.find('\n') == std::string::npos && all.find('\r') != std::string::npos ? '\r' : '\n';
  std::size_t start = 0, number = 0;
  while (start <= all.size()) {
    std::size_t end = all.find(eol, start);
    if (end == std::string::npos) end = all.size();
    std::string line = all.substr(start, end - start);
    ++number;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
      t.crlf = true;
    }
    if (line.find('\0') != std::string::npos)
      throw InputError(where(path, number) + "NUL byte (a binary file, not CSV text)");
    if (!(end == all.size() && line.empty())) t.lines.push_back({number, std::move(line)});
    start = end + 1;
  }
  return t;
}

bool skippable(const std::string& text) {
  const std::string t = trim(text);
  return t.empty() || t[0] == '#';
}

// Fields of one line; trailing empty fields are dropped (spreadsheets pad rows with them).
std::vector<std::string> split(const std::string& line, char delim, const std::string& path,
                               std::size_t number) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delim) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(where(path, number) + "unterminated double quote");
  out.push_back(trim(cur));
  while (out.size() > 1 && out.back().empty()) out.pop_back();
  return out;
}

// Header location, delimiter, header names and units: everything but the values.
struct Layout {
  char delimiter = ',';
  bool delimiter_detected = false;
  std::size_t header_line = 0;  // file line
  std::size_t header_pos = 0;   // index into Text::lines
  std::size_t data_pos = 0;     // first data line index into Text::lines
  std::vector<std::string> names, units;
  std::vector<std::pair<std::string, std::string>> metadata;
};

std::size_t pos_of_line(const Text& t, std::size_t number, const std::string& path,
                        const std::string& key) {
  for (std::size_t i = 0; i < t.lines.size(); ++i)
    if (t.lines[i].number == number) {
      if (skippable(t.lines[i].text))
        throw InputError(where(path, number) + key + " points at a blank or comment line");
      return i;
    }
  throw InputError(where(path, number) + key + " = " + std::to_string(number) +
                   " is past the end of the file (" +
                   std::to_string(t.lines.empty() ? 0 : t.lines.back().number) + " lines)");
}

// Delimiter from the header and the first data lines: the one candidate that splits the header
// into at least two fields and every sampled data line into the same number.
char detect_delimiter(const Text& t, const Layout& l, const std::string& path) {
  std::vector<char> ok, header_ok;
  for (const char d : {';', '\t', ','}) {
    const auto n = split(t.lines[l.header_pos].text, d, path, l.header_line).size();
    if (n < 2) continue;
    header_ok.push_back(d);
    bool all = true;
    std::size_t checked = 0;
    for (std::size_t i = l.data_pos; i < t.lines.size() && checked < 20 && all; ++i) {
      if (skippable(t.lines[i].text)) continue;
      ++checked;
      all = split(t.lines[i].text, d, path, t.lines[i].number).size() == n;
    }
    if (all) ok.push_back(d);
  }
  if (ok.size() == 1) return ok.front();
  if (ok.empty() && header_ok.size() == 1) return header_ok.front();  // the rows will say why
  if (ok.empty() && header_ok.empty())
    throw InputError(where(path, l.header_line) +
                     "header has a single field with ',', ';' and tab as separator (declare "
                     "[table] delimiter in a mapping, or check header_row)");
  std::string c;
  for (char d : ok.empty() ? header_ok : ok) c += (c.empty() ? "" : ", ") + delimiter_name(d);
  throw InputError(where(path, l.header_line) + "the separator is ambiguous (" + c +
                   " all split the table consistently); declare [table] delimiter in the mapping");
}

// Metadata rows: key, value [, unit] above the table ("Height;100;mm", "Operator: A. Smith").
// Rows with more than three non-empty fields are further header rows and are not metadata.
void read_metadata(const Text& t, std::size_t end_pos, Layout& l, const std::string& path) {
  for (std::size_t i = 0; i < end_pos; ++i) {
    if (skippable(t.lines[i].text)) continue;
    std::vector<std::string> f;
    for (auto& x : split(t.lines[i].text, l.delimiter, path, t.lines[i].number))
      if (!x.empty()) f.push_back(x);
    if (f.empty() || f.size() > 3) continue;
    std::string key = f[0], value;
    if (f.size() == 1) {
      const auto c = key.find(':');
      if (c == std::string::npos) continue;
      value = trim(key.substr(c + 1));
      key = trim(key.substr(0, c));
    } else {
      for (std::size_t k = 1; k < f.size(); ++k) value += (k > 1 ? " " : "") + f[k];
    }
    while (!key.empty() && (key.back() == ':' || key.back() == '=')) key.pop_back();
    key = trim(key);
    if (!key.empty()) l.metadata.emplace_back(key, value);
  }
}

Layout layout_of(const Text& t, const CsvFormat& f, const std::string& path) {
  Layout l;
  if (f.header_row > 0) {
    l.header_pos = pos_of_line(t, f.header_row, path, "[table] header_row");
  } else {
    l.header_pos = t.lines.size();
    for (std::size_t i = 0; i < t.lines.size(); ++i)
      if (!skippable(t.lines[i].text)) {
        l.header_pos = i;
        break;
      }
    if (l.header_pos == t.lines.size())
      throw InputError(path + ": no header line (file empty or only comments)");
  }
  l.header_line = t.lines[l.header_pos].number;
  std::size_t unit_pos = 0;
  if (f.unit_row > 0) unit_pos = pos_of_line(t, f.unit_row, path, "[table] unit_row");
  const std::size_t last_header = std::max(l.header_pos, f.unit_row > 0 ? unit_pos : 0);
  if (f.data_row > 0) {
    l.data_pos = t.lines.size();
    for (std::size_t i = 0; i < t.lines.size(); ++i)
      if (t.lines[i].number >= f.data_row) {
        l.data_pos = i;
        break;
      }
    if (l.data_pos <= last_header)
      throw InputError(where(path, f.data_row) + "[table] data_row = " +
                       std::to_string(f.data_row) + " must come after the header and unit rows");
  } else {
    l.data_pos = last_header + 1;
  }
  if (f.delimiter != 0) {
    l.delimiter = f.delimiter;
  } else {
    l.delimiter = detect_delimiter(t, l, path);
    l.delimiter_detected = true;
  }
  l.names = split(t.lines[l.header_pos].text, l.delimiter, path, l.header_line);
  if (f.unit_row > 0) {
    l.units = split(t.lines[unit_pos].text, l.delimiter, path, t.lines[unit_pos].number);
    for (auto& u : l.units) u = unit_from_cell(u);
  }
  read_metadata(t, std::min(l.header_pos, f.unit_row > 0 ? unit_pos : l.header_pos), l, path);
  return l;
}

// One mapped column: where it is, and its linear conversion to SI.
struct Mapped {
  std::string role;
  std::size_t index = 0;
  std::string name;
  std::string unit;
  double factor = 1.0;
  double offset = 0.0;
  Quantity quantity = Quantity::time;
  enum class Kind { number, date, clock } kind = Kind::number;
  std::string format;
  [[nodiscard]] std::string desc() const {
    return "column '" + name + "' (" + std::to_string(index + 1) + ")";
  }
};

std::string header_list(const Layout& l) {
  std::string have;
  for (const auto& n : l.names) have += (have.empty() ? "'" : ", '") + n + "'";
  return have;
}

std::size_t find_column(const Layout& l, const ColumnMapping& c, const std::string& role,
                        const std::string& path) {
  const std::string at = where(path, l.header_line);
  if (c.index > 0) {
    const auto i = static_cast<std::size_t>(c.index - 1);
    if (i >= l.names.size())
      throw InputError(at + role + ": index = " + std::to_string(c.index) + " but the header has " +
                       std::to_string(l.names.size()) + " columns");
    if (!c.column.empty() && l.names[i] != c.column)
      throw InputError(at + role + ": column " + std::to_string(c.index) + " is named '" +
                       l.names[i] + "', not '" + c.column + "'");
    if (c.occurrence > 0) throw InputError(at + role + ": give index or occurrence, not both");
    return i;
  }
  std::vector<std::size_t> hits;
  for (std::size_t i = 0; i < l.names.size(); ++i)
    if (l.names[i] == c.column) hits.push_back(i);
  if (hits.empty())
    throw InputError(at + "missing column '" + c.column + "' for " + role + " (header has " +
                     header_list(l) + ")");
  if (c.occurrence > 0) {
    if (static_cast<std::size_t>(c.occurrence) > hits.size())
      throw InputError(at + role + ": occurrence = " + std::to_string(c.occurrence) +
                       " but column '" + c.column + "' appears " + std::to_string(hits.size()) +
                       " time(s)");
    return hits[static_cast<std::size_t>(c.occurrence - 1)];
  }
  if (hits.size() > 1) {
    std::string where_all;
    for (auto h : hits) where_all += (where_all.empty() ? "" : ", ") + std::to_string(h + 1);
    throw InputError(at + role + ": column '" + c.column + "' appears " +
                     std::to_string(hits.size()) + " times (columns " + where_all +
                     "); give occurrence = 1.." + std::to_string(hits.size()) + " or index");
  }
  return hits.front();
}

Mapped map_column(const Layout& l, const ColumnMapping& c, Quantity q, const std::string& role,
                  bool flip, const std::string& path, const std::string& mapping_file) {
  Mapped m;
  m.role = role;
  m.quantity = q;
  m.index = find_column(l, c, role, path);
  m.name = l.names[m.index].empty() ? "#" + std::to_string(m.index + 1) : l.names[m.index];
  m.unit = c.unit;
  if (m.unit.empty() && m.index < l.units.size()) m.unit = l.units[m.index];
  if (m.unit.empty())
    throw InputError(where(path, l.header_line) + role + " " + m.desc() +
                     ": no unit (give unit in the mapping, or [table] unit_row)");
  try {
    m.factor = unit_factor(q, m.unit);
  } catch (const InputError& e) {
    throw InputError((mapping_file.empty() || c.unit.empty() ? where(path, l.header_line)
                                                             : mapping_file + ": ") +
                     role + " " + m.desc() + ": " + e.what());
  }
  if (q == Quantity::temperature) m.offset = to_kelvin(0.0, m.unit);
  if (c.negate != flip) m.factor = -m.factor;
  return m;
}

// Strict decimal number: [+-]digits[.digits][e[+-]digits] (also ".5", "5."); no hex, inf, nan.
bool is_decimal(const std::string& s) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t b = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - b;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t n = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    n += digits();
  }
  if (n == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant, "chrono-compatible low-level
// date algorithms", days_from_civil).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

// Date by a format of YYYY, MM, DD and separators (MM and DD take one or two digits).
bool parse_date(const std::string& s, const std::string& fmt, double& seconds) {
  std::size_t i = 0, k = 0;
  long y = -1, mo = -1, d = -1;
  const auto number = [&](std::size_t max_digits, long& out) {
    const std::size_t b = i;
    while (i < s.size() && i - b < max_digits && s[i] >= '0' && s[i] <= '9') ++i;
    if (i == b) return false;
    out = std::stol(s.substr(b, i - b));
    return true;
  };
  while (k < fmt.size()) {
    if (fmt.compare(k, 4, "YYYY") == 0) {
      if (!number(4, y)) return false;
      k += 4;
    } else if (fmt.compare(k, 2, "MM") == 0) {
      if (!number(2, mo)) return false;
      k += 2;
    } else if (fmt.compare(k, 2, "DD") == 0) {
      if (!number(2, d)) return false;
      k += 2;
    } else {
      if (i >= s.size() || s[i] != fmt[k]) return false;
      ++i;
      ++k;
    }
  }
  if (i != s.size() || y < 0 || mo < 1 || mo > 12 || d < 1) return false;
  static const int mdays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (d > mdays[mo - 1] + (mo == 2 && leap ? 1 : 0)) return false;
  seconds = 86400.0 * static_cast<double>(
                          days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)));
  return true;
}

// Time of day H:MM[:SS[.fff]] with an optional AM/PM suffix (12 AM = 0 h, 12 PM = noon).
bool parse_clock(const std::string& raw, double& seconds) {
  std::string s = trim(raw);
  int ampm = 0;
  if (s.size() > 2) {
    std::string suf = s.substr(s.size() - 2);
    for (auto& ch : suf) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (suf == "AM" || suf == "PM") {
      ampm = suf == "AM" ? 1 : 2;
      s = trim(s.substr(0, s.size() - 2));
    }
  }
  std::size_t i = 0;
  const auto number = [&](long& out) {
    const std::size_t b = i;
    while (i < s.size() && i - b < 2 && s[i] >= '0' && s[i] <= '9') ++i;
    if (i == b) return false;
    out = std::stol(s.substr(b, i - b));
    return true;
  };
  long h = 0, mi = 0, sec = 0;
  if (!number(h) || i >= s.size() || s[i++] != ':' || !number(mi)) return false;
  double frac = 0.0;
  if (i < s.size() && s[i] == ':') {
    ++i;
    if (!number(sec)) return false;
    if (i < s.size() && (s[i] == '.' || s[i] == ',')) {
      const std::string f = "0." + s.substr(i + 1);
      if (!is_decimal(f)) return false;
      frac = std::strtod(f.c_str(), nullptr);
      i = s.size();
    }
  }
  if (i != s.size() || mi > 59 || sec > 59) return false;
  if (ampm != 0) {
    if (h < 1 || h > 12) return false;
    h = h % 12 + (ampm == 2 ? 12 : 0);
  } else if (h > 23) {
    return false;
  }
  seconds = 3600.0 * static_cast<double>(h) + 60.0 * static_cast<double>(mi) +
            static_cast<double>(sec) + frac;
  return true;
}

double plausible_limit(Quantity q) {
  switch (q) {
    case Quantity::time:
      return kPlausible.time;
    case Quantity::stress:
      return kPlausible.stress;
    case Quantity::strain:
      return kPlausible.strain;
    case Quantity::temperature:
      return kPlausible.temperature;
  }
  return 0.0;
}

std::string num_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

struct Table {
  Text text;
  Layout layout;
};

Table open_table(const std::string& path, const CsvFormat& f) {
  Table t{read_text(path), {}};
  t.layout = layout_of(t.text, f, path);
  return t;
}

std::string dialect_of(const Table& t, char decimal, bool decimal_detected) {
  std::ostringstream o;
  o << delimiter_name(t.layout.delimiter) << "-separated"
    << (t.layout.delimiter_detected ? " (detected)" : "") << ", decimal "
    << (decimal == ',' ? "comma" : "point") << (decimal_detected ? " (detected)" : "")
    << (t.text.crlf ? ", CRLF line ends" : "") << (t.text.bom ? ", UTF-8 BOM" : "")
    << ", header on line " << t.layout.header_line;
  return o.str();
}

}  // namespace

std::vector<double> LabRecord::deviator() const {
  std::vector<double> q = axial_stress;
  if (has_confining())
    for (std::size_t i = 0; i < q.size(); ++i) q[i] -= confining_stress[i];
  return q;
}

LabRecord read_lab_csv(const std::string& path, const LabMapping& mapping) {
  const Table table = open_table(path, mapping.format);
  const Layout& layout = table.layout;
  const auto& lines = table.text.lines;

  const bool flip = !mapping.compression_positive;
  const std::string& mf = mapping.mapping_file;
  // Order of the mapped columns: time (or date, clock), sigma1, eps1, then the optional ones.
  std::vector<Mapped> cols;
  const bool by_date = mapping.date.has_value() || mapping.clock.has_value();
  if (by_date) {
    if (!mapping.date || !mapping.clock)
      throw InputError((mf.empty() ? path : mf) +
                       ": a date column needs a clock column and "
                       "vice versa ([columns.date] and [columns.clock])");
    if (mapping.date->format.empty())
      throw InputError((mf.empty() ? path : mf) +
                       ": [columns.date] needs format (e.g. "
                       "\"DD.MM.YYYY\", \"MM/DD/YYYY\", \"YYYY-MM-DD\")");
    Mapped d;
    d.role = "date";
    d.index = find_column(layout, *mapping.date, "date", path);
    d.name = layout.names[d.index];
    d.kind = Mapped::Kind::date;
    d.format = mapping.date->format;
    Mapped c;
    c.role = "clock";
    c.index = find_column(layout, *mapping.clock, "clock", path);
    c.name = layout.names[c.index];
    c.kind = Mapped::Kind::clock;
    cols.push_back(d);
    cols.push_back(c);
  } else {
    cols.push_back(map_column(layout, mapping.time, Quantity::time, "time", false, path, mf));
  }
  const std::size_t n_time = cols.size();
  cols.push_back(
      map_column(layout, mapping.axial_stress, Quantity::stress, "axial_stress", flip, path, mf));
  cols.push_back(
      map_column(layout, mapping.axial_strain, Quantity::strain, "axial_strain", flip, path, mf));
  int i_lat = -1, i_conf = -1, i_temp = -1;
  if (mapping.lateral_strain) {
    i_lat = static_cast<int>(cols.size() - n_time + 1);
    cols.push_back(map_column(layout, *mapping.lateral_strain, Quantity::strain, "lateral_strain",
                              flip, path, mf));
  }
  if (mapping.confining_stress) {
    i_conf = static_cast<int>(cols.size() - n_time + 1);
    cols.push_back(map_column(layout, *mapping.confining_stress, Quantity::stress,
                              "confining_stress", flip, path, mf));
  }
  if (mapping.temperature) {
    i_temp = static_cast<int>(cols.size() - n_time + 1);
    cols.push_back(map_column(layout, *mapping.temperature, Quantity::temperature, "temperature",
                              false, path, mf));
  }
  for (std::size_t a = 0; a < cols.size(); ++a)
    for (std::size_t b = a + 1; b < cols.size(); ++b)
      if (cols[a].index == cols[b].index)
        throw InputError(where(path, layout.header_line) + "roles '" + cols[a].role + "' and '" +
                         cols[b].role + "' are both mapped to " + cols[a].desc());

  // Rows as fields, checked against the header's field count.
  struct Row {
    std::size_t line;
    std::vector<std::string> fields;
  };
  std::vector<Row> raw;
  const std::size_t n_fields = layout.names.size();
  for (std::size_t i = layout.data_pos; i < lines.size(); ++i) {
    if (skippable(lines[i].text)) continue;
    auto f = split(lines[i].text, layout.delimiter, path, lines[i].number);
    if (f.size() != n_fields) {
      // Name the first column that is missing, or the first extra one.
      const std::size_t j = std::min(f.size(), n_fields);
      const std::string col = j < n_fields ? "column '" + layout.names[j] + "' (" +
                                                 std::to_string(j + 1) + ") is missing"
                                           : "extra field in column " + std::to_string(j + 1);
      std::string hint;
      if (f.size() > n_fields && layout.delimiter == ',')
        hint = "; a decimal comma in a ','-separated file? export with ';' or a decimal point";
      throw InputError(where(path, lines[i].number) + "row has " + std::to_string(f.size()) +
                       " fields but the header (line " + std::to_string(layout.header_line) +
                       ") has " + std::to_string(n_fields) + " (" + col + hint + ")");
    }
    raw.push_back({lines[i].number, std::move(f)});
  }
  if (raw.size() < 2)
    throw InputError(where(path, lines.empty() ? 1 : lines.back().number) +
                     "fewer than two data rows (header on line " +
                     std::to_string(layout.header_line) + ")");

  // Decimal separator: declared, or detected from the numeric cells when only one kind occurs.
  char decimal = mapping.format.decimal;
  const bool decimal_detected = decimal == 0;
  {
    std::size_t comma_line = 0, point_line = 0;
    std::string comma_cell, point_cell;
    for (const auto& r : raw)
      for (const auto& c : cols) {
        if (c.kind != Mapped::Kind::number) continue;
        const std::string& v = r.fields[c.index];
        const bool has_c = v.find(',') != std::string::npos,
                   has_p = v.find('.') != std::string::npos;
        if (has_c && has_p)
          throw InputError(where(path, r.line) + c.desc() + ": '" + v +
                           "' has both '.' and ',' (thousands separators are not supported)");
        if (has_c && comma_line == 0) {
          comma_line = r.line;
          comma_cell = v;
        }
        if (has_p && point_line == 0) {
          point_line = r.line;
          point_cell = v;
        }
      }
    if (decimal == 0) {
      if (comma_line && point_line)
        throw InputError(where(path, std::max(comma_line, point_line)) +
                         "mixed decimal separators ('" + point_cell + "' on line " +
                         std::to_string(point_line) + ", '" + comma_cell + "' on line " +
                         std::to_string(comma_line) + "); declare [table] decimal in the mapping");
      decimal = comma_line ? ',' : '.';
    }
  }

  // Raw rows (SI values) grouped by timestamp before the duplicate policy is applied.
  const std::size_t n_val = cols.size() - n_time + 1;  // time + the other roles
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> row_lines;
  double time_origin = 0.0;
  for (const auto& r : raw) {
    std::vector<double> row(n_val);
    double date_s = 0.0;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const Mapped& c = cols[k];
      const std::string& f = r.fields[c.index];
      const std::string at = where(path, r.line) + c.desc() + ": ";
      if (f.empty()) throw InputError(at + "missing value");
      if (c.kind == Mapped::Kind::date) {
        if (!parse_date(f, c.format, date_s))
          throw InputError(at + "'" + f + "' is not a date of format " + c.format);
        continue;
      }
      if (c.kind == Mapped::Kind::clock) {
        double s = 0.0;
        if (!parse_clock(f, s))
          throw InputError(at + "'" + f + "' is not a time of day (H:MM[:SS] [AM|PM])");
        const double abs_t = date_s + s;
        if (rows.empty()) time_origin = abs_t;
        row[0] = abs_t - time_origin;
        continue;
      }
      std::string v = f;
      if (decimal == ',') {
        if (v.find('.') != std::string::npos)
          throw InputError(at + "'" + f + "' has a decimal point but the decimal separator is ','");
        std::replace(v.begin(), v.end(), ',', '.');
      } else if (v.find(',') != std::string::npos) {
        throw InputError(at + "'" + f + "' has a decimal comma but the decimal separator is '.'" +
                         " (declare [table] decimal = \",\")");
      }
      if (!is_decimal(v)) {
        const std::string low = [&] {
          std::string x = v;
          for (auto& ch : x) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
          return x;
        }();
        if (low.find("nan") != std::string::npos || low.find("inf") != std::string::npos)
          throw InputError(at + "value '" + f + "' is not finite");
        throw InputError(at + "non-numeric value '" + f + "'");
      }
      errno = 0;
      const double x = std::strtod(v.c_str(), nullptr);
      if (errno == ERANGE || !std::isfinite(x))
        throw InputError(at + "value '" + f + "' is out of the double range");
      const double si = x * c.factor + c.offset;
      const double lim = plausible_limit(c.quantity);
      const bool bad =
          c.quantity == Quantity::temperature ? !(si > 0.0 && si <= lim) : !(std::abs(si) <= lim);
      if (bad) {
        std::ostringstream m;
        m << at << "value '" << f << "' [" << c.unit << "] = " << si << " (SI) is outside the "
          << "plausible " << to_string(c.quantity) << " range "
          << (c.quantity == Quantity::temperature ? "(0, " : "[-" + num_text(lim) + ", ")
          << num_text(lim) << "] "
          << (c.quantity == Quantity::time     ? "s"
              : c.quantity == Quantity::stress ? "Pa"
              : c.quantity == Quantity::strain ? "(absolute)"
                                               : "K")
          << " (check the unit"
          << (c.quantity == Quantity::time ? ", or subtract a time offset" : "") << ")";
        throw InputError(m.str());
      }
      row[k - n_time + 1] = si;
    }
    if (!rows.empty() && row[0] < rows.back()[0]) {
      std::ostringstream m;
      m << where(path, r.line) << cols[0].desc() << ": time decreases (" << row[0] << " s after "
        << rows.back()[0] << " s on line " << row_lines.back() << ")";
      throw InputError(m.str());
    }
    rows.push_back(std::move(row));
    row_lines.push_back(r.line);
  }

  LabRecord rec;
  rec.source = path;
  rec.metadata = layout.metadata;
  if (by_date)
    rec.metadata.emplace_back("record start", raw.front().fields[cols[0].index] + " " +
                                                  raw.front().fields[cols[1].index]);
  rec.dialect = dialect_of(table, decimal, decimal_detected);
  const auto push = [&](const std::vector<double>& r, std::size_t ln) {
    rec.time.push_back(r[0]);
    rec.axial_stress.push_back(r[1]);
    rec.axial_strain.push_back(r[2]);
    if (i_lat >= 0) rec.lateral_strain.push_back(r[static_cast<std::size_t>(i_lat)]);
    if (i_conf >= 0) rec.confining_stress.push_back(r[static_cast<std::size_t>(i_conf)]);
    if (i_temp >= 0) rec.temperature.push_back(r[static_cast<std::size_t>(i_temp)]);
    rec.line.push_back(ln);
  };
  // Column (in cols) of value k of a row, for the messages.
  const auto col_of = [&](std::size_t k) -> const Mapped& {
    return cols[k == 0 ? n_time - 1 : k + n_time - 1];
  };
  for (std::size_t a = 0; a < rows.size();) {
    std::size_t b = a + 1;
    while (b < rows.size() && rows[b][0] == rows[a][0]) ++b;
    // Group [a, b) shares one timestamp.
    std::size_t conflict = 0;
    for (std::size_t j = a + 1; j < b && conflict == 0; ++j)
      if (rows[j] != rows[a]) conflict = j;
    if (conflict == 0) {
      push(rows[a], row_lines[a]);
      rec.dropped_duplicates += b - a - 1;
    } else if (mapping.duplicates == DuplicatePolicy::error) {
      std::size_t k = 1;
      while (rows[conflict][k] == rows[a][k]) ++k;
      throw InputError(where(path, row_lines[conflict]) + col_of(k).desc() +
                       ": same time as line " + std::to_string(row_lines[a]) +
                       " but a different value (conflicting duplicate; set [duplicates] "
                       "conflicting = \"mean\" in the mapping to average such rows)");
    } else {
      std::vector<double> mean(rows[a].size(), 0.0);
      for (std::size_t j = a; j < b; ++j)
        for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += rows[j][k];
      for (auto& v : mean) v /= static_cast<double>(b - a);
      push(mean, row_lines[a]);
      ++rec.merged_conflicts;
    }
    a = b;
  }
  if (rec.size() < 2)
    throw InputError(where(path, row_lines.back()) + "fewer than two distinct times");
  return rec;
}

void require_plausible(const LabRecord& r) {
  const std::size_t n = r.size();
  const auto bad_size = [&](const std::vector<double>& v) { return !v.empty() && v.size() != n; };
  if (r.axial_stress.size() != n || r.axial_strain.size() != n || bad_size(r.lateral_strain) ||
      bad_size(r.confining_stress) || bad_size(r.temperature) ||
      (!r.line.empty() && r.line.size() != n))
    throw InputError(r.source + ": record columns have different lengths");
  const auto check = [&](const std::vector<double>& v, Quantity q, const char* name) {
    const double lim = plausible_limit(q);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double x = v[i];
      const bool ok = q == Quantity::temperature ? (x > 0.0 && x <= lim) : std::abs(x) <= lim;
      if (ok) continue;
      std::ostringstream m;
      m << r.source << ":" << (i < r.line.size() ? r.line[i] : i + 1) << ": " << name << " = " << x
        << " (SI) is not finite or outside the plausible " << to_string(q) << " range "
        << (q == Quantity::temperature ? "(0, " : "[-" + num_text(lim) + ", ") << num_text(lim)
        << "]";
      throw InputError(m.str());
    }
  };
  check(r.time, Quantity::time, "time");
  check(r.axial_stress, Quantity::stress, "axial_stress");
  check(r.axial_strain, Quantity::strain, "axial_strain");
  check(r.lateral_strain, Quantity::strain, "lateral_strain");
  check(r.confining_stress, Quantity::stress, "confining_stress");
  check(r.temperature, Quantity::temperature, "temperature");
  for (std::size_t i = 1; i < n; ++i)
    if (!(r.time[i] > r.time[i - 1]))
      throw InputError(r.source + ":" + std::to_string(i < r.line.size() ? r.line[i] : i + 1) +
                       ": time does not increase");
}

LabMapping mapping_from_header(const std::string& csv_path) {
  const Table table = open_table(csv_path, CsvFormat{});
  const Layout& h = table.layout;
  LabMapping m;
  m.csv_file = csv_path;
  bool has_time = false, has_stress = false, has_strain = false;
  for (const auto& raw : h.names) {
    std::string base, unit;
    const auto open = raw.find_last_of("([");
    if (open != std::string::npos && open > 0 && (raw.back() == ')' || raw.back() == ']')) {
      base = trim(raw.substr(0, open));
      unit = unit_from_cell(raw.substr(open));
    } else if (const auto u = raw.rfind('_'); u != std::string::npos) {
      base = raw.substr(0, u);
      unit = raw.substr(u + 1);
    } else {
      continue;
    }
    ColumnMapping c;
    c.column = raw;
    c.unit = unit;
    bool* seen = nullptr;
    std::optional<ColumnMapping>* opt = nullptr;
    if (base == "time") {
      m.time = c;
      seen = &has_time;
    } else if (base == "axial_stress") {
      m.axial_stress = c;
      seen = &has_stress;
    } else if (base == "axial_strain") {
      m.axial_strain = c;
      seen = &has_strain;
    } else if (base == "lateral_strain")
      opt = &m.lateral_strain;
    else if (base == "confining_stress")
      opt = &m.confining_stress;
    else if (base == "temperature")
      opt = &m.temperature;
    else
      continue;
    if ((seen && *seen) || (opt && opt->has_value()))
      throw InputError(csv_path + ":" + std::to_string(h.header_line) + ": two columns for '" +
                       base + "' (give a mapping TOML instead)");
    if (seen) *seen = true;
    if (opt) *opt = c;
  }
  std::string missing;
  if (!has_time) missing += " time_<unit>";
  if (!has_stress) missing += " axial_stress_<unit>";
  if (!has_strain) missing += " axial_strain_<unit>";
  if (!missing.empty())
    throw InputError(csv_path + ":" + std::to_string(h.header_line) +
                     ": header lacks conventional column(s)" + missing +
                     " (give a mapping TOML instead)");
  return m;
}

}  // namespace creepdem::models
