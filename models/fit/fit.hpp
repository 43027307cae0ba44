#pragma once
// Least-squares fits of creep-model parameters to a strain record (Ceres 2.1, only in
// ceres_fit.cpp). Parameters are fitted as u = log(p) where the spec says log_scale (so they stay
// positive and badly scaled magnitudes become O(1)), with the spec bounds as box constraints.
// Residuals are (model - data)/scale with scale = max|data| so Ceres' absolute tolerances are
// meaningful. Standard errors: Ceres covariance (J^T J)^-1 at the optimum times the residual
// variance s^2 = sum r^2 / (N - p_free), mapped to physical units by the delta method
// (sigma_p = p sigma_u for log parameters).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "models/creep_model.hpp"
#include "models/piecewise_linear.hpp"
#include "models/simulate.hpp"

namespace creepdem::models {

enum class RobustLoss { none, huber, cauchy };
[[nodiscard]] const char* to_string(RobustLoss l);
[[nodiscard]] RobustLoss parse_robust_loss(const std::string& s);  // throws InputError

struct FitOptions {
  RobustLoss loss = RobustLoss::none;
  double loss_scale = 0.0;  // [-] strain residual where the robust loss bends; 0 = auto
                            // (1.345 x robust noise estimate of the data, Huber's constant)
  int max_iterations = 200;
  double function_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  double gradient_tolerance = 1e-16;
  std::vector<std::string> fixed;  // parameter names held at their start value
  // CVODE path: a model that fails before a data point predicts there
  // eps_f + post_failure_rate (t - t_f), a runaway that penalises premature failure.
  double post_failure_rate = 1e-6;  // [1/s], ~0.36 %/h

