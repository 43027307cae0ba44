// fit_hold_from_rest (fit.hpp): any creep model fitted to one creep hold as a step load from
// rest, through fit_model (CVODE + Ceres).
#include <algorithm>
#include <cmath>
#include <limits>

#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/fit/goodness.hpp"
#include "models/model_registry.hpp"

namespace creepdem::models {

std::optional<HoldForm> closed_hold_form(const std::string& model) {
  for (const HoldForm f : {HoldForm::burgers, HoldForm::damage_burgers})
    if (model == to_string(f)) return f;
  return std::nullopt;
}

namespace {

LoadHistory hold_step(double sigma, double duration) {
  return {PiecewiseLinear({0.0, duration}, {sigma, sigma}), {}};
}

void check_hold(const CreepModel& model, double sigma, std::span<const double> tau,
                std::span<const double> strain, const std::vector<double>& start) {
  const std::string where = "fit_hold_from_rest (" + model.name() + "): ";
  const auto specs = model.parameters();
  if (specs.empty() || specs[0].name != "maxwell_modulus")
    throw InputError(where +
                     "the first parameter must be maxwell_modulus, the instantaneous "
                     "strain sigma/E_M that stands for the hold's starting strain");
  if (start.size() != specs.size())
    throw InputError(where + "start has " + std::to_string(start.size()) + " values, the model " +
                     std::to_string(specs.size()) + " parameters");
  if (tau.size() != strain.size()) throw InputError(where + "times and strains differ in length");
  if (tau.size() < 6) throw InputError(where + "need at least 6 points in the hold");
  if (!(tau.front() == 0.0) || !(tau.back() > 0.0))
    throw InputError(where + "time must start at 0 (the hold's first sample) and increase");
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw InputError(where + "hold stress " + std::to_string(sigma) + " Pa must be > 0");
}

}  // namespace

HoldFit fit_hold_from_rest(const CreepModel& model, double sigma, std::span<const double> tau,
                           std::span<const double> strain, const std::vector<double>& start,
                           const FitOptions& o, const SimulationSettings& simulation) {
  check_hold(model, sigma, tau, strain, start);
  const auto specs = model.parameters();
  std::vector<double> p0 = start;
  for (std::size_t i = 0; i < p0.size(); ++i)
    p0[i] = std::clamp(p0[i], specs[i].lower, specs[i].upper);
  // E_M carries the offset: sigma/E_M = first sample, unless that modulus is out of bounds
  // (a non-positive or tiny starting strain); then the data are shifted to E_M's start value.
  const double y0 = strain.front();
  double shift = 0.0;
  const double e_data = y0 > 0.0 ? sigma / y0 : -1.0;
  if (e_data >= specs[0].lower && e_data <= specs[0].upper)
    p0[0] = e_data;
  else
    shift = sigma / p0[0] - y0;
  std::vector<double> y(strain.begin(), strain.end());
  for (double& v : y) v += shift;
  FitOptions fo = o;
  fo.fixed.clear();
  for (const auto& s : specs)
    if (s.stress_dependence) fo.fixed.push_back(s.name);
  const LoadHistory history = hold_step(sigma, tau.back());
  const FitResult r = fit_model(model, history, tau, y, p0, fo, simulation);

  HoldFit h;
  h.model = model.name();
  h.method = "cvode_from_rest";
  h.names = r.names;
  h.units = r.units;
  h.values = r.values;
  h.std_errors = r.std_errors;
  const double e = r.values[0];
  h.names[0] = "eps_0";
  h.units[0] = "-";
  h.values[0] = sigma / e - shift;
  h.std_errors[0] = sigma / (e * e) * r.std_errors[0];  // delta method
  h.points = tau.size();
  h.converged = r.converged;
  h.covariance_ok = r.covariance_ok;
  h.model_values = r.values;
  h.shift = shift;
  const SimulationResult s = simulate(model, r.values, history, tau, simulation);
  std::vector<double> pred(tau.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < s.strain.size(); ++i) pred[i] = s.strain[i] - shift;
  const StageFitError err = overall_error(strain, pred);  // RMSE, R^2 about the hold's mean
  h.rmse = err.rmse;
  h.r2 = err.r2;
  h.rate_min = std::numeric_limits<double>::infinity();
  for (const double v : s.strain_rate) h.rate_min = std::min(h.rate_min, v);
  // A model that fails inside the hold: its rate runs away there.
  h.rate_end = s.failed                ? std::numeric_limits<double>::infinity()
               : s.strain_rate.empty() ? std::numeric_limits<double>::quiet_NaN()
                                       : s.strain_rate.back();
  return h;
}

std::vector<double> hold_from_rest_strain(const CreepModel& model, const HoldFit& fit, double sigma,
                                          std::span<const double> tau,
                                          const SimulationSettings& simulation) {
  if (fit.method != "cvode_from_rest" || fit.model != model.name())
    throw InputError("hold_from_rest_strain: the fit is not a fit_hold_from_rest of " +
                     model.name());
  const SimulationResult s =
      simulate(model, fit.model_values,
               hold_step(sigma, tau.empty() ? 1.0 : std::max(tau.back(), 1e-12)), tau, simulation);
  std::vector<double> out(tau.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < s.strain.size(); ++i) out[i] = s.strain[i] - fit.shift;
  return out;
}

HoldFit fit_hold_model(const std::string& model, double sigma, std::span<const double> tau,
                       std::span<const double> strain, const std::vector<double>& start,
                       const FitOptions& o, const SimulationSettings& simulation) {
  if (const auto form = closed_hold_form(model)) return fit_hold(*form, sigma, tau, strain, o);
  return fit_hold_from_rest(*make_model(model), sigma, tau, strain, start, o, simulation);
}

std::vector<double> hold_fit_strain(const HoldFit& fit, double sigma, std::span<const double> tau,
                                    const SimulationSettings& simulation) {
  if (fit.method == "closed_form") {
    std::vector<double> out;
    for (const double x : tau) out.push_back(hold_strain(fit.form, sigma, fit.values, x));
    return out;
  }
  return hold_from_rest_strain(*make_model(fit.model), fit, sigma, tau, simulation);
}

}  // namespace creepdem::models
