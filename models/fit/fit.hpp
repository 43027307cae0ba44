#pragma once
// Least-squares fits of creep-model parameters to a strain record (Ceres 2.1, only in
// ceres_fit.cpp). Parameters are fitted as u = log(p) where the spec says log_scale (so they stay
// positive and badly scaled magnitudes become O(1)), with the spec bounds as box constraints.
// Residuals are (model - data)/scale with scale = max|data| so Ceres' absolute tolerances are
// meaningful. Standard errors: Ceres covariance (J^T J)^-1 at the optimum times the residual
// variance s^2 = sum r^2 / (N - p_free), mapped to physical units by the delta method
// (sigma_p = p sigma_u for log parameters).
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
  std::string method;   // "closed_form_autodiff" or "cvode_numeric"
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

// Robust noise estimate of a sampled signal: 1.4826 MAD(first differences)/sqrt(2).
[[nodiscard]] double robust_noise(std::span<const double> y);

}  // namespace creepdem::models
