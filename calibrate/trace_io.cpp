#include "calibrate/trace_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace creepdem::calibrate {

namespace {

struct Row {
  std::vector<std::string> fields;
  std::size_t line = 0;  // 1-based line where the row starts
};

std::vector<Row> split_csv(const std::string& text, const std::string& source) {
  std::vector<Row> rows;
  Row row;
  std::string field;
  bool quoted = false, any = false;
  std::size_t line = 1;
  row.line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.fields.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        row.fields.push_back(field);
        rows.push_back(row);
      }
      row = Row{};
      field.clear();
      any = false;
      row.line = ++line;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted)
    throw std::runtime_error(source + ":" + std::to_string(row.line) +
                             ": unterminated quoted field");
  if (any || !field.empty()) {
    row.fields.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TraceTable parse_trace_csv(const std::string& text, const std::string& source) {
  const auto rows = split_csv(text, source);
  if (rows.empty()) throw std::runtime_error(source + ": empty file (no header)");
  const auto& header = rows[0].fields;
  long stage_col = -1, note_col = -1;
  TraceTable t;
  std::vector<std::size_t> numeric_cols;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "stage")
      stage_col = static_cast<long>(c);
    else if (header[c] == "note")
      note_col = static_cast<long>(c);
    else {
      t.numeric_names.push_back(header[c]);
      numeric_cols.push_back(c);
    }
  }
  if (stage_col < 0 || note_col < 0)
    throw std::runtime_error(source +
                             ":1: not a calibration trace (no 'stage' and 'note' columns)");
  t.numeric.resize(numeric_cols.size());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r].fields;
    if (f.size() != header.size())
      throw std::runtime_error(source + ":" + std::to_string(rows[r].line) + ": " +
                               std::to_string(f.size()) + " fields, the header has " +
                               std::to_string(header.size()));
    t.stage.push_back(f[static_cast<std::size_t>(stage_col)]);
    t.note.push_back(f[static_cast<std::size_t>(note_col)]);
    for (std::size_t k = 0; k < numeric_cols.size(); ++k) {
      const std::string& s = f[numeric_cols[k]];
      double v = NAN;
      if (!s.empty()) {
        char* end = nullptr;
        errno = 0;
        v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() + s.size())
          throw std::runtime_error(source + ":" + std::to_string(rows[r].line) + ": column '" +
                                   header[numeric_cols[k]] + "' = '" + s + "' is not a number");
      }
      t.numeric[k].push_back(v);
    }
  }
  return t;
}

TraceTable read_trace_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the trace file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_trace_csv(ss.str(), path);
}

}  // namespace creepdem::calibrate
