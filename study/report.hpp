#pragma once
// The report of one run: report.md with the stage table, provenance, genesis, time scale,
// failure and limitations, and figures/ with PNGs (gnuplot, io/gnuplot.hpp) analogous to
// the seed's Figs. 9-15 and a CSV of every plotted series. Layout: docs/results.md.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "study/run_record.hpp"

namespace creepdem::study {

// Strain rate by local linear regression (docs/results.md): at sample i the slope of the
// least-squares line through the samples with |t_j - t_i| <= h_i, where
// h_i = max(relative_window * (t_i - t0), min_window), widened to the min_points nearest
// samples when fewer fall inside. A window proportional to the time since stage start keeps
// the relative resolution constant on the log-time axis where primary creep is read.
struct RateOptions {
  double relative_window = 0.1;
  double min_window = 0;       // [s]
  std::size_t min_points = 5;  // >= 2
  [[nodiscard]] std::vector<std::string> validate() const;
};

// d y / d t at every sample of one segment (t non-decreasing, t0 its start). NaN where the
// window has no spread in t. Throws std::invalid_argument for unequal lengths, decreasing
// t or invalid options.
[[nodiscard]] std::vector<double> local_rate(std::span<const double> t, std::span<const double> y,
                                             double t0, const RateOptions& options = {});

struct ReportOptions {
  std::string title = "Creep test";
  double lab_youngs_modulus = 0;  // [Pa]; > 0 draws the lab E line on the stress-strain figure
  std::string results_file;       // results HDF5, relative to the report folder; linked if set
  std::string xdmf_file;          // XDMF of the snapshots, relative; linked if set
  RateOptions rate;
  std::string gnuplot = "gnuplot";  // executable
  std::string terminal;             // "" = pngcairo if available, else png
  int width_px = 960, height_px = 640;
  [[nodiscard]] std::vector<std::string> validate() const;
};

// One row of the stage table. Rows of the time series belong to a stage when
// t_dem_start <= t_dem <= t_dem_end (an unfinished stage runs to the last row); cracks by
// their time, in the same interval.
struct StageSummary {
  std::int32_t index = 0;
  StageKind kind = StageKind::loading;
  double target_stress = 0;     // [Pa]
  double lab_duration = 0;      // [s]
  double dem_duration = 0;      // [s]
  double strain_increment = 0;  // eps1_end - eps1_start (the creep strain of a creep stage)
  double min_rate = 0;          // [1/s] smallest positive local rate; NaN if none
  // Creep stages: least-squares slope of ln(rate) against ln(t - t_start) over the second half
  // of the stage (positive rates only). About 0 is a steady (secondary) rate, about -1
  // logarithmic primary creep, > 0 acceleration. NaN for loading stages or < 5 usable rows.
  double late_rate_exponent = 0;
  // The same slope over the second quarter [T/4, T/2]. late well above mid (a Burgers stage:
  // by about 1) means the rate is levelling off toward a steady rate; late near or below mid
  // (both near -1) means logarithmic creep, no secondary stage.
  double mid_rate_exponent = 0;
  std::size_t samples = 0;
  std::size_t tension_cracks = 0, shear_cracks = 0;
  bool completed = false;
};
[[nodiscard]] std::vector<StageSummary> summarize_stages(const RunRecord& record,
                                                         const RateOptions& rate = {});

// Creates `dir` and `dir/figures` if needed and writes report.md, figures/*.png,
// figures/*.csv and figures/figures.gp, each atomically; report.md last, so that a report.md
// present means its figures are. Figures without data are left out and listed under
// limitations. Throws std::invalid_argument for invalid options, GnuplotError when gnuplot
// fails, std::runtime_error for file errors.
void write_report(const std::string& dir, const RunRecord& record,
                  const ReportOptions& options = {});

}  // namespace creepdem::study
