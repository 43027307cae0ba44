#include "models/lab/units.hpp"

#include <utility>
#include <vector>

#include "models/errors.hpp"

namespace creepdem::models {

namespace {
using Table = std::vector<std::pair<std::string, double>>;
const Table& table(Quantity q) {
  static const Table time{{"s", 1.0}, {"sec", 1.0}, {"min", 60.0}, {"h", 3600.0},
                          {"hours", 3600.0}, {"hour", 3600.0}};
  static const Table stress{{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
  static const Table strain{{"absolute", 1.0}, {"-", 1.0}, {"%", 1e-2}, {"percent", 1e-2},
                            {"pct", 1e-2}, {"microstrain", 1e-6}, {"ustrain", 1e-6}};
  static const Table temperature{{"K", 1.0}, {"C", 1.0}, {"degC", 1.0}};
  switch (q) {
    case Quantity::time: return time;
    case Quantity::stress: return stress;
    case Quantity::strain: return strain;
    case Quantity::temperature: return temperature;
  }
  return time;
}
}  // namespace

const char* to_string(Quantity q) {
  switch (q) {
    case Quantity::time: return "time";
    case Quantity::stress: return "stress";
    case Quantity::strain: return "strain";
    case Quantity::temperature: return "temperature";
  }
  return "?";
}

double unit_factor(Quantity q, const std::string& unit) {
  std::string known;
  for (const auto& [name, f] : table(q)) {
    if (name == unit) return f;
    known += (known.empty() ? "" : ", ") + name;
  }
  throw InputError(std::string("unknown ") + to_string(q) + " unit '" + unit + "' (known: " +
                   known + ")");
}

double to_kelvin(double value, const std::string& unit) {
  if (unit == "K") return value;
  if (unit == "C" || unit == "degC") return value + 273.15;
  (void)unit_factor(Quantity::temperature, unit);  // throws with the list of known units
  return value;
}

}  // namespace creepdem::models
