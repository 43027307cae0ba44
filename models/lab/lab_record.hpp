#pragma once
// A lab creep test after mapping: SI units, compression positive, time strictly increasing.
// Read from CSV with a column/unit mapping (lab_mapping.hpp) or header conventions.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace creepdem::models {

// What to do with rows that share a timestamp with the previous row.
// Exact duplicates (all mapped values equal) are always dropped (kept once).
enum class DuplicatePolicy {
  error,  // conflicting values at one timestamp: error naming both lines
  mean,   // replace the group by the mean of its rows
};

struct ColumnMapping {
  std::string column;  // header name in the CSV
  std::string unit;    // see units.hpp
  bool negate = false; // flip sign (e.g. a logger reporting extension positive)
};

struct SegmentationSettings {
  double window = 0.0;               // [s] local-regression window for dsigma/dt; 0 = auto
  double hold_rate_threshold = 0.0;  // [Pa/s] |dsigma/dt| below this = hold; 0 = auto
  double min_hold_duration = 0.0;    // [s] shorter holds are pauses inside ramps; 0 = auto
  double rate_window_fraction = 0.1; // strain-rate regression window / hold duration
  double creep_level_fraction = 0.08; // creep hold if level - baseline > this * range

  [[nodiscard]] std::vector<std::string> validate() const;
};

struct LabMapping {
  std::string csv_file;      // resolved path (relative paths are relative to the TOML file)
  std::string description;
  std::string mapping_file;  // the TOML it came from, or "" for header conventions
  ColumnMapping time, axial_stress, axial_strain;
  std::optional<ColumnMapping> lateral_strain, confining_stress, temperature;
  bool compression_positive = true;  // false: negate all stresses and strains
  DuplicatePolicy duplicates = DuplicatePolicy::error;
  SegmentationSettings segmentation;
};

struct LabRecord {
  std::string source;                    // CSV path
  std::vector<double> time;              // [s]
  std::vector<double> axial_stress;      // [Pa]
  std::vector<double> axial_strain;      // [-]
  std::vector<double> lateral_strain;    // [-], empty if absent
  std::vector<double> confining_stress;  // [Pa], empty if absent
  std::vector<double> temperature;       // [K], empty if absent
  std::vector<std::size_t> line;         // CSV line number of each row (1-based, header = 1)
  std::size_t dropped_duplicates = 0;    // exact duplicate rows removed
  std::size_t merged_conflicts = 0;      // conflicting groups averaged (policy mean)

  [[nodiscard]] std::size_t size() const noexcept { return time.size(); }
  [[nodiscard]] bool has_confining() const noexcept { return !confining_stress.empty(); }
  // sigma1 - sigma3 when the confining stress is present, else sigma1 [Pa].
  [[nodiscard]] std::vector<double> deviator() const;
};

// Reads and maps the CSV. Errors (InputError) name file, line and column: missing column,
// non-numeric or NaN value, non-monotonic time, conflicting duplicates, unknown unit.
[[nodiscard]] LabRecord read_lab_csv(const std::string& path, const LabMapping& mapping);

// Mapping from header conventions when no TOML is given: columns named
//   time_<u>, axial_stress_<u>, axial_strain_<u>, lateral_strain_<u>, confining_stress_<u>,
//   temperature_<u>      or the same names with the unit in parentheses: "time (h)".
[[nodiscard]] LabMapping mapping_from_header(const std::string& csv_path);

// Mapping from a TOML file (schema in docs/models.md); toml++ is used only in toml_input.cpp.
[[nodiscard]] LabMapping read_lab_mapping(const std::string& toml_path);

}  // namespace creepdem::models
