#include "calibrate/dem/dem_model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include <system_error>

#include "calibrate/dem/parameters.hpp"
#include "creepdem/version.hpp"
#include "io/h5_handles.hpp"
#include "study/genesis.hpp"
#include "study/ucmct.hpp"

namespace creepdem::calibrate::dem {

DemUcsModel::DemUcsModel(study::Study study, std::string cache_dir, int omp_threads)
    : study_(std::move(study)),
      cache_dir_(std::move(cache_dir)),
      omp_threads_(omp_threads),
      cores_(omp_get_max_threads()) {}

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
  study::Study s = apply_parameters(study_, params, /*ucs_only=*/true);  // unknown name: InputError
  s.seed = seed;
  study::RunOptions ro;
  ro.cache_dir = cache_dir_;
  Evaluation e;
  try {
    const study::UcsResult r = study::run_ucs_test(s, {}, ro);
    e.responses["youngs_modulus"] = r.youngs_modulus;
    e.responses["youngs_modulus_platen"] =
        r.youngs_modulus_platen;  // the same fit on the platen strain (smooth; a target if the
                                  // study says so)
    e.responses["peak_stress"] = r.peak_stress;
    e.responses["lm_to_fj_ratio"] = r.genesis.lm_to_fj_ratio;
    e.responses["tension_cracks"] = static_cast<double>(r.tension_cracks);
    e.responses["shear_cracks"] = static_cast<double>(r.shear_cracks);
    e.responses["wall_seconds"] = r.wall_seconds;
    e.feasible = r.youngs_modulus > 0.0 && r.peak_stress > 0.0 && std::isfinite(r.youngs_modulus);
    if (!e.feasible) e.note = "no usable stress-strain curve (specimen collapsed)";
  } catch (...) {
    e.feasible = false;
    e.note = infeasible_point_note();  // rethrows anything that is not an infeasibility
  }
  return e;
}

std::string infeasible_point_note() {
  try {
    throw;
  } catch (const io::H5Error&) {
    throw;  // the specimen cache could not be read or written: not a property of the point
  } catch (const std::system_error&) {
    throw;  // a file-system failure (std::filesystem::filesystem_error), likewise
  } catch (const std::runtime_error& ex) {
    return ex.what();
  }
}

std::string DemUcsModel::cache_identity() const {
  // The code version and the whole study text: any change to either invalidates old results.
  return std::string("dem-ucs/") + creepdem::kGitDescribe + "/" +
         std::to_string(study::fnv1a64(study_.text));
}

std::vector<ParameterInfo> DemUcsModel::parameters() const {
  return parameter_infos(/*ucs_only=*/true);
}

std::vector<ResponseInfo> DemUcsModel::responses() const {
  return {{"youngs_modulus", "Pa"}, {"youngs_modulus_platen", "Pa"}, {"peak_stress", "Pa"},
          {"lm_to_fj_ratio", ""},   {"tension_cracks", ""},          {"shear_cracks", ""},
          {"wall_seconds", "s"}};
}

}  // namespace creepdem::calibrate::dem
