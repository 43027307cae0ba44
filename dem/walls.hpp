#pragma once
// Walls: straight wall segments, their contacts with the balls (linear model, constant
// friction), the wall forces and stresses, wall motion and the stress servo.
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <vector>

#include "dem/archive.hpp"
#include "dem/archive_fields.hpp"
#include "dem/contact_models/linear.hpp"
#include "dem/particles.hpp"
#include "rpt/friction.hpp"

namespace creepdem::dem {

enum class WallMotion : std::uint8_t { fixed = 0, velocity = 1, servo = 2 };

// A straight wall segment from (x0,y0) to (x1,y1); balls touch it from either side.
struct Wall {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double vx = 0, vy = 0;  // current velocity [m/s]
  WallMotion motion = WallMotion::fixed;
  // Servo (docs/physics.md 3.4): moves along `servo_dir` (unit, pointing into the specimen) so that
  // the compressive stress on the wall approaches `servo_target`.
  double servo_dir_x = 0, servo_dir_y = 0;
  double servo_target = 0;       // [Pa]
  double servo_gain = 0.5;       // alpha_s in (0, 1)
  double servo_max_speed = 1.0;  // [m/s]
  // Recorded each cycle: total force the balls exert on the wall, stress, contacts.
  double force_x = 0, force_y = 0;
  double stress = 0;  // compression positive, along -servo_dir or the wall normal [Pa]
  int active_contacts = 0;
  double stiffness_sum = 0;       // sum of kn over active contacts [N/m]
  double work = 0;                // cumulative work done by the wall on the balls [J]
  double ref_x0 = 0, ref_y0 = 0;  // position at the last neighbour rebuild

  [[nodiscard]] double length() const;
};

// Every stored member of Wall (checkpoint: one array walls/<name> per field).
inline constexpr auto kWallFields =
    std::tuple{field("x0", &Wall::x0, "m"),
               field("y0", &Wall::y0, "m"),
               field("x1", &Wall::x1, "m"),
               field("y1", &Wall::y1, "m"),
               field("vx", &Wall::vx, "m/s"),
               field("vy", &Wall::vy, "m/s"),
               field("motion", &Wall::motion),
               field("servo_dir_x", &Wall::servo_dir_x),
               field("servo_dir_y", &Wall::servo_dir_y),
               field("servo_target", &Wall::servo_target, "Pa"),
               field("servo_gain", &Wall::servo_gain),
               field("servo_max_speed", &Wall::servo_max_speed, "m/s"),
               field("force_x", &Wall::force_x, "N"),
               field("force_y", &Wall::force_y, "N"),
               field("stress", &Wall::stress, "Pa"),
               field("active_contacts", &Wall::active_contacts),
               field("stiffness_sum", &Wall::stiffness_sum, "N/m"),
               field("work", &Wall::work, "J"),
               field("ref_x0", &Wall::ref_x0, "m"),
               field("ref_y0", &Wall::ref_y0, "m")};

class Walls {
 public:
  // Validates both (InputError naming the violated constraint).
  Walls(LinearParams contact, rpt::ConstantFriction friction);

  [[nodiscard]] std::vector<Wall>& list() { return walls_; }
  [[nodiscard]] const std::vector<Wall>& list() const { return walls_; }
  [[nodiscard]] const LinearParams& contact() const { return lm_; }
  [[nodiscard]] const rpt::ConstantFriction& friction() const { return friction_; }

  std::int32_t add(const Wall& w);  // servo direction normalised; throws on a bad wall
  // Removes wall w and its contacts (their slip work goes to `dropped_slip_work`); the other
  // walls keep their contact histories.
  void remove(std::int32_t w, double& dropped_slip_work);

  // Ball-wall pairs within R + skin, sorted by (wall, ball), shear springs carried over from the
  // previous list; takes the wall positions as the reference of the rebuild criterion.
  void rebuild_contacts(const Particles& p, double skin, double& dropped_slip_work);
  // Contact forces on the balls (added to p.fx, p.fy, p.torque after the ball-ball sums, in
  // contact order), the wall forces and stresses. `increment_dt` as in the contact sets.
  void add_forces(Particles& p, double increment_dt, bool track_energy, double& dashpot_work);
  // Moves every wall by its velocity over dt (and books its work); returns the largest wall
  // displacement since the last rebuild.
  double move(double dt, bool track_energy);
  // Servo walls pick their next velocity from the stress error (docs/physics.md 3.4).
  void update_servos(double dt);

  // Contacts that carried force in the last update.
  [[nodiscard]] std::size_t contact_count() const;
  void add_contact_counts(std::vector<std::int32_t>& per_ball) const;
  // kt += kn + ks, kr += ks R^2 per contact (the time-step bound, in contact order).
  void add_stiffness(const Particles& p, std::vector<double>& kt, std::vector<double>& kr) const;
  // Energy terms added to the given sums contact after contact (the order fixes the bits).
  void add_strain_energy(const Particles& p, double& strain) const;
  void add_slip_work(double& slip) const;
  void add_boundary_work(double& work) const;
  void reset_work();

  // Renumbering the balls needs contacts without history; clear() drops them (slip work kept).
  [[nodiscard]] bool has_shear_history() const;
  void clear_contacts(double& dropped_slip_work);

  // Checkpoint: walls/<field>, walls/count and wall_contacts/*.
  void save(Archive& a) const;
  void load(const Archive& a);

 private:
  LinearParams lm_;
  rpt::ConstantFriction friction_;
  std::vector<Wall> walls_;
  // Ball-wall contacts, sorted by (wall, ball).
  std::vector<std::int32_t> wc_wall_, wc_ball_;
  std::vector<double> wc_kn_, wc_ks_, wc_fs_, wc_slip_work_;
  std::vector<double> wc_fn_out_, wc_fs_out_;
};

}  // namespace creepdem::dem
