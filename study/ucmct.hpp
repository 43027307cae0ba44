#pragma once
// The uniaxial multistage creep test (UCMCT, seed section 5.1 steps 6-8) and a plain UCS test
// on a genesis specimen.
//
// Platens are the genesis walls kBottomPlaten/kTopPlaten. Stage 0 loads to sigma_i; every
// stage k then loads at the constant strain rate (both platens at v = rate * H / 2, H the
// current platen gap) until sigma_1 reaches the stage stress, and holds it by the wall servo
// (Potyondy & Cundall 2004; docs/physics.md eq. 3.4-1) for lab_duration * time_scale of DEM time.
// sigma_1 is the mean platen force over the current width between the outer edges of the two gage
// particles; eps1 and eps3 come from the measurement circle at the centre (Itasca PFC "Measured
// Quantities"; docs/physics.md eq. 3.5-2), compression positive.
//
// Time scale t_DEM / t_lab (RunRecord::time_scale), by TimeScaleMode:
//  - given: the study's value;
//  - friction_rate_scale: 1 / S of the RPT law (t_lab = S t_DEM while inertia is negligible,
//    docs/rpt.md section 1);
//  - lab_stage1_creep_strain (the seed's way): stage 1 holds until the circle's creep strain
//    (eps1 - eps1 at the start of the hold) equals the lab value; ratio = t_DEM / t_lab of
//    stage 1, then used for every later stage. If the strain is not reached within
//    max_stage1_dem_s, the ratio at that limit is used and the record says it is a lower bound.
//
// With test.confining_stress = sigma3 > 0, two servoed vertical walls hold the lateral stress
// (wall force / platen gap) at sigma3 from the start; stage 0 loads to max(sigma_i, sigma3), the
// stage stresses are sigma1, and sigma1 is the platen force over the wall distance.
//
// With test.hold_acceleration = K > 1, each hold runs at t_DEM / t_lab = time_scale / K: the
// RPT rate scale (and the stress-corrosion rate) is K times the study's while it lasts, its
// DEM duration is a K-th, and the lab clock advances K / time_scale per DEM second. The ramps
// are unchanged. This is exact while the hold is quasi-static (inertia negligible), which the
// convergence study of docs/performance.md checks.
//
// Control decisions are taken every `chunk_steps` cycles from the state at the chunk end, so
// a run restored from a checkpoint (taken between chunks) continues bit-identically.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dem/archive.hpp"
#include "dem/simulation.hpp"
#include "study/genesis.hpp"
#include "study/run_record.hpp"
#include "study/study_file.hpp"

namespace creepdem::study {

struct Progress {
  std::int32_t stage = 0;
  std::string phase;  // loading | creep | post-failure | done
  double t_dem = 0, sigma1 = 0, eps1 = 0;
  std::int64_t tension_cracks = 0, shear_cracks = 0, steps = 0;
  double fraction = 0;  // of the planned DEM time (estimate)
  // Cycles left in the remaining schedule at the current time step: the rest of the current
  // ramp or hold, then every later stage's ramp (stress rise / (E* * strain rate)) and hold,
  // and the final loading; an estimate, since a specimen that fails early ends sooner.
  double steps_left = 0;
  // The holds are timed by the search limit max_stage1_dem_s while the stage-1 time scale is
  // not yet known (lab_stage1_creep_strain): steps_left is then an upper bound.
  bool steps_left_upper_bound = false;
};

enum class AdvanceResult { budget, stage_end, done };

class UcmctRun {
 public:
  // A fresh run on the specimen.
  UcmctRun(const Study& study, const Sample& sample);
  // A run resumed from archives written by save().
  UcmctRun(const Study& study, const dem::Archive& sim, const dem::Archive& runner,
           RunRecord record);

  // Steps whole chunks until `wall_seconds` of wall time are used, a stage ends or the test is
  // over.
  AdvanceResult advance(double wall_seconds);
  [[nodiscard]] bool done() const { return phase_ == Phase::done; }

  // Engine checkpoint + runner state; with the record these restore the run exactly.
  [[nodiscard]] dem::Archive sim_archive() const { return sim_.checkpoint(); }
  [[nodiscard]] dem::Archive runner_archive() const;
  [[nodiscard]] const RunRecord& record() const { return record_; }
  // The record with the summary filled (E, peak, cracks, final snapshot).
  [[nodiscard]] RunRecord finish();
  [[nodiscard]] Progress progress() const;
  [[nodiscard]] const dem::Simulation& simulation() const { return sim_; }

 private:
  enum class Phase : std::int32_t { loading = 0, creep = 1, post_failure = 2, done = 3 };
  void start_loading(std::int32_t stage);
  void start_creep();
  void next_stage();
  void check_ball_motion() const;  // throws when the integration has diverged
  void control();
  void measure();
  void sample_row(bool force);
  void snapshot();
  void fail(StageKind during, const std::string& why);
  void set_platen_velocity();
  [[nodiscard]] bool confined() const;
  void add_confining_walls();
  void hold_confinement();  // lateral servo targets for the current platen gap
  void set_servo(double stress);
  void end_stage_record();
  [[nodiscard]] double planned_total() const;
  // DEM time left in the schedule from the current state (Progress::steps_left).
  [[nodiscard]] double planned_remaining() const;
  // t_DEM / t_lab for the planning of holds: the known scale, else the search limit's.
  [[nodiscard]] double planning_time_scale() const;
  [[nodiscard]] double platen_gap() const;
  // test.hold_acceleration K in a hold (and in the post-failure phase of a creep failure),
  // else 1.
  [[nodiscard]] double acceleration() const;
  // DEM time at the ramps' time scale: t_lab = equivalent_time() / time_scale. Equal to the
  // DEM time when K = 1.
  [[nodiscard]] double equivalent_time() const;
  // The friction law's rate scale and the stress-corrosion rate for acceleration().
  void apply_acceleration();

