#pragma once
// Periodic boundary in x: the cell [x0, x0 + length) repeats along x. Contacts use the minimum
// image of the branch vector (Allen & Tildesley, Computer Simulation of Liquids, 2nd ed. 2017,
// section 1.6.2); positions are wrapped into the cell at every neighbour rebuild, so between
// rebuilds a ball is at most the skin outside it and one shift by `length` gives the image.
#include <cmath>

namespace creepdem::dem {

struct PeriodicX {
  double x0 = 0.0;
  double length = 0.0;  // 0: not periodic

  [[nodiscard]] bool on() const { return length > 0.0; }
  // Minimum image of a branch component x_j - x_i with |x_j - x_i| < 1.5 length.
  [[nodiscard]] double image(double dx) const {
    const double half = 0.5 * length;
    return dx > half ? dx - length : (dx < -half ? dx + length : dx);
  }
  // A position moved into [x0, x0 + length) by whole periods.
  [[nodiscard]] double wrap(double x) const {
    if (x >= x0 && x < x0 + length) return x;  // most balls: unchanged bits
    x -= length * std::floor((x - x0) / length);
    return x < x0 + length ? x : x0;  // rounding can land on the upper edge
  }
};

}  // namespace creepdem::dem
