#pragma once
// The 2D DEM engine: disks, walls, contact sets, explicit integration in PFC's cycle order,
// measurement, energy bookkeeping and exact checkpoint/restart.
//
// Cycle (PFC; docs/physics.md section 0): (1) velocities from the forces of the previous cycle with
// local damping, (2) positions and rotations, walls move, (3) contact detection (Verlet list with
// a skin, rebuilt only when something moved more than the skin allows), (4) force-displacement
// law at every contact, (5) force sums per body, (6) servo walls pick their next velocity.
//
// Simulation owns the balls, the contact sets and the parts, and keeps the cycle order. The
// parts are classes with their own state: NeighbourList (3; the slot adjacency of 5),
// Walls (ball-wall contacts, stresses, motion, servo 6), Measurement (circles) and Integrator
// (1, 2; the clock). Energy and checkpoint are functions over the parts (docs/contact_models.md).
//
// Ball-ball contacts live in one ContactSet per contact model of the registry
// (dem/contact_models/registry.hpp); ball-wall contacts use the linear model.
//
// Determinism: contact laws write per-contact results; each body then sums its contacts in a
// fixed (contact-index) order, so results are bit-identical for any OpenMP thread count.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/archive.hpp"
#include "dem/contact_models/registry.hpp"
#include "dem/conventions.hpp"
#include "dem/hybrid_assignment.hpp"
#include "dem/integrator.hpp"
#include "dem/load_split.hpp"
#include "dem/measurement.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"
#include "dem/periodic.hpp"
#include "dem/rng.hpp"
#include "dem/stress_corrosion.hpp"
#include "dem/walls.hpp"
#include "rpt/friction_laws.hpp"

namespace creepdem::dem {

// Name and version of the checkpoint layout (Simulation::checkpoint); part of the genesis cache
// keys, so cached specimens of another layout are rebuilt rather than rejected.
inline constexpr const char* kCheckpointFormat =
    "creepdem-dem-checkpoint-4";  // 3: periodic x; 4: viscous_bonds group

struct EngineSettings {
  double local_damping = 0.0;       // PFC local damping coefficient alpha, 0 = off (0.7 typical)
  double timestep_safety = 0.8;     // dt = safety * min over bodies of sqrt(m/k)
  double skin = 0.0;                // Verlet skin [m]; 0 = 0.2 * smallest radius
  bool track_energy = false;        // accumulate slip, dashpot, damping and boundary work
  double density_scaling_dt = 0.0;  // > 0: scale inertias so this dt is stable (quasi-static only)
  StressCorrosionParams stress_corrosion{};  // bond degradation of flat joints (off by default)
  [[nodiscard]] std::vector<std::string> validate() const;
};

struct Energy {
  double kinetic = 0, strain = 0, slip = 0, dashpot = 0, damping = 0, boundary_work = 0;
  [[nodiscard]] double balance_error() const {  // (Ek+Es+D) - W; constant in time if conserved
    return kinetic + strain + slip + dashpot + damping - boundary_work;
  }
};

// A broken bond part: a flat-joint element or a parallel bond (crack log entry).
struct Crack {
  double time = 0;                    // [s] DEM time
  double x = 0, y = 0;                // element centre [m]
  double length = 0;                  // element length [m]
  double normal_angle = 0;            // direction of the contact normal [rad]
  std::int32_t ball1 = 0, ball2 = 0;  // the contact id is the ball pair
  std::int32_t element = 0;
  CrackMode mode = CrackMode::tension;
  std::int32_t stage = 0;
};

inline constexpr auto kCrackFields = std::tuple{field("time", &Crack::time, "s"),
                                                field("x", &Crack::x, "m"),
                                                field("y", &Crack::y, "m"),
                                                field("length", &Crack::length, "m"),
                                                field("normal_angle", &Crack::normal_angle, "rad"),
                                                field("ball1", &Crack::ball1),
                                                field("ball2", &Crack::ball2),
                                                field("element", &Crack::element),
                                                field("mode", &Crack::mode),
                                                field("stage", &Crack::stage)};

class Simulation {
 public:
  Simulation(EngineSettings settings, LinearParams ball_contact, rpt::FrictionLaw ball_friction,
             LinearParams wall_contact, rpt::ConstantFriction wall_friction);

