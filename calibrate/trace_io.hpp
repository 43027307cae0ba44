#pragma once
// Reading back a calibration's trace.csv (write_trace_csv): one numeric column per header
// except the two text columns `stage` and `note`. Used by the Python module.
#include <string>
#include <vector>

namespace creepdem::calibrate {

struct TraceTable {
  std::vector<std::string> numeric_names;    // headers as written ("cohesion_Pa", "misfit", ...)
  std::vector<std::vector<double>> numeric;  // numeric[c][row]; an empty field is NaN
  std::vector<std::string> stage, note;      // per row
  [[nodiscard]] std::size_t rows() const noexcept { return stage.size(); }
};

// Parses RFC 4180 CSV (quoted fields with "" and line breaks). Throws std::runtime_error
// naming file, line and column for an unreadable file, a row whose field count differs from
// the header, a missing `stage` or `note` column, or a field that is not a number.
[[nodiscard]] TraceTable read_trace_csv(const std::string& path);
// The same from text; `source` names it in messages.
[[nodiscard]] TraceTable parse_trace_csv(const std::string& text, const std::string& source);

}  // namespace creepdem::calibrate
