#pragma once
// Burgers model with switchable, named extensions ("effects") for the discrepancy workflow
// (docs/discovery.md). Each effect is nested: at its neutral parameter value the model is
// exactly the Burgers model, so a fit with the effect on can only lower the misfit.
//   strain      = eps_e(sigma) + eps_Mv + eps_K [+ drift (t - t0) + offset]
//   eps_e       = sigma/E_M                                       (no seating), or
//   eps_e       = (1/E_M) [sigma + s_c ln((1 - a e^{-sigma/s_c})/(1 - a))]       (seating)
//                 = int_0^sigma ds / E(s) with E(s) = E_M (1 - a exp(-s/s_c)): a stress-dependent
//                 tangent modulus, softer at low stress for a > 0 (crack closure / seating,
//                 Walsh 1965 form used by e.g. Brace 1965); neutral a = 0.
//   d eps_Mv/dt = (sigma_n/eta) (|sigma_n|/sigma_ref)^(n-1),   sigma_n = sigma/(1 - D)
//                 (Norton power law written about sigma_ref so that eta_M keeps its meaning at
//                 sigma_ref; neutral n = 1; net stress of Kachanov 1958 when damage is on)
//   eta         = eta_M f_T f_d,   f_T = exp(Q/R (1/T - 1/T0))    (Arrhenius, arrhenius.hpp;
//                 neutral Q = 0), f_d = exp(-(t - t0)/tau_d)       (time-dependent degradation
//                 of the viscosity, the continuum analogue of stress corrosion; neutral
//                 tau_d -> infinity)
//   d eps_K/dt  = (sigma - E_K eps_K)/(eta_K f_T)
//   dD/dt       = A_D (|sigma|/(sigma_u (1 - D)))^r               (damage_burgers.hpp law,
//                 sigma_u = 1 MPa, r fixed by the settings; neutral A_D -> 0)
//   eps_tr      = A (sigma/sigma_ref)^n (t/t_u)^m under constant stress, t_u = 1 h, n fixed by
//                 the settings (power-law Andrade-type transient, transient.hpp
//                 power_transient, strain-hardening form through the hardening time theta:
//                 d theta/dt = (sigma+/sigma_ref)^(n/m)/t_u, eps_tr = A theta^m; neutral A -> 0)
//   E_K, eta_K  x exp(k_E (|sigma| - sigma_ref)/sigma_u), x exp(k_eta (|sigma| - sigma_ref)/
//                 sigma_u)   (stress-dependent Kelvin unit of the LUBBY2 kind, transient.hpp
//                 lubby2, written about sigma_ref so E_K, eta_K keep their meaning there;
//                 neutral k_E = k_eta = 0)
// The measurement effect (gauge drift and offset) is additive on the strain output.
#include <string>
#include <vector>

#include "models/creep_model.hpp"

namespace creepdem::models {

struct EffectSwitches {
  bool seating = false;           // stress-dependent stiffness: seating_amplitude, seating_stress
  bool norton = false;            // power-law Maxwell viscosity: norton_exponent
  bool damage = false;            // Kachanov damage -> tertiary creep: damage_rate
  bool arrhenius = false;         // temperature on all viscosities: activation_energy
  bool degradation = false;       // viscosity decay in time: degradation_time
  bool drift = false;             // gauge drift and offset: drift_rate, strain_offset
  bool power_transient = false;   // transient_amplitude, transient_time_exponent
  bool stress_transient = false;  // kelvin_modulus_exponent, kelvin_viscosity_exponent

  [[nodiscard]] int count() const {
    return int(seating) + int(norton) + int(damage) + int(arrhenius) + int(degradation) +
           int(drift) + int(power_transient) + int(stress_transient);
  }
};

struct EffectSettings {
  double norton_reference_stress = 10.0e6;  // sigma_ref [Pa]
  double damage_exponent = 4.0;             // r [-], held fixed (see docs/discovery.md)
  double reference_temperature = 293.15;    // T0 [K]
  double time_origin = 0.0;                 // t0 [s] for drift and degradation
  double transient_stress_exponent = 1.0;   // n [-] of the power-law transient, held fixed

  [[nodiscard]] std::vector<std::string> validate() const;
};

class EffectBurgersModel final : public CreepModel {
 public:
  // Throws InputError for invalid settings.
  EffectBurgersModel(EffectSwitches on, EffectSettings settings);
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override {
    return 2 + (on_.damage ? 1 : 0) + (on_.power_transient ? 1 : 0);
  }
  [[nodiscard]] std::vector<std::string> state_names() const override;
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
  [[nodiscard]] double strain(const ModelInput& in, std::span<const double> p,
                              std::span<const double> y) const override;
  [[nodiscard]] double strain_rate(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y,
                                   std::span<const double> ydot) const override;
  [[nodiscard]] std::optional<std::size_t> damage_index() const override {
    return on_.damage ? std::optional<std::size_t>(2) : std::nullopt;
  }

  [[nodiscard]] const EffectSwitches& switches() const noexcept { return on_; }
  [[nodiscard]] const EffectSettings& settings() const noexcept { return settings_; }

 private:
  struct Index {
    int seating = -1, norton = -1, damage = -1, arrhenius = -1, degradation = -1, drift = -1;
    int transient = -1, stress_transient = -1;
    std::size_t theta = 0;  // state index of the hardening time (power_transient)
  };
  [[nodiscard]] double kelvin_factor(int k, double sigma, std::span<const double> p) const;
  [[nodiscard]] double viscosity_factor(const ModelInput& in, std::span<const double> p) const;
  [[nodiscard]] double elastic_strain(double sigma, std::span<const double> p) const;

  EffectSwitches on_;
  EffectSettings settings_;
  Index idx_;
};

}  // namespace creepdem::models
