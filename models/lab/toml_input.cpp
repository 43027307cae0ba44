// The only file that talks to toml++: lab mapping files and stress schedules. Keys carry their
// units (window_h, ramp_rate_MPa_per_s) and are converted to SI here; unknown keys are errors.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <sstream>

#include "models/errors.hpp"
#include "models/lab/lab_record.hpp"
#include "models/lab/schedule.hpp"

namespace creepdem::models {

namespace {

toml::table parse(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": file not found");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(m.str());
  }
}

// ":<line>: " of a node (line 1 for the document root, whose source has no line).
std::string at(const toml::node& n) {
  std::string s(":");
  s += std::to_string(std::max<std::uint32_t>(1, n.source().begin.line));
  s += ": ";
  return s;
}

void check_keys(const toml::table& t, const std::set<std::string>& allowed, const std::string& path,
                const std::string& where) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(path + ":" + std::to_string(k.source().begin.line) + ": unknown key '" +
                       key + "' in " + where + " (allowed: " + list + ")");
    }
  }
}

std::optional<double> number(const toml::table& t, const std::string& key,
                             const std::string& path) {
  const auto* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  if (const auto v = n->value<double>(); v && (n->is_integer() || n->is_floating_point())) {
    if (!std::isfinite(*v)) throw InputError(path + at(*n) + "key '" + key + "' must be finite");
    return *v;
  }
  throw InputError(path + ":" + std::to_string(n->source().begin.line) + ": key '" + key +
                   "' must be a number");
}

std::string text(const toml::table& t, const std::string& key, const std::string& path,
                 bool required) {
  const auto* n = t.get(key);
  if (n == nullptr) {
    if (required) throw InputError(path + at(t) + "missing key '" + key + "'");
    return {};
  }
  if (const auto v = n->value<std::string>()) return *v;
  throw InputError(path + ":" + std::to_string(n->source().begin.line) + ": key '" + key +
                   "' must be a string");
}

bool boolean(const toml::table& t, const std::string& key, const std::string& path, bool dflt) {
  const auto* n = t.get(key);
  if (n == nullptr) return dflt;
  if (const auto v = n->value<bool>()) return *v;
  throw InputError(path + ":" + std::to_string(n->source().begin.line) + ": key '" + key +
                   "' must be true or false");
}

const toml::table* subtable(const toml::table& t, const std::string& key, const std::string& path) {
  const auto* n = t.get(key);
  if (n == nullptr) return nullptr;
  if (const auto* tt = n->as_table()) return tt;
  throw InputError(path + ":" + std::to_string(n->source().begin.line) + ": '" + key +
                   "' must be a table");
}

void check_schema(const toml::table& t, const std::string& path) {
  const auto v = number(t, "schema_version", path);
  if (!v || *v != 1.0) throw InputError(path + at(t) + "schema_version = 1 is required");
}

// Reads one of two alternative keys in different units, e.g. window_s / window_h.
double either(const toml::table& t, const std::string& key_a, double f_a, const std::string& key_b,
              double f_b, const std::string& path) {
  const auto a = number(t, key_a, path);
  const auto b = number(t, key_b, path);
  if (a && b)
    throw InputError(path + at(t) + "give only one of '" + key_a + "' and '" + key_b + "'");
  if (a) return *a * f_a;
  if (b) return *b * f_b;
  return 0.0;
}

std::string line_of(const toml::node& n) {
  return std::to_string(std::max<std::uint32_t>(1, n.source().begin.line));
}

// A 1-based position key (occurrence, index, header_row, ...): a positive integer.
int position(const toml::table& t, const std::string& key, const std::string& path) {
  const auto* n = t.get(key);
  if (n == nullptr) return 0;
  const auto v = n->value<std::int64_t>();
  if (!n->is_integer() || !v || *v < 1 || *v > 100000000)
    throw InputError(path + ":" + line_of(*n) + ": key '" + key +
                     "' must be a positive integer (1-based)");
  return static_cast<int>(*v);
}

// A column by name (and occurrence) or by index. The unit may come from the table's unit row
// ([table] unit_row) instead of the mapping; date columns carry a format and no unit.
ColumnMapping column(const toml::table& cols, const std::string& role, const std::string& path,
                     bool required, bool& present) {
  const toml::table* c = subtable(cols, role, path);
  present = c != nullptr;
  if (!c) {
    if (required)
      throw InputError(path + ":" + line_of(cols) + ": missing table [columns." + role + "]");
    return {};
  }
  const bool is_date = role == "date", is_clock = role == "clock";
  const std::string where = "[columns." + role + "]";
  if (is_date)
    check_keys(*c, {"name", "occurrence", "index", "format"}, path, where);
  else if (is_clock)
    check_keys(*c, {"name", "occurrence", "index"}, path, where);
  else
    check_keys(*c, {"name", "unit", "negate", "occurrence", "index"}, path, where);
  ColumnMapping m;
  m.column = text(*c, "name", path, false);
  m.occurrence = position(*c, "occurrence", path);
  m.index = position(*c, "index", path);
  if (!is_date && !is_clock) {
    m.unit = text(*c, "unit", path, false);
    m.negate = boolean(*c, "negate", path, false);
  }
  if (is_date) m.format = text(*c, "format", path, true);
  if (m.column.empty() && m.index == 0)
    throw InputError(path + ":" + line_of(*c) + ": " + where + " needs name or index");
  if (m.index > 0 && m.occurrence > 0)
    throw InputError(path + ":" + line_of(*c) + ": " + where +
                     " gives index and occurrence; give one");
  return m;
}

