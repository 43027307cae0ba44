#pragma once
// Force-driven ("forward") RPT creep slip, after Kuhn & Mitchell (1993, J. Geotech. Eng.
// 119(3)): the shear spring ks is in series with an Eyring slider, so the slider creeps at
// the rate its force ratio |T|/Fn dictates and the creep slip is taken out of the spring.
// Over one step, with Fn and the spring's far end held, the trial force T relaxes by
//
//   dT/dt = -ks * 2 alpha0 S sinh(b T),   b = beta / Fn                        (sinh form)
//   exact: tanh(b T_new / 2) = tanh(b T / 2) exp(-2 alpha0 S ks b dt)
//   (check: d/dt ln tanh(bT/2) = b / sinh(bT) dT/dt = -2 alpha0 S ks b)
//
//   dT/dt = -ks alpha0 S exp(b T)                                                (exp form)
//   exact: exp(-b T_new) = exp(-b T) + b ks alpha0 S dt, and T_new is floored at 0 because the
//   approximation (valid only for b T >> 1) would otherwise creep through zero force.
//
// Both updates are exact for any dt (unconditionally stable, no sub-stepping). The result is
// then capped at the static strength mu_max Fn, and the contact reports slipping only there.
// The elastic increment is applied first (fs_trial), the relaxation second: in steady sliding
// at speed v this over-predicts the rate by about b ks v dt / 2 (docs/rpt.md, "Accuracy").
#include <cmath>
#include <string>
#include <vector>

#include "rpt/eyring.hpp"
#include "rpt/friction.hpp"

namespace creepdem::rpt {

struct RptCreepParams {
  EyringParams eyring;
  EyringForm form = EyringForm::kSinh;
  double mu_max = 1.0;  // [-] Coulomb cap (static strength) after relaxation

  [[nodiscard]] std::vector<std::string> validate(std::string_view prefix = "friction") const;
};

// Exact relaxation of a non-negative force ratio z = b T / 2 by the sinh law over a
// dimensionless time kappa = 2 alpha0 S ks b dt >= 0. Written in log space so that it stays
// accurate where tanh(z) rounds to 1 (z > ~19) and where exp(-kappa) rounds to 1.
[[nodiscard]] inline double relax_sinh(double z, double kappa) noexcept {
  double t, omt;  // tanh(z) and 1 - tanh(z), each without cancellation
  if (z < 1.0) {
    t = std::tanh(z);
    omt = 1.0 - t;
  } else {
    const double q = std::exp(-2.0 * z);
    t = (1.0 - q) / (1.0 + q);
    omt = 2.0 * q / (1.0 + q);
  }
  const double ek = std::exp(-kappa);
  const double omek = -std::expm1(-kappa);
  const double y = t * ek;             // tanh(z_new)
  const double omy = omek + ek * omt;  // 1 - tanh(z_new), a sum of non-negative terms
  if (y < 0.5) return std::atanh(y);
  return 0.5 * (std::log1p(y) - std::log(omy));
}

// Exact relaxation by the exp law of x = b T >= 0 over c = b ks alpha0 S dt >= 0:
// x_new = -ln(exp(-x) + c), as a log-sum-exp so exp(-x) may underflow; floored at 0.
[[nodiscard]] inline double relax_exp(double x, double c) noexcept {
  if (!(c > 0.0)) return x;
  const double a1 = -x, a2 = std::log(c);
  const double hi = a1 > a2 ? a1 : a2, lo = a1 > a2 ? a2 : a1;
  const double x_new = -(hi + std::log1p(std::exp(lo - hi)));
  return x_new > 0.0 ? x_new : 0.0;
}

class RptCreepSlipFriction {
 public:
  static constexpr const char* kName = "rpt_creep";

  RptCreepSlipFriction() : RptCreepSlipFriction(RptCreepParams{}) {}
  // Does not throw; validate() reports an invalid parameter set.
  explicit RptCreepSlipFriction(const RptCreepParams& p) noexcept : p_(p), law_(p.eyring) {}

  [[nodiscard]] const RptCreepParams& params() const noexcept { return p_; }
  [[nodiscard]] const EyringLaw& law() const noexcept { return law_; }

  [[nodiscard]] std::vector<std::string> validate() const;
  [[nodiscard]] double max_mu() const noexcept { return p_.mu_max; }

  // The relaxed shear force before the Coulomb cap (odd in fs_trial, |result| <= |fs_trial|).
  [[nodiscard]] double relax(double fs_trial, double fn, double ks, double dt) const noexcept {
    const double b = law_.beta() / fn;
    const double x = b * std::abs(fs_trial);
    double x_new;
    if (p_.form == EyringForm::kSinh) {
      x_new = 2.0 * relax_sinh(0.5 * x, 2.0 * law_.alpha() * ks * b * dt);
    } else {
      x_new = relax_exp(x, b * ks * law_.alpha() * dt);
    }
    return std::copysign(x_new / b, fs_trial);
  }

  [[nodiscard]] ShearUpdate update(double fs_trial, double fn, double /*slip_speed*/, double ks,
                                   double dt) const noexcept {
    // No normal force, no strength (as the Coulomb cap of ConstantFriction at fn = 0).
    if (fn <= 0.0) return {std::copysign(0.0, fs_trial), fs_trial != 0.0};
    const double t_new = dt > 0.0 && fs_trial != 0.0 ? relax(fs_trial, fn, ks, dt) : fs_trial;
    const double cap = p_.mu_max * fn;
    if (std::abs(t_new) <= cap) return {t_new, false};
    return {std::copysign(cap, t_new), true};
  }

 private:
  RptCreepParams p_;
  EyringLaw law_;
};

}  // namespace creepdem::rpt
