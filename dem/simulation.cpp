// Simulation: construction and editing of the state, bond installation, the force pass (contact
// sets, gather, walls) and the neighbour rebuild over the parts. The parts are NeighbourList
// (neighbour_list.cpp), Walls (walls.cpp), Measurement (measurement.cpp) and Integrator
// (integrator.cpp, with Simulation::step); energy.cpp and checkpoint.cpp sum and save the parts.
#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::num;

std::vector<std::string> EngineSettings::validate() const {
  std::vector<std::string> e;
  if (!(local_damping >= 0.0 && local_damping < 1.0))
    e.push_back("engine.local_damping = " + num(local_damping) + ": must be in [0, 1)");
  if (!(timestep_safety > 0.0 && timestep_safety <= 1.0))
    e.push_back("engine.timestep_safety = " + num(timestep_safety) + ": must be in (0, 1]");
  if (!(skin >= 0.0) || !std::isfinite(skin))
    e.push_back("engine.skin = " + num(skin) + ": must be finite and >= 0");
  if (!(density_scaling_dt >= 0.0) || !std::isfinite(density_scaling_dt))
    e.push_back("engine.density_scaling_dt = " + num(density_scaling_dt) + ": must be >= 0");
  return e;
}

// The checks in the order of the arguments (settings, ball contact, then the walls' own).
EngineSettings Simulation::validated(const EngineSettings& s, const LinearParams& ball_contact) {
  throw_if_invalid("engine settings", s.validate());
  throw_if_invalid("ball-ball linear contact", ball_contact.validate("contact.linear"));
  return s;
}

Simulation::Simulation(EngineSettings settings, LinearParams ball_contact,
                       rpt::FrictionLaw ball_friction, LinearParams wall_contact,
                       rpt::ConstantFriction wall_friction)
    : settings_(validated(settings, ball_contact)),
      friction_(std::move(ball_friction)),
      walls_(wall_contact, wall_friction) {
  neighbour_set().params = ball_contact;
  throw_if_invalid("stress corrosion", settings_.stress_corrosion.validate());
  std::visit([](const auto& law) { throw_if_invalid("ball friction", law.validate()); }, friction_);
}

std::int32_t Simulation::add_particle(double x, double y, double radius, double density) {
  if (!std::isfinite(x) || !std::isfinite(y))
    throw InputError("particle position (" + num(x) + ", " + num(y) + ") must be finite");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw InputError("particle radius = " + num(radius) + ": must be finite and > 0");
  if (!(density > 0.0) || !std::isfinite(density))
    throw InputError("particle density = " + num(density) + ": must be finite and > 0");
  const double m = density * kPi * radius * radius * kThickness;
  p_.x.push_back(x);
  p_.y.push_back(y);
  p_.vx.push_back(0);
  p_.vy.push_back(0);
  p_.w.push_back(0);
  p_.theta.push_back(0);
  p_.r.push_back(radius);
  p_.mass.push_back(m);
  p_.inertia.push_back(0.5 * m * radius * radius);
  p_.inv_mass.push_back(1.0 / m);
  p_.inv_inertia.push_back(1.0 / (0.5 * m * radius * radius));
  p_.fx.push_back(0);
  p_.fy.push_back(0);
  p_.torque.push_back(0);
  p_.damping_work.push_back(0);
  p_.ext_fx.push_back(0);
  p_.ext_fy.push_back(0);
  p_.ext_torque.push_back(0);
  p_.fixity.push_back(0);
  nl_.add_ball(x, y, radius);
  forces_valid_ = false;
  return static_cast<std::int32_t>(p_.size() - 1);
}

std::int32_t Simulation::add_wall(const Wall& w) {
  const std::int32_t id = walls_.add(w);
  nl_.invalidate();
  forces_valid_ = false;
  return id;
}

void Simulation::remove_wall(std::int32_t w) {
  walls_.remove(w, dropped_slip_work_);
  nl_.invalidate();
  forces_valid_ = false;
}

