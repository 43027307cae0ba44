#include "rpt/velocity_friction.hpp"

#include "rpt/messages.hpp"

namespace creepdem::rpt {

std::vector<std::string> RptVelocityParams::validate(std::string_view prefix) const {
  std::vector<std::string> e = EyringLaw(eyring).validate(detail::join_key(prefix, "eyring"));
  if (form != EyringForm::kSinh && form != EyringForm::kExp) {
    e.push_back(detail::violation(detail::join_key(prefix, "form"), static_cast<int>(form),
                                  "must be sinh or exp"));
  }
  if (!(std::isfinite(mu_min) && mu_min >= 0.0)) {
    e.push_back(
        detail::violation(detail::join_key(prefix, "mu_min"), mu_min, "must be finite and >= 0"));
  }
  if (!(std::isfinite(mu_max) && mu_max > 0.0 && mu_max >= mu_min)) {
    e.push_back(detail::violation(detail::join_key(prefix, "mu_max"), mu_max,
                                  "must be finite, > 0 and >= mu_min"));
  }
  return e;
}

std::vector<std::string> RptVelocityFriction::validate() const { return p_.validate(); }

}  // namespace creepdem::rpt
