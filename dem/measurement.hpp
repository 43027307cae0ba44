#pragma once
// Measurement: circles in which the engine fits the strain rate of the balls every cycle and
// averages the contact stress on demand (docs/physics.md 3.5), compression positive; and the
// per-contact view of the contact sets used for output and the stress average.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <tuple>
#include <vector>

#include "dem/archive.hpp"
#include "dem/archive_fields.hpp"
#include "dem/contact_models/registry.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"
#include "dem/periodic.hpp"

namespace creepdem::dem {

// Average stress and best-fit strain rate inside a circle (docs/physics.md 3.5), compression
// positive.
struct MeasurementCircle {
  double cx = 0, cy = 0, radius = 0;
  std::array<double, 3> strain{0, 0, 0};       // integrated (xx, yy, xy)
  std::array<double, 3> strain_rate{0, 0, 0};  // (xx, yy, xy) [1/s]
  std::vector<std::int32_t> members;           // balls with centroid inside, set at rebuild
};

// The fixed-size members of MeasurementCircle (members are stored as a ragged list beside).
inline constexpr auto kCircleFields = std::tuple{
    field("cx", &MeasurementCircle::cx, "m"), field("cy", &MeasurementCircle::cy, "m"),
    field("radius", &MeasurementCircle::radius, "m"), field("strain", &MeasurementCircle::strain),
    field("strain_rate", &MeasurementCircle::strain_rate, "1/s")};

// One ball-ball contact for output and measurement: the contacts of every set in registry order
// (forming-model contacts only while they carry force). `model` is the registry index, `bond`
// says it is a bond model, `bonded` counts its intact bond parts.
struct ContactView {
  std::int32_t i, j;
  double fn, fs, moment;
  bool flat_joint;
  bool bond;
  int bonded;
  int model;
};
void for_each_contact(const ContactSets& sets, const std::function<void(const ContactView&)>& f);

class Measurement {
 public:
  // Throws if the radius is not positive or the circle crosses the periodic cell.
  std::size_t add(double cx, double cy, double radius, const PeriodicX& px);
  [[nodiscard]] const MeasurementCircle& circle(std::size_t k) const { return circles_[k]; }
  [[nodiscard]] std::size_t size() const { return circles_.size(); }
  // Throws InputError naming the first circle that crosses the periodic cell.
  void check_inside(const PeriodicX& px) const;
  // Members: the balls whose centre lies inside (at every neighbour rebuild).
  void rebuild_members(const Particles& p);
  // Strain-rate fit of every circle and its strain integrated over dt (once per cycle).
  void update(const Particles& p, const NeighbourList& nl, const ContactSets& sets, double dt);
  // Average stress (xx, yy, xy) in circle k from the contact forces, compression positive.
  [[nodiscard]] std::array<double, 3> stress(std::size_t k, const Particles& p, const PeriodicX& px,
                                             const ContactSets& sets) const;

  // Checkpoint: circles/<field>, circles/member_offsets, circles/members.
  void save(Archive& a) const;
  void load(const Archive& a);

 private:
  std::vector<MeasurementCircle> circles_;
  std::vector<char> use_;  // scratch of update: member in the fit (no state)
};

}  // namespace creepdem::dem