void Simulation::set_radius(std::int32_t i, double radius, double density) {
  if (!(radius > 0.0)) throw InputError("set_radius: radius = " + num(radius) + ": must be > 0");
  const double m = density * kPi * radius * radius * kThickness;
  p_.r[i] = radius;
  p_.mass[i] = m;
  p_.inertia[i] = 0.5 * m * radius * radius;
  p_.inv_mass[i] = (p_.fixity[i] & 1) ? 0.0 : 1.0 / m;
  p_.inv_inertia[i] = (p_.fixity[i] & 2) ? 0.0 : 1.0 / p_.inertia[i];
  forces_valid_ = false;  // the neighbour criterion tracks radius growth itself
}

void Simulation::set_velocity(std::int32_t i, double vx, double vy, double w) {
  p_.vx[i] = vx;
  p_.vy[i] = vy;
  p_.w[i] = w;
}

void Simulation::set_external_load(std::int32_t i, double fx, double fy, double torque) {
  p_.ext_fx.at(i) = fx;
  p_.ext_fy.at(i) = fy;
  p_.ext_torque.at(i) = torque;
}

void Simulation::set_fixity(std::int32_t i, bool translation, bool rotation) {
  p_.fixity.at(i) = static_cast<std::uint8_t>((translation ? 1 : 0) | (rotation ? 2 : 0));
  p_.inv_mass[i] = translation ? 0.0 : 1.0 / p_.mass[i];
  p_.inv_inertia[i] = rotation ? 0.0 : 1.0 / p_.inertia[i];
  if (settings_.density_scaling_dt > 0.0) nl_.invalidate();  // re-scale at the rebuild
}

void Simulation::permute_particles(const std::vector<std::int32_t>& order) {
  const std::size_t n = p_.size();
  if (order.size() != n)
    throw InputError("permute_particles: order has " + std::to_string(order.size()) +
                     " entries for " + std::to_string(n) + " balls");
  std::vector<std::uint8_t> seen(n, 0);
  for (std::int32_t o : order) {
    if (o < 0 || static_cast<std::size_t>(o) >= n || seen[static_cast<std::size_t>(o)])
      throw InputError("permute_particles: order is not a permutation of 0.." +
                       std::to_string(n - 1) + " (entry " + std::to_string(o) + ")");
    seen[static_cast<std::size_t>(o)] = 1;
  }
  if (bond_count() != 0 || !cracks_.empty())
    throw InputError("permute_particles: the packing has bonds or cracks (contact history)");
  for (const auto& st : neighbour_set().state)
    if (Neighbours::Model::has_history(st))
      throw InputError(
          "permute_particles: a ball-ball contact carries history (shear force or reference gap)");
  if (walls_.has_shear_history())
    throw InputError("permute_particles: a ball-wall shear spring carries force (contact history)");
  auto apply = [&](auto& v) {
    auto old = v;
    for (std::size_t q = 0; q < n; ++q) v[q] = old[static_cast<std::size_t>(order[q])];
  };
  Particles::each_real(p_, [&](const char*, std::vector<double>& v) { apply(v); });
  nl_.permute(order);
  apply(p_.fixity);
  // The contact lists are rebuilt from the new numbering; their slip work stays in the total.
  auto& nb = neighbour_set();
  for (const auto& st : nb.state) dropped_slip_work_ += Neighbours::Model::slip_work(st);
  walls_.clear_contacts(dropped_slip_work_);
  nb.first.clear();
  nb.second.clear();
  nb.state.clear();
  nb.reset_outputs();
  nl_.invalidate();
  forces_valid_ = false;
}

void Simulation::set_stress_corrosion(const StressCorrosionParams& p) {
  throw_if_invalid("stress corrosion", p.validate());
  settings_.stress_corrosion = p;
}

void Simulation::set_linear_model(const LinearParams& p) {
  throw_if_invalid("ball-ball linear contact", p.validate("contact.linear"));
  neighbour_set().params = p;
  nl_.invalidate();  // the pair stiffnesses are cached at the rebuild
  forces_valid_ = false;
  integ_.forget_automatic();
}

void Simulation::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw InputError("local_damping = " + num(alpha) + ": must be in [0, 1)");
  settings_.local_damping = alpha;
}

// ------------------------------------------------------------------------------------------
// Forces

