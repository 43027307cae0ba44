#include "rpt/creep_slip_friction.hpp"

#include "rpt/messages.hpp"

namespace creepdem::rpt {

std::vector<std::string> RptCreepParams::validate(std::string_view prefix) const {
  std::vector<std::string> e = EyringLaw(eyring).validate(detail::join_key(prefix, "eyring"));
  if (form != EyringForm::kSinh && form != EyringForm::kExp) {
    e.push_back(detail::violation(detail::join_key(prefix, "form"), static_cast<int>(form),
                                  "must be sinh or exp"));
  }
  if (!(std::isfinite(mu_max) && mu_max > 0.0)) {
    e.push_back(
        detail::violation(detail::join_key(prefix, "mu_max"), mu_max, "must be finite and > 0"));
  }
  return e;
}

std::vector<std::string> RptCreepSlipFriction::validate() const { return p_.validate(); }

}  // namespace creepdem::rpt
