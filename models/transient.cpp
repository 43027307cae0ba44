#include "models/transient.hpp"

#include <algorithm>
#include <cmath>

#include "models/burgers.hpp"
#include "models/errors.hpp"

namespace creepdem::models {

double stress_power_integral(const PiecewiseLinear& stress, double k, double a, double b) {
  if (!(b > a)) return 0.0;
  const auto& ts = stress.times();
  const auto& vs = stress.values();
  // (s/sigma_u)^k for s > 0, and the integral of it over [t0, t1] where s is linear and >= 0.
  const auto pw = [k](double s) { return s > 0.0 ? std::pow(s / kReferenceStress, k) : 0.0; };
  const auto piece = [&](double t0, double t1, double s0, double s1) {
    if (!(t1 > t0)) return 0.0;
    if (s0 <= 0.0 && s1 <= 0.0) return 0.0;
    if (std::abs(s1 - s0) <= 1e-12 * std::max(std::abs(s0), std::abs(s1)))
      return (t1 - t0) * pw(0.5 * (s0 + s1));
    // The positive part of a linear function: cut at its zero.
    const double slope = (s1 - s0) / (t1 - t0);
    if (s0 < 0.0) {
      t0 += -s0 / slope;
      s0 = 0.0;
    }
    if (s1 < 0.0) {
      t1 = t0 + (0.0 - s0) / slope;
      s1 = 0.0;
    }
    const double u0 = s0 / kReferenceStress, u1 = s1 / kReferenceStress;
    return (t1 - t0) * (std::pow(u1, k + 1.0) - std::pow(u0, k + 1.0)) / ((k + 1.0) * (u1 - u0));
  };
  double sum = 0.0;
  // Held constant before the first and after the last breakpoint.
  if (a < ts.front()) sum += (std::min(b, ts.front()) - a) * pw(vs.front());
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    const double t0 = std::max(a, ts[i]), t1 = std::min(b, ts[i + 1]);
    if (!(t1 > t0)) continue;
    const double slope = (vs[i + 1] - vs[i]) / (ts[i + 1] - ts[i]);
    sum += piece(t0, t1, vs[i] + slope * (t0 - ts[i]), vs[i] + slope * (t1 - ts[i]));
  }
  if (b > ts.back()) sum += (b - std::max(a, ts.back())) * pw(vs.back());
  return sum;
}

double SeriesStrainModel::strain(const ModelInput& in, std::span<const double> p,
                                 std::span<const double> y) const {
  double e = in.stress / p[0];
  for (double v : y) e += v;
  return e;
}

double SeriesStrainModel::strain_rate(const ModelInput& in, std::span<const double> p,
                                      std::span<const double> /*y*/,
                                      std::span<const double> ydot) const {
  double r = in.stress_rate / p[0];
  for (double v : ydot) r += v;
  return r;
}

