#pragma once
// Small CSV and JSON text helpers shared by the cache, traces, sweeps and the CLIs.
#include <string>

namespace creepdem::calibrate {

// Writes to path + ".tmp" and renames, so a reader never sees half a file.
void write_text_atomically(const std::string& path, const std::string& text);
// Column header "name_unit" (unit suffixes only in headers); "name" when dimensionless.
std::string header_with_unit(const std::string& name, const std::string& unit);
std::string csv_field(const std::string& s);  // quoted when needed
std::string csv_number(double v);             // %.17g, exact round trip
// The body of a JSON string (RFC 8259 section 7): quote, backslash and control characters escaped.
std::string json_escape(const std::string& s);

}  // namespace creepdem::calibrate
