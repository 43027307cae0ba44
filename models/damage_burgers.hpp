#pragma once
// Burgers model with a Kachanov-type damage variable D on the Maxwell dashpot: the
// tertiary-capable variant (docs/physics.md 6.4, eq. 6.4-1; Kachanov 1958 / Rabotnov 1969
// creep-damage law in its net-stress form).
//   strain       = sigma/E_M + eps_Mv + eps_K
//   d eps_Mv/dt  = sigma / (eta_M (1 - D))             (net stress sigma/(1-D) on the dashpot)
//   d eps_K/dt   = (sigma - E_K eps_K)/eta_K
//   dD/dt        = A_D (|sigma| / (sigma_u (1 - D)))^r,   sigma_u = 1 MPa, A_D [1/s]
// Under constant sigma from D = 0 this integrates in closed form (separable ODE):
//   D(t) = 1 - (1 - t/t_f)^(1/(r+1)),   t_f = 1/((r+1) A_D (sigma/sigma_u)^r)
//   eps_Mv(t) = sigma t_f (r+1) / (eta_M r) [1 - (1 - t/t_f)^(r/(r+1))]
// so the strain stays finite at t_f while its rate diverges: failure in finite time.
#include <string>
#include <vector>

#include "models/creep_model.hpp"

namespace creepdem::models {

struct DamageBurgersParams {
  double maxwell_modulus = 0.0;    // E_M [Pa]
  double maxwell_viscosity = 0.0;  // eta_M [Pa s]
  double kelvin_modulus = 0.0;     // E_K [Pa]
  double kelvin_viscosity = 0.0;   // eta_K [Pa s]
  double damage_rate = 0.0;        // A_D [1/s]
  double damage_exponent = 0.0;    // r [-]

  [[nodiscard]] std::vector<double> to_vector() const {
    return {maxwell_modulus,  maxwell_viscosity, kelvin_modulus,
            kelvin_viscosity, damage_rate,       damage_exponent};
  }
  [[nodiscard]] static DamageBurgersParams from_vector(const std::vector<double>& v);
  [[nodiscard]] std::vector<std::string> validate() const;
};

// t_f = 1/((r+1) A_D (sigma/sigma_u)^r) for constant stress sigma > 0 applied at t = 0.
[[nodiscard]] double damage_failure_time(const DamageBurgersParams& p, double stress);
// Closed-form D(t) and total strain under constant stress (t < t_f), for verification.
[[nodiscard]] double damage_closed_form_damage(const DamageBurgersParams& p, double stress,
                                               double t);
[[nodiscard]] double damage_closed_form_strain(const DamageBurgersParams& p, double stress,
                                               double t);

class DamageBurgersModel final : public CreepModel {
 public:
  [[nodiscard]] std::string name() const override { return "damage_burgers"; }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 3; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"maxwell_viscous_strain", "kelvin_strain", "damage"};
  }
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
  [[nodiscard]] double strain(const ModelInput& in, std::span<const double> p,
                              std::span<const double> y) const override;
  [[nodiscard]] double strain_rate(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y,
                                   std::span<const double> ydot) const override;
  [[nodiscard]] std::optional<std::size_t> damage_index() const override { return 2; }
};

}  // namespace creepdem::models
