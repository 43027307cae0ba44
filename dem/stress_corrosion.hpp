#pragma once
// Stress corrosion of flat-joint bonds: the FJ analogue of Potyondy's (2007) parallel-bonded
// stress-corrosion model (docs/physics.md section 5). A bonded contact whose largest element
// tensile stress sigma exceeds the activation stress sigma_a = activation_ratio * sigma_t
// loses tensile strength at
//     d sigma_t / dt = -rate * exp(exponent * sigma / sigma_t)        (Potyondy 2007, Eq. 3 form)
// and its cohesion in proportion (c/sigma_t kept), so the ordinary strength checks break it
// once sigma > sigma_t: delayed failure and tertiary creep, which RPT friction alone cannot give.
// `rate` is per second of DEM time [Pa/s]; a study maps lab time to DEM time.
#include <cmath>
#include <string>
#include <vector>

namespace creepdem::dem {

struct StressCorrosionParams {
  bool enabled = false;
  double rate = 0.0;              // beta_1 [Pa/s]
  double exponent = 0.0;          // beta_2 [-]
  double activation_ratio = 0.0;  // sigma_a / sigma_t in [0, 1)
  [[nodiscard]] std::vector<std::string> validate() const;
};

// New tensile strength after dt under the largest element tensile stress `sigma` (tension
// positive). Exact for a step in which sigma and the exponent's argument change little.
[[nodiscard]] inline double corroded_strength(const StressCorrosionParams& p, double strength,
                                              double sigma, double dt) noexcept {
  if (!(strength > 0.0) || sigma < p.activation_ratio * strength) return strength;
  const double s = strength - dt * p.rate * std::exp(p.exponent * sigma / strength);
  return s > 0.0 ? s : 0.0;
}

}  // namespace creepdem::dem
