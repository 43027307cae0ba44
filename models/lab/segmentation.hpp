#pragma once
// Stage segmentation of a multistage creep record from its stress signal, and per-stage
// analysis (modulus from the loading ramp, creep strain and strain rate in holds).
// Algorithm (docs/models.md "Segmentation"):
//  1. dsigma/dt at every sample by local linear regression over a centred time window w
//     (a first-order Savitzky-Golay filter on irregular sampling): robust to logger noise.
//     Automatic w = 20 median sampling intervals, or 5 when 20 leave no creep hold (coarse
//     logging, e.g. every 10 min for 3-h holds).
//  2. hold where |dsigma/dt| < threshold (auto: 10 % of the largest |dsigma/dt|), else
//     loading/unloading by sign; runs of equal label.
//  3. holds shorter than min_hold become part of the neighbouring ramp (pauses), ramps whose
//     stress change is within the noise band become holds (blips); equal neighbours merge.
//  4. hold level = median stress; ramp ends are then moved to where the raw signal leaves /
//     enters a band (4 noise sigma or 0.5 % of the step) around the neighbouring hold levels,
//     which undoes the widening of ramps by the regression window.
//  5. holds reached by loading whose level is above the baseline by > creep_level_fraction of
//     the range are creep holds; holds reached by unloading are recovery holds.
#include <cstddef>
#include <string>
#include <vector>

#include "models/lab/lab_record.hpp"

namespace creepdem::models {

enum class StageKind { loading, unloading, creep_hold, recovery_hold, other_hold };
[[nodiscard]] const char* to_string(StageKind k);
[[nodiscard]] inline bool is_hold(StageKind k) {
  return k == StageKind::creep_hold || k == StageKind::recovery_hold || k == StageKind::other_hold;
}

struct Stage {
  StageKind kind = StageKind::other_hold;
  std::size_t begin = 0, end = 0;     // sample indices [begin, end)
  double t_begin = 0.0, t_end = 0.0;  // [s] time of first sample and of the next stage start
  double level = 0.0;                 // [Pa] hold: median stress; ramp: stress at its end
};

struct SegmentationResult {
  std::vector<Stage> stages;
  double window = 0.0;          // [s] used
  double rate_threshold = 0.0;  // [Pa/s] used
  double min_hold = 0.0;        // [s] used
  double noise = 0.0;           // [Pa] robust stress-noise estimate
};

// Local linear regression of y(t) over samples with |t_j - t_c| <= half_window around t_c,
// restricted to [lo, hi). Returns value and slope at t_c; false if fewer than 3 samples.
struct LocalFit {
  double value = 0.0, slope = 0.0;
  std::size_t count = 0;
};
[[nodiscard]] LocalFit local_linear_fit(const std::vector<double>& t, const std::vector<double>& y,
                                        double t_c, double half_window, std::size_t lo,
                                        std::size_t hi);

[[nodiscard]] SegmentationResult segment_stress(const std::vector<double>& time,
                                                const std::vector<double>& stress,
                                                const SegmentationSettings& settings);

struct StageSummary {
  std::size_t index = 0;
  StageKind kind = StageKind::other_hold;
  double t_begin = 0.0, t_end = 0.0;                                            // [s]
  double stress_begin = 0.0, stress_end = 0.0, level = 0.0, peak_stress = 0.0;  // [Pa]
  // Ramps: secant-free regression modulus of stress vs axial strain over the 10-90 % stress band.
  double modulus = 0.0;  // [Pa]; for creep holds: modulus of the preceding loading ramp
  double modulus_r2 = 0.0;
  // Holds: strain gained during the hold and local-regression strain rates.
  double creep_strain = 0.0;                                    // [-]
  double lateral_creep_strain = 0.0;                            // [-], 0 without lateral strain
  double rate_initial = 0.0, rate_final = 0.0, rate_min = 0.0;  // [1/s]
  // Tertiary creep: the final rate exceeds 3x the minimum rate reached earlier in the hold.
  // Smaller rises are lab fluctuations (Z3 Leine hold 3 rises by 1.9x without tertiary creep).
  bool accelerating = false;
};

[[nodiscard]] std::vector<StageSummary> analyse_stages(const LabRecord& record,
                                                       const SegmentationResult& seg,
                                                       const SegmentationSettings& settings);

// Table output: CSV with unit-suffixed headers, and Markdown for report.md.
[[nodiscard]] std::string stage_table_csv(const std::vector<StageSummary>& s);
[[nodiscard]] std::string stage_table_markdown(const std::vector<StageSummary>& s);

}  // namespace creepdem::models
