#pragma once
// Hybrid FJ + LM contact assignment at installation (docs/physics.md section 2.6; the seed's rule).
//
// A grain pair with installation-time surface gap g gets
//   a flat joint      if g <  g_c           (the control gap),
//   a linear contact  if g_c <= g <= g_o    (g_o the installation gap),
//   nothing           if g >  g_o.
// g_c is chosen so that N_LM / N_FJ hits a target (the seed: 1588 / 9069 = 0.1751).
#include <cstddef>
#include <span>

namespace creepdem::dem {

enum class HybridModel : unsigned char { flat_joint = 0, linear = 1, none = 2 };

struct HybridCounts {
  std::size_t flat_joint = 0;  // g <  g_c
  std::size_t linear = 0;      // g_c <= g <= g_o
  std::size_t none = 0;        // g >  g_o
  // N_LM / N_FJ; +infinity when there is no flat joint.
  [[nodiscard]] double lm_to_fj_ratio() const noexcept;
};

// The rule above for one contact; the engine and count_hybrid share it so they cannot differ.
[[nodiscard]] inline HybridModel classify_hybrid(double gap, double control_gap,
                                                 double installation_gap) noexcept {
  if (gap < control_gap) return HybridModel::flat_joint;
  if (gap <= installation_gap) return HybridModel::linear;
  return HybridModel::none;
}

// Throws std::invalid_argument if a gap or g_o is not finite or g_c > g_o (the two classes
// would overlap). g_c may be -infinity (no FJ).
[[nodiscard]] HybridCounts count_hybrid(std::span<const double> gaps, double control_gap,
                                        double installation_gap);

struct ControlGapSolution {
  double control_gap = 0;        // g_c [m]
  HybridCounts counts;           // count_hybrid(gaps, g_c, g_o)
  double target_ratio = 0;       // requested N_LM / N_FJ
  double achieved_ratio = 0;     // counts.lm_to_fj_ratio()
  double target_flat_joint = 0;  // exact (real) N_FJ that the target implies: N/(1 + ratio)
};

// Exact, deterministic quantile split of the N contacts with g <= g_o: N_FJ is the integer
// nearest N/(1 + ratio) (else the other neighbour, if ties in the gaps block the nearest), and
// g_c is the midpoint between the largest FJ gap and the smallest LM gap. Throws
// std::invalid_argument for bad inputs and std::runtime_error when no split within one contact
// of the target exists (no contact within g_o, N_FJ would be 0, or tied gaps).
[[nodiscard]] ControlGapSolution solve_control_gap_detailed(std::span<const double> gaps,
                                                            double installation_gap,
                                                            double target_lm_to_fj_ratio);
[[nodiscard]] double solve_control_gap(std::span<const double> gaps, double installation_gap,
                                       double target_lm_to_fj_ratio);

}  // namespace creepdem::dem
