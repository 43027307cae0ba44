#pragma once
// The DEM as a black box for calibration: one evaluation = genesis (cached) + a UCS test to
// failure at the study's loading rate (study::run_ucs_test). Parameters: the UCS entries of
// calibrate/dem/parameters.hpp (effective_modulus for LM and FJ, cohesion, tensile_strength,
// control_gap); an unknown name throws InputError. Responses: youngs_modulus (E from the
// elastic part of the DEM stress-strain curve, as in the lab), youngs_modulus_platen,
// peak_stress, lm_to_fj_ratio, crack counts, wall_seconds.
//
// Infeasible points: a std::runtime_error from genesis or the test (balls that cannot be
// placed, an isotropic stress not reached, no admissible control gap, a parameter value the
// engine refuses) makes the point infeasible (Evaluation::feasible = false, the message as the
// note). Everything else propagates: std::logic_error (a bug), an HDF5 or file-system failure
// of the specimen cache, bad_alloc.
#include <atomic>
#include <string>

#include "calibrate/objective.hpp"
#include "study/study_file.hpp"

namespace creepdem::calibrate::dem {

class DemUcsModel final : public Model {
 public:
  // `omp_threads` per evaluation; 0 = OpenMP's default thread count at construction
  // (OMP_NUM_THREADS, else all cores) shared out among the evaluations that run at once
  // (set_concurrent_evaluations; 1 thread until an executor says).
  DemUcsModel(study::Study study, std::string cache_dir, int omp_threads);
  Evaluation evaluate(const std::map<std::string, double>& params,
                      std::uint64_t specimen_seed) override;
  [[nodiscard]] std::string cache_identity() const override;
  [[nodiscard]] std::vector<ParameterInfo> parameters() const override;
  [[nodiscard]] std::vector<ResponseInfo> responses() const override;
  void set_concurrent_evaluations(std::size_t n) override { concurrent_ = n; }
  // OpenMP threads the next evaluation will use.
  [[nodiscard]] int threads_per_evaluation() const;

 private:
  study::Study study_;
  std::string cache_dir_;
  int omp_threads_;
  int cores_;
  std::atomic<std::size_t> concurrent_{0};  // 0: not told (MPI ranks, direct calls)
};

// Inside a catch block: the note of the exception in flight if it marks an infeasible point
// (see above), else rethrows it. Shared by the DEM models of calibrate and sweep.
[[nodiscard]] std::string infeasible_point_note();

}  // namespace creepdem::calibrate::dem