  const Study& study_;
  dem::Simulation sim_;
  RunRecord record_;
  // Runner state (all of it goes into runner_archive()).
  Phase phase_ = Phase::loading;
  std::int32_t stage_ = 0;  // 0 = to sigma_i, 1..n the study stages, n+1 final loading
  std::int32_t gage_left_ = 0, gage_right_ = 0;
  double h0_ = 0;  // platen gap at the start of the test
  double target_ = 0, hold_dem_ = 0;
  double t_phase_ = 0, eps_phase_ = 0;
  double next_sample_ = 0;
  std::int64_t log_index_ = 0;
  double peak_ = 0, peak_eps_ = 0;
  double win_t_ = 0, win_eps_ = 0, min_rate_ = 0, min_rate_eps_ = 0;
  std::int64_t win_count_ = 0;  // creep-rate windows completed in this hold
  double fail_eps_ = 0, fail_t_ = 0;
  double time_scale_ = 0;  // 0 = not yet known
  double extra_time_ = 0;  // (K - 1) x DEM time of the finished accelerated phases
  bool stage_end_flag_ = false;
  // Measured at the last chunk end (not state: recomputed from the engine).
  double sigma1_ = 0, eps1_ = 0, eps3_ = 0, width_ = 0, sigma3_ = 0;
};

// Runs a whole study on its (cached) specimen, reporting progress.
struct RunOptions {
  std::string cache_dir;
  std::function<void(const std::string&)> log;
  bool adapt_threads = true;  // DriveOptions::adapt_threads (fewer threads under load)
  // Called between chunks about every progress_interval wall seconds (results do not depend
  // on it); an exception it throws ends the run (the Python module's Ctrl-C).
  std::function<void(const Progress&)> progress;
  double progress_interval = 1.0;  // [s] wall
};
[[nodiscard]] RunRecord run_study(const Study& study, const RunOptions& opt = {});

// --- plain UCS test -------------------------------------------------------------------------
// Parameters a calibration may change without editing the study (E* applies to LM and FJ).
struct ParameterOverrides {
  std::optional<double> effective_modulus;  // [Pa]
  std::optional<double> cohesion;           // [Pa]
  std::optional<double> tensile_strength;   // [Pa]
  std::optional<double> control_gap;        // [m] (replaces a target ratio)
  // Test physics a discrepancy fit varies (discovery/dem_base.hpp). Stress corrosion acts on
  // the test only. The temperature is part of the specimen's cache key (the release runs with
  // the friction law), so run_study re-makes the specimen at a new T; DemBase instead runs
  // every temperature on one specimen (UcmctRun on its Sample).
  std::optional<dem::StressCorrosionParams> stress_corrosion;  // replaces the study's table
  std::optional<double> temperature;                           // [K] of the RPT friction law
};
[[nodiscard]] Study with_overrides(Study s, const ParameterOverrides& o);

// The current time as ISO 8601 UTC, for provenance.
[[nodiscard]] std::string utc_now();

struct UcsResult {
  double youngs_modulus = 0;         // [Pa] least-squares slope of sigma1 - sigma3 vs eps1 over
                                     // [0.1, 0.5] of its peak (ISRM "average" modulus; sigma3 = 0
                                     // unless the study is confined)
  double youngs_modulus_platen = 0;  // [Pa] the same fit against the platen strain (whole
                                     // specimen, its ends and platen contacts included)
  double peak_stress = 0;            // [Pa]
  double strain_at_peak = 0;         // eps1 (circle) at the peak
  std::int64_t tension_cracks = 0, shear_cracks = 0;
  GenesisSummary genesis;
  std::vector<SeriesRow> series;  // the sampled run, up to its end (failure plus margin)
  std::int64_t steps = 0;
  double wall_seconds = 0;
};
// Loads at the study's strain rate from the genesis state to failure (no holds).
[[nodiscard]] UcsResult run_ucs_test(const Study& study, const ParameterOverrides& o = {},
                                     const RunOptions& opt = {});

// UCS modulus of a run without loading ramps: the least-squares slope of the deviator
// sigma1 - sigma3 against the given strain column for the deviator in [0.1, 0.5] of its peak,
// up to failure (sigma3 = 0 in a uniaxial run: sigma1 in [0.1, 0.5] of the peak).
[[nodiscard]] double ucs_modulus(const RunRecord& r, double SeriesRow::*strain);

// Slope of y(x) by least squares over the points with y in [lo, hi]; 0 if fewer than 3.
[[nodiscard]] double fit_slope(const std::vector<double>& x, const std::vector<double>& y,
                               double lo, double hi);

}  // namespace creepdem::study
