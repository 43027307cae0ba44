#pragma once
// Quasi-Newton calibration ("newton"): the paired targets of the staged strategy (one free
// parameter per target, default_stages) solved as one square system g(u) = 0 instead of one
// 1-D root at a time. The Jacobian comes from forward differences, all columns evaluated as one
// parallel batch (n DEM runs at once on n workers); every further step is a single evaluation
// followed by Broyden's rank-one update (Broyden 1965; Nocedal & Wright 2006, Eq. 11.27), so the
// weak cross-couplings (sigma_peak on E*, E on c) cost no extra sweeps. Steps are clipped to
// the unit cube and to max_step; a step that does not lower max_i |g_i| / tol_i is halved.
// When it stalls (no usable Jacobian, no decrease), the caller falls back to run_staged from the
// best point, which handles infeasible regions one parameter at a time.
#include <cstdint>
#include <vector>

#include "calibrate/evaluator.hpp"
#include "calibrate/staged.hpp"

namespace creepdem::calibrate {

struct NewtonOutcome {
  bool converged = false;
  std::size_t iterations = 0;  // quasi-Newton steps after the Jacobian batch
  bool stalled = false;        // stopped for a reason other than success or budget
  std::vector<std::string> notes;
};

// Uses options.stages (or default_stages), probe_step (difference step, unit cube) and
// max_step (largest move per step, infinity norm). `tolerance[i]`: accepted |residual| of
// target i (normalised units). Targets without a stage are not solved for (validated upstream).
NewtonOutcome run_newton(Evaluator& evaluator, std::vector<double>& u, std::uint64_t seed,
                         const StagedOptions& options, const std::vector<double>& tolerance);

}  // namespace creepdem::calibrate
