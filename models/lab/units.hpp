#pragma once
// Unit names accepted in lab mapping files and CSV headers, and their factor to SI.
// time: s, min, h (hours), d (days); stress: Pa, kPa, MPa, GPa, N/mm2; strain: absolute (-,
// mm/mm), %, microstrain (ustrain, µε, µm/m); temperature: K, C (degC, °C;
// offset, handled by to_kelvin).
#include <string>

namespace creepdem::models {

enum class Quantity { time, stress, strain, temperature };

[[nodiscard]] const char* to_string(Quantity q);
// Multiplicative factor to SI; throws InputError "unknown <quantity> unit 'x' (known: ...)".
[[nodiscard]] double unit_factor(Quantity q, const std::string& unit);
// The unit written in a unit-row cell: "[h]", "(MPa)", " % " -> "h", "MPa", "%".
[[nodiscard]] std::string unit_from_cell(const std::string& cell);
// Absolute temperature [K] from a value in the given unit (K or C).
[[nodiscard]] double to_kelvin(double value, const std::string& unit);

}  // namespace creepdem::models