  // --- building ---------------------------------------------------------------------------
  std::int32_t add_particle(double x, double y, double radius, double density);
  std::int32_t add_wall(const Wall& w);
  void set_radius(std::int32_t i, double radius, double density);  // keeps the position
  void set_velocity(std::int32_t i, double vx, double vy, double w);
  void set_external_load(std::int32_t i, double fx, double fy, double torque);
  // A fixed degree of freedom keeps its current velocity (zero unless set) whatever the forces.
  void set_fixity(std::int32_t i, bool translation, bool rotation);
  void remove_wall(std::int32_t w);
  // Makes x periodic with the cell [x0, x0 + length) (dem/periodic.hpp): ball-ball contacts
  // across the boundary use the minimum image, balls are wrapped into the cell at every
  // neighbour rebuild. length = 0 switches it off. The cell must be wider than twice the
  // contact reach 2 (2 R_max + skin), so that a pair touches through one image only (checked at
  // every rebuild), and measurement circles must lie inside it. Walls are not periodic: platens
  // should span the cell plus the skin on each side.
  void set_periodic_x(double x0, double length);
  [[nodiscard]] const PeriodicX& periodic_x() const { return periodic_; }
  // Renumbers the balls: new ball q is old ball order[q]. Only for a packing whose contacts
  // carry no history (no flat joints, no cracks, zero shear springs: a frictionless genesis),
  // so the contact lists are simply rebuilt; throws InputError otherwise. Genesis uses it to
  // index balls in space, which keeps each thread's contacts on its own balls.
  void permute_particles(const std::vector<std::int32_t>& order);
  // Hybrid assignment (seed section 5.1 step 4; dem/hybrid_assignment.hpp): every ball-ball pair
  // present now with gap g < control_gap becomes a flat joint (type drawn from `rng` with
  // phi_B, phi_G); control_gap <= g <= installation_gap stays a linear contact, as does every
  // contact that forms later. Returns the counts.
  // install_bonds does the same for any bond model of the registry (the parameters' type
  // picks the model); install_flat_joints is install_bonds with flat-joint parameters.
  HybridCounts install_bonds(const BondParams& p, double control_gap, double installation_gap,
                             Rng& rng);
  HybridCounts install_flat_joints(const FlatJointParams& p, double control_gap,
                                   double installation_gap, Rng& rng) {
    return install_bonds(BondParams{p}, control_gap, installation_gap, rng);
  }
  // Removes every bond, of any bond model, between balls i and j with cut(i, j): a saw cut, not
  // a fracture, so no crack is logged. A pair that still touches is an ordinary contact of the
  // forming model from the next cycle on. Returns the number of bonds removed.
  std::size_t cut_bonds(const std::function<bool(std::int32_t, std::int32_t)>& cut);
  // Calls f(tensile strength [Pa], cohesion [Pa]) of every bond, set after set in registry
  // order and contact order within a set (strength heterogeneity drawn after installation).
  void for_each_bond_strength(const std::function<void(double&, double&)>& f);
  // Gaps of all present ball-ball pairs (for solving the control gap from a target ratio).
  [[nodiscard]] std::vector<double> pair_gaps();
  // Takes the present geometry as the zero-force state of every touching ball-ball linear
  // pair (PFC linear-model reference gap `rgap`): its normal force is kn (g_r - g) while
  // g < g_r, with g_r its gap now, and zero otherwise. The reference is forgotten when the balls
  // separate (g >= 0), so a contact that forms later starts from g_r = 0. Genesis uses it for a
  // packing made softer than the material (genesis.stress_free_linear_contacts). Returns the
  // number of pairs given a reference.
  std::size_t make_linear_contacts_stress_free();
  void set_friction(rpt::FrictionLaw law) { friction_ = std::move(law); }
  void set_stage(std::int32_t stage) { stage_ = stage; }
  // Switch stress corrosion on or off between cycles (e.g. only during creep holds).
  void set_stress_corrosion(const StressCorrosionParams& p);
  // Local damping may differ between phases (e.g. genesis and test); it is state, like above.
  void set_local_damping(double alpha);
  // Replaces the ball-ball linear model between cycles (genesis packs with one stiffness and
  // bonds with another, so a calibration that varies E* keeps its packing). Stiffnesses are
  // recomputed at the next cycle; the normal force is absolute (kn x overlap beyond the pair's
  // reference gap, see make_linear_contacts_stress_free), the shear force keeps its value.
  // Part of the checkpoint settings like the constructor argument.
  void set_linear_model(const LinearParams& p);

