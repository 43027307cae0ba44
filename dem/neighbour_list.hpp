#pragma once
// NeighbourList: the Verlet list of the ball-ball contact sets. A rebuild wraps balls into the
// periodic cell, deletes bonds their model releases, finds every pair within R1 + R2 + skin
// with a cell list, gives the pairs that are not bonds to the forming model's set (sorted
// merges carry each pair's history over), numbers the slots of all sets and builds the CSR
// adjacency by which every ball sums its slots in a fixed order (dem/contact_set.hpp). It
// keeps the reference positions and radii that decide when the next rebuild is due.
//
// The contact sets belong to Simulation; the list edits them only in rebuild() and
// build_adjacency().
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/archive.hpp"
#include "dem/contact_models/registry.hpp"
#include "dem/load_split.hpp"
#include "dem/particles.hpp"
#include "dem/periodic.hpp"

namespace creepdem::dem {

class NeighbourList {
 public:
  // Fixes the skin at the first call (`requested` > 0, else 0.2 x the smallest radius), wraps
  // the balls into the periodic cell and checks that the cell is wider than twice the contact
  // reach 2 (2 R_max + skin). The first part of a rebuild; rebuild() follows.
  void prepare(Particles& p, const PeriodicX& px, double requested_skin);
  // The rest of a rebuild (after prepare): bonds kept or deleted by their model, the cell list,
  // the forming model's pairs merged with their history (the slip work of dropped pairs is
  // added to `dropped_slip_work`), the slot adjacency, the reference positions. Marks the
  // list valid and counts the rebuild.
  void rebuild(Particles& p, const PeriodicX& px, ContactSets& sets, double& dropped_slip_work);
  // Numbers the slots set after set (ContactSet::slot0), builds the CSR adjacency and sizes the
  // slot buffers (after a rebuild, a restore, or any edit of the sets' membership).
  void build_adjacency(ContactSets& sets, std::size_t n_balls);
  // Sums every ball's slots into p.fx, p.fy, p.torque in increasing slot order (threaded runs).
  void gather(Particles& p);
  void rebalance() { split_gather_.rebalance(); }  // once per cycle (dem/load_split.hpp)
  // Whether ball i has a contact whose model says it carries load.
  [[nodiscard]] bool carries_load(const ContactSets& sets, std::int32_t i) const;

  // Rebuild criterion: the largest ball displacement `max_d` and radius growth `max_dr` since
  // the last rebuild, and the largest wall displacement `max_wall`, against the skin.
  [[nodiscard]] bool due(double max_d, double max_dr, double max_wall) const {
    return 2.0 * (max_d + max_dr) >= skin_ || max_d + max_dr + max_wall >= skin_;
  }

  [[nodiscard]] bool valid() const { return valid_; }
  void invalidate() { valid_ = false; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] std::int64_t rebuild_count() const { return rebuilds_; }
  [[nodiscard]] SlotForces& slots() { return slots_; }
  // Positions and radii at the last rebuild.
  [[nodiscard]] const std::vector<double>& reference_x() const { return x_ref_; }
  [[nodiscard]] const std::vector<double>& reference_y() const { return y_ref_; }
  [[nodiscard]] const std::vector<double>& reference_r() const { return r_ref_; }

  // Building and renumbering the balls (Simulation::add_particle, permute_particles).
  void add_ball(double x, double y, double r);
  void permute(const std::vector<std::int32_t>& order);

  // Checkpoint: clock/skin, clock/rebuilds, reference/{x,y,r}; `valid` travels in clock/flags.
  void save(Archive& a) const;
  void load(const Archive& a, bool valid);

 private:
  void merge_forming_history(ContactSets& sets, const Particles& p, std::vector<std::int32_t>& ni,
                             std::vector<std::int32_t>& nj, double& dropped_slip_work);

  double skin_ = 0.0;
  std::int64_t rebuilds_ = 0;
  bool valid_ = false;
  std::vector<double> x_ref_, y_ref_, r_ref_;
  SlotForces slots_;
  std::vector<std::int32_t> adj_offset_, adj_entry_;  // CSR: entry = 2*slot + side (1 = ball 2)
  LoadSplit split_gather_;                            // thread ranges of gather (speed only)
};

}  // namespace creepdem::dem
