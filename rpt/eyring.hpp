#pragma once
// Rate process theory (Eyring 1936; Mitchell & Soga, Fundamentals of Soil Behavior, ch. on
// time effects): a contact slides by thermally activated jumps of length lambda over barriers
// of free energy dF, and the net sliding rate at mobilised friction mu = T/N is
//
//   sdot = 2 alpha0 S sinh(beta mu)                           (full law)
//        ~ alpha0 S exp(beta mu)          for beta mu >> 1    (seed paper Eq. 6)
//   alpha0 = lambda (k T / h) exp(-dF / (R T))   [m/s]
//   beta   = lambda / (2 k T n1)                 [-]
//
// with n1 bonds per newton of normal force and S a dimensionless time acceleration (S > 1
// makes DEM time stand for S times as much real time; equivalent to lowering dF by R T ln S).
// At the seed paper's Table 1 values alpha0 = 2.727e-15 m/s and beta = 37.08 (its Eq. 6 is
// 2.727e-15 exp(37 mu)). Two notation traps, both resolved by those numbers:
//  - The seed prints beta = 1/(2 k T n1) (Eq. 5) without lambda: that is 1.236e11 1/m, not
//    dimensionless; only lambda/(2 k T n1) = 37.08 is, and it matches.
//  - Some texts write alpha = lambda (2 k T / h) exp(-dF/RT) with sdot ~ (alpha/2) e^{beta mu};
//    that is the same law: alpha/2 = alpha0. The factor 2 belongs only to the sinh form.
// SI units throughout; mu, T, N are magnitudes (compression-positive N > 0).
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace creepdem::rpt {

// CODATA 2018 exact values (SI 2019 redefinition).
inline constexpr double kBoltzmann = 1.380649e-23;   // [J/K]
inline constexpr double kPlanck = 6.62607015e-34;    // [J s]
inline constexpr double kGasConstant = 8.314462618;  // [J/(mol K)] = N_A k, truncated

struct EyringParams {
  double temperature = 293.0;        // T [K]
  double jump_distance = 3e-10;      // lambda [m]
  double activation_energy = 100e3;  // dF [J/mol]
  double bonds_per_newton = 1e9;     // n1 [1/N]
  double rate_scale = 1.0;           // S [-], time acceleration

  // Every violation, each naming `prefix.key`, the value and the constraint.
  [[nodiscard]] std::vector<std::string> validate(std::string_view prefix = "eyring") const;
};

// Which branch of the law a friction law evaluates: the full sinh law, or its large-argument
// exponential approximation (the seed paper's Eq. 6).
enum class EyringForm { kSinh, kExp };

[[nodiscard]] std::string to_string(EyringForm f);
// Accepts "sinh" and "exp"; throws std::invalid_argument naming the value and the choices.
[[nodiscard]] EyringForm parse_eyring_form(std::string_view name);

// The law with its derived constants precomputed (exp() once, not per contact).
class EyringLaw {
 public:
  EyringLaw() : EyringLaw(EyringParams{}) {}
  // Does not throw; an invalid parameter set is reported by validate().
  explicit EyringLaw(const EyringParams& p) noexcept;

  [[nodiscard]] const EyringParams& params() const noexcept { return p_; }
  [[nodiscard]] double alpha0() const noexcept { return alpha0_; }  // unscaled [m/s]
  [[nodiscard]] double alpha() const noexcept { return alpha_; }    // alpha0 S [m/s]
  [[nodiscard]] double beta() const noexcept { return beta_; }      // [-]

  // Sliding rate [m/s] at mobilised friction mu (odd in mu).
  [[nodiscard]] double rate_sinh(double mu) const noexcept {
    return 2.0 * alpha_ * std::sinh(beta_ * mu);
  }
  [[nodiscard]] double rate_exp(double mu) const noexcept { return alpha_ * std::exp(beta_ * mu); }
  [[nodiscard]] double rate(EyringForm f, double mu) const noexcept {
    return f == EyringForm::kSinh ? rate_sinh(mu) : rate_exp(mu);
  }
  // Inverses: the friction mobilised at sliding speed v >= 0. mu_sinh(0) = 0; mu_exp is
  // negative below v = alpha0 S and -inf at v = 0 (callers clamp, see RptVelocityFriction).
  [[nodiscard]] double mu_sinh(double v) const noexcept {
    return std::asinh(v * inv_two_alpha_) * inv_beta_;
  }
  [[nodiscard]] double mu_exp(double v) const noexcept {
    return std::log(v * inv_alpha_) * inv_beta_;
  }
  [[nodiscard]] double mu(EyringForm f, double v) const noexcept {
    return f == EyringForm::kSinh ? mu_sinh(v) : mu_exp(v);
  }

  // Parameter violations plus derived-constant failures (e.g. alpha0 S underflowing to 0).
  [[nodiscard]] std::vector<std::string> validate(std::string_view prefix = "eyring") const;

 private:
  EyringParams p_;
  double alpha0_, alpha_, beta_, inv_alpha_, inv_two_alpha_, inv_beta_;
};

}  // namespace creepdem::rpt
