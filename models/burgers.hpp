#pragma once
// Burgers model (Maxwell unit in series with a Kelvin unit), 1D, under arbitrary stress.
// Sources: Findley, Lai & Onaran 1976 (closed form, docs/physics.md eq. 6.1-1); ODE form
// docs/physics.md eq. 6.2-2.
//   strain = sigma/E_M + eps_Mv + eps_K
//   d eps_Mv/dt = sigma/eta_M                      (linear Maxwell dashpot), or
//   d eps_Mv/dt = A_N sgn(sigma) |sigma/sigma_u|^n (Norton power-law dashpot, sigma_u = 1 MPa)
//   d eps_K/dt  = (sigma - E_K eps_K)/eta_K
// Viscosities are multiplied (rates divided) by ModelInput::viscosity_factor (Arrhenius).
#include <string>
#include <vector>

#include "models/creep_model.hpp"

namespace creepdem::models {

// Reference stress that makes Norton's A_N [1/s] independent of the stress unit: the law reads
// eps_dot = A sigma^n with sigma in MPa, the usual form for rock salt (e.g. Honorio et al. 2024).
inline constexpr double kReferenceStress = 1.0e6;  // [Pa]

struct BurgersParams {
  double maxwell_modulus = 0.0;    // E_M [Pa]
  double maxwell_viscosity = 0.0;  // eta_M [Pa s]
  double kelvin_modulus = 0.0;     // E_K [Pa]
  double kelvin_viscosity = 0.0;   // eta_K [Pa s]

  [[nodiscard]] std::vector<double> to_vector() const {
    return {maxwell_modulus, maxwell_viscosity, kelvin_modulus, kelvin_viscosity};
  }
  [[nodiscard]] static BurgersParams from_vector(const std::vector<double>& v);
  // Every violation: key, value and constraint (positive, finite).
  [[nodiscard]] std::vector<std::string> validate() const;
};

enum class MaxwellDashpot { linear, norton };

class BurgersModel final : public CreepModel {
 public:
  explicit BurgersModel(MaxwellDashpot dashpot = MaxwellDashpot::linear) : dashpot_(dashpot) {}
  [[nodiscard]] std::string name() const override {
    return dashpot_ == MaxwellDashpot::linear ? "burgers" : "norton_burgers";
  }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 2; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"maxwell_viscous_strain", "kelvin_strain"};
  }
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
  [[nodiscard]] double strain(const ModelInput& in, std::span<const double> p,
                              std::span<const double> y) const override;
  [[nodiscard]] double strain_rate(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y,
                                   std::span<const double> ydot) const override;

 private:
  MaxwellDashpot dashpot_;
};

}  // namespace creepdem::models
