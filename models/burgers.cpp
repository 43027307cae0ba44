#include "models/burgers.hpp"

#include <cmath>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

BurgersParams BurgersParams::from_vector(const std::vector<double>& v) {
  if (v.size() != 4)
    throw InputError("BurgersParams: expected 4 values, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2], v[3]};
}

std::vector<std::string> BurgersParams::validate() const {
  std::vector<std::string> e;
  const auto check = [&e](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream m;
      m << "burgers." << key << " = " << v << " must be finite and > 0";
      e.push_back(m.str());
    }
  };
  check("maxwell_modulus", maxwell_modulus);
  check("maxwell_viscosity", maxwell_viscosity);
  check("kelvin_modulus", kelvin_modulus);
  check("kelvin_viscosity", kelvin_viscosity);
  return e;
}

std::vector<ParameterSpec> BurgersModel::parameters() const {
  // Bounds are wide on purpose (rock salt to hard rock, lab to geological rates); typical values
  // are of the order found for the Z3 Leine salt test (docs/models.md).
  std::vector<ParameterSpec> s;
  s.push_back({"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10});
  if (dashpot_ == MaxwellDashpot::linear) {
    s.push_back({"maxwell_viscosity", "Pa s", 1e9, 1e22, true, 1e16});
  } else {
    s.push_back({"norton_rate", "1/s", 1e-35, 1.0, true, 1e-12});
    s.push_back({"norton_exponent", "-", 1.0, 10.0, false, 3.0, true});
  }
  s.push_back({"kelvin_modulus", "Pa", 1e7, 1e12, true, 1e10});
  s.push_back({"kelvin_viscosity", "Pa s", 1e7, 1e20, true, 1e14});
  return s;
}

namespace {
struct Unpacked {
  double e_m, e_k, eta_k;
};
Unpacked unpack(MaxwellDashpot d, std::span<const double> p) {
  return d == MaxwellDashpot::linear ? Unpacked{p[0], p[2], p[3]} : Unpacked{p[0], p[3], p[4]};
}
}  // namespace

void BurgersModel::rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
                       std::span<double> ydot) const {
  const Unpacked u = unpack(dashpot_, p);
  const double f = in.viscosity_factor;
  if (dashpot_ == MaxwellDashpot::linear) {
    ydot[0] = in.stress / (p[1] * f);
  } else {
    const double s = in.stress / kReferenceStress;
    ydot[0] = p[1] * std::copysign(std::pow(std::abs(s), p[2]), s) / f;
  }
  ydot[1] = (in.stress - u.e_k * y[1]) / (u.eta_k * f);
}

double BurgersModel::strain(const ModelInput& in, std::span<const double> p,
                            std::span<const double> y) const {
  return in.stress / p[0] + y[0] + y[1];
}

double BurgersModel::strain_rate(const ModelInput& in, std::span<const double> p,
                                 std::span<const double> /*y*/,
                                 std::span<const double> ydot) const {
  return in.stress_rate / p[0] + ydot[0] + ydot[1];
}

}  // namespace creepdem::models