// Serial scan in contact order, so the crack log is identical for any thread count.
template <class Set>
void Simulation::record_cracks(const Set& set) {
  using M = typename Set::Model;
  for (std::size_t k = 0; k < set.size(); ++k) {
    const std::uint8_t b = set.breaks[k];
    if (b == 0) continue;
    const std::int32_t i = set.first[k], j = set.second[k];
    const double dx = branch_x(i, j), dy = p_.y[j] - p_.y[i];
    const double d = std::hypot(dx, dy);
    const double nx = dx / d, ny = dy / d;
    const double gap = d - p_.r[i] - p_.r[j];
    const double xc = p_.x[i] + (p_.r[i] + 0.5 * gap) * nx,
                 yc = p_.y[i] + (p_.r[i] + 0.5 * gap) * ny;
    const auto& st = set.state[k];
    for (int e = 0; e < M::parts(st); ++e) {
      const bool ten = (b >> e) & 1, shr = (b >> (4 + e)) & 1;
      if (!ten && !shr) continue;
      const PartGeometry g = M::part_geometry(st, e);
      Crack c;
      c.time = integ_.time();
      c.x = xc - ny * g.offset;                       // along t = (-n_y, n_x)
      if (periodic_.on()) c.x = periodic_.wrap(c.x);  // logged inside the cell
      c.y = yc + nx * g.offset;
      c.length = g.length;
      c.normal_angle = std::atan2(ny, nx);
      c.ball1 = i;
      c.ball2 = j;
      c.element = e;
      c.mode = ten ? CrackMode::tension : CrackMode::shear;
      c.stage = stage_;
      (ten ? tension_cracks_ : shear_cracks_) += 1;
      cracks_.push_back(c);
    }
  }
}

void Simulation::for_each_bond_strength(const std::function<void(double&, double&)>& f) {
  each_bond_set([&](auto& set) {
    for (auto& st : set.state) {
      if constexpr (requires {
                      st.tensile_strength;
                      st.cohesion;
                    })
        f(st.tensile_strength, st.cohesion);
    }
  });
  forces_valid_ = false;
}

std::size_t Simulation::cut_bonds(const std::function<bool(std::int32_t, std::int32_t)>& cut) {
  std::size_t removed = 0;
  each_bond_set([&](auto& set) {
    const std::size_t before = set.size();
    set.compact([&](std::size_t k) { return !cut(set.first[k], set.second[k]); });
    removed += before - set.size();
  });
  if (removed > 0) invalidate_neighbors();  // slots and adjacency are rebuilt with the list
  return removed;
}

std::size_t Simulation::make_linear_contacts_stress_free() {
  const auto gaps = pair_gaps();
  auto& set = std::get<ContactSet<LinearContact>>(sets_);
  std::size_t n = 0;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    set.state[k].rgap = gaps[k] < 0.0 ? gaps[k] : 0.0;
    set.state[k].fs = 0.0;  // the zero-force state has no shear force either
    if (gaps[k] < 0.0) ++n;
  }
  forces_valid_ = false;
  return n;
}

HybridCounts Simulation::install_bonds(const BondParams& p, double control_gap,
                                       double installation_gap, Rng& rng) {
  return std::visit(
      [&](const auto& params) {
        HybridCounts c;
        each_bond_set([&](auto& set) {
          using M = typename std::decay_t<decltype(set)>::Model;
          if constexpr (std::is_same_v<std::decay_t<decltype(params)>, typename M::Params>)
            c = install_bond_set<M>(params, control_gap, installation_gap, rng);
        });
        return c;
      },
      p);
}

