#pragma once
// A lab creep test after mapping: SI units, compression positive, time strictly increasing.
// Read from CSV with a column/unit mapping (lab_mapping.hpp) or header conventions.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace creepdem::models {

// What to do with rows that share a timestamp with the previous row.
// Exact duplicates (all mapped values equal) are always dropped (kept once).
enum class DuplicatePolicy {
  error,  // conflicting values at one timestamp: error naming both lines
  mean,   // replace the group by the mean of its rows
};

struct ColumnMapping {
  std::string column;   // header name in the CSV ("" when picked by index alone)
  std::string unit;     // see units.hpp; "" = read it from the unit row
  bool negate = false;  // flip sign (e.g. a logger reporting extension positive)
  int occurrence = 0;   // 1-based among columns of the same name; 0 = the name must be unique
  int index = 0;        // 1-based column number; 0 = find the column by name
  std::string format;   // date columns only: e.g. "DD.MM.YYYY", "MM/DD/YYYY", "YYYY-MM-DD"
};

// How the text is laid out. Rows are file line numbers (1-based, as in every error message).
struct CsvFormat {
  char delimiter = 0;          // ',', ';' or '\t'; 0 = detect (must be unambiguous)
  char decimal = 0;            // '.' or ','; 0 = detect (',' only if no value has a '.')
  std::size_t header_row = 0;  // line of the column names; 0 = first non-comment line
  std::size_t unit_row = 0;    // line of the units ("[h]", "(MPa)", "%"); 0 = none
  std::size_t data_row = 0;    // first data line; 0 = the line after the header rows
};

struct SegmentationSettings {
  double window = 0.0;                 // [s] local-regression window for dsigma/dt; 0 = auto
  double hold_rate_threshold = 0.0;    // [Pa/s] |dsigma/dt| below this = hold; 0 = auto
  double min_hold_duration = 0.0;      // [s] shorter holds are pauses inside ramps; 0 = auto
  double rate_window_fraction = 0.1;   // strain-rate regression window / hold duration
  double creep_level_fraction = 0.08;  // creep hold if level - baseline > this * range

  [[nodiscard]] std::vector<std::string> validate() const;
};

struct LabMapping {
  std::string csv_file;  // resolved path (relative paths are relative to the TOML file)
  std::string description;
  std::string mapping_file;  // the TOML it came from, or "" for header conventions
  ColumnMapping time, axial_stress, axial_strain;
  std::optional<ColumnMapping> lateral_strain, confining_stress, temperature;
  // Time from a date and a time-of-day column (H:MM[:SS[.f]] with optional AM/PM) instead of
  // `time`: seconds since the first data row, local clock without daylight-saving changes.
  std::optional<ColumnMapping> date, clock;
  CsvFormat format;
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
  // Specimen block above the table (key, value), e.g. ("Height", "100 mm"), in file order.
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string dialect;  // how the file was read, e.g. "';'-separated, ..."

  [[nodiscard]] std::size_t size() const noexcept { return time.size(); }
  [[nodiscard]] bool has_confining() const noexcept { return !confining_stress.empty(); }
  // sigma1 - sigma3 when the confining stress is present, else sigma1 [Pa].
  [[nodiscard]] std::vector<double> deviator() const;
};

// Reads and maps the CSV. Errors (InputError) name file, line and column: missing or ambiguous
// column, two roles on one column, a row whose field count differs from the header's,
// non-numeric, non-finite or implausible value (kPlausible below), non-monotonic time,
// conflicting duplicates, unknown unit, mixed or undeclared-but-ambiguous dialect.
[[nodiscard]] LabRecord read_lab_csv(const std::string& path, const LabMapping& mapping);

// Plausibility limits of the mapped values in SI (a value outside is an input error: a wrong
// unit, a corrupted cell, or a time axis with an offset that leaves no resolution).
struct PlausibleRange {
  double time = 1e10;         // [s] |t| (317 years; Unix times in seconds pass)
  double stress = 1e10;       // [Pa] |sigma|
  double strain = 10.0;       // [-] |eps| (1000 %)
  double temperature = 2000;  // [K] upper; the lower limit is 0 K (exclusive)
};
inline constexpr PlausibleRange kPlausible{};

// The checks read_lab_csv makes, for records built in code or read by other readers: equal
// column lengths, finite values inside kPlausible, strictly increasing time. Throws InputError
// naming the source, the row's line and the quantity.
void require_plausible(const LabRecord& record);

// Mapping from header conventions when no TOML is given: columns named
//   time_<u>, axial_stress_<u>, axial_strain_<u>, lateral_strain_<u>, confining_stress_<u>,
//   temperature_<u>      or the same names with the unit in parentheses or brackets:
//   "time (h)", "time [h]". Delimiter and decimal separator are detected as for a mapping.
[[nodiscard]] LabMapping mapping_from_header(const std::string& csv_path);

// Mapping from a TOML file (schema in docs/models.md); toml++ is used only in toml_input.cpp.
[[nodiscard]] LabMapping read_lab_mapping(const std::string& toml_path);

}  // namespace creepdem::models
