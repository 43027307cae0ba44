#include "calibrate/dem/dem_model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "creepdem/version.hpp"
#include "study/genesis.hpp"
#include "study/ucmct.hpp"

namespace creepdem::calibrate::dem {

DemUcsModel::DemUcsModel(study::Study study, std::string cache_dir, int omp_threads)
    : study_(std::move(study)), cache_dir_(std::move(cache_dir)), omp_threads_(omp_threads), cores_(omp_get_max_threads()) {}

int DemUcsModel::threads_per_evaluation() const {
  if (omp_threads_ > 0) return omp_threads_;
  const std::size_t n = concurrent_.load();
  if (n == 0) return 1;
  return std::max(1, cores_ / static_cast<int>(n));
}

Evaluation DemUcsModel::evaluate(const std::map<std::string, double>& params, std::uint64_t seed) {
  // Per calling thread: side-by-side workers do not oversubscribe the cores, and a lone
  // evaluation (a Newton step) gets them all. Results are bit-identical for any count.
  omp_set_num_threads(threads_per_evaluation());
  study::Study s = study_;
  s.seed = seed;
  study::ParameterOverrides o;
  for (const auto& [k, v] : params) (void)study::set_parameter_override(o, k, v);  // the problem checked the names
  study::RunOptions ro;
  ro.cache_dir = cache_dir_;
  Evaluation e;
  try {
    const study::UcsResult r = study::run_ucs_test(s, o, ro);
    e.responses["youngs_modulus"] = r.youngs_modulus;
    e.responses["youngs_modulus_platen"] = r.youngs_modulus_platen;  // the same fit on the platen strain (smooth; a target if the study says so)
    e.responses["peak_stress"] = r.peak_stress;
    e.responses["lm_to_fj_ratio"] = r.genesis.lm_to_fj_ratio;
    e.responses["tension_cracks"] = static_cast<double>(r.tension_cracks);
    e.responses["shear_cracks"] = static_cast<double>(r.shear_cracks);
    e.responses["wall_seconds"] = r.wall_seconds;
    e.feasible = r.youngs_modulus > 0.0 && r.peak_stress > 0.0 && std::isfinite(r.youngs_modulus);
    if (!e.feasible) e.note = "no usable stress-strain curve (specimen collapsed)";
  } catch (const std::exception& ex) {
    // A specimen that cannot be built or tested at this point is infeasible, not fatal.
    e.feasible = false;
    e.note = ex.what();
  }
  return e;
}

std::string DemUcsModel::cache_identity() const {
  // The code version and the whole study text: any change to either invalidates old results.
  return std::string("dem-ucs/") + creepdem::kGitDescribe + "/" + std::to_string(study::fnv1a64(study_.text));
}

std::vector<ParameterInfo> DemUcsModel::parameters() const {
  const double inf = std::numeric_limits<double>::infinity();
  return {{"effective_modulus", "Pa", 0.0, inf}, {"cohesion", "Pa", 0.0, inf},
          {"tensile_strength", "Pa", 0.0, inf}, {"control_gap", "m", -inf, inf}};
}

std::vector<ResponseInfo> DemUcsModel::responses() const {
  return {{"youngs_modulus", "Pa"}, {"youngs_modulus_platen", "Pa"}, {"peak_stress", "Pa"}, {"lm_to_fj_ratio", ""},
          {"tension_cracks", ""}, {"shear_cracks", ""}, {"wall_seconds", "s"}};
}

}  // namespace creepdem::calibrate::dem
