#pragma once
// Unit names accepted in lab mapping files and CSV headers, and their factor to SI.
// time: s, min, h (hours); stress: Pa, kPa, MPa, GPa; strain: absolute (-), %, microstrain;
// temperature: K, C (offset, handled by to_si_temperature).
#include <string>

namespace creepdem::models {

enum class Quantity { time, stress, strain, temperature };

[[nodiscard]] const char* to_string(Quantity q);
// Multiplicative factor to SI; throws InputError "unknown <quantity> unit 'x' (known: ...)".
[[nodiscard]] double unit_factor(Quantity q, const std::string& unit);
// Absolute temperature [K] from a value in the given unit (K or C).
[[nodiscard]] double to_kelvin(double value, const std::string& unit);

}  // namespace creepdem::models
