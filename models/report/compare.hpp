#pragma once
// The comparison report: fit the continuum models to a reference record and write tables,
// figures and report.md into a directory. Everything is written into a temporary sibling
// directory first and renamed into place at the end, so a failed run leaves an existing
// output directory untouched.
#include <string>
#include <vector>

#include "models/fit/fit.hpp"
#include "models/fit/goodness.hpp"
#include "models/lab/segmentation.hpp"
#include "models/model_registry.hpp"
#include "models/report/reference.hpp"
#include "models/simulate.hpp"

namespace creepdem::models {

struct CompareOptions {
  std::string out_dir;
  bool force = false;  // replace out_dir even when it is not a creepdem result (io/output_dir.hpp)
  std::vector<std::string> models = model_names();  // every model of the registry
  RobustLoss loss = RobustLoss::none;
  std::size_t max_fit_points = 2000;  // uniform subsample of the record used by the fits
  bool plots = true;
  double relative_tolerance = 1e-8;   // CVODE, for fits and predictions
  int max_iterations = 100;           // per fit (Ceres)
  bool per_hold = true;               // fit every creep hold on its own, with every model
  bool lateral = true;                // also fit the lateral strain when the record has one
  std::size_t max_hold_points = 400;  // uniform subsample of each hold for the per-hold fits

  [[nodiscard]] std::vector<std::string> validate() const;
};

// Strain-rate error of a whole-record fit inside one creep hold, on a log-time grid: RMS over
// the grid of log10(model rate / data rate). Grid times where the data rate (local linear
// regression over +-0.3 tau) is not positive, or has fewer than 5 samples, are left out.
struct HoldRateError {
  std::size_t stage = 0;           // 1-based stage number
  double stress = 0.0;             // [Pa]
  std::size_t points = 0;          // grid times used
  double rms_log10 = 0.0;          // [-]; NaN when no grid time is usable
  bool data_accelerates = false;   // the reference's strain rate rises in the hold (tertiary)
  bool model_accelerates = false;  // the fitted model's rate rises in it (or the model fails)
  // The model does not represent this hold: rate error above kHoldRateFailure (or no usable
  // grid time), or a tertiary hold the model does not follow (data accelerate, model not).
  bool fails = false;
  std::string why;  // "rate", "tertiary", "rate+tertiary", "no data rate"; empty when !fails
};

// Per-hold RMS log10 rate error above which a model is said to fail in a hold: 0.3 is a factor
// 2 between model and data rate on average over the hold's log-time grid.
inline constexpr double kHoldRateFailure = 0.3;

struct ModelComparison {
  FitResult fit;
  std::vector<HoldRateError> hold_rates;  // one per creep hold
  double rate_error = 0.0;  // RMS of log10 rate error over every used grid time of every hold
  std::vector<StageFitError> stages;
  StageFitError overall;
  bool failed = false;
  double failure_time = 0.0;            // [s]
  bool accelerates = false;             // strain rate rises inside a creep hold (tertiary creep)
  std::vector<bool> stage_accelerates;  // per segmentation stage (creep holds only true)
  // Whole-record information criterion on the axial strain, Gaussian independent residuals:
  // BIC = N ln(SSE/N) + k ln N (Schwarz 1978), N = overall.points, k = free parameters.
  // Serially correlated residuals (any creep record) make N overstate the information, so
  // only differences between models on one record are meaningful.
  std::size_t free_parameters = 0;
  double bic = 0.0;
};

// One creep hold fitted on its own (fit_hold), for one signal: axial strain, or the lateral
// extension -eps_3 (positive when the specimen bulges, so the same positive parameters apply).
struct HoldComparison {
  std::string signal;     // "axial" or "lateral"
  std::size_t stage = 0;  // 1-based index into the segmentation's stages
  double stress = 0.0;    // [Pa] hold level
  double step = 0.0;      // [Pa] stress change from the previous hold level (or the start)
  double t_begin = 0.0, duration = 0.0;  // [s]
  double creep_strain = 0.0;             // [-] data, last minus first sample of the hold
  bool data_accelerates = false;         // segmentation's tertiary flag (axial signal)
  // One per model, in the order of CompareSummary::models: the closed hold form where the
  // model has one (burgers, damage_burgers: fit_hold), else fit_hold_from_rest (fit.hpp).
  std::vector<HoldFit> fits;
  // The fit of this model, nullptr when the model was not fitted.
  [[nodiscard]] const HoldFit* fit(const std::string& model) const;
};

// Data and model strain rates of one creep hold on its log-time grid (the figure's data).
struct HoldRateCurve {
  std::size_t stage = 0;
  double stress = 0.0, t_begin = 0.0;       // [Pa], [s]
  std::vector<double> tau, data;            // [s] since the hold start, [1/s] (NaN = unusable)
  std::vector<std::vector<double>> models;  // [1/s], in the order of CompareSummary::models
};

// Log-time grid of a hold of duration d: 41 times from min(60 s, d/2) to 0.98 d, log-spaced.
[[nodiscard]] std::vector<double> hold_log_grid(double duration);

struct CompareSummary {
  ReferenceRecord reference;
  SegmentationResult segmentation;
  std::vector<StageSummary> stages;
  std::vector<ModelComparison> models;
  std::vector<HoldComparison> holds;            // axial holds, then lateral ones
  std::vector<HoldRateCurve> hold_rate_curves;  // axial, one per creep hold
  std::vector<ModelComparison> lateral_models;  // whole-record Burgers on -eps_3
  // Norton exponent implied by the per-hold Burgers fits: slope of log(sigma/eta_M) against
  // log(sigma) over the axial creep holds (1 for a linear material); NaN with < 2 holds or
  // without burgers among the models.
  double hold_norton_exponent = 0.0;
  double history_rms_error = 0.0;     // [Pa] idealised vs measured stress
  double closed_form_vs_cvode = 0.0;  // max |closed form - CVODE| for fitted Burgers [-]
  // Indices into models, best first: by the number of holds the model fails in, then the
  // per-hold rate error over all holds (how well it follows the transients), then BIC
  // (model_ranking.csv).
  std::vector<std::size_t> ranking;
  std::vector<std::string> files;  // written, relative to out_dir
  double seconds = 0.0;
};

// The stress history the models are driven with: the segmented stages as ideal ramps between
// hold levels (hold = median stress), starting from the first sample.
[[nodiscard]] PiecewiseLinear idealised_history(const std::vector<double>& time,
                                                const std::vector<double>& stress,
                                                const SegmentationResult& seg);

// Graphical Burgers start values from the first creep hold (docs/physics.md 6.3; the usual
// practice, Jaeger et al. 2007).
[[nodiscard]] std::vector<double> burgers_start_values(const LabRecord& record,
                                                       const std::vector<StageSummary>& stages);

[[nodiscard]] CompareSummary run_compare(const ReferenceReader& reader,
                                         const CompareOptions& options);

}  // namespace creepdem::models
