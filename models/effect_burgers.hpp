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
// The measurement effect (gauge drift and offset) is additive on the strain output.
#include <string>
#include <vector>

#include "models/creep_model.hpp"

namespace creepdem::models {

struct EffectSwitches {
  bool seating = false;      // stress-dependent stiffness: seating_amplitude, seating_stress
  bool norton = false;       // power-law Maxwell viscosity: norton_exponent
  bool damage = false;       // Kachanov damage -> tertiary creep: damage_rate
  bool arrhenius = false;    // temperature on all viscosities: activation_energy
  bool degradation = false;  // viscosity decay in time: degradation_time
  bool drift = false;        // gauge drift and offset: drift_rate, strain_offset

  [[nodiscard]] int count() const {
    return int(seating) + int(norton) + int(damage) + int(arrhenius) + int(degradation) +
           int(drift);
  }
};

struct EffectSettings {
  double norton_reference_stress = 10.0e6;  // sigma_ref [Pa]
  double damage_exponent = 4.0;             // r [-], held fixed (see docs/discovery.md)
  double reference_temperature = 293.15;    // T0 [K]
  double time_origin = 0.0;                 // t0 [s] for drift and degradation

  [[nodiscard]] std::vector<std::string> validate() const;
};

class EffectBurgersModel final : public CreepModel {
 public:
  // Throws InputError for invalid settings.
  EffectBurgersModel(EffectSwitches on, EffectSettings settings);
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return on_.damage ? 3 : 2; }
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
  };
  [[nodiscard]] double viscosity_factor(const ModelInput& in, std::span<const double> p) const;
  [[nodiscard]] double elastic_strain(double sigma, std::span<const double> p) const;

  EffectSwitches on_;
  EffectSettings settings_;
  Index idx_;
};

}  // namespace creepdem::models
