#pragma once
// Generator of lab-like creep records and of the files a lab would export from them, for the
// robustness corpus and the reader fuzz tests. Independent of models::run_virtual_lab: times
// are chosen here (fixed logging interval with optional extra ramp sampling, jitter, gaps),
// the model is integrated at exactly those times (models::simulate), and noise, outliers and
// the file dialect (separator, decimal comma, BOM, CRLF, units, sign, lab header layout) are
// applied on export. Header-only so both test areas can use it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "models/creep_model.hpp"
#include "models/lab/lab_record.hpp"
#include "models/piecewise_linear.hpp"
#include "models/random.hpp"
#include "models/simulate.hpp"

namespace creepdem::testing {

// Stress steps from 0 at `ramp_rate`, each held for `hold` seconds.
inline models::PiecewiseLinear step_history(const std::vector<double>& levels, double hold,
                                            double ramp_rate) {
  std::vector<double> t{0.0}, v{0.0};
  for (double s : levels) {
    t.push_back(t.back() + std::abs(s - v.back()) / ramp_rate);
    v.push_back(s);
    t.push_back(t.back() + hold);
    v.push_back(s);
  }
  return {t, v};
}

struct Sampling {
  double interval = 60.0;      // [s] logger interval
  double ramp_interval = 0.0;  // [s] extra samples on ramps; 0 = none (logger interval only)
  double jitter = 0.0;         // fraction of the interval, uniform +-
  double gap_start = 0.0, gap_length = 0.0;  // [s] no samples in [gap_start, +gap_length)
  double white_noise = 0.0;                  // [-] strain
  double stress_noise = 0.0;                 // [Pa]
  std::size_t outliers = 0;  // strain spikes of 50 x white noise (or 1e-4) at random rows
  std::uint64_t seed = 1;
};

struct Generated {
  models::LabRecord record;   // the "measured" record, SI, compression positive
  std::vector<double> truth;  // noise-free model strain at the record times
  std::vector<std::size_t> outlier_rows;
};

inline Generated generate(const models::CreepModel& model, const std::vector<double>& params,
                          const models::LoadHistory& history, const Sampling& s) {
  models::Rng rng(s.seed);
  const double t1 = history.stress.end_time();
  std::vector<double> times;
  for (double k = 0.0;; k += 1.0) {
    double t = k * s.interval;
    if (t > t1) break;
    if (k > 0 && s.jitter > 0) t += s.jitter * s.interval * (2.0 * rng.uniform() - 1.0);
    if (t >= s.gap_start && t < s.gap_start + s.gap_length) continue;
    times.push_back(std::clamp(t, 0.0, t1));
  }
  if (s.ramp_interval > 0.0) {
    const auto& bt = history.stress.times();
    const auto& bv = history.stress.values();
    for (std::size_t i = 0; i + 1 < bt.size(); ++i)
      if (bv[i + 1] != bv[i])
        for (double t = bt[i]; t <= bt[i + 1]; t += s.ramp_interval) times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  const models::SimulationResult r = models::simulate(model, params, history, times, {});
  Generated g;
  g.record.source = "generated";
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    g.record.time.push_back(r.times[k]);
    g.record.axial_stress.push_back(r.stress[k] + s.stress_noise * rng.normal());
    g.record.axial_strain.push_back(r.strain[k] + s.white_noise * rng.normal());
    g.record.line.push_back(k + 2);
    g.truth.push_back(r.strain[k]);
  }
  for (std::size_t o = 0; o < s.outliers; ++o) {
    const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(g.truth.size()));
    const std::size_t row = std::min(i, g.truth.size() - 1);
    g.record.axial_strain[row] += std::max(50.0 * s.white_noise, 1e-4);
    g.outlier_rows.push_back(row);
  }
  return g;
}