// ---------------------------------------------------------------- power_transient
std::vector<ParameterSpec> PowerTransientModel::parameters() const {
  return {{"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10},
          {"norton_rate", "1/s", 1e-35, 1.0, true, 1e-12},
          {"norton_exponent", "-", 1.0, 10.0, false, 3.0, true},
          {"transient_amplitude", "-", 1e-20, 1.0, true, 1e-4},
          {"transient_stress_exponent", "-", 0.2, 8.0, false, 1.0, true},
          {"transient_time_exponent", "-", 0.05, 0.95, false, 0.35}};
}

void PowerTransientModel::rhs(const ModelInput& in, std::span<const double> p,
                              std::span<const double> /*y*/, std::span<double> ydot) const {
  const double f = in.viscosity_factor;
  const double s = in.stress / kReferenceStress;
  ydot[0] = p[1] * std::copysign(std::pow(std::abs(s), p[2]), s) / f;
  ydot[1] = s > 0.0 ? std::pow(s, p[4] / p[5]) / (kTransientTimeUnit * f) : 0.0;
}

double PowerTransientModel::strain(const ModelInput& in, std::span<const double> p,
                                   std::span<const double> y) const {
  return in.stress / p[0] + y[0] + p[3] * std::pow(std::max(y[1], 0.0), p[5]);
}

double PowerTransientModel::strain_rate(const ModelInput& in, std::span<const double> p,
                                        std::span<const double> y,
                                        std::span<const double> ydot) const {
  // The transient rate m A theta^(m-1) theta' is unbounded at the instant of first loading
  // (theta = 0); that single instant is reported without it.
  const double tr = y[1] > 0.0 ? p[3] * p[5] * std::pow(y[1], p[5] - 1.0) * ydot[1] : 0.0;
  return in.stress_rate / p[0] + ydot[0] + tr;
}

double power_transient_strain(std::span<const double> p, const PiecewiseLinear& stress, double t) {
  const double t0 = stress.start_time();
  const double s = stress.value(t);
  const double steady_abs = p[1] * stress_power_integral(stress, p[2], t0, t);
  const double theta = stress_power_integral(stress, p[4] / p[5], t0, t) / kTransientTimeUnit;
  return s / p[0] + steady_abs + p[3] * std::pow(theta, p[5]);
}

// ---------------------------------------------------------------- log_transient
std::vector<ParameterSpec> LogTransientModel::parameters() const {
  return {{"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10},
          {"norton_rate", "1/s", 1e-35, 1.0, true, 1e-12},
          {"norton_exponent", "-", 1.0, 10.0, false, 3.0, true},
          {"transient_fraction", "-", 1e-4, 1e2, true, 0.1},
          {"transient_rate", "1/s", 1e-9, 10.0, true, 1e-3}};
}

void LogTransientModel::rhs(const ModelInput& in, std::span<const double> p,
                            std::span<const double> y, std::span<double> ydot) const {
  const double f = in.viscosity_factor;
  const double s = in.stress / kReferenceStress;
  ydot[0] = p[1] * std::copysign(std::pow(std::abs(s), p[2]), s) / f;
  if (in.stress > 0.0) {
    const double c = in.stress * p[3] / p[0];  // sigma q / E_M: the transient strain scale
    // A negative trial state is clamped so the rate stays bounded by its initial value.
    ydot[1] = c * p[4] * std::exp(-std::max(y[1], 0.0) / c) / f;
  } else {
    ydot[1] = 0.0;
  }
}

PiecewiseLinear SteppedStress::to_piecewise(double end_time) const {
  if (step_times.empty() || step_times.size() != levels.size())
    throw InputError("SteppedStress: step_times and levels must be non-empty and of equal size");
  std::vector<double> t, v;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    t.push_back(step_times[i]);
    v.push_back(levels[i]);
    const double end = i + 1 < levels.size() ? step_times[i + 1] : end_time;
    t.push_back(end);
    v.push_back(levels[i]);
  }
  return {t, v};
}

namespace {
// Calls f(level, duration) for every step of s reached by time t (the last one cut at t) and
// returns the level at t (0 before the first step).
template <class F>
double for_each_step(const SteppedStress& s, double t, F&& f) {
  double sigma = 0.0;
  for (std::size_t i = 0; i < s.levels.size() && s.step_times[i] <= t; ++i) {
    sigma = s.levels[i];
    const double end = i + 1 < s.levels.size() ? std::min(t, s.step_times[i + 1]) : t;
    f(sigma, end - s.step_times[i]);
  }
  return sigma;
}
}  // namespace

double log_transient_strain(std::span<const double> p, const SteppedStress& s, double t) {
  double steady = 0.0, tr = 0.0;
  const double sigma = for_each_step(s, t, [&](double level, double dt) {
    steady += p[1] * std::pow(level / kReferenceStress, p[2]) * dt;
    const double c = level * p[3] / p[0];
    const double t_eq = std::expm1(tr / c) / p[4];  // equivalent time of the strain reached
    tr = c * std::log1p(p[4] * (t_eq + dt));
  });
  return sigma / p[0] + steady + tr;
}

// ---------------------------------------------------------------- lubby2
std::vector<ParameterSpec> Lubby2Model::parameters() const {
  return {{"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10},
          {"maxwell_viscosity", "Pa s", 1e9, 1e24, true, 1e17},
          {"maxwell_viscosity_exponent", "-", -2.0, 2.0, false, 0.0, true},
          {"kelvin_modulus", "Pa", 1e6, 1e13, true, 1e10},
          {"kelvin_modulus_exponent", "-", -2.0, 2.0, false, 0.0, true},
          {"kelvin_viscosity", "Pa s", 1e7, 1e21, true, 1e14},
          {"kelvin_viscosity_exponent", "-", -2.0, 2.0, false, 0.0, true}};
}

namespace {
struct Lubby2At {
  double eta_m, e_k, eta_k;
};
Lubby2At lubby2_at(std::span<const double> p, double stress) {
  const double s = std::abs(stress) / kReferenceStress;
  return {p[1] * std::exp(p[2] * s), p[3] * std::exp(p[4] * s), p[5] * std::exp(p[6] * s)};
}
}  // namespace

void Lubby2Model::rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
                      std::span<double> ydot) const {
  const Lubby2At c = lubby2_at(p, in.stress);
  const double f = in.viscosity_factor;
  ydot[0] = in.stress / (c.eta_m * f);
  ydot[1] = (in.stress - c.e_k * y[1]) / (c.eta_k * f);
}

double lubby2_strain(std::span<const double> p, const SteppedStress& s, double t) {
  double eps_m = 0.0, eps_k = 0.0;
  const double sigma = for_each_step(s, t, [&](double level, double dt) {
    const Lubby2At c = lubby2_at(p, level);
    eps_m += level * dt / c.eta_m;
    const double target = level / c.e_k;
    eps_k = target + (eps_k - target) * std::exp(-dt * c.e_k / c.eta_k);
  });
  return sigma / p[0] + eps_m + eps_k;
}

// ---------------------------------------------------------------- prony
PronyModel::PronyModel(std::size_t n, double tau_min, double tau_max, bool fit_times)
    : n_(n), fit_times_(fit_times) {
  if (n_ < 1) throw InputError("prony: the number of Kelvin elements must be >= 1");
  if (!(tau_min > 0.0) || !(tau_max >= tau_min) || !std::isfinite(tau_max) ||
      (n_ > 1 && !(tau_max > tau_min)))
    throw InputError("prony: retardation times need 0 < tau_min < tau_max (tau_min = " +
                     std::to_string(tau_min) + " s, tau_max = " + std::to_string(tau_max) + " s)");
  for (std::size_t i = 0; i < n_; ++i) {
    const double f = n_ > 1 ? static_cast<double>(i) / static_cast<double>(n_ - 1) : 0.0;
    tau_.push_back(tau_min * std::pow(tau_max / tau_min, f));
  }
}

std::vector<ParameterSpec> PronyModel::parameters() const {
  std::vector<ParameterSpec> s{{"maxwell_modulus", "Pa", 1e7, 1e12, true, 1e10},
                               {"maxwell_viscosity", "Pa s", 1e9, 1e22, true, 1e16}};
  for (std::size_t i = 0; i < n_; ++i)
    s.push_back({"kelvin_modulus_" + std::to_string(i + 1), "Pa", 1e7, 1e14, true, 1e11});
  if (fit_times_)
    for (std::size_t i = 0; i < n_; ++i)
      s.push_back({"retardation_time_" + std::to_string(i + 1), "s", 1.0, 1e9, true, tau_[i]});
  return s;
}

std::vector<std::string> PronyModel::state_names() const {
  std::vector<std::string> v{"maxwell_viscous_strain"};
  for (std::size_t i = 0; i < n_; ++i) v.push_back("kelvin_strain_" + std::to_string(i + 1));
  return v;
}

double PronyModel::retardation_time(std::span<const double> p, std::size_t i) const {
  return fit_times_ ? p[2 + n_ + i] : tau_[i];
}

void PronyModel::rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
                     std::span<double> ydot) const {
  const double f = in.viscosity_factor;
  ydot[0] = in.stress / (p[1] * f);
  for (std::size_t i = 0; i < n_; ++i) {
    const double e = p[2 + i], tau = retardation_time(p, i);
    ydot[1 + i] = (in.stress - e * y[1 + i]) / (e * tau * f);
  }
}

