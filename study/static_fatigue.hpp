#pragma once
// Static fatigue (creep to failure at constant stress) on a genesis specimen: the UCS of the
// specimen, then for each stress fraction f a single-stage UCMCT (study/ucmct.hpp) that loads
// at test.loading_strain_rate to f * UCS and holds it by the platen servo until failure or
// the cap. Brittle rock gives ln t_f roughly linear in sigma (static fatigue; Kranz 1980,
// J. Geophys. Res. 85; review: Brantut, Heap, Meredith & Baud 2013, J. Struct. Geol. 52); the
// fit reports that slope.
//
// Failure in a hold is the UCMCT's creep-failure test, whichever fires first, checked every
// test.chunk_steps cycles (docs/static_fatigue.md):
//  - strain-rate runaway: the mean axial strain rate over a rate window exceeds
//    test.failure.creep_rate_factor times the smallest window rate of the hold, and the strain
//    since that minimum exceeds test.failure.creep_min_strain (tertiary creep);
//  - eps1 > test.failure.strain_limit;
//  - after three rate windows, sigma1 below (1 - test.failure.stress_loss) of the target (the
//    servo can no longer hold the stress: a collapse outside the measurement circle).
// t_f is the DEM time from the start of the hold to that detection. A hold that reaches the
// cap is censored (t_f > cap) and not fitted; a specimen that fails on the ramp (the peak
// passed before f * UCS) has no hold and is not fitted either.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/study_file.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study {

struct FatigueOptions {
  std::vector<double> fractions;  // of the UCS, each in (0, 1)
  std::optional<double> ucs;      // [Pa]; absent: measured by run_ucs_test on the same specimen
  double max_hold = 0;            // [s] DEM time cap of each hold (> 0)
  double rate_window = 0;         // [s] DEM creep-rate window (> 0), the detection resolution
};

// Throws dem::InputError naming `what` (the option or key) when the fractions are empty, not
// finite or outside (0, 1), the cap or window is not positive or the window exceeds the cap.
void validate_fatigue_options(const FatigueOptions& o, const std::string& what);

// The fractions from text tokens (a comma-separated option split by the CLI): each must be a
// whole number literal; throws dem::InputError naming `what` and the token otherwise, or when
// there is no token.
[[nodiscard]] std::vector<double> parse_fractions(const std::vector<std::string>& tokens,
                                                  const std::string& what);

enum class FatigueOutcome { failed, censored, failed_on_loading };
[[nodiscard]] const char* to_string(FatigueOutcome o);

struct FatigueHold {
  double fraction = 0;  // sigma / UCS
  double stress = 0;    // [Pa]
  FatigueOutcome outcome = FatigueOutcome::censored;
  double t_failure =
      0;  // [s] DEM from the hold start to failure; the cap when censored; 0 on loading
  double t_failure_lab = 0;  // [s] lab time by the study's time scale; NaN when it is not known
  double creep_strain = 0;   // eps1 at failure (or the cap) minus eps1 at the hold start
  std::string criterion;     // the failure description of the UCMCT; empty when censored
  std::int64_t tension_cracks = 0, shear_cracks = 0;  // in the whole run (ramp and hold)
  std::int64_t steps = 0;
  double wall_seconds = 0;
};

// ln t = intercept + slope * x by ordinary least squares, with the standard errors of the
// coefficients s^2 = SSR / (n - 2), se(slope) = s / sqrt(Sxx), se(intercept) =
// s sqrt(1/n + xbar^2 / Sxx) (Draper & Smith 1998, Applied Regression Analysis, 3rd ed., ch. 1).
// The standard errors are NaN with exactly two points.
struct LogTimeFit {
  double slope = 0, intercept = 0;
  double slope_se = 0, intercept_se = 0;
  std::size_t points = 0;
};
// Throws dem::InputError with fewer than two points, a non-positive time or fewer than two
// distinct x.
[[nodiscard]] LogTimeFit fit_log_time(const std::vector<double>& x, const std::vector<double>& t);

struct FatigueResult {
  double ucs = 0;                        // [Pa]
  bool ucs_measured = false;             // false: given by the caller
  double max_hold = 0, rate_window = 0;  // [s] DEM
  double time_scale = 0;  // t_DEM / t_lab of the study, 0 when not known before a run
  std::string time_scale_source;
  bool stress_corrosion = false;
  std::vector<FatigueHold> holds;
  std::optional<LogTimeFit> fit;  // ln t_f (DEM s) against sigma / UCS over the failed holds (>= 2)
  GenesisSummary genesis;
  double wall_seconds = 0;
};

[[nodiscard]] FatigueResult run_static_fatigue(const Study& study, const FatigueOptions& o,
                                               const ParameterOverrides& overrides = {},
                                               const RunOptions& opt = {});

// The table as JSON (one object) and as CSV (one row per hold).
[[nodiscard]] std::string fatigue_json(const FatigueResult& r);
[[nodiscard]] std::string fatigue_csv(const FatigueResult& r);
// fatigue.gp, its data and fatigue.png in `dir` (io/gnuplot.hpp; io::GnuplotError on failure):
// ln t_f against sigma / UCS, censored holds drawn at the cap, and the fitted line.
void write_fatigue_figure(const std::string& dir, const FatigueResult& r,
                          const std::string& gnuplot = "gnuplot");

}  // namespace creepdem::study
