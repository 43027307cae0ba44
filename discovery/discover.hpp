#pragma once
// The discrepancy workflow (docs/discovery.md): localise where the calibrated base model and
// the record disagree, name the missing effect from the library (effects.hpp) by an
// information criterion corrected for correlated noise, a held-out-stage check and a block
// bootstrap, then re-fit with the effect on and measure the gap before and after.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "discovery/base_model.hpp"
#include "discovery/statistics.hpp"
#include "models/lab/lab_record.hpp"
#include "models/lab/segmentation.hpp"

namespace creepdem::discovery {

struct DiscoveryOptions {
  std::string base = "burgers";      // burgers | norton_burgers (discover), dem (DemBase)
  std::vector<std::string> effects;  // candidate keys; empty = the whole library
  std::size_t max_fit_points = 600;  // uniform subsample of the record used by every fit
  double bic_threshold = 10.0;       // accept only if Delta BIC > this (Kass & Raftery 1995)
  std::size_t bootstrap_resamples = 10;
  double bootstrap_acceptance = 0.8;    // fraction of resamples that must accept, stably
  double stability_factor = 3.0;        // resampled effect size within this factor of the fit
  double noise_window = 0.0;            // [s] local-regression window of the noise estimate;
                                        // 0 = a sixth of the median hold duration
  double significance = 0.01;           // family-wise level of the localisation flags
  std::uint64_t seed = 1;               // block-bootstrap draws (models/random.hpp)
  double relative_tolerance = 1e-8;     // CVODE
  int max_iterations = 300;             // Ceres, per fit (60 left some fits short of convergence)
  double damage_exponent = 4.0;         // fixed r of the damage effect
  double temperature_bin = 2.0 * 3600;  // [s] bin of the temperature history's breakpoints
  bool correlated_noise = true;         // N_eff = N/tau_int in the BIC; false = plain N (the
                                        // uncorrected criterion, kept to show what it does)
  // Iterative discovery (continuum bases): after an effect is named it joins the base, which
  // is re-fitted and localised again, until no candidate is accepted or this many effects are
  // named. 1 = a single step.
  std::size_t max_effects = 3;

