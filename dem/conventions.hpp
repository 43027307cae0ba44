#pragma once
// creepdem conventions, stated once for the whole code base.
//
// Units: SI inside every library (m, kg, s, N, Pa, rad, K, J). Unit suffixes appear only at
// the boundaries (TOML keys, CSV headers, CLI flags, report labels).
// Geometry: 2D disks of unit thickness t = 1 m (as PFC2D): mass = rho*pi*R^2*1 m,
// inertia = 0.5*m*R^2. Spin and moments are counter-clockwise positive.
// Contacts (docs/physics.md section 0): unit normal n points from ball 1 to ball 2, tangent
// t = (-n_y, n_x); gap g = |x2-x1| - R1 - R2 (negative = overlap); normal force F_n is
// COMPRESSION POSITIVE and acts on ball 2 along +n; shear force F_s is a scalar along t acting
// on ball 2; ball 1 receives the opposite force and the opposite contact moment.
// Reported stresses and strains are COMPRESSION POSITIVE (rock mechanics).
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepdem::dem {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kThickness = 1.0;  // [m] out-of-plane thickness of every disk

// Input or environment problem (bad parameter, malformed file). Messages name the source,
// the key or line, the value and the violated constraint.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A value as it appears in messages (10 significant digits).
inline std::string format_value(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Joins validation messages into one InputError (thrown only when there are any).
inline void throw_if_invalid(const std::string& what, const std::vector<std::string>& errors) {
  if (errors.empty()) return;
  std::string msg = what + ": " + std::to_string(errors.size()) + " invalid value(s)";
  for (const auto& e : errors) msg += "\n  - " + e;
  throw InputError(msg);
}

}  // namespace creepdem::dem
