#pragma once
// Arrhenius temperature dependence of viscosities (thermally activated creep, e.g. Frost &
// Ashby 1982, ch. 2; the usual form for rock salt, Honorio et al. 2024 eq. for the dislocation
// creep rate): eta(T) = eta(T0) * exp(Q/R (1/T - 1/T0)). Rates scale with the inverse factor.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace creepdem::models {

inline constexpr double kGasConstant = 8.314462618;  // R [J/(mol K)], CODATA 2018

struct ArrheniusLaw {
  double activation_energy = 0.0;         // Q [J/mol]
  double reference_temperature = 293.15;  // T0 [K], at which the fitted viscosities hold

  [[nodiscard]] double viscosity_factor(double temperature) const {
    return std::exp(activation_energy / kGasConstant *
                    (1.0 / temperature - 1.0 / reference_temperature));
  }
  [[nodiscard]] std::vector<std::string> validate() const {
    std::vector<std::string> e;
    if (!(activation_energy >= 0.0) || !std::isfinite(activation_energy)) {
      std::ostringstream m;
      m << "arrhenius.activation_energy = " << activation_energy << " must be finite and >= 0";
      e.push_back(m.str());
    }
    if (!(reference_temperature > 0.0) || !std::isfinite(reference_temperature)) {
      std::ostringstream m;
      m << "arrhenius.reference_temperature = " << reference_temperature << " must be > 0 K";
      e.push_back(m.str());
    }
    return e;
  }
};

}  // namespace creepdem::models