  [[nodiscard]] std::vector<std::string> validate() const;
};

// Residual summary of one phase of one stage (loading jump, primary, secondary, tertiary,
// unloading, recovery, other).
struct PhaseResidual {
  std::size_t stage = 0;  // 1-based stage number of the segmentation
  models::StageKind kind = models::StageKind::other_hold;
  std::string phase;
  double t_begin = 0.0, t_end = 0.0;  // [s]
  std::size_t points = 0;
  double bias = 0.0, rmse = 0.0;      // [-] model - data
  double bias_z = 0.0, bias_p = 1.0;  // against the AR(1) noise (N_eff-corrected)
  RunsTest runs;                      // on the prewhitened residuals
  LjungBox ljung_box;                 // on the prewhitened residuals
  bool significant = false;           // any p below significance / (3 x number of phases)
};

struct Localisation {
  NoiseEstimate noise;    // from the record (base residuals detrended per hold)
  double rmse = 0.0;      // [-] over the whole record
  RunsTest runs;          // whole record, prewhitened
  LjungBox ljung_box;     // whole record, prewhitened
  Regression covariates;  // hold residuals on stress, time in stage, T, strain
  std::vector<PhaseResidual> phases;
};

struct BootstrapSummary {
  std::size_t resamples = 0, accepted = 0, stable = 0;
  double parameter_median = 0.0, parameter_lo = 0.0, parameter_hi = 0.0;  // 16/84 %
  [[nodiscard]] double acceptance() const {
    return resamples ? static_cast<double>(stable) / static_cast<double>(resamples) : 0.0;
  }
};

struct CandidateScore {
  Effect effect = Effect::seating;
  std::string not_applicable;  // reason, empty when the candidate was fitted
  EffectFit fit;
  double delta_bic = 0.0;
  double n_eff = 0.0, tau_int = 1.0;  // effective sample size of the candidate's residuals
  double heldout_base = 0.0, heldout_candidate = 0.0;  // sum of squares on held-out stages
  bool heldout_done = false;
  std::optional<BootstrapSummary> bootstrap;
  bool pass_bic = false, pass_heldout = false, pass_bootstrap = false;
  [[nodiscard]] bool accepted() const { return pass_bic && pass_heldout && pass_bootstrap; }
  [[nodiscard]] std::string verdict() const;
};

struct GapRow {
  std::size_t stage = 0;
  models::StageKind kind = models::StageKind::other_hold;
  double t_begin = 0.0, t_end = 0.0;
  std::size_t points = 0;
  double rmse_before = 0.0, rmse_after = 0.0, bias_before = 0.0, bias_after = 0.0;
};

// One round of an iterative discovery: the base (with the effects named before it), its
// candidates, what was named, and the gap after the round.
struct DiscoveryRound {
  std::string base;  // e.g. "burgers+norton"
  std::vector<CandidateScore> candidates;
  std::optional<Effect> named;  // nullopt: the round that stopped the sequence
  std::vector<Effect> competing;
  double rmse_before = 0.0, rmse_after = 0.0;  // [-] whole record, this round's base / result
  std::vector<double> stage_rmse_after;        // [-] per stage, after this round
};

struct DiscoveryResult {
  std::string base;
  std::size_t fit_points = 0;
  models::SegmentationResult segmentation;
  std::vector<models::StageSummary> stages;
  EffectFit base_fit;
  Localisation before, after;
  std::vector<CandidateScore> candidates;
  std::optional<Effect> named;
  // Candidates that also passed Delta BIC and the held-out check with a Delta BIC within
  // bic_threshold of the named one: the record does not discriminate between them.
  std::vector<Effect> competing;
  EffectFit final_fit;  // the base fit when nothing is named
  std::vector<double> times, data, prediction_before, prediction_after;  // full record
  std::vector<GapRow> gap;
  double rmse_before = 0.0, rmse_after = 0.0;  // [-] whole record
  double seconds = 0.0;
  std::vector<EffectInfo> effect_infos;  // the base's realisation of each effect
  // Iterative discovery: every round in order (the first is the one above), and the effects
  // named, in order. final_fit, prediction_after, after, gap and rmse_after then describe the
  // model with all of them.
  std::vector<DiscoveryRound> rounds;
  std::vector<Effect> named_sequence;
  // The base's EffectInfo of e (the library's if the base gave none).
  [[nodiscard]] const EffectInfo& info_of(Effect e) const;
};

// The workflow against any base model. `stages` index the record samples.
[[nodiscard]] DiscoveryResult run_discovery(const BaseModel& base, const models::LabRecord& record,
                                            const models::SegmentationResult& segmentation,
                                            const std::vector<models::StageSummary>& stages,
                                            const DiscoveryOptions& options);

// The stress history the continuum models are driven with: holds at their median levels (as
// models::idealised_history) joined by ramps whose start and end come from a straight line
// fitted to the ramp samples, so a ramp sampled between sparse hold samples keeps its true
// timing (a loading jump of a few seconds between 60-s hold samples otherwise becomes a 60-s
// ramp and a spurious misfit at every loading sample).
[[nodiscard]] models::PiecewiseLinear ramp_fitted_history(const std::vector<double>& time,
                                                          const std::vector<double>& stress,
                                                          const models::SegmentationResult& seg);

// Any base on a record: segments its stress (deviator) and runs the workflow. The DEM base
// (dem_base.hpp) is driven this way; its own study gives the stress history.
[[nodiscard]] DiscoveryResult discover_with(const BaseModel& base, const models::LabRecord& record,
                                            const models::SegmentationSettings& segmentation,
                                            const DiscoveryOptions& options);

// Continuum front end: segments the record, drives the models with the idealised stress
// history (ramp_fitted_history) and the record's temperature, and runs the workflow.
[[nodiscard]] DiscoveryResult discover(const models::LabRecord& record,
                                       const models::SegmentationSettings& segmentation,
                                       const DiscoveryOptions& options);

}  // namespace creepdem::discovery