  // --- stepping ---------------------------------------------------------------------------
  [[nodiscard]] double stable_timestep();  // from masses and current contact stiffnesses
  // Fixes the timestep. Without it the step is automatic: the stable estimate, recomputed at
  // every neighbour rebuild from the contacts within the skin (PFC's automatic mode).
  void set_timestep(double dt) { integ_.set_fixed(dt); }
  void set_automatic_timestep() { integ_.set_automatic(); }
  [[nodiscard]] double timestep() const { return integ_.dt(); }
  void step(std::int64_t n = 1);
  [[nodiscard]] double time() const { return integ_.time(); }
  [[nodiscard]] std::int64_t step_count() const { return integ_.steps(); }
  // Starts a new experiment on this state (a test on a genesis specimen): the clock restarts
  // at 0, logged crack times move with it (earlier cracks get negative times), and the
  // accumulated work (damping, slip, dashpot, boundary) restarts at 0, so the test's time and
  // energy columns count from its own start. Positions, velocities, contacts and forces are
  // untouched; the motion that follows is the same as without the call.
  void restart_clock_and_work();

  // --- access -----------------------------------------------------------------------------
  [[nodiscard]] const Particles& particles() const { return p_; }
  [[nodiscard]] Particles& mutable_particles() {
    nl_.invalidate();
    forces_valid_ = false;
    return p_;
  }
  [[nodiscard]] std::vector<Wall>& walls() { return walls_.list(); }
  [[nodiscard]] const std::vector<Wall>& walls() const { return walls_.list(); }
  // The contacts of one model (read only; sorted by (ball 1, ball 2)).
  template <class M>
  [[nodiscard]] const ContactSet<M>& contact_set() const {
    return std::get<ContactSet<M>>(sets_);
  }
  [[nodiscard]] std::size_t pair_count() const { return neighbour_set().size(); }
  [[nodiscard]] std::size_t active_contact_count() const;  // LM pairs overlapping + bonds
  [[nodiscard]] std::size_t lm_active_count() const;
  [[nodiscard]] std::size_t bond_count() const;  // contacts of all bond models
  [[nodiscard]] std::size_t fj_count() const { return contact_set<FlatJointContact>().size(); }
  [[nodiscard]] const std::vector<FlatJointState>& flat_joints() const {
    return contact_set<FlatJointContact>().state;
  }
  [[nodiscard]] const std::vector<std::int32_t>& fj_first() const {
    return contact_set<FlatJointContact>().first;
  }
  [[nodiscard]] const std::vector<std::int32_t>& fj_second() const {
    return contact_set<FlatJointContact>().second;
  }
  [[nodiscard]] const std::vector<Crack>& cracks() const { return cracks_; }
  [[nodiscard]] std::int64_t crack_count(CrackMode m) const {
    return m == CrackMode::tension ? tension_cracks_ : shear_cracks_;
  }
  [[nodiscard]] std::size_t wall_contact_count() const { return walls_.contact_count(); }
  [[nodiscard]] std::int64_t rebuild_count() const { return nl_.rebuild_count(); }
  [[nodiscard]] std::vector<std::int32_t> contact_counts() const;  // per ball (active contacts)
  [[nodiscard]] Energy energy() const;
  [[nodiscard]] const EngineSettings& settings() const { return settings_; }

