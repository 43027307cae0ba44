#include "models/effect_burgers.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/arrhenius.hpp"
#include "models/burgers.hpp"
#include "models/errors.hpp"
#include "models/transient.hpp"

namespace creepdem::models {

std::vector<std::string> EffectSettings::validate() const {
  std::vector<std::string> e;
  const auto positive = [&e](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream m;
      m << "effects." << key << " = " << v << " must be finite and > 0";
      e.push_back(m.str());
    }
  };
  positive("norton_reference_stress", norton_reference_stress);
  positive("damage_exponent", damage_exponent);
  positive("reference_temperature", reference_temperature);
  positive("transient_stress_exponent", transient_stress_exponent);
  if (!std::isfinite(time_origin)) e.push_back("effects.time_origin must be finite");
  return e;
}

EffectBurgersModel::EffectBurgersModel(EffectSwitches on, EffectSettings settings)
    : on_(on), settings_(settings) {
  if (const auto e = settings_.validate(); !e.empty()) {
    std::string m = "invalid effect settings:";
    for (const auto& x : e) m += "\n  " + x;
    throw InputError(m);
  }
  int k = 4;  // after E_M, eta_M, E_K, eta_K
  if (on_.seating) {
    idx_.seating = k;
    k += 2;
  }
  if (on_.norton) idx_.norton = k++;
  if (on_.damage) idx_.damage = k++;
  if (on_.arrhenius) idx_.arrhenius = k++;
  if (on_.degradation) idx_.degradation = k++;
  if (on_.drift) {
    idx_.drift = k;
    k += 2;
  }
  // Appended after the older effects so their parameter layouts stay as they were.
  if (on_.power_transient) {
    idx_.transient = k;
    k += 2;
  }
  if (on_.stress_transient) {
    idx_.stress_transient = k;
    k += 2;
  }
  idx_.theta = on_.damage ? 3 : 2;
}

double EffectBurgersModel::kelvin_factor(int k, double sigma, std::span<const double> p) const {
  if (!on_.stress_transient) return 1.0;
  const double x = p[static_cast<std::size_t>(idx_.stress_transient + k)];
  return std::exp(x * (std::abs(sigma) - settings_.norton_reference_stress) / kReferenceStress);
}

std::string EffectBurgersModel::name() const {
  std::string n = "burgers";
  if (on_.seating) n += "+seating";
  if (on_.norton) n += "+norton";
  if (on_.damage) n += "+damage";
  if (on_.arrhenius) n += "+arrhenius";
  if (on_.degradation) n += "+degradation";
  if (on_.drift) n += "+drift";
  if (on_.power_transient) n += "+power_transient";
  if (on_.stress_transient) n += "+stress_transient";
  return n;
}

std::vector<ParameterSpec> EffectBurgersModel::parameters() const {
  // Base bounds as BurgersModel; every effect's typical value is its neutral value (or, for
  // parameters bounded away from neutral, a value whose effect is negligible in lab time).
  std::vector<ParameterSpec> s = BurgersModel(MaxwellDashpot::linear).parameters();
  if (on_.seating) {
    s.push_back({"seating_amplitude", "-", -0.9, 0.95, false, 0.0});
    s.push_back({"seating_stress", "Pa", 1e5, 1e8, true, 3e6});
  }
  if (on_.norton) s.push_back({"norton_exponent", "-", 0.3, 8.0, false, 1.0});
  if (on_.damage) s.push_back({"damage_rate", "1/s", 1e-40, 1e-2, true, 1e-30});
  if (on_.arrhenius) s.push_back({"activation_energy", "J/mol", 0.0, 3e5, false, 0.0});
  if (on_.degradation) s.push_back({"degradation_time", "s", 1e3, 1e14, true, 1e14});
  if (on_.drift) {
    s.push_back({"drift_rate", "1/s", -1e-6, 1e-6, false, 0.0});
    s.push_back({"strain_offset", "-", -0.1, 0.1, false, 0.0});
  }
  if (on_.power_transient) {
    s.push_back({"transient_amplitude", "-", 1e-12, 0.1, true, 1e-12});
    s.push_back({"transient_time_exponent", "-", 0.05, 0.95, false, 0.3});
  }
  if (on_.stress_transient) {
    s.push_back({"kelvin_modulus_exponent", "-", -0.5, 0.5, false, 0.0});
    s.push_back({"kelvin_viscosity_exponent", "-", -0.5, 0.5, false, 0.0});
  }
  return s;
}

