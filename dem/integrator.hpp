#pragma once
// Integrator: the clock (time step, time, step count) and the explicit update of the balls in
// PFC's order (docs/physics.md section 0): velocities from last cycle's forces with local
// damping (3.2), then positions and rotations. Also the stable-step bound (3.1) and density
// scaling (3.3) from per-body stiffnesses the caller sums over the contacts.
#include <cstdint>
#include <vector>

#include "dem/archive.hpp"
#include "dem/contact_models/linear.hpp"
#include "dem/load_split.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"

namespace creepdem::dem {

class Integrator {
 public:
  // Largest ball displacement and radius growth since the last neighbour rebuild.
  struct Motion {
    double max_displacement = 0.0;
    double max_radius_growth = 0.0;
  };
  // One step of every ball over dt(): damped velocities, positions, rotations, damping work.
  Motion advance(Particles& p, const NeighbourList& nl, double local_damping, bool track_energy);
  void tick(double dt) {
    time_ += dt;
    ++steps_;
  }

  // safety x min over bodies of sqrt(m/k) with the inertial masses; without any stiffness, six
  // neighbours of the forming model's stiffness at the largest radius.
  [[nodiscard]] static double stable_step(const Particles& p, const std::vector<double>& kt,
                                          const std::vector<double>& kr,
                                          const LinearParams& forming, double safety);
  // Inertial masses raised so that density_scaling_dt is stable for each body (PFC "scaled").
  static void scale_inertias(Particles& p, const std::vector<double>& kt,
                             const std::vector<double>& kr, double density_scaling_dt,
                             double safety);

  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] bool fixed() const { return fixed_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::int64_t steps() const { return steps_; }
  void set_fixed(double dt);  // throws unless dt is finite and > 0
  void set_automatic() {
    fixed_ = false;
    dt_ = 0.0;
  }
  void set_automatic_value(double dt) { dt_ = dt; }  // the automatic mode's current estimate
  void forget_automatic() {
    if (!fixed_) dt_ = 0.0;
  }  // recomputed before the next cycle
  void restart_clock() { time_ = 0.0; }
  void rebalance() { split_.rebalance(); }

  // Checkpoint: clock/time, clock/dt, clock/steps; `fixed` travels in clock/flags.
  void save(Archive& a) const;
  void load(const Archive& a, bool fixed);

 private:
  double dt_ = 0.0, time_ = 0.0;
  std::int64_t steps_ = 0;
  bool fixed_ = false;
  LoadSplit split_;               // thread ranges (speed only)
  std::vector<double> step_max_;  // per-thread partial maxima of advance()
};

}  // namespace creepdem::dem
