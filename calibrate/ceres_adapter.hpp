#pragma once
// The only user of Ceres: bounded least squares over normalised residuals in the unit cube with
// batch central-difference Jacobians (all 2n stencil points of a Jacobian go out as one batch,
// so a worker pool or MPI farm evaluates them in parallel).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace creepdem::calibrate {

struct CeresOptions {
  double relative_step = 0.05;  // h as a fraction of each (unit) parameter range
  int max_iterations = 30;
  double cost_resolution = 0.0;        // stop when a successful step lowers 0.5*sum r^2 by less
  std::size_t evaluation_reserve = 0;  // stop when fewer evaluations than a step needs remain

  [[nodiscard]] std::vector<std::string> validate() const;
};

// Residuals of each point (weighted, normalised); nullopt = infeasible point.
using BatchResiduals = std::function<std::vector<std::optional<std::vector<double>>>(
    const std::vector<std::vector<double>>& u)>;

struct CeresHooks {
  std::function<bool()> stop;              // e.g. all targets within tolerance
  std::function<std::size_t()> remaining;  // evaluations left in the budget
};

struct CeresOutcome {
  std::vector<double> u;
  double cost = 0.0;  // 0.5 * sum r^2
  int iterations = 0;
  std::string termination;
  bool usable = false;
};

CeresOutcome minimize_ceres(const BatchResiduals& f, std::size_t num_residuals,
                            const std::vector<double>& u0, const CeresOptions& options,
                            const CeresHooks& hooks);

}  // namespace creepdem::calibrate
