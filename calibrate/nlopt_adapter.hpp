#pragma once
// The only user of NLopt: derivative-free minimisation of a scalar misfit over the unit cube.
// NLopt's methods are sequential (one point per call), so they cannot use a worker pool; the
// staged strategy, Ceres Jacobians, noise estimation and sweeps are the batch-parallel paths.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace creepdem::calibrate {

struct NloptOptions {
  std::string algorithm = "bobyqa";  // bobyqa cobyla neldermead sbplx | crs2_lm esch isres
  std::size_t max_evaluations = 60;
  double ftol_abs = 0.0;      // stop when one step improves the misfit by less (noise-based)
  double xtol_rel = 1e-6;     // relative step in the unit cube below which to stop
  double initial_step = 0.1;  // unit-cube step for the local methods' first simplex / trust region
  unsigned population = 0;    // global methods; 0 = NLopt default
  std::uint64_t random_seed = 1;  // global methods are stochastic: fixed seed, repeatable run

  [[nodiscard]] std::vector<std::string> validate() const;
};

struct NloptOutcome {
  std::vector<double> u;  // best point found
  double value = 0.0;
  int status = 0;  // nlopt_result
  std::string status_text;
  std::size_t calls = 0;
};

// f(u, stop): misfit at u; set stop = true to end the run (e.g. all targets within tolerance).
using ScalarObjective = std::function<double(const std::vector<double>& u, bool& stop)>;

NloptOutcome minimize_nlopt(const ScalarObjective& f, const std::vector<double>& u0,
                            const NloptOptions& options);

std::vector<std::string> nlopt_algorithm_names();
bool is_global_nlopt_algorithm(const std::string& name);

}  // namespace creepdem::calibrate