char separator(const toml::table& t, const std::string& key, const std::string& path,
               const std::vector<std::pair<std::string, char>>& allowed) {
  const std::string v = text(t, key, path, false);
  if (v.empty()) return 0;
  std::string list;
  for (const auto& [name, c] : allowed) {
    if (v == name) return c;
    list += (list.empty() ? "\"" : ", \"") + name + "\"";
  }
  throw InputError(path + ":" + line_of(*t.get(key)) + ": [table] " + key + " = \"" + v +
                   "\" must be one of " + list);
}

}  // namespace

LabMapping read_lab_mapping(const std::string& toml_path) {
  const toml::table t = parse(toml_path);
  check_keys(
      t,
      {"schema_version", "source", "table", "columns", "conventions", "duplicates", "segmentation"},
      toml_path, "the top level");
  check_schema(t, toml_path);
  LabMapping m;
  m.mapping_file = toml_path;
  if (const auto* s = subtable(t, "source", toml_path)) {
    check_keys(*s, {"csv", "description", "citation"}, toml_path, "[source]");
    const std::string csv = text(*s, "csv", toml_path, false);
    if (!csv.empty()) {
      const std::filesystem::path p(csv);
      m.csv_file =
          p.is_absolute()
              ? csv
              : (std::filesystem::path(toml_path).parent_path() / p).lexically_normal().string();
    }
    m.description = text(*s, "description", toml_path, false);
  }
  if (const auto* tb = subtable(t, "table", toml_path)) {
    check_keys(*tb, {"delimiter", "decimal", "header_row", "unit_row", "data_row"}, toml_path,
               "[table]");
    auto& f = m.format;
    f.delimiter = separator(*tb, "delimiter", toml_path,
                            {{"auto", 0}, {",", ','}, {";", ';'}, {"tab", '\t'}, {"\t", '\t'}});
    f.decimal = separator(*tb, "decimal", toml_path, {{"auto", 0}, {".", '.'}, {",", ','}});
    if (f.delimiter != 0 && f.delimiter == f.decimal)
      throw InputError(toml_path + ":" + line_of(*tb) +
                       ": [table] delimiter and decimal are the same character");
    f.header_row = static_cast<std::size_t>(position(*tb, "header_row", toml_path));
    f.unit_row = static_cast<std::size_t>(position(*tb, "unit_row", toml_path));
    f.data_row = static_cast<std::size_t>(position(*tb, "data_row", toml_path));
    if (f.unit_row > 0 && f.unit_row == f.header_row)
      throw InputError(toml_path + ":" + line_of(*tb) +
                       ": [table] unit_row and header_row are the same line");
  }
  const toml::table* cols = subtable(t, "columns", toml_path);
  if (!cols) throw InputError(toml_path + ":1: missing table [columns]");
  check_keys(*cols,
             {"time", "date", "clock", "axial_stress", "axial_strain", "lateral_strain",
              "confining_stress", "temperature"},
             toml_path, "[columns]");
  bool present = false;
  if (auto c = column(*cols, "date", toml_path, false, present); present) m.date = c;
  if (auto c = column(*cols, "clock", toml_path, false, present); present) m.clock = c;
  const bool by_date = m.date || m.clock;
  if (by_date && (!m.date || !m.clock))
    throw InputError(toml_path + ":" + line_of(*cols) +
                     ": [columns.date] and [columns.clock] go together");
  m.time = column(*cols, "time", toml_path, !by_date, present);
  if (by_date && present)
    throw InputError(toml_path + ":" + line_of(*cols) +
                     ": give [columns.time] or [columns.date] + [columns.clock], not both");
  m.axial_stress = column(*cols, "axial_stress", toml_path, true, present);
  m.axial_strain = column(*cols, "axial_strain", toml_path, true, present);
  if (auto c = column(*cols, "lateral_strain", toml_path, false, present); present)
    m.lateral_strain = c;
  if (auto c = column(*cols, "confining_stress", toml_path, false, present); present)
    m.confining_stress = c;
  if (auto c = column(*cols, "temperature", toml_path, false, present); present) m.temperature = c;
  if (const auto* c = subtable(t, "conventions", toml_path)) {
    check_keys(*c, {"compression_positive"}, toml_path, "[conventions]");
    m.compression_positive = boolean(*c, "compression_positive", toml_path, true);
  }
  if (const auto* d = subtable(t, "duplicates", toml_path)) {
    check_keys(*d, {"conflicting"}, toml_path, "[duplicates]");
    const std::string p = text(*d, "conflicting", toml_path, false);
    if (p == "error" || p.empty())
      m.duplicates = DuplicatePolicy::error;
    else if (p == "mean")
      m.duplicates = DuplicatePolicy::mean;
    else
      throw InputError(toml_path + at(*d) + "[duplicates] conflicting = '" + p +
                       "' must be \"error\" or \"mean\"");
  }
  if (const auto* s = subtable(t, "segmentation", toml_path)) {
    check_keys(
        *s,
        {"window_s", "window_h", "hold_rate_threshold_MPa_per_s", "hold_rate_threshold_MPa_per_h",
         "min_hold_s", "min_hold_h", "rate_window_fraction", "creep_level_fraction"},
        toml_path, "[segmentation]");
    auto& g = m.segmentation;
    g.window = either(*s, "window_s", 1.0, "window_h", 3600.0, toml_path);
    g.hold_rate_threshold = either(*s, "hold_rate_threshold_MPa_per_s", 1e6,
                                   "hold_rate_threshold_MPa_per_h", 1e6 / 3600.0, toml_path);
    g.min_hold_duration = either(*s, "min_hold_s", 1.0, "min_hold_h", 3600.0, toml_path);
    if (auto v = number(*s, "rate_window_fraction", toml_path)) g.rate_window_fraction = *v;
    if (auto v = number(*s, "creep_level_fraction", toml_path)) g.creep_level_fraction = *v;
    const auto e = g.validate();
    if (!e.empty()) {
      std::string msg = toml_path + at(*s) + "invalid [segmentation]:";
      for (const auto& x : e) msg += "\n  " + x;
      throw InputError(msg);
    }
  }
  return m;
}