template <class M>
HybridCounts Simulation::install_bond_set(const typename M::Params& bp, double control_gap,
                                          double installation_gap, Rng& rng) {
  throw_if_invalid(std::string(M::kName) + " parameters", bp.validate());
  if (!(installation_gap >= control_gap))
    throw InputError("installation_gap = " + num(installation_gap) +
                     " must be >= control_gap = " + num(control_gap));
  const auto gaps = pair_gaps();
  if (installation_gap > nl_.skin())
    throw InputError("installation_gap = " + num(installation_gap) +
                     " m exceeds the neighbour skin " + num(nl_.skin()) +
                     " m: pairs beyond the skin would be missed (raise engine.skin)");
  auto& set = std::get<ContactSet<M>>(sets_);
  const auto& nb = neighbour_set();
  HybridCounts counts;
  std::vector<std::int32_t> ni, nj;
  std::vector<typename M::State> ns;
  // Merge the new bonds into the (sorted) existing set.
  std::size_t f = 0;
  auto keep_old = [&] {
    ni.push_back(set.first[f]);
    nj.push_back(set.second[f]);
    ns.push_back(set.state[f]);
    ++f;
  };
  for (std::size_t k = 0; k < nb.size(); ++k) {
    const std::int32_t i = nb.first[k], j = nb.second[k];
    const HybridModel m = classify_hybrid(gaps[k], control_gap, installation_gap);
    if (m == HybridModel::linear) {
      ++counts.linear;
      continue;
    }
    if (m == HybridModel::none) {
      ++counts.none;
      continue;
    }
    ++counts.flat_joint;
    while (f < set.size() && (set.first[f] < i || (set.first[f] == i && set.second[f] < j)))
      keep_old();
    ni.push_back(i);
    nj.push_back(j);
    ns.push_back(M::install(bp, p_.r[i], p_.r[j], gaps[k], rng.uniform()));
  }
  while (f < set.size()) keep_old();
  set.params = bp;
  set.first = std::move(ni);
  set.second = std::move(nj);
  set.state = std::move(ns);
  set.reset_outputs();
  nl_.invalidate();  // the new bonds leave the forming model's pair list at the rebuild
  forces_valid_ = false;
  integ_.forget_automatic();
  return counts;
}

void Simulation::compute_forces(double increment_dt) {
  const bool fused = omp_get_max_threads() == 1;
  if (fused) {
    std::fill(p_.fx.begin(), p_.fx.end(), 0.0);
    std::fill(p_.fy.begin(), p_.fy.end(), 0.0);
    std::fill(p_.torque.begin(), p_.torque.end(), 0.0);
  }
  const ContactStepContext ctx{increment_dt, settings_.track_energy, settings_.stress_corrosion};
  std::visit(
      [&](const auto& law) {
        each_set([&](auto& set) {
          if (set.update(law, p_, nl_.slots(), ctx, fused, periodic_)) record_cracks(set);
        });
      },
      friction_);
  if (!fused) nl_.gather(p_);
  if (settings_.track_energy) {
    each_set([&](const auto& set) {
      for (double v : set.dashpot_work) dashpot_work_ += v;  // empty without dashpots
    });
  }
  walls_.add_forces(p_, increment_dt, settings_.track_energy, dashpot_work_);
  forces_valid_ = true;
}

// ------------------------------------------------------------------------------------------
// Neighbour rebuild and the periodic cell

void Simulation::rebuild_neighbors() {
  nl_.prepare(p_, periodic_, settings_.skin);
  circles_.check_inside(periodic_);
  nl_.rebuild(p_, periodic_, sets_, dropped_slip_work_);
  walls_.rebuild_contacts(p_, nl_.skin(), dropped_slip_work_);
  circles_.rebuild_members(p_);
  if (settings_.density_scaling_dt > 0.0) recompute_inertias();
  if (!integ_.fixed()) integ_.set_automatic_value(stable_timestep());
}

std::size_t Simulation::add_measurement_circle(double cx, double cy, double radius) {
  const std::size_t k = circles_.add(cx, cy, radius, periodic_);
  nl_.invalidate();  // membership is set at the next rebuild
  return k;
}

void Simulation::set_periodic_x(double x0, double length) {
  if (!std::isfinite(x0) || !(length >= 0.0) || !std::isfinite(length))
    throw InputError("periodic x: x0 = " + num(x0) + " m, length = " + num(length) +
                     " m: x0 must be finite and length finite and >= 0");
  periodic_.x0 = length > 0.0 ? x0 : 0.0;
  periodic_.length = length;
  nl_.invalidate();
  forces_valid_ = false;
}

std::vector<double> Simulation::pair_gaps() {
  if (!nl_.valid()) rebuild_neighbors();
  const auto& set = neighbour_set();
  std::vector<double> g(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    const std::int32_t i = set.first[k], j = set.second[k];
    g[k] = std::hypot(branch_x(i, j), p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
  }
  return g;
}

}  // namespace creepdem::dem