std::vector<std::string> EffectBurgersModel::state_names() const {
  std::vector<std::string> n{"maxwell_viscous_strain", "kelvin_strain"};
  if (on_.damage) n.push_back("damage");
  if (on_.power_transient) n.push_back("hardening_time");
  return n;
}

double EffectBurgersModel::viscosity_factor(const ModelInput& in, std::span<const double> p) const {
  double f = in.viscosity_factor;
  if (on_.arrhenius && in.temperature > 0.0)
    f *= ArrheniusLaw{p[static_cast<std::size_t>(idx_.arrhenius)], settings_.reference_temperature}
             .viscosity_factor(in.temperature);
  return f;
}

double EffectBurgersModel::elastic_strain(double sigma, std::span<const double> p) const {
  if (!on_.seating) return sigma / p[0];
  const auto k = static_cast<std::size_t>(idx_.seating);
  const double a = p[k], sc = p[k + 1], s = std::abs(sigma);
  // int_0^s dx/(1 - a e^{-x/sc}) = s + sc ln((1 - a e^{-s/sc})/(1 - a)); odd in sigma.
  const double e = (s + sc * std::log((1.0 - a * std::exp(-s / sc)) / (1.0 - a))) / p[0];
  return std::copysign(e, sigma);
}

void EffectBurgersModel::rhs(const ModelInput& in, std::span<const double> p,
                             std::span<const double> y, std::span<double> ydot) const {
  const double f_t = viscosity_factor(in, p);
  double eta_m = p[1] * f_t;
  if (on_.degradation)
    eta_m *= std::exp(-(in.time - settings_.time_origin) /
                      p[static_cast<std::size_t>(idx_.degradation)]);
  // Clamp D for trial states the integrator may try beyond failure.
  const double d = on_.damage ? std::min(std::max(y[2], 0.0), 1.0 - 1e-12) : 0.0;
  const double sn = in.stress / (1.0 - d);
  double rate = sn / eta_m;
  if (on_.norton) {
    const double n = p[static_cast<std::size_t>(idx_.norton)];
    rate *= std::pow(std::abs(sn) / settings_.norton_reference_stress, n - 1.0);
  }
  ydot[0] = rate;
  ydot[1] = (in.stress - p[2] * kelvin_factor(0, in.stress, p) * y[1]) /
            (p[3] * kelvin_factor(1, in.stress, p) * f_t);
  if (on_.power_transient) {
    const double m = p[static_cast<std::size_t>(idx_.transient) + 1];
    const double s = in.stress / settings_.norton_reference_stress;
    ydot[idx_.theta] =
        s > 0.0 ? std::pow(s, settings_.transient_stress_exponent / m) / (kTransientTimeUnit * f_t)
                : 0.0;
  }
  if (on_.damage) {
    const double a_d = p[static_cast<std::size_t>(idx_.damage)];
    ydot[2] = a_d * std::pow(std::abs(in.stress) / (kReferenceStress * (1.0 - d)),
                             settings_.damage_exponent);
  }
}

double EffectBurgersModel::strain(const ModelInput& in, std::span<const double> p,
                                  std::span<const double> y) const {
  double e = elastic_strain(in.stress, p) + y[0] + y[1];
  if (on_.power_transient) {
    const auto k = static_cast<std::size_t>(idx_.transient);
    e += p[k] * std::pow(std::max(y[idx_.theta], 0.0), p[k + 1]);
  }
  if (on_.drift) {
    const auto k = static_cast<std::size_t>(idx_.drift);
    e += p[k] * (in.time - settings_.time_origin) + p[k + 1];
  }
  return e;
}

double EffectBurgersModel::strain_rate(const ModelInput& in, std::span<const double> p,
                                       std::span<const double> y,
                                       std::span<const double> ydot) const {
  double modulus = p[0];
  if (on_.seating) {
    const auto k = static_cast<std::size_t>(idx_.seating);
    modulus *= 1.0 - p[k] * std::exp(-std::abs(in.stress) / p[k + 1]);
  }
  double r = in.stress_rate / modulus + ydot[0] + ydot[1];
  if (on_.drift) r += p[static_cast<std::size_t>(idx_.drift)];
  if (on_.power_transient && y[idx_.theta] > 0.0) {
    // Unbounded at the instant of first loading (theta = 0), left out there.
    const auto k = static_cast<std::size_t>(idx_.transient);
    r += p[k] * p[k + 1] * std::pow(y[idx_.theta], p[k + 1] - 1.0) * ydot[idx_.theta];
  }
  return r;
}

}  // namespace creepdem::models