// How the file is written.
struct Export {
  char delimiter = ',';
  char decimal = '.';
  bool bom = false, crlf = false;
  std::string time_unit = "s";      // s, min, h, d
  std::string stress_unit = "MPa";  // Pa, kPa, MPa
  std::string strain_unit = "%";    // %, microstrain, absolute
  bool extension_positive = false;  // the file's sign convention (compression negative)
  std::string temperature_unit;     // "" = no temperature column; "C" or "K"
  bool lab_layout = false;      // metadata block, 3 header rows (German, English, units), the time
                                // column twice (h and d), cell and room temperature, date + AM/PM
  bool declare_decimal = true;  // write [table] decimal into the mapping (else auto)
};

inline double unit_factor(const std::string& u) {
  if (u == "min") return 60.0;
  if (u == "h") return 3600.0;
  if (u == "d") return 86400.0;
  if (u == "kPa") return 1e3;
  if (u == "MPa") return 1e6;
  if (u == "%") return 1e-2;
  if (u == "microstrain") return 1e-6;
  return 1.0;
}

inline std::string cell(double v, char decimal) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  std::string s = buf;
  if (decimal == ',') std::replace(s.begin(), s.end(), '.', ',');
  return s;
}

// Date and 12-hour clock of `seconds` after 2024-02-28 11:00:00 (crosses a leap day, noon and
// midnight within two days).
inline void date_clock(double seconds, std::string& date, std::string& clock) {
  static const int mdays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const double total = 11 * 3600.0 + seconds;
  long day = static_cast<long>(std::floor(total / 86400.0));
  double sod = total - 86400.0 * static_cast<double>(day);
  int y = 2024, m = 2, d = 28;
  for (long k = 0; k < day; ++k)
    if (++d > mdays[m - 1]) {
      d = 1;
      if (++m > 12) {
        m = 1;
        ++y;
      }
    }
  const long isec = static_cast<long>(std::floor(sod));
  const double frac = sod - static_cast<double>(isec);
  const long h = isec / 3600, mi = isec / 60 % 60, se = isec % 60;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%02d/%02d/%04d", m, d, y);  // MM/DD/YYYY
  date = buf;
  const long h12 = h % 12 == 0 ? 12 : h % 12;
  char ms[8] = "";
  if (frac > 0) std::snprintf(ms, sizeof ms, ".%03ld", std::min(999L, std::lround(frac * 1000)));
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld%s %s", h12, mi, se, ms, h < 12 ? "AM" : "PM");
  clock = buf;
}

