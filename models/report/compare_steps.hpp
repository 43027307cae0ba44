#pragma once
// The steps of run_compare (compare.hpp), each a function from its input to its output:
//   prepare_record     reference -> PreparedRecord (read, segmented, idealised history, subsample)
//   fit_record_models  PreparedRecord -> RecordFits (whole-record fits of the chosen models)
//   fit_lateral_model  PreparedRecord -> whole-record Burgers on -eps_3 (if the record has it)
//   fit_hold_models    PreparedRecord + RecordFits -> HoldFits (each hold fitted on its own)
//   judge_holds        PreparedRecord + RecordFits -> per-hold rate curves and errors, ranking
//   tabulate_compare   everything -> CompareTables (CSV / Markdown tables, plot data)
//   write_compare      CompareTables + summary -> figures, report.md, published directory
// compare.cpp holds the fit steps, compare_write.cpp the tables and the writer.
#include <chrono>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "models/report/compare.hpp"

namespace creepdem::models {

// Step 1: the reference as read, segmented, and prepared for the fits.
struct PreparedRecord {
  ReferenceRecord reference;
  SegmentationResult segmentation;
  std::vector<StageSummary> stages;
  std::vector<double> deviator;               // [Pa] the stress the models are compared against
  LoadHistory history;                        // idealised_history of the segmented stages
  double history_rms_error = 0.0;             // [Pa] idealised vs measured stress
  std::vector<std::size_t> fit_index;         // uniform subsample used by the whole-record fits
  std::vector<double> fit_times, fit_strain;  // [s], [-] axial strain at fit_index
  std::vector<double> lateral;                // -eps_3 on every sample; empty when not fitted
  double peak_stress = 0.0;                   // [Pa] highest creep-hold level
  double duration = 0.0;                      // [s] record length
  std::vector<double> burgers_start;          // burgers_start_values of the record
  SimulationSettings simulation;
  FitOptions fit;

  [[nodiscard]] const LabRecord& record() const { return reference.record; }
};
// Throws InputError when the record has no creep hold.
[[nodiscard]] PreparedRecord prepare_record(const ReferenceReader& reader, const CompareOptions& o);

// Step 2: whole-record fits, in the order of CompareOptions::models (hold_rates, rate_error
// still empty; judge_holds fills them).
struct RecordFits {
  std::vector<ModelComparison> models;
  double closed_form_vs_cvode = 0.0;  // max |closed form - CVODE| for fitted Burgers [-]
};
[[nodiscard]] RecordFits fit_record_models(const PreparedRecord& p, const CompareOptions& o);
// Empty unless the lateral fit is asked for and the record has a lateral strain.
[[nodiscard]] std::vector<ModelComparison> fit_lateral_model(const PreparedRecord& p);

// Step 3: per-hold fits of every whole-record model (their fits are the start values),
// axial holds then lateral ones.
struct HoldFits {
  std::vector<HoldComparison> holds;
  double norton_exponent = 0.0;  // CompareSummary::hold_norton_exponent
};
[[nodiscard]] HoldFits fit_hold_models(const PreparedRecord& p,
                                       const std::vector<ModelComparison>& models,
                                       const CompareOptions& o);

// Step 4: the whole-record fits judged hold by hold: rate curves on each hold's log-time grid,
// each model's HoldRateError per hold and rate_error (written into models), and the ranking.
struct HoldJudgement {
  std::vector<HoldRateCurve> curves;
  std::vector<std::size_t> ranking;
};
[[nodiscard]] HoldJudgement judge_holds(const PreparedRecord& p,
                                        std::vector<ModelComparison>& models);

// Step 5: every table and plot-data file, in the order they are written.
struct CompareTables {
  std::vector<std::pair<std::string, std::string>> files;  // path relative to out_dir, text
  std::string stage_errors_markdown;                       // also in files, quoted by report.md
};
[[nodiscard]] CompareTables tabulate_compare(const PreparedRecord& p, const CompareSummary& s);

// Step 6: writes the tables, the figures (when o.plots) and report.md into a temporary sibling
// of out and renames it into place; fills s.files and s.seconds (run time since t_start).
void write_compare(const std::filesystem::path& out, const PreparedRecord& p,
                   const CompareTables& tables, CompareSummary& s, const CompareOptions& o,
                   std::chrono::steady_clock::time_point t_start);

}  // namespace creepdem::models