  // Per-contact views for output and measurement (dem/measurement.hpp).
  using ContactView = dem::ContactView;
  void for_each_contact(const std::function<void(const ContactView&)>& f) const;

  // Measurement circles: updated every cycle once added.
  std::size_t add_measurement_circle(double cx, double cy, double radius);
  [[nodiscard]] const MeasurementCircle& circle(std::size_t k) const { return circles_.circle(k); }
  // Average stress (xx, yy, xy) in the circle from the contact forces, compression positive.
  [[nodiscard]] std::array<double, 3> circle_stress(std::size_t k) const {
    return circles_.stress(k, p_, periodic_, sets_);
  }

  // --- state ------------------------------------------------------------------------------
  [[nodiscard]] Archive checkpoint() const;
  void restore(const Archive& a);
  // Forces the neighbour list to be rebuilt at the next cycle (after moving or resizing balls).
  void invalidate_neighbors() {
    nl_.invalidate();
    forces_valid_ = false;
  }

 private:
  using Neighbours = std::tuple_element_t<0, ContactSets>;
  [[nodiscard]] const Neighbours& neighbour_set() const { return std::get<0>(sets_); }
  [[nodiscard]] Neighbours& neighbour_set() { return std::get<0>(sets_); }
  template <class F>
  void each_set(F&& f) {
    std::apply([&](auto&... s) { (f(s), ...); }, sets_);
  }
  template <class F>
  void each_set(F&& f) const {
    std::apply([&](const auto&... s) { (f(s), ...); }, sets_);
  }
  // Bond sets only (registry order after the forming model).
  template <class F>
  void each_bond_set(F&& f) {
    each_set([&](auto& s) {
      if constexpr (!std::decay_t<decltype(s)>::Model::kFormsOnContact) f(s);
    });
  }
  template <class F>
  void each_bond_set(F&& f) const {
    each_set([&](const auto& s) {
      if constexpr (!std::decay_t<decltype(s)>::Model::kFormsOnContact) f(s);
    });
  }
  template <class M>
  HybridCounts install_bond_set(const typename M::Params& p, double control_gap,
                                double installation_gap, Rng& rng);
  template <class Set>
  void record_cracks(const Set& set);

  static EngineSettings validated(const EngineSettings& s, const LinearParams& ball_contact);
  void ensure_ready();
  // The parts of a neighbour rebuild in order: list, wall contacts, circle members, inertias
  // (density scaling), automatic time step.
  void rebuild_neighbors();
  // increment_dt: the time over which shear springs, bend rotations, friction relaxation and
  // corrosion advance; the step in a cycle, 0 when forces are only refreshed.
  void compute_forces(double increment_dt);
  void recompute_inertias();
  void body_stiffness(std::vector<double>& kt, std::vector<double>& kr) const;
  // Branch vector x_j - x_i along x (the minimum image when x is periodic; the identity, bit
  // for bit, when it is not).
  [[nodiscard]] double branch_x(std::int32_t i, std::int32_t j) const {
    return periodic_.image(p_.x[j] - p_.x[i]);
  }

  EngineSettings settings_;
  rpt::FrictionLaw friction_;

  // The parts. Simulation owns the balls and the contact sets and runs the cycle; each part
  // keeps its own state and sees the balls and sets only through its arguments.
  Particles p_;
  PeriodicX periodic_;
  Walls walls_;
  NeighbourList nl_;
  Measurement circles_;
  Integrator integ_;

  // Ball-ball contacts, one set per registry model; slots = the sets one after the other.
  ContactSets sets_;
  std::vector<Crack> cracks_;
  std::int64_t tension_cracks_ = 0, shear_cracks_ = 0;

  std::int32_t stage_ = 0;
  double dropped_slip_work_ = 0.0, dashpot_work_ = 0.0;
  bool forces_valid_ = false;
};

}  // namespace creepdem::dem
