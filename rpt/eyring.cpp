#include "rpt/eyring.hpp"

#include <stdexcept>

#include "rpt/messages.hpp"

namespace creepdem::rpt {

namespace {

void require_positive(std::vector<std::string>& e, std::string_view prefix, std::string_view key,
                      double v, std::string_view unit) {
  if (!(std::isfinite(v) && v > 0.0)) {
    e.push_back(detail::violation(detail::join_key(prefix, key), v,
                                  std::string("must be finite and > 0 ") + std::string(unit)));
  }
}

}  // namespace

std::vector<std::string> EyringParams::validate(std::string_view prefix) const {
  std::vector<std::string> e;
  require_positive(e, prefix, "temperature", temperature, "[K]");
  require_positive(e, prefix, "jump_distance", jump_distance, "[m]");
  if (!(std::isfinite(activation_energy) && activation_energy >= 0.0)) {
    e.push_back(detail::violation(detail::join_key(prefix, "activation_energy"), activation_energy,
                                  "must be finite and >= 0 [J/mol]"));
  }
  require_positive(e, prefix, "bonds_per_newton", bonds_per_newton, "[1/N]");
  require_positive(e, prefix, "rate_scale", rate_scale, "[-]");
  return e;
}

std::string to_string(EyringForm f) { return f == EyringForm::kSinh ? "sinh" : "exp"; }

EyringForm parse_eyring_form(std::string_view name) {
  if (name == "sinh") return EyringForm::kSinh;
  if (name == "exp") return EyringForm::kExp;
  throw std::invalid_argument("unknown Eyring form '" + std::string(name) +
                              "'; allowed: sinh, exp");
}

EyringLaw::EyringLaw(const EyringParams& p) noexcept : p_(p) {
  const double kt = kBoltzmann * p.temperature;
  alpha0_ = p.jump_distance * kt / kPlanck *
            std::exp(-p.activation_energy / (kGasConstant * p.temperature));
  alpha_ = alpha0_ * p.rate_scale;
  beta_ = p.jump_distance / (2.0 * kt * p.bonds_per_newton);
  inv_alpha_ = 1.0 / alpha_;
  inv_two_alpha_ = 0.5 / alpha_;
  inv_beta_ = 1.0 / beta_;
}

std::vector<std::string> EyringLaw::validate(std::string_view prefix) const {
  std::vector<std::string> e = p_.validate(prefix);
  if (!e.empty()) return e;  // derived values of invalid inputs say nothing new
  // Valid inputs can still leave the double range, e.g. dF/(R T) > 745 underflows exp().
  if (!(std::isfinite(alpha_) && alpha_ > 0.0 && std::isfinite(inv_alpha_))) {
    e.push_back(detail::violation(detail::join_key(prefix, "alpha0*rate_scale"), alpha_,
                                  "must be finite and > 0 [m/s] (check activation_energy, "
                                  "temperature, rate_scale)"));
  }
  if (!(std::isfinite(beta_) && beta_ > 0.0 && std::isfinite(inv_beta_))) {
    e.push_back(detail::violation(detail::join_key(prefix, "beta"), beta_,
                                  "must be finite and > 0 (check jump_distance, temperature, "
                                  "bonds_per_newton)"));
  }
  return e;
}

}  // namespace creepdem::rpt
