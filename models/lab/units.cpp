#include "models/lab/units.hpp"

#include <utility>
#include <vector>

#include "models/errors.hpp"

namespace creepdem::models {

namespace {
using Table = std::vector<std::pair<std::string, double>>;
const Table& table(Quantity q) {
  static const Table time{{"s", 1.0},     {"sec", 1.0},      {"min", 60.0},
                          {"h", 3600.0},  {"hours", 3600.0}, {"hour", 3600.0},
                          {"d", 86400.0}, {"day", 86400.0},  {"days", 86400.0}};
  static const Table stress{{"Pa", 1.0},  {"kPa", 1e3},   {"MPa", 1e6},
                            {"GPa", 1e9}, {"N/mm2", 1e6}, {"N/mm²", 1e6}};
  static const Table strain{{"absolute", 1.0},
                            {"-", 1.0},
                            {"mm/mm", 1.0},
                            {"m/m", 1.0},
                            {"%", 1e-2},
                            {"percent", 1e-2},
                            {"pct", 1e-2},
                            {"microstrain", 1e-6},
                            {"ustrain", 1e-6},
                            {"\u00b5strain", 1e-6},
                            {"\u00b5\u03b5", 1e-6},
                            {"\u03bc\u03b5", 1e-6},
                            {"\u00b5m/m", 1e-6},
                            {"um/m", 1e-6}};
  static const Table temperature{{"K", 1.0}, {"C", 1.0}, {"degC", 1.0}, {"\u00b0C", 1.0}};
  switch (q) {
    case Quantity::time:
      return time;
    case Quantity::stress:
      return stress;
    case Quantity::strain:
      return strain;
    case Quantity::temperature:
      return temperature;
  }
  return time;
}
}  // namespace

const char* to_string(Quantity q) {
  switch (q) {
    case Quantity::time:
      return "time";
    case Quantity::stress:
      return "stress";
    case Quantity::strain:
      return "strain";
    case Quantity::temperature:
      return "temperature";
  }
  return "?";
}

double unit_factor(Quantity q, const std::string& unit) {
  std::string known;
  for (const auto& [name, f] : table(q)) {
    if (name == unit) return f;
    known += (known.empty() ? "" : ", ") + name;
  }
  throw InputError(std::string("unknown ") + to_string(q) + " unit '" + unit +
                   "' (known: " + known + ")");
}

std::string unit_from_cell(const std::string& cell) {
  std::string u = cell;
  const auto trim = [&u] {
    const auto b = u.find_first_not_of(" \t");
    const auto e = u.find_last_not_of(" \t");
    u = b == std::string::npos ? std::string() : u.substr(b, e - b + 1);
  };
  trim();
  if (u.size() >= 2 &&
      ((u.front() == '[' && u.back() == ']') || (u.front() == '(' && u.back() == ')'))) {
    u = u.substr(1, u.size() - 2);
    trim();
  }
  return u;
}

double to_kelvin(double value, const std::string& unit) {
  if (unit == "K") return value;
  if (unit == "C" || unit == "degC" || unit == "\u00b0C") return value + 273.15;
  (void)unit_factor(Quantity::temperature, unit);  // throws with the list of known units
  return value;
}

}  // namespace creepdem::models
