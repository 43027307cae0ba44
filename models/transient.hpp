#pragma once
// Transient-creep models: primary creep that a single exponential Kelvin unit cannot follow
// (power-law and logarithmic transients, stress-dependent Kelvin units, a spectrum of Kelvin
// units). Each is a CreepModel integrated by simulate() (CVODE) and fitted by fit_model()
// (Ceres); the free functions below are the closed forms the verification tests compare with.
// Stress sigma [Pa] compression positive; sigma_u = kReferenceStress = 1 MPa.
//
// power_transient (Andrade-type transient, Norton steady state):
//   strain = sigma/E_M + eps_s + eps_tr,   d eps_s/dt = A_N (sigma/sigma_u)^n_N
//   constant stress:  eps_tr = A (sigma/sigma_u)^n (t/t_u)^m,  t_u = 1 h
//   (Andrade 1910, Proc. R. Soc. Lond. A 84, 1-12: transient ~ t^(1/3); the stress-power form
//   A sigma^n t^m is the Bailey-Norton law, Kraus 1980 "Creep Analysis" ch. 2).
//   Variable stress, strain hardening: the rate is a function of stress and of the transient
//   strain reached, d eps_tr/dt = m A^(1/m) (sigma/sigma_u)^(n/m) eps_tr^(1-1/m) / t_u. It is
//   integrated through the hardening time theta = (eps_tr/A)^(1/m) [-]:
//     d theta/dt = (sigma+/sigma_u)^(n/m) / t_u,   eps_tr = A theta^m.
//   Why strain hardening: time hardening (eps_tr rate = m A sigma^n t^(m-1) with t the time
//   since the first loading) makes the rate after a stress step depend on the clock, not on the
//   state, so the same stress history started at a different time gives a different response
//   (not history-consistent). With strain hardening, a step continues from the strain reached.
//   theta is linear in time inside a hold, so CVODE integrates it exactly; for any piecewise-
//   linear history theta(t) = int (sigma+/sigma_u)^(n/m) dt / t_u has a closed form.
//   Limit: no recovery (the transient never reverses on unloading); sigma <= 0 stops it.
//
// log_transient (Lomnitz-type transient, Norton steady state):
//   constant stress:  strain = (sigma/E_M)[1 + q ln(1 + a t)] + A_N (sigma/sigma_u)^n_N t
//   (Lomnitz 1956, J. Geol. 64, 473-479, creep of igneous rocks). Variable stress in the same
//   strain-hardening form as above: d eps_tr/dt = (sigma q a/E_M) exp(-E_M eps_tr/(sigma q))
//   for sigma > 0, 0 otherwise. A stress step continues from the transient strain reached, at
//   the equivalent time t* = (exp(E_M eps_tr/(sigma q)) - 1)/a of the new stress.
//
// lubby2 (stress-dependent Burgers body of the LUBBY2 salt model; Lux 1984 "Gebirgsmechanischer
// Entwurf und Felderfahrungen im Salzkavernenbau", Enke; Heusermann, Rolfs & Schmidt 2003,
// Comput. Methods Appl. Mech. Engrg. 192, 779-797), reduced to 1D with the equivalent stress
// sigma_eq = |sigma| (the deviator of a triaxial test):
//   strain = sigma/E_M + eps_M + eps_K
//   d eps_M/dt = sigma / eta_M(sigma_eq),                  eta_M = eta_M0 exp(m sigma_eq/sigma_u)
//   d eps_K/dt = (sigma - E_K(sigma_eq) eps_K) / eta_K(sigma_eq),
//                E_K = E_K0 exp(k_E sigma_eq/sigma_u),  eta_K = eta_K0 exp(k_eta sigma_eq/sigma_u)
//   (m, k_E, k_eta per MPa; negative for salt: softer and faster at higher stress.) Inside a
//   hold at constant stress both ODEs are linear, so a stepped history has a closed form.
//
// prony (a Prony series of Kelvin units in series with a Maxwell unit, linear viscoelastic):
//   J(u) = 1/E_M + u/eta_M + sum_i (1 - exp(-u/tau_i))/E_i,  eta_i = E_i tau_i
//   with N retardation times log-spaced in [tau_min, tau_max] and fixed (default), or fitted.
//   Boltzmann superposition holds (as burgers_closed_form.hpp): any piecewise-linear history has
//   a closed form. A log-spaced spectrum approximates power-law and logarithmic compliances
//   over the decades it covers (e.g. Park & Schapery 1999, Int. J. Solids Struct. 36, 1653).
// Viscous rates are divided by ModelInput::viscosity_factor (Arrhenius), as in burgers.hpp.
#include <cstddef>
#include <string>
#include <vector>

