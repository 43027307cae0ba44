#pragma once
// The DEM as a black box for calibration: one evaluation = genesis (cached) + a UCS test to
// failure at the study's loading rate (study::run_ucs_test). Parameters: effective_modulus
// (E*, LM and FJ), cohesion, tensile_strength, control_gap; responses: youngs_modulus (E from
// the elastic part of the DEM stress-strain curve, as in the lab), peak_stress, lm_to_fj_ratio.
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
  Evaluation evaluate(const std::map<std::string, double>& params, std::uint64_t specimen_seed) override;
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

}  // namespace creepdem::calibrate::dem
