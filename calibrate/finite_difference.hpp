#pragma once
// Central differences in the unit cube with a step chosen for a noisy response: with a relative
// noise s and step h the derivative error is ~ s / h (Nocedal & Wright, Numerical Optimization,
// 2nd ed., eq. 8.8 with the noise in place of round-off), so h is 5-10 % of the range rather
// than sqrt(machine epsilon). Near a bound the 2h-wide stencil is shifted inside the cube.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace creepdem::calibrate {

// Stencil points for coordinate j: (a, b) with b - a = 2h, inside [0, 1].
inline std::pair<double, double> stencil_ends(double u, double h) {
  double a = u - h, b = u + h;
  if (a < 0.0) {
    a = 0.0;
    b = std::min(1.0, 2.0 * h);
  } else if (b > 1.0) {
    b = 1.0;
    a = std::max(0.0, 1.0 - 2.0 * h);
  }
  return {a, b};
}

// 2n points: for each j, u with u_j = a_j, then u with u_j = b_j.
inline std::vector<std::vector<double>> central_stencil(const std::vector<double>& u, double h) {
  std::vector<std::vector<double>> pts;
  pts.reserve(2 * u.size());
  for (std::size_t j = 0; j < u.size(); ++j) {
    const auto [a, b] = stencil_ends(u[j], h);
    auto lo = u, hi = u;
    lo[j] = a;
    hi[j] = b;
    pts.push_back(std::move(lo));
    pts.push_back(std::move(hi));
  }
  return pts;
}

}  // namespace creepdem::calibrate
