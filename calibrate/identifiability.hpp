#pragma once
// Local identifiability from the Jacobian of the weighted normalised residuals with respect to
// the unit-cube parameters at the solution (Bates & Watts, Nonlinear Regression Analysis, 1988,
// sec. 2.2-2.3: approximate covariance (J^T J)^-1 and its correlation matrix). A trade-off is a
// parameter pair with |correlation| near 1 or a singular value of J below the resolution set by
// the response noise.
#include <cstddef>
#include <string>
#include <vector>

namespace creepdem::calibrate {

struct TradeOff {
  std::string first, second;
  double correlation = 0.0;
};

struct IdentifiabilityReport {
  bool computed = false;
  std::vector<std::string> parameters;        // free parameters (columns)
  std::vector<std::string> targets;           // rows
  std::vector<std::vector<double>> jacobian;  // d(sqrt(w) r)/du, rows = targets
  std::vector<double> singular_values;        // of J, descending
  double condition_number = 0.0;              // of J^T J = (s_max / s_min)^2; inf if singular
  std::size_t rank = 0;                       // singular values above the resolution
  double resolution = 0.0;                    // singular values below this count as zero
  std::vector<std::vector<double>>
      correlation;  // of the pseudo-inverse of J^T J; +-1 along null directions
  std::vector<std::vector<double>> null_directions;  // unit vectors in parameter space
  std::vector<TradeOff> trade_offs;
  bool identifiable = false;
  std::vector<std::string> messages;  // plain-language findings for the report
};

struct IdentifiabilityOptions {
  double correlation_threshold = 0.95;
  double relative_singular_floor = 1e-3;  // s_i < floor * s_max is treated as zero
};

// `jacobian_noise`: standard deviation of one Jacobian entry caused by the response noise
// (sqrt(2) sigma_r / (2 h)); singular values below it are not resolvable.
IdentifiabilityReport analyse_identifiability(const std::vector<std::string>& parameters,
                                              const std::vector<std::string>& targets,
                                              const std::vector<std::vector<double>>& jacobian,
                                              double jacobian_noise,
                                              const IdentifiabilityOptions& options);

}  // namespace creepdem::calibrate
