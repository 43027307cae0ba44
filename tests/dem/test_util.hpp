#pragma once
// Small builders shared by the engine tests.
#include <cmath>
#include <cstring>
#include <vector>

#include "dem/simulation.hpp"

namespace creepdem::dem::test {

inline LinearParams explicit_lm(double kn, double ks) {
  LinearParams p;
  p.normal_stiffness = kn;
  p.shear_stiffness = ks;
  return p;
}

inline Simulation make_sim(const LinearParams& lm, double mu, EngineSettings s = {},
                           double wall_mu = 0.0) {
  return Simulation(s, lm, rpt::FrictionLaw{rpt::ConstantFriction{mu}}, lm,
                    rpt::ConstantFriction{wall_mu});
}

inline bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// A random loose assembly in a box of four fixed walls, with random velocities: exercises
// contacts, walls and neighbour rebuilds.
inline void add_random_box(Simulation& sim, int n, double width, double height, double rmin,
                           double rmax, std::uint64_t seed, double speed) {
  Rng rng(seed, "test-box");
  const int cols = static_cast<int>(width / (2.2 * rmax));
  for (int k = 0; k < n; ++k) {
    const int cx = k % cols, cy = k / cols;
    const double r = rng.uniform(rmin, rmax);
    const int id = sim.add_particle((cx + 0.5) * 2.2 * rmax, (cy + 0.5) * 2.2 * rmax, r, 2700.0);
    sim.set_velocity(id, speed * (2 * rng.uniform() - 1), speed * (2 * rng.uniform() - 1), 0.0);
  }
  Wall w;
  w.x0 = 0;
  w.y0 = 0;
  w.x1 = width;
  w.y1 = 0;
  sim.add_wall(w);
  w.x0 = width;
  w.y0 = 0;
  w.x1 = width;
  w.y1 = height;
  sim.add_wall(w);
  w.x0 = width;
  w.y0 = height;
  w.x1 = 0;
  w.y1 = height;
  sim.add_wall(w);
  w.x0 = 0;
  w.y0 = height;
  w.x1 = 0;
  w.y1 = 0;
  sim.add_wall(w);
}

// Linear momentum (x, y) and the sum of |m v|, the scale for the round-off tolerance.
struct Momentum {
  double px, py, scale;
};
inline Momentum momentum(const Particles& p) {
  Momentum m{0, 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    m.px += p.mass[i] * p.vx[i];
    m.py += p.mass[i] * p.vy[i];
    m.scale += p.mass[i] * std::hypot(p.vx[i], p.vy[i]);
  }
  return m;
}

}  // namespace creepdem::dem::test
