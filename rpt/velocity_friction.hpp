#pragma once
// Velocity-driven ("inverse") RPT friction, after Kwok & Bolton (2010, Geotechnique 60(6)) and
// the seed paper's use of its Eq. 6: each step the contact's friction coefficient is the
// Eyring friction mobilised at its current sliding speed, then an ordinary Coulomb cap
// |Fs| <= mu(v) Fn applies. See rpt/eyring.hpp for the law and docs/rpt.md for the numbers.
//
// Near-zero-speed policy: mu(v) = clamp(mu_form(v), mu_min, mu_max).
//  - form = sinh: mu = asinh(v / (2 alpha0 S)) / beta, exactly 0 at rest, never negative.
//  - form = exp:  mu = ln(v / (alpha0 S)) / beta, negative below v = alpha0 S and -inf at
//    rest; the clamp turns both into mu_min.
//  - mu_min (default 0) is a static strength: a resting contact then carries mu_min Fn, but
//    it also stops all creep below mu_min, so the default keeps the law's behaviour
//    (any shear creeps). mu_max (default 1) bounds impacts and fast sliding.
// Stability: while sliding the law acts as a dashpot c = dFs/dv = Fn / (beta sqrt(v^2 +
// 4 alpha0^2 S^2)) on the contact's mass m; an explicit step is stable only for dt < 2 m / c,
// which at creep speeds is far below DEM timesteps (docs/rpt.md, "Stability").
#include <cmath>
#include <string>
#include <vector>

#include "rpt/eyring.hpp"
#include "rpt/friction.hpp"

namespace creepdem::rpt {

struct RptVelocityParams {
  EyringParams eyring;
  EyringForm form = EyringForm::kSinh;
  double mu_min = 0.0;  // [-] floor of the rate-dependent coefficient
  double mu_max = 1.0;  // [-] ceiling of the rate-dependent coefficient

  [[nodiscard]] std::vector<std::string> validate(std::string_view prefix = "friction") const;
};

class RptVelocityFriction {
 public:
  static constexpr const char* kName = "rpt_velocity";

  RptVelocityFriction() : RptVelocityFriction(RptVelocityParams{}) {}
  // Does not throw; validate() reports an invalid parameter set.
  explicit RptVelocityFriction(const RptVelocityParams& p) noexcept : p_(p), law_(p.eyring) {}

  [[nodiscard]] const RptVelocityParams& params() const noexcept { return p_; }
  [[nodiscard]] const EyringLaw& law() const noexcept { return law_; }

  [[nodiscard]] std::vector<std::string> validate() const;
  [[nodiscard]] double max_mu() const noexcept { return p_.mu_max; }

  // The clamped coefficient at sliding speed v = |ds/dt| [m/s].
  [[nodiscard]] double mu(double slip_speed) const noexcept {
    const double m =
        p_.form == EyringForm::kSinh ? law_.mu_sinh(slip_speed) : law_.mu_exp(slip_speed);
    // Written out rather than std::clamp so a NaN speed stays visible as NaN.
    return m < p_.mu_min ? p_.mu_min : (m > p_.mu_max ? p_.mu_max : m);
  }

  [[nodiscard]] ShearUpdate update(double fs_trial, double fn, double slip_speed, double /*ks*/,
                                   double /*dt*/) const noexcept {
    const double cap = mu(slip_speed) * fn;
    if (std::abs(fs_trial) <= cap) return {fs_trial, false};
    return {std::copysign(cap, fs_trial), true};
  }

 private:
  RptVelocityParams p_;
  EyringLaw law_;
};

}  // namespace creepdem::rpt
