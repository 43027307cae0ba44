#pragma once
// 1-DOF verification driver: a block of mass m on a fixed base under constant normal force N
// and constant applied shear force tau N, tied to the base through one contact (shear spring
// ks in series with the friction law), integrated by leapfrog exactly as a DEM cycle does it:
//   v += F/m dt;  x += v dt;  Fs_trial = Fs - ks v dt;  Fs = law.update(Fs_trial, N, |v|, ks, dt)
// with F = tau N + Fs (the contact force acts on the block, docs/physics.md section 0 sign).
// In steady sliding Fs = -tau N and the block moves at the slider's Eyring rate.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace creepdem::rpt::testing {

struct BlockSetup {
  double mass = 1e-2;          // m [kg]
  double normal_force = 1e3;   // N [N]
  double tau = 0.1;            // applied shear / N [-]
  double ks = 1e9;             // [N/m]
  double dt = 1e-8;            // [s]
  double t_end = 2e-3;         // [s]
  double window_start = 1e-3;  // averaging window [window_start, t_end] [s]
  bool preload = true;         // start at rest with the spring already carrying tau N
};

struct BlockResult {
  double mean_speed = 0;  // (x(t_end) - x(window_start)) / window length [m/s]
  double min_speed = 0;   // extremes of v over the window [m/s]
  double max_speed = 0;
  std::int64_t steps = 0;
  bool finite = true;
};

template <class Law>
[[nodiscard]] BlockResult run_block(const Law& law, const BlockSetup& s) {
  const double n = s.normal_force, applied = s.tau * s.normal_force;
  double v = 0.0, x = 0.0, fs = s.preload ? -applied : 0.0;
  const auto steps = static_cast<std::int64_t>(std::llround(s.t_end / s.dt));
  const auto first = static_cast<std::int64_t>(std::llround(s.window_start / s.dt));
  BlockResult r;
  r.steps = steps;
  r.min_speed = std::numeric_limits<double>::infinity();
  r.max_speed = -std::numeric_limits<double>::infinity();
  double x_first = 0.0;
  for (std::int64_t i = 0; i < steps; ++i) {
    v += (applied + fs) / s.mass * s.dt;
    x += v * s.dt;
    fs = law.update(fs - s.ks * v * s.dt, n, std::abs(v), s.ks, s.dt).shear_force;
    if (i + 1 == first) x_first = x;
    if (i + 1 > first) {
      r.min_speed = std::min(r.min_speed, v);
      r.max_speed = std::max(r.max_speed, v);
    }
    if (!std::isfinite(v)) {
      r.finite = false;
      return r;
    }
  }
  r.mean_speed = (x - x_first) / (static_cast<double>(steps - first) * s.dt);
  return r;
}

}  // namespace creepdem::rpt::testing
