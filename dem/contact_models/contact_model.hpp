#pragma once
// The contact-model interface: what a ball-ball contact model provides to the engine, and the
// field lists from which checkpoints and cache keys are generated.
//
// A model M is a struct of static functions over its Params (validated material values) and
// its State (trivially copyable per-contact history). The engine keeps one ContactSet<M> per
// model of the registry (dem/contact_models/registry.hpp) and runs one generic loop per set,
// templated on M and on the friction law: static dispatch, no virtual call, no allocation per
// contact. docs/contact_models.md describes every member with the parallel bond as example.
//
// Sign conventions are those of dem/conventions.hpp: n from ball 1 to ball 2, t = n turned
// +90 deg, gap negative in overlap, forces on ball 2 with the normal force compression positive.
#include <array>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dem/stress_corrosion.hpp"
#include "rpt/friction_laws.hpp"

namespace creepdem::dem {

// Contact frame and relative motion at the contact point x_c, halfway across the gap.
struct PairFrame {
  double nx, ny;    // unit normal, ball 1 -> ball 2
  double gap;       // |x2 - x1| - R1 - R2 [m]
  double r1c, r2c;  // lever arms from the centres to x_c [m]
  double dn_dot;    // relative normal velocity, positive opening [m/s]
  double ds_dot;    // relative shear velocity of x_c along t [m/s]
};

[[nodiscard]] inline PairFrame pair_frame(double dx, double dy, double d, double ri, double rj,
                                          double dvx, double dvy, double wi, double wj) noexcept {
  PairFrame f;
  const double inv_d = 1.0 / d;
  f.nx = dx * inv_d;
  f.ny = dy * inv_d;
  f.gap = d - (ri + rj);
  f.r1c = ri + 0.5 * f.gap;
  f.r2c = rj + 0.5 * f.gap;
  f.dn_dot = dvx * f.nx + dvy * f.ny;
  f.ds_dot = dvx * (-f.ny) + dvy * f.nx - (f.r1c * wi + f.r2c * wj);  // along t = (-n_y, n_x)
  return f;
}

// Everything a force update may read about the pair.
struct PairMotion {
  PairFrame frame;
  double w1, w2;  // spins [rad/s]
  double m1, m2;  // masses [kg] (dashpots)
};

// Per-cycle values shared by all contacts.
struct ContactStepContext {
  double dt;                        // time the histories advance by [s]; 0 in a refresh
  bool track_energy;                // accumulate slip and dashpot work
  StressCorrosionParams corrosion;  // bond degradation (models that support it)
};

// Resultant of one update at x_c, acting on ball 2 (ball 1 gets the opposite force and moment).
struct PairResult {
  double normal_force;  // [N], compression positive
  double shear_force;   // [N], along t
  double moment;        // [N m], ccw, on ball 2 (zero for models without kHasMoment)
  double dashpot_work;  // [J] dissipated by dashpots in this update (kHasDashpots models)
  std::uint8_t breaks;  // bit e: part e broke in tension; bit 4 + e: in shear
};

// Stiffness a contact adds to each of its balls (the single-body oscillator bound of the
// time step): kt += translational, kr += rotational + shear * R^2.
struct BodyStiffness {
  double translational;  // [N/m]
  double rotational;     // [N m/rad]
  double shear;          // [N/m], acts on the lever arm R
};

// Where a broken part lies on the contact (crack log): offset along t from x_c, length.
struct PartGeometry {
  double offset;  // [m]
  double length;  // [m]
};

// ------------------------------------------------------------------------------------------
// Field lists: name + member pointer, the one description of a struct's stored values. The
// checkpoint writes one archive array per field, genesis hashes parameters field by field, so
// a member added to the list is saved, restored and keyed everywhere, and one left out of a
// State fails the size check of the ContactModel concept at compile time.

template <class S, class T>
struct Field {
  const char* name;
  T S::*member;
  const char* unit;
};

template <class S, class T>
[[nodiscard]] constexpr Field<S, T> field(const char* name, T S::*member, const char* unit = "") {
  return {name, member, unit};
}

template <class T>
struct ArrayExtent : std::integral_constant<std::size_t, 0> {};
template <class T, std::size_t N>
struct ArrayExtent<std::array<T, N>> : std::integral_constant<std::size_t, N> {};

template <class T>
struct ArrayElement {
  using type = T;
};
template <class T, std::size_t N>
struct ArrayElement<std::array<T, N>> {
  using type = T;
};

// Values a field holds (1, or N for std::array<T, N>) and whether they are stored as reals.
template <class T>
inline constexpr std::size_t kFieldExtent = ArrayExtent<T>::value == 0 ? 1 : ArrayExtent<T>::value;
template <class T>
inline constexpr bool kFieldIsReal = std::is_floating_point_v<typename ArrayElement<T>::type>;

// Sum of the listed members' sizes. States put their small members last, so the only padding
// is at the end (less than alignof(S)); a forgotten member of 8 bytes or more breaks the check.
template <class S, class... T>
[[nodiscard]] constexpr std::size_t listed_bytes(const std::tuple<Field<S, T>...>&) {
  return (sizeof(T) + ... + 0);
}

// Calls f(field) for every field of the tuple.
template <class Tuple, class F>
constexpr void for_each_field(const Tuple& fields, F&& f) {
  std::apply([&](const auto&... fd) { (f(fd), ...); }, fields);
}

// ------------------------------------------------------------------------------------------
// The contract. Every model provides (all static):
//   kName, kArchiveKey        TOML section / archive group ("flat_joint", "flat_joints")
//   Params                    with validate() -> every violation naming key, value, constraint
//   State                     trivially copyable; kStateFields lists every member
//   kFormsOnContact           true: contacts come and go with the neighbour list (one such
//                             model, the first of the registry); false: bonds, installed by
//                             the hybrid assignment and kept until broken and separated
//   kActiveAtAnyGap           update also when the balls do not touch (bonds)
//   kHasMoment, kHasDashpots  which parts of PairResult are used
//   update(State&, Params, Law, PairMotion, ContactStepContext) noexcept -> PairResult
//   stiffness(State) -> BodyStiffness
//   strain_energy(State, gap, last normal force) -> [J]
//   carries_load(State, last normal force) -> bool (coordination, floater test)
//   bonded_parts(State) -> intact bond parts (0 for unbonded models)
//   slip_work(State), reset_work(State&): accumulated friction work
//   kMaxParts, parts(State), part_geometry(State, e): crack geometry
// Forming models also: form(Params, R1, R2) -> State, rebuild(State&, Params, R1, R2)
// (stiffness from the current radii at each neighbour rebuild), release(State&) (the balls
// separated), has_history(State) (renumbering needs none). Bonds also: install(Params, R1, R2, gap,
// u01) -> State, keep(State, gap, skin).
template <class M>
concept ContactModel = std::is_trivially_copyable_v<typename M::State> &&
    requires(const typename M::Params& p, typename M::State& s, const typename M::State& cs,
             const PairMotion& m, const ContactStepContext& c, const rpt::ConstantFriction& law,
             double x) {
  { M::kName } -> std::convertible_to<std::string_view>;
  { M::kArchiveKey } -> std::convertible_to<std::string_view>;
  { p.validate() } -> std::same_as<std::vector<std::string>>;
  { M::update(s, p, law, m, c) }
  noexcept->std::same_as<PairResult>;
  { M::stiffness(cs) } -> std::same_as<BodyStiffness>;
  { M::strain_energy(cs, x, x) } -> std::same_as<double>;
  { M::carries_load(cs, x) } -> std::same_as<bool>;
  { M::bonded_parts(cs) } -> std::same_as<int>;
  { M::slip_work(cs) } -> std::same_as<double>;
  M::reset_work(s);
  { M::parts(cs) } -> std::same_as<int>;
  { M::part_geometry(cs, 0) } -> std::same_as<PartGeometry>;
  M::kStateFields;
} &&(listed_bytes(M::kStateFields) <= sizeof(typename M::State)) &&
    (sizeof(typename M::State) - listed_bytes(M::kStateFields) < alignof(typename M::State));

template <class M>
concept FormingModel = ContactModel<M> && M::kFormsOnContact &&
    requires(const typename M::Params& p, typename M::State& s, double x) {
  { M::form(p, x, x) } -> std::same_as<typename M::State>;
  M::rebuild(s, p, x, x);
  M::release(s);
  { M::has_history(s) } -> std::same_as<bool>;
};

template <class M>
concept BondModel = ContactModel<M> && !M::kFormsOnContact &&
                    requires(const typename M::Params& p, const typename M::State& cs, double x) {
  { M::install(p, x, x, x, x) } -> std::same_as<typename M::State>;
  { M::keep(cs, x, x) } -> std::same_as<bool>;
};

}  // namespace creepdem::dem
