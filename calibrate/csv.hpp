#pragma once
// Small CSV helpers shared by traces and sweeps.
#include <string>

namespace creepdem::calibrate {

// Writes to path + ".tmp" and renames, so a reader never sees half a file.
void write_text_atomically(const std::string& path, const std::string& text);
// Column header "name_unit" (unit suffixes only in headers); "name" when dimensionless.
std::string header_with_unit(const std::string& name, const std::string& unit);
std::string csv_field(const std::string& s);  // quoted when needed
std::string csv_number(double v);             // %.17g, exact round trip

}  // namespace creepdem::calibrate
