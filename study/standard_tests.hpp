#pragma once
// The standard bonded-material tests on a genesis specimen: direct tension, Brazilian
// (diametral compression of a disc cut from the specimen) and biaxial (confined) compression
// with servoed lateral walls, plus the strength envelopes fitted to confined peaks.
//
// Every test starts from the cached genesis specimen of the study (study/genesis.hpp), loads at
// the study's test.loading_strain_rate and stops after the peak (test.failure.peak_drop marks
// it, test.failure.post_peak_drop ends the run) or at test.failure.strain_limit.
//  - tension: the platens are removed; the balls within a tenth of the height of each end are
//    grips, fixed in translation and rotation and moved apart at rate * L / 2 each (L: the
//    centre distance between the grips). sigma = force on the grips / specimen width.
//  - brazilian: the balls lying wholly inside the disc of diameter D = specimen width at the
//    centre are kept; the others lose their bonds (no crack is logged) and are parked, fixed,
//    beside the platens; the disc settles, the platens are brought to it and close at
//    rate * D / 2 each. Indirect tensile stress at the centre sigma = 2 F / (pi D t)
//    (Hondros 1959; ISRM 1978), exact in plane elasticity, t = 1 m.
//  - biaxial: two vertical servo walls confine the specimen; both platens and walls are first
//    servoed to sigma3, then the platens load at rate * H / 2 each while the walls hold sigma3.
//    Lateral stress = wall force / current platen gap; sigma1 = platen force / wall distance.
// Signs: stresses and strains compression positive (the tension curve is negative); the
// reported strengths are magnitudes.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "study/run_record.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

namespace creepdem::study {

struct StandardRow {
  double t_dem = 0;   // [s] since the start of loading
  double stress = 0;  // loading stress [Pa]: sigma_yy (tension, biaxial sigma1), or 2F/(pi D t)
  double strain = 0;  // boundary strain: grip separation / L, platen closure / H or D
  double strain_circle = 0;   // eps_yy of the measurement circle (0 for the Brazilian disc)
  double lateral_stress = 0;  // biaxial: mean wall force / platen gap [Pa]; else 0
  std::int64_t tension_cracks = 0, shear_cracks = 0;  // since the start of loading
};

struct StandardTestResult {
  std::string kind;             // tension | brazilian | biaxial
  double confining_stress = 0;  // sigma3 [Pa] (biaxial)
  double peak_stress = 0;       // |stress| at the peak [Pa]: sigma_t, sigma_t,BR or sigma1
  double strain_at_peak = 0;    // boundary strain at the peak (magnitude)
  double modulus = 0;           // slope of |stress - sigma3| against the boundary strain over
                                // [0.1, 0.5] of its peak [Pa]
  double modulus_circle = 0;    // the same against the circle strain (0: Brazilian)
  double peak_force = 0;        // Brazilian: F_max per metre thickness [N]
  double diameter = 0;          // Brazilian: D [m]
  // Biaxial, |sigma_lat - sigma3| / sigma3 over the sampled rows up to the peak: the mean, the
  // maximum, and the maximum before the first crack (cracks send stress waves to the walls,
  // which the servo then removes within a few chunks).
  double mean_lateral_error = 0, max_lateral_error = 0, max_lateral_error_uncracked = 0;
  std::int64_t tension_cracks = 0, shear_cracks = 0;  // during the test
  std::size_t balls = 0;  // balls taking part (the disc for the Brazilian)
  GenesisSummary genesis;
  std::vector<StandardRow> series;
  std::int64_t steps = 0;
  double wall_seconds = 0;
};

// Loading controls taken from the study (test.loading_strain_rate, servo and failure keys,
// output.sample_interval).
struct LoadingControl {
  double strain_rate = 0;  // [1/s]
  int chunk_steps = 50;
  double servo_gain = 0.5;
  double servo_max_speed_factor = 4;
  double peak_drop = 0.05, post_peak_drop = 0.3, strain_limit = 0.03;
  double peak_floor = 0;                   // a peak counts only above this stress magnitude [Pa]
  double sample_interval = 1e-4;           // [s] DEM time between rows
  double consolidation_tolerance = 0.005;  // biaxial: relative wall-stress error accepted
  std::int64_t max_consolidation_cycles = 200000;
};
[[nodiscard]] LoadingControl loading_control(const Study& s);

// Direct tension of an arbitrary bonded assembly between two grip sets (ball indices): the
// engine-level driver, used on genesis specimens and on the test lattice. `width` is the
// cross-section that the grip force is divided by [m]; `circle` is the index of a measurement
// circle for strain_circle (-1: none).
[[nodiscard]] StandardTestResult run_tension(dem::Simulation& sim,
                                             const std::vector<std::int32_t>& bottom,
                                             const std::vector<std::int32_t>& top, double width,
                                             const LoadingControl& c, int circle = -1);

[[nodiscard]] StandardTestResult run_tension_test(const Study& study,
                                                  const ParameterOverrides& o = {},
                                                  const RunOptions& opt = {});
[[nodiscard]] StandardTestResult run_brazilian_test(const Study& study,
                                                    const ParameterOverrides& o = {},
                                                    const RunOptions& opt = {});
// sigma3 = 0 is the unconfined test (no lateral walls).
[[nodiscard]] StandardTestResult run_biaxial_test(const Study& study, double sigma3,
                                                  const ParameterOverrides& o = {},
                                                  const RunOptions& opt = {});

// Strength envelopes from peak stresses (sigma3_k, sigma1_k), least squares.
struct MohrCoulombFit {
  double cohesion = 0;        // c [Pa]
  double friction_angle = 0;  // phi [rad]
  double intercept = 0;       // sigma1 at sigma3 = 0 of the line [Pa]
  double slope = 0;           // q = (1 + sin phi) / (1 - sin phi)
  double r2 = 0;
};
// sigma1 = intercept + q sigma3, c = intercept (1 - sin phi) / (2 cos phi) (Jaeger, Cook &
// Zimmerman 2007, section 4.5). Throws dem::InputError with fewer than two distinct sigma3 or q
// <= 1.
[[nodiscard]] MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3,
                                              const std::vector<double>& sigma1);

struct HoekBrownFit {
  double sigma_c = 0;  // [Pa]
  double m_i = 0;
  double r2 = 0;  // of the linearised regression
};
// Intact rock, sigma1 = sigma3 + sigma_c sqrt(m_i sigma3 / sigma_c + 1) (Hoek & Brown 1980):
// (sigma1 - sigma3)^2 = m_i sigma_c sigma3 + sigma_c^2 is linear in sigma3; slope and intercept
// by least squares (Hoek & Brown 1997, Appendix). Throws dem::InputError when the intercept is
// not positive or fewer than two distinct sigma3.
[[nodiscard]] HoekBrownFit fit_hoek_brown(const std::vector<double>& sigma3,
                                          const std::vector<double>& sigma1);

// The curve as CSV (t_dem_s, stress_MPa, strain, strain_circle, lateral_stress_MPa,
// tension_cracks, shear_cracks), one block per result with its sigma3 in the first column.
[[nodiscard]] std::string standard_series_csv(const std::vector<StandardTestResult>& results);

}  // namespace creepdem::study
