#pragma once
// Friction laws seen by the contact kernels (LM contacts and unbonded flat-joint elements).
//
// Every law answers one question per contact and step: given the elastic trial shear force
// `fs_trial` [N], the normal force `fn` [N] (compression positive, > 0 when called), the
// sliding speed |ds/dt| at the contact point [m/s], the shear stiffness of the spring in
// series with the slider `ks` [N/m] and the step `dt` [s], what is the new shear force and is
// the contact slipping? Laws are small value types, stateless per contact, so the kernels are
// templated on them (no virtual call per contact). The list of laws is `FrictionLaw` below:
// adding a law means one file pair plus one entry there.
#include <cmath>
#include <string>
#include <variant>
#include <vector>

namespace creepdem::rpt {

struct ShearUpdate {
  double shear_force;  // [N], along the contact tangent
  bool slipping;
};

// Coulomb friction with a constant coefficient: |Fs| <= mu Fn.
struct ConstantFriction {
  static constexpr const char* kName = "constant";
  double mu = 0.0;

  [[nodiscard]] std::vector<std::string> validate() const {
    std::vector<std::string> e;
    if (!(mu >= 0.0) || !std::isfinite(mu)) e.push_back("friction.mu must be finite and >= 0");
    return e;
  }
  [[nodiscard]] double max_mu() const noexcept { return mu; }
  [[nodiscard]] ShearUpdate update(double fs_trial, double fn, double /*slip_speed*/, double /*ks*/,
                                   double /*dt*/) const noexcept {
    const double cap = mu * fn;
    if (std::abs(fs_trial) <= cap) return {fs_trial, false};
    return {std::copysign(cap, fs_trial), true};
  }
};

}  // namespace creepdem::rpt