#include "models/creep_model.hpp"
#include "models/piecewise_linear.hpp"

namespace creepdem::models {

inline constexpr double kTransientTimeUnit = 3600.0;  // t_u [s] of the power-law transient

// int_a^b (max(s(t), 0)/sigma_u)^k dt over a piecewise-linear stress history: exact, segment by
// segment (s linear on each: the integral of a power of a linear function).
[[nodiscard]] double stress_power_integral(const PiecewiseLinear& stress, double k, double a,
                                           double b);

// ---- power_transient: E_M, A_N, n_N, A, n, m ----
class PowerTransientModel final : public CreepModel {
 public:
  [[nodiscard]] std::string name() const override { return "power_transient"; }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 2; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"steady_viscous_strain", "hardening_time"};
  }
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
  [[nodiscard]] double strain(const ModelInput& in, std::span<const double> p,
                              std::span<const double> y) const override;
  [[nodiscard]] double strain_rate(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y,
                                   std::span<const double> ydot) const override;
};
// Closed form for any piecewise-linear stress history starting at rest (isothermal).
[[nodiscard]] double power_transient_strain(std::span<const double> p,
                                            const PiecewiseLinear& stress, double t);

// Models whose strain is sigma/E_M (E_M = p[0]) plus the sum of all their states.
class SeriesStrainModel : public CreepModel {
 public:
  [[nodiscard]] double strain(const ModelInput& in, std::span<const double> p,
                              std::span<const double> y) const final;
  [[nodiscard]] double strain_rate(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y,
                                   std::span<const double> ydot) const final;
};

// ---- log_transient: E_M, A_N, n_N, q, a ----
class LogTransientModel final : public SeriesStrainModel {
 public:
  [[nodiscard]] std::string name() const override { return "log_transient"; }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 2; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"steady_viscous_strain", "transient_strain"};
  }
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
};

// A stepped history: stress levels[i] > 0 from step_times[i] to step_times[i+1] (the last to
// infinity), jumps in between, zero before step_times[0].
struct SteppedStress {
  std::vector<double> step_times, levels;
  [[nodiscard]] PiecewiseLinear to_piecewise(double end_time) const;
};
// Closed form of log_transient under a stepped history (equivalent-time construction).
[[nodiscard]] double log_transient_strain(std::span<const double> p, const SteppedStress& s,
                                          double t);

// ---- lubby2: E_M, eta_M0, m, E_K0, k_E, eta_K0, k_eta ----
class Lubby2Model final : public SeriesStrainModel {
 public:
  [[nodiscard]] std::string name() const override { return "lubby2"; }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 2; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"maxwell_viscous_strain", "kelvin_strain"};
  }
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
};
// Closed form of lubby2 under a stepped history (the linear ODEs of each hold solved exactly).
[[nodiscard]] double lubby2_strain(std::span<const double> p, const SteppedStress& s, double t);

// ---- prony: E_M, eta_M, E_1..E_N [, tau_1..tau_N when the times are fitted] ----
class PronyModel final : public SeriesStrainModel {
 public:
  // Throws InputError unless n >= 1 and 0 < tau_min <= tau_max (tau_min < tau_max for n > 1).
  explicit PronyModel(std::size_t n = 5, double tau_min = 1e2, double tau_max = 1e6,
                      bool fit_times = false);
  [[nodiscard]] std::string name() const override { return fit_times_ ? "prony_fitted" : "prony"; }
  [[nodiscard]] std::vector<ParameterSpec> parameters() const override;
  [[nodiscard]] std::size_t state_size() const override { return 1 + n_; }
  [[nodiscard]] std::vector<std::string> state_names() const override;
  void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
           std::span<double> ydot) const override;
  [[nodiscard]] std::size_t elements() const noexcept { return n_; }
  // Retardation time of element i for the parameter vector p.
  [[nodiscard]] double retardation_time(std::span<const double> p, std::size_t i) const;

 private:
  std::size_t n_;
  std::vector<double> tau_;  // fixed times (also the start of fitted ones)
  bool fit_times_;
};
// Closed form by Boltzmann superposition for any piecewise-linear history (isothermal).
[[nodiscard]] double prony_strain(const PronyModel& model, std::span<const double> p,
                                  const PiecewiseLinear& stress, double t);

}  // namespace creepdem::models
