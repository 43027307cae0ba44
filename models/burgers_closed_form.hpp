#pragma once
// Closed-form Burgers strain under a piecewise-linear stress history by Boltzmann
// superposition (Findley, Lai & Onaran 1976; docs/physics.md eq. 6.2-1, exact for the linear
// model):
//   eps(t) = sum_jumps dsigma_i J(t - t_i) + sum_ramps rate_j [R(t - a_j) - R(t - min(t, b_j))]
// with the creep compliance (docs/physics.md eq. 6.1-1)
//   J(u) = 1/E_M + u/eta_M + (1 - exp(-u/tau))/E_K,   tau = eta_K/E_K,
// and its integral R(u) = int_0^u J = u/E_M + u^2/(2 eta_M) + (u - tau (1 - exp(-u/tau)))/E_K.
// Stress is zero before the first breakpoint, so a non-zero first value is a jump.
// Templated on the scalar so Ceres can differentiate it automatically (Jet).
#include <algorithm>
#include <cmath>

#include "models/piecewise_linear.hpp"

namespace creepdem::models {

template <class T>
T burgers_compliance(const T& e_m, const T& eta_m, const T& e_k, const T& eta_k, double u) {
  using std::expm1;
  const T tau = eta_k / e_k;
  return T(1.0) / e_m + u / eta_m - expm1(-u / tau) / e_k;
}

template <class T>
T burgers_ramp_integral(const T& e_m, const T& eta_m, const T& e_k, const T& eta_k, double u) {
  using std::expm1;
  const T tau = eta_k / e_k;
  return u / e_m + u * u / (2.0 * eta_m) + (u + tau * expm1(-u / tau)) / e_k;
}

template <class T>
T burgers_strain(const T& e_m, const T& eta_m, const T& e_k, const T& eta_k,
                 const PiecewiseLinear& stress, double t) {
  const auto& ts = stress.times();
  const auto& vs = stress.values();
  T eps(0.0);
  for (std::size_t i = 0; i < ts.size() && ts[i] <= t; ++i) {
    const bool is_jump = (i == 0) || ts[i] == ts[i - 1];
    const double jump = (i == 0) ? vs[0] : vs[i] - vs[i - 1];
    if (is_jump && jump != 0.0) eps += jump * burgers_compliance(e_m, eta_m, e_k, eta_k, t - ts[i]);
    if (i + 1 < ts.size() && ts[i + 1] > ts[i]) {
      const double rate = (vs[i + 1] - vs[i]) / (ts[i + 1] - ts[i]);
      if (rate != 0.0) {
        const double end = std::min(t, ts[i + 1]);
        eps += rate * (burgers_ramp_integral(e_m, eta_m, e_k, eta_k, t - ts[i]) -
                       burgers_ramp_integral(e_m, eta_m, e_k, eta_k, t - end));
      }
    }
  }
  return eps;
}

}  // namespace creepdem::models