StressSchedule read_schedule(const std::string& toml_path) {
  const toml::table t = parse(toml_path);
  check_keys(t, {"schema_version", "schedule"}, toml_path, "the top level");
  check_schema(t, toml_path);
  const toml::table* s = subtable(t, "schedule", toml_path);
  if (!s) throw InputError(toml_path + ": missing table [schedule]");
  check_keys(*s,
             {"name", "description", "source", "ramp_rate_MPa_per_s", "initial_stress_MPa",
              "total_duration_h", "stage"},
             toml_path, "[schedule]");
  StressSchedule sch;
  sch.source_file = toml_path;
  sch.name = text(*s, "name", toml_path, true);
  sch.description = text(*s, "description", toml_path, false);
  const auto rate = number(*s, "ramp_rate_MPa_per_s", toml_path);
  if (!rate) throw InputError(toml_path + ": missing key 'ramp_rate_MPa_per_s'");
  sch.ramp_rate = *rate * 1e6;
  sch.initial_stress = number(*s, "initial_stress_MPa", toml_path).value_or(0.0) * 1e6;
  const auto* stages = s->get("stage") ? s->get("stage")->as_array() : nullptr;
  if (!stages) throw InputError(toml_path + ": missing array [[schedule.stage]]");
  for (const auto& node : *stages) {
    const auto* st = node.as_table();
    if (!st) throw InputError(toml_path + ": [[schedule.stage]] entries must be tables");
    check_keys(*st, {"stress_MPa", "hold_s", "hold_h", "ends_in_failure", "note"}, toml_path,
               "[[schedule.stage]]");
    ScheduleStep step;
    const auto sv = number(*st, "stress_MPa", toml_path);
    if (!sv)
      throw InputError(toml_path + ":" + std::to_string(st->source().begin.line) +
                       ": stage lacks 'stress_MPa'");
    step.stress = *sv * 1e6;
    step.hold = either(*st, "hold_s", 1.0, "hold_h", 3600.0, toml_path);
    step.ends_in_failure = boolean(*st, "ends_in_failure", toml_path, false);
    sch.steps.push_back(step);
  }
  // A stated total is a consistency check on the reconstruction, not an input.
  if (const auto total = number(*s, "total_duration_h", toml_path)) {
    const double have = sch.total_duration() / 3600.0;
    if (std::abs(have - *total) > 0.01 * *total)
      throw InputError(toml_path + ": stages add up to " + std::to_string(have) +
                       " h but total_duration_h = " + std::to_string(*total));
  }
  const auto e = sch.validate();
  if (!e.empty()) {
    std::string msg = toml_path + ": invalid schedule:";
    for (const auto& x : e) msg += "\n  " + x;
    throw InputError(msg);
  }
  return sch;
}

}  // namespace creepdem::models