  [[nodiscard]] std::vector<std::string> validate() const;
};

struct FitResult {
  std::string model;
  std::vector<std::string> names, units;
  std::vector<double> values;      // SI
  std::vector<double> std_errors;  // SI; NaN if the covariance is not available
  std::vector<bool> fixed;
  std::size_t num_residuals = 0;
  double rmse = 0.0;  // [-] over the fitted points
  int iterations = 0;
  bool converged = false;
  bool covariance_ok = false;
  std::string message;  // Ceres' brief report
  double seconds = 0.0;
  std::string method;  // "closed_form_autodiff" or "cvode_numeric"
};

// Burgers by the closed-form superposition (burgers_closed_form.hpp), automatic derivatives.
// start = {E_M, eta_M, E_K, eta_K}.
[[nodiscard]] FitResult fit_burgers_closed_form(const PiecewiseLinear& stress,
                                                std::span<const double> times,
                                                std::span<const double> strain,
                                                const std::vector<double>& start,
                                                const FitOptions& options);

// Any CreepModel through CVODE; central-difference derivatives in u (2 p simulations per
// Jacobian). Robust losses are applied per point by the residual transform
// r -> sgn(r) sqrt(rho(r^2)), which has the same objective sum rho(r_i^2).
[[nodiscard]] FitResult fit_model(const CreepModel& model, const LoadHistory& history,
                                  std::span<const double> times, std::span<const double> strain,
                                  const std::vector<double>& start, const FitOptions& options,
                                  const SimulationSettings& simulation);

// One creep hold fitted on its own: tau = time since the hold's first sample, sigma = the hold's
// (constant) stress. Both forms are exact inside a hold whatever the earlier history, because
// the earlier stages only set the initial state of the elements (docs/models.md "Per-hold fits"):
//   burgers:        eps = eps_0 + sigma tau / eta_M + A (1 - exp(-tau / tau_K)),
//                   A = sigma / E_K - eps_K(0) (Kelvin strain still to come);
//   damage_burgers: eps = eps_0 + A (1 - exp(-tau / tau_K))
//                         + sigma t_r (r+1) / (eta' r) [1 - (1 - tau / t_r)^(r/(r+1))],
//                   eta' = eta_M (1 - D_0), t_r = (1 - D_0)^(r+1) / ((r+1) A_D (sigma/s_u)^r)
//                   the remaining life (integral of the Kachanov law from D_0,
//                   docs/physics.md 6.4-1).
// The Burgers rate sigma/eta_M + (A/tau_K) exp(-tau/tau_K) never rises: that form cannot follow
// tertiary creep, the damage form can (its rate diverges at t_r).
enum class HoldForm { burgers, damage_burgers };
[[nodiscard]] const char* to_string(HoldForm f);

struct HoldFit {
  std::string model;   // the registry keyword (model_registry.hpp) whose hold this is
  std::string method;  // "closed_form" (fit_hold) or "cvode_from_rest" (fit_hold_from_rest)
  HoldForm form = HoldForm::burgers;  // closed_form only
  // closed_form: eps_0, eta, A, tau_K [, t_r, r]; cvode_from_rest: eps_0 and the model's
  // parameters after E_M (which the offset replaces).
  std::vector<std::string> names, units;
  std::vector<double> values, std_errors;  // SI; std_errors NaN without a covariance
  std::size_t points = 0;
  double rmse = 0.0;      // [-]
  double r2 = 0.0;        // about the hold's mean strain
  double rate_end = 0.0;  // [1/s] model strain rate at the hold's last sample
  double rate_min = 0.0;  // [1/s] smallest model rate over the hold's samples
  bool converged = false;
  bool covariance_ok = false;
  // cvode_from_rest only: the fitted parameter vector of the model (E_M included) and the
  // strain shift of the data (fit_hold_from_rest), for hold_from_rest_strain.
  std::vector<double> model_values;
  double shift = 0.0;
};

// Strain and strain rate of a hold form at tau for the parameter values of a HoldFit.
[[nodiscard]] double hold_strain(HoldForm form, double sigma, std::span<const double> values,
                                 double tau);
[[nodiscard]] double hold_strain_rate(HoldForm form, double sigma, std::span<const double> values,
                                      double tau);

// Fits one hold (tau increasing from 0, at least 6 points, sigma > 0). Starts from the data
// (steady rate of the last quarter, a tenth of the hold for tau_K); the damage form starts from
// the Burgers hold fit, with two remaining lives (1.5 and 100 hold durations), and keeps the
// better. t_r is bounded below by 1.001 x the hold duration.
[[nodiscard]] HoldFit fit_hold(HoldForm form, double sigma, std::span<const double> tau,
                               std::span<const double> strain, const FitOptions& options);

// The closed hold form of a registry model, if it has one ("burgers", "damage_burgers").
[[nodiscard]] std::optional<HoldForm> closed_hold_form(const std::string& model);

// Any model fitted to one creep hold as a step load from rest at the hold's first sample:
// stress sigma from tau = 0, every state zero there. The model's first parameter must be the
// Maxwell modulus E_M with strain sigma/E_M + (states): the instantaneous strain then stands
// for the hold's starting strain, eps_0 = sigma/E_M - shift, where shift = 0 unless sigma/y_0
// (y_0 the first sample) lies outside E_M's bounds, then shift = sigma/E_start - y_0.
// Parameters marked stress_dependence stay at their start value (one stress cannot determine
// them). Exact for a hold reached from rest; for a later hold exact when the earlier history
// only changes amplitudes that the hold's own parameters absorb (the Kelvin units of burgers,
// norton_burgers, lubby2 and prony, while every unit still extends), approximate for the
// strain-hardening transients (power_transient, log_transient continue their transient) and
// for damage_burgers (the initial damage). start: the model's parameters (a whole-record fit).
[[nodiscard]] HoldFit fit_hold_from_rest(const CreepModel& model, double sigma,
                                         std::span<const double> tau,
                                         std::span<const double> strain,
                                         const std::vector<double>& start,
                                         const FitOptions& options,
                                         const SimulationSettings& simulation);
// The per-hold fit of a registry model (model_registry.hpp), as compare runs it: the closed
// hold form (fit_hold) where the model has one, else fit_hold_from_rest from start.
[[nodiscard]] HoldFit fit_hold_model(const std::string& model, double sigma,
                                     std::span<const double> tau, std::span<const double> strain,
                                     const std::vector<double>& start, const FitOptions& options,
                                     const SimulationSettings& simulation);
// Strain of any per-hold fit at the times tau (NaN after a model failure).
[[nodiscard]] std::vector<double> hold_fit_strain(const HoldFit& fit, double sigma,
                                                  std::span<const double> tau,
                                                  const SimulationSettings& simulation);

// Strain of a fit_hold_from_rest result at the times tau (NaN after a model failure).
[[nodiscard]] std::vector<double> hold_from_rest_strain(const CreepModel& model, const HoldFit& fit,
                                                        double sigma, std::span<const double> tau,
                                                        const SimulationSettings& simulation);

// Robust noise estimate of a sampled signal: 1.4826 MAD(first differences)/sqrt(2).
[[nodiscard]] double robust_noise(std::span<const double> y);

}  // namespace creepdem::models