double prony_strain(const PronyModel& model, std::span<const double> p,
                    const PiecewiseLinear& stress, double t) {
  // J(u) and R(u) = int_0^u J of the header, summed over the jumps and ramps (Boltzmann).
  const auto compliance = [&](double u) {
    double j = 1.0 / p[0] + u / p[1];
    for (std::size_t i = 0; i < model.elements(); ++i)
      j -= std::expm1(-u / model.retardation_time(p, i)) / p[2 + i];
    return j;
  };
  const auto ramp = [&](double u) {
    double r = u / p[0] + u * u / (2.0 * p[1]);
    for (std::size_t i = 0; i < model.elements(); ++i) {
      const double tau = model.retardation_time(p, i);
      r += (u + tau * std::expm1(-u / tau)) / p[2 + i];
    }
    return r;
  };
  const auto& ts = stress.times();
  const auto& vs = stress.values();
  double eps = 0.0;
  for (std::size_t i = 0; i < ts.size() && ts[i] <= t; ++i) {
    const bool is_jump = (i == 0) || ts[i] == ts[i - 1];
    const double jump = (i == 0) ? vs[0] : vs[i] - vs[i - 1];
    if (is_jump && jump != 0.0) eps += jump * compliance(t - ts[i]);
    if (i + 1 < ts.size() && ts[i + 1] > ts[i]) {
      const double rate = (vs[i + 1] - vs[i]) / (ts[i + 1] - ts[i]);
      if (rate != 0.0) eps += rate * (ramp(t - ts[i]) - ramp(t - std::min(t, ts[i + 1])));
    }
  }
  return eps;
}

}  // namespace creepdem::models