inline std::string write_csv(const models::LabRecord& r, const Export& e,
                             double room_temperature_c = 21.0) {
  std::ostringstream o;
  const std::string nl = e.crlf ? "\r\n" : "\n";
  const char d = e.delimiter;
  if (e.bom) o << "\xEF\xBB\xBF";
  const double sign = e.extension_positive ? -1.0 : 1.0;
  const bool temp = !e.temperature_unit.empty() && !r.temperature.empty();
  const auto temp_out = [&](double k) { return e.temperature_unit == "C" ? k - 273.15 : k; };
  if (!e.lab_layout) {
    o << "time_" << e.time_unit << d << "axial_stress_" << e.stress_unit << d << "axial_strain_"
      << e.strain_unit;
    if (temp) o << d << "temperature_" << e.temperature_unit;
    o << nl;
    for (std::size_t i = 0; i < r.size(); ++i) {
      o << cell(r.time[i] / unit_factor(e.time_unit), e.decimal) << d
        << cell(sign * r.axial_stress[i] / unit_factor(e.stress_unit), e.decimal) << d
        << cell(sign * r.axial_strain[i] / unit_factor(e.strain_unit), e.decimal);
      if (temp) o << d << cell(temp_out(r.temperature[i]), e.decimal);
      o << nl;
    }
    return o.str();
  }
  // Lab export: metadata, a German name row, an English name row, a unit row, then data.
  const std::string tu = e.temperature_unit.empty() ? "C" : e.temperature_unit;
  const std::string deg = tu == "C" ? "[\u00b0C]" : "[K]";
  o << "Pr\u00fcfbericht Kriechversuch" << nl;
  o << "Height" << d << cell(100.0, e.decimal) << d << "mm" << nl;
  o << "Diameter" << d << cell(50.0, e.decimal) << d << "mm" << nl;
  o << "Density" << d << cell(2.65, e.decimal) << d << "g/cm3" << nl;
  o << "Operator: A. Smith" << nl << nl;
  o << "Datum" << d << "Uhrzeit" << d << "Zeit" << d << "Zeit" << d << "Spannung" << d << "Dehnung"
    << d << "Temperatur" << d << "Temperatur" << nl;
  o << "Date" << d << "Time" << d << "time" << d << "time" << d << "stress" << d << "strain" << d
    << "T" << d << "T" << nl;
  o << "" << d << "" << d << "[" << e.time_unit << "]" << d << "[d]" << d << "[" << e.stress_unit
    << "]" << d << "[" << (e.strain_unit == "microstrain" ? "\u00b5\u03b5" : e.strain_unit) << "]"
    << d << deg << d << deg << nl;
  for (std::size_t i = 0; i < r.size(); ++i) {
    std::string date, clock;
    date_clock(r.time[i], date, clock);
    const double cell_t = r.temperature.empty() ? 293.15 : r.temperature[i];
    o << date << d << clock << d << cell(r.time[i] / unit_factor(e.time_unit), e.decimal) << d
      << cell(r.time[i] / 86400.0, e.decimal) << d
      << cell(sign * r.axial_stress[i] / unit_factor(e.stress_unit), e.decimal) << d
      << cell(sign * r.axial_strain[i] / unit_factor(e.strain_unit), e.decimal) << d
      << cell(temp_out(cell_t), e.decimal) << d
      << cell(tu == "C" ? room_temperature_c : room_temperature_c + 273.15, e.decimal) << nl;
  }
  return o.str();
}

// Mapping TOML for a file written by write_csv. `by_clock`: time from the date and clock
// columns instead of the numeric time column (lab layout only).
inline std::string write_mapping(const Export& e, const std::string& csv, bool by_clock = false) {
  std::ostringstream m;
  const std::string delim = e.delimiter == '\t' ? "tab" : std::string(1, e.delimiter);
  m << "schema_version = 1\n[source]\ncsv = \"" << csv << "\"\n[table]\ndelimiter = \"" << delim
    << "\"\n";
  if (e.declare_decimal) m << "decimal = \"" << e.decimal << "\"\n";
  if (e.lab_layout) {
    m << "header_row = 8\nunit_row = 9\n";
    if (by_clock)
      m << "[columns.date]\nname = \"Date\"\nformat = \"MM/DD/YYYY\"\n[columns.clock]\nindex = 2\n";
    else
      m << "[columns.time]\nname = \"time\"\noccurrence = 1\n";
    m << "[columns.axial_stress]\nname = \"stress\"\n[columns.axial_strain]\nname = \"strain\"\n";
    if (!e.temperature_unit.empty()) m << "[columns.temperature]\nname = \"T\"\noccurrence = 1\n";
  } else {
    m << "[columns.time]\nname = \"time_" << e.time_unit << "\"\nunit = \"" << e.time_unit
      << "\"\n[columns.axial_stress]\nname = \"axial_stress_" << e.stress_unit << "\"\nunit = \""
      << e.stress_unit << "\"\n[columns.axial_strain]\nname = \"axial_strain_" << e.strain_unit
      << "\"\nunit = \"" << e.strain_unit << "\"\n";
    if (!e.temperature_unit.empty())
      m << "[columns.temperature]\nname = \"temperature_" << e.temperature_unit << "\"\nunit = \""
        << e.temperature_unit << "\"\n";
  }
  m << "[conventions]\ncompression_positive = " << (e.extension_positive ? "false" : "true")
    << "\n";
  return m.str();
}

}  // namespace creepdem::testing
