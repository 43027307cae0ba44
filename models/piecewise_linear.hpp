#pragma once
// A piecewise-linear function of time (stress [Pa] or temperature [K] histories).
// Breakpoints (t_i, v_i) with t non-decreasing; two equal consecutive times form a jump.
// The function is right-continuous (at a jump, value() returns the value after it) and is
// held constant before the first and after the last breakpoint.
#include <cstddef>
#include <vector>

namespace creepdem::models {

class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;
  // Throws InputError on size mismatch, non-finite values, decreasing times or more than two
  // equal consecutive times.
  PiecewiseLinear(std::vector<double> times, std::vector<double> values);
  [[nodiscard]] static PiecewiseLinear constant(double value);

  [[nodiscard]] double value(double t) const;
  // Slope on the segment that starts at or before t (right derivative).
  [[nodiscard]] double slope(double t) const;
  [[nodiscard]] const std::vector<double>& times() const noexcept { return times_; }
  [[nodiscard]] const std::vector<double>& values() const noexcept { return values_; }
  [[nodiscard]] bool empty() const noexcept { return times_.empty(); }
  [[nodiscard]] double start_time() const;
  [[nodiscard]] double end_time() const;

 private:
  std::vector<double> times_;
  std::vector<double> values_;
};

// Stress history plus an optional temperature history (empty = isothermal).
struct LoadHistory {
  PiecewiseLinear stress;       // [Pa], compression positive
  PiecewiseLinear temperature;  // [K]; empty when the test is isothermal
};

}  // namespace creepdem::models
