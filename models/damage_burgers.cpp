#include "models/damage_burgers.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/burgers.hpp"
#include "models/errors.hpp"

namespace creepdem::models {

DamageBurgersParams DamageBurgersParams::from_vector(const std::vector<double>& v) {
  if (v.size() != 6)
    throw InputError("DamageBurgersParams: expected 6 values, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

std::vector<std::string> DamageBurgersParams::validate() const {
  std::vector<std::string> e;
  const auto check = [&e](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream m;
      m << "damage_burgers." << key << " = " << v << " must be finite and > 0";
      e.push_back(m.str());
    }
  };
  check("maxwell_modulus", maxwell_modulus);
  check("maxwell_viscosity", maxwell_viscosity);
  check("kelvin_modulus", kelvin_modulus);
  check("kelvin_viscosity", kelvin_viscosity);
  check("damage_rate", damage_rate);
  check("damage_exponent", damage_exponent);
  return e;
}

double damage_failure_time(const DamageBurgersParams& p, double stress) {
  if (!(stress > 0.0)) throw InputError("damage_failure_time: stress must be > 0");
  const double r = p.damage_exponent;
  return 1.0 / ((r + 1.0) * p.damage_rate * std::pow(stress / kReferenceStress, r));
}

double damage_closed_form_damage(const DamageBurgersParams& p, double stress, double t) {
  const double tf = damage_failure_time(p, stress);
  return 1.0 - std::pow(1.0 - t / tf, 1.0 / (p.damage_exponent + 1.0));
}

double damage_closed_form_strain(const DamageBurgersParams& p, double stress, double t) {
  const double tf = damage_failure_time(p, stress);
  const double r = p.damage_exponent;
  const double maxwell_viscous = stress * tf * (r + 1.0) / (p.maxwell_viscosity * r) *
                                 (1.0 - std::pow(1.0 - t / tf, r / (r + 1.0)));
  const double tau = p.kelvin_viscosity / p.kelvin_modulus;
  return stress / p.maxwell_modulus + maxwell_viscous -
         stress / p.kelvin_modulus * std::expm1(-t / tau);
}

std::vector<ParameterSpec> DamageBurgersModel::parameters() const {
  return {{"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10},
          {"maxwell_viscosity", "Pa s", 1e9, 1e22, true, 1e16},
          {"kelvin_modulus", "Pa", 1e7, 1e12, true, 1e10},
          {"kelvin_viscosity", "Pa s", 1e7, 1e20, true, 1e14},
          {"damage_rate", "1/s", 1e-40, 1.0, true, 1e-12},
          {"damage_exponent", "-", 0.5, 20.0, false, 3.0}};
}

void DamageBurgersModel::rhs(const ModelInput& in, std::span<const double> p,
                             std::span<const double> y, std::span<double> ydot) const {
  // Trial states of the integrator may overshoot D = 1; the floor keeps the rhs finite, and the
  // failure root (D = 1 - eps) stops integration before the floor matters physically.
  const double intact = std::max(1.0 - y[2], 1e-12);
  const double f = in.viscosity_factor;
  ydot[0] = in.stress / (p[1] * f * intact);
  ydot[1] = (in.stress - p[2] * y[1]) / (p[3] * f);
  ydot[2] = p[4] * std::pow(std::abs(in.stress) / (kReferenceStress * intact), p[5]);
}

double DamageBurgersModel::strain(const ModelInput& in, std::span<const double> p,
                                  std::span<const double> y) const {
  return in.stress / p[0] + y[0] + y[1];
}

double DamageBurgersModel::strain_rate(const ModelInput& in, std::span<const double> p,
                                       std::span<const double> /*y*/,
                                       std::span<const double> ydot) const {
  return in.stress_rate / p[0] + ydot[0] + ydot[1];
}

}  // namespace creepdem::models
