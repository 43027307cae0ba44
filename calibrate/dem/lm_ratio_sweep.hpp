#pragma once
// Parameter sweeps of a study on the DEM, built on the generic engine calibrate/sweep.hpp: the
// LM-to-FJ ratio sensitivity of the seed's Fig. 8 (creep strain of one hold against normalised
// time, one curve per ratio) and sweeps of any parameter the calibration layer overrides
// (study::ParameterOverrides), with the creep test (UCMCT) or the UCS test as the model.
//
// The swept parameter is named by its key in calibrate/dem/parameters.hpp, with its unit
// suffix (`effective_modulus_GPa`, `cohesion_MPa`, `tensile_strength_MPa`, `control_gap_mm`,
// `target_lm_to_fj_ratio`, `temperature_K` of the RPT law, creep test only); inside
// everything is SI. A ratio of 0 means g_c = g_i (every pair
// within the installation gap is a flat joint, studies/README.md), since a solved g_c cannot
// reach an empty LM set.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "calibrate/objective.hpp"
#include "calibrate/sweep.hpp"
#include "study/study_file.hpp"

namespace creepdem::calibrate::dem {

// One sweepable study parameter: the user-facing key (unit-suffixed) and the model's name,
// derived from the entries of calibrate/dem/parameters.hpp.
struct SweepParameter {
  std::string key;                 // "cohesion_MPa"
  std::string name;                // "cohesion" (Model parameter, SI)
  std::string unit;                // "Pa"
  double to_si = 1.0;              // user value * to_si = SI value
  bool strictly_positive = false;  // moduli: 0 is not a material
  bool non_negative = false;       // strengths, ratio
};
[[nodiscard]] const std::vector<SweepParameter>& sweep_parameters();
[[nodiscard]] const SweepParameter* find_sweep_parameter(const std::string& key);

inline constexpr const char* kRatioKey = "target_lm_to_fj_ratio";
// The seed's Fig. 8 ratios (0 %, 5 %, 10 %, 17.5 %, 25 %).
[[nodiscard]] std::vector<double> default_ratios();

enum class SweepTest { creep, ucs };

// "0,0.05,0.1" -> values. An item that is not a number (or not a non-negative integer for
// seeds) adds a message naming the flag, the position and the text, and stands as NaN in the
// values (SweepPlan::validate leaves NaN to this message); "" gives an empty list.
[[nodiscard]] std::vector<double> parse_value_list(const std::string& flag, const std::string& text,
                                                   std::vector<std::string>& errors);
[[nodiscard]] std::vector<std::uint64_t> parse_seed_list(const std::string& flag,
                                                         const std::string& text,
                                                         std::vector<std::string>& errors);

// What the user asked for, in user units. validate() returns every violation, each naming the
// key, the value and the constraint, before anything runs or touches the disk.
struct SweepPlan {
  std::string parameter = kRatioKey;
  std::vector<double> values;        // user units
  std::vector<std::uint64_t> seeds;  // specimen seeds; empty = the study's seed
  SweepTest test = SweepTest::creep;
  int curve_stage = 1;         // study stage (1-based) whose hold is plotted
  bool through_stage = false;  // run the schedule only up to curve_stage

  [[nodiscard]] std::vector<std::string> validate(const study::Study& study) const;
  // The engine's spec (SI values, seeds filled). Call after validate() found nothing.
  [[nodiscard]] SweepSpec spec(const study::Study& study) const;
};

// The creep test (UCMCT) as a calibrate::Model. One evaluation = genesis (cached) + the study's
// schedule with the parameters applied. Responses (SI): lm_to_fj_ratio_reached,
// linear_contacts, flat_joints, control_gap, youngs_modulus, peak_stress, failed (0/1),
// creep_strain_stage<k> (eps1 at the end minus at the start of every hold k that ran),
// steps, wall_seconds, and the hold curve of `curve_stage` as curve.t_norm.<i> /
// curve.creep_strain.<i> (t / planned hold duration, eps1 - eps1 at the hold start), which
// travels through the executors and the cache like any response.
struct CreepModelOptions {
  int curve_stage = 1;
  bool through_stage = false;
  std::string cache_dir;  // genesis specimens
  int omp_threads = 1;    // per evaluation (1 when evaluations run side by side)
  std::function<void(const std::string&)> log;  // one line per finished evaluation (may be empty)
};

class DemCreepModel final : public Model {
 public:
  DemCreepModel(study::Study study, CreepModelOptions options);
  Evaluation evaluate(const std::map<std::string, double>& params,
                      std::uint64_t specimen_seed) override;
  [[nodiscard]] std::string cache_identity() const override;
  [[nodiscard]] std::vector<ParameterInfo> parameters() const override;
  [[nodiscard]] std::vector<ResponseInfo> responses() const override;
  // The study one evaluation runs (parameters applied, schedule cut if through_stage).
  [[nodiscard]] study::Study study_for(const std::map<std::string, double>& params,
                                       std::uint64_t seed) const;

 private:
  study::Study study_;
  CreepModelOptions opt_;
};

struct CreepCurve {
  std::vector<double> t_norm, creep_strain;
};
[[nodiscard]] CreepCurve curve_of(const Evaluation& e);
// The result without curve points and wall times: what goes into the summary CSV, identical
// for any executor (wall time is provenance, not a result).
[[nodiscard]] SweepResult without_curves(const SweepResult& r);

// Output files in `dir` (which must exist), each written atomically:
//   summary.csv     write_sweep_csv of without_curves(): one row per value x seed
//   curves.csv      <parameter>,specimen_seed,t_over_stage_duration,creep_strain
//   provenance.json study path, FNV-1a 64 of the study text, version, seeds, plan, wall times
//   study.toml      the study text as read
//   figures/        creep_curves.png (gnuplot, one curve per value) with its script and data
struct SweepRunInfo {
  std::string started_utc;
  double wall_seconds = 0;
  std::size_t workers = 1, ranks = 1;
  int omp_threads = 1;
};
void write_curves_csv(const std::string& path, const SweepPlan& plan, const SweepResult& r);
void write_provenance(const std::string& path, const study::Study& study, const SweepPlan& plan,
                      const SweepResult& r, const SweepRunInfo& info);
// Throws io::GnuplotError if gnuplot fails; the CSVs do not depend on it.
void write_curve_figure(const std::string& dir, const SweepPlan& plan, const SweepResult& r,
                        const std::string& gnuplot = "gnuplot");

}  // namespace creepdem::calibrate::dem
