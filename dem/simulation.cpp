#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <omp.h>

#include <Eigen/Dense>

namespace creepdem::dem {

namespace {
constexpr std::size_t kMaxPad = 8;  // per-thread partial maxima one cache line apart

std::string num(double v) { return format_value(v); }

// Closest point of segment (x0,y0)-(x1,y1) to (px,py).
inline void closest_on_segment(const Wall& w, double px, double py, double& qx, double& qy) {
  const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
  const double len2 = ex * ex + ey * ey;
  double s = len2 > 0.0 ? ((px - w.x0) * ex + (py - w.y0) * ey) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  qx = w.x0 + s * ex;
  qy = w.y0 + s * ey;
}
}  // namespace

double Wall::length() const { return std::hypot(x1 - x0, y1 - y0); }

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

Simulation::Simulation(EngineSettings settings, LinearParams ball_contact,
                       rpt::FrictionLaw ball_friction, LinearParams wall_contact,
                       rpt::ConstantFriction wall_friction)
    : settings_(settings),
      friction_(std::move(ball_friction)),
      wall_lm_(wall_contact),
      wall_friction_(wall_friction) {
  throw_if_invalid("engine settings", settings_.validate());
  throw_if_invalid("ball-ball linear contact", ball_contact.validate("contact.linear"));
  neighbour_set().params = ball_contact;
  throw_if_invalid("ball-wall linear contact", wall_lm_.validate("contact.wall"));
  throw_if_invalid("wall friction", wall_friction_.validate());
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
  p_.x.push_back(x); p_.y.push_back(y);
  p_.vx.push_back(0); p_.vy.push_back(0); p_.w.push_back(0); p_.theta.push_back(0);
  p_.r.push_back(radius); p_.mass.push_back(m); p_.inertia.push_back(0.5 * m * radius * radius);
  p_.inv_mass.push_back(1.0 / m); p_.inv_inertia.push_back(1.0 / (0.5 * m * radius * radius));
  p_.fx.push_back(0); p_.fy.push_back(0); p_.torque.push_back(0); p_.damping_work.push_back(0);
  p_.ext_fx.push_back(0); p_.ext_fy.push_back(0); p_.ext_torque.push_back(0); p_.fixity.push_back(0);
  x_ref_.push_back(x); y_ref_.push_back(y); r_ref_.push_back(radius);
  neighbors_valid_ = false;
  forces_valid_ = false;
  return static_cast<std::int32_t>(p_.size() - 1);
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
  p_.vx[i] = vx; p_.vy[i] = vy; p_.w[i] = w;
}

void Simulation::set_external_load(std::int32_t i, double fx, double fy, double torque) {
  p_.ext_fx.at(i) = fx; p_.ext_fy.at(i) = fy; p_.ext_torque.at(i) = torque;
}

void Simulation::set_fixity(std::int32_t i, bool translation, bool rotation) {
  p_.fixity.at(i) = static_cast<std::uint8_t>((translation ? 1 : 0) | (rotation ? 2 : 0));
  p_.inv_mass[i] = translation ? 0.0 : 1.0 / p_.mass[i];
  p_.inv_inertia[i] = rotation ? 0.0 : 1.0 / p_.inertia[i];
  if (settings_.density_scaling_dt > 0.0) neighbors_valid_ = false;  // re-scale at the rebuild
}

std::int32_t Simulation::add_wall(const Wall& w) {
  Wall c = w;
  if (!(c.length() > 0.0)) throw InputError("wall has zero length");
  if (c.motion == WallMotion::servo) {
    const double d = std::hypot(c.servo_dir_x, c.servo_dir_y);
    if (!(d > 0.0)) throw InputError("servo wall needs a non-zero servo direction");
    c.servo_dir_x /= d; c.servo_dir_y /= d;
    if (!(c.servo_gain > 0.0 && c.servo_gain < 1.0))
      throw InputError("wall.servo_gain = " + num(c.servo_gain) + ": must be in (0, 1)");
  }
  c.ref_x0 = c.x0; c.ref_y0 = c.y0;
  walls_.push_back(c);
  neighbors_valid_ = false;
  forces_valid_ = false;
  return static_cast<std::int32_t>(walls_.size() - 1);
}

void Simulation::remove_wall(std::int32_t w) {
  if (w < 0 || static_cast<std::size_t>(w) >= walls_.size())
    throw InputError("remove_wall: no wall " + std::to_string(w));
  walls_.erase(walls_.begin() + w);
  // Keep the other walls' contact histories: drop this wall's contacts, renumber the rest.
  std::size_t k2 = 0;
  for (std::size_t k = 0; k < wc_wall_.size(); ++k) {
    if (wc_wall_[k] == w) { dropped_slip_work_ += wc_slip_work_[k]; continue; }
    wc_wall_[k2] = wc_wall_[k] > w ? wc_wall_[k] - 1 : wc_wall_[k];
    wc_ball_[k2] = wc_ball_[k]; wc_fs_[k2] = wc_fs_[k]; wc_slip_work_[k2] = wc_slip_work_[k];
    wc_kn_[k2] = wc_kn_[k]; wc_ks_[k2] = wc_ks_[k]; wc_fn_out_[k2] = wc_fn_out_[k]; wc_fs_out_[k2] = wc_fs_out_[k];
    ++k2;
  }
  for (auto* v : {&wc_wall_, &wc_ball_}) v->resize(k2);
  for (auto* v : {&wc_fs_, &wc_slip_work_, &wc_kn_, &wc_ks_, &wc_fn_out_, &wc_fs_out_}) v->resize(k2);
  neighbors_valid_ = false;
  forces_valid_ = false;
}

void Simulation::permute_particles(const std::vector<std::int32_t>& order) {
  const std::size_t n = p_.size();
  if (order.size() != n)
    throw InputError("permute_particles: order has " + std::to_string(order.size()) + " entries for " +
                     std::to_string(n) + " balls");
  std::vector<std::uint8_t> seen(n, 0);
  for (std::int32_t o : order) {
    if (o < 0 || static_cast<std::size_t>(o) >= n || seen[static_cast<std::size_t>(o)])
      throw InputError("permute_particles: order is not a permutation of 0.." + std::to_string(n - 1) +
                       " (entry " + std::to_string(o) + ")");
    seen[static_cast<std::size_t>(o)] = 1;
  }
  if (bond_count() != 0 || !cracks_.empty())
    throw InputError("permute_particles: the packing has bonds or cracks (contact history)");
  for (const auto& st : neighbour_set().state)
    if (Neighbours::Model::has_history(st))
      throw InputError("permute_particles: a ball-ball contact carries history (shear force or reference gap)");
  for (double v : wc_fs_)
    if (v != 0.0) throw InputError("permute_particles: a ball-wall shear spring carries force (contact history)");
  auto apply = [&](auto& v) {
    auto old = v;
    for (std::size_t q = 0; q < n; ++q) v[q] = old[static_cast<std::size_t>(order[q])];
  };
  Particles::each_real(p_, [&](const char*, std::vector<double>& v) { apply(v); });
  for (auto* v : {&x_ref_, &y_ref_, &r_ref_}) apply(*v);
  apply(p_.fixity);
  // The contact lists are rebuilt from the new numbering; their slip work stays in the total.
  auto& nb = neighbour_set();
  for (const auto& st : nb.state) dropped_slip_work_ += Neighbours::Model::slip_work(st);
  for (double v : wc_slip_work_) dropped_slip_work_ += v;
  nb.first.clear(); nb.second.clear(); nb.state.clear(); nb.reset_outputs();
  for (auto* v : {&wc_wall_, &wc_ball_}) v->clear();
  for (auto* v : {&wc_kn_, &wc_ks_, &wc_fs_, &wc_slip_work_, &wc_fn_out_, &wc_fs_out_}) v->clear();
  neighbors_valid_ = false;
  forces_valid_ = false;
}

void Simulation::set_stress_corrosion(const StressCorrosionParams& p) {
  throw_if_invalid("stress corrosion", p.validate());
  settings_.stress_corrosion = p;
}

void Simulation::set_linear_model(const LinearParams& p) {
  throw_if_invalid("ball-ball linear contact", p.validate("contact.linear"));
  neighbour_set().params = p;
  neighbors_valid_ = false;  // the pair stiffnesses are cached at the rebuild
  forces_valid_ = false;
  if (!dt_fixed_) dt_ = 0.0;
}

void Simulation::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw InputError("local_damping = " + num(alpha) + ": must be in [0, 1)");
  settings_.local_damping = alpha;
}

void Simulation::set_timestep(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("timestep = " + num(dt) + ": must be > 0");
  dt_ = dt;
  dt_fixed_ = true;
}

std::size_t Simulation::add_measurement_circle(double cx, double cy, double radius) {
  if (!(radius > 0.0)) throw InputError("measurement circle radius = " + num(radius) + ": must be > 0");
  MeasurementCircle c;
  c.cx = cx; c.cy = cy; c.radius = radius;
  circles_.push_back(c);
  neighbors_valid_ = false;  // membership is set at the next rebuild
  return circles_.size() - 1;
}

// ------------------------------------------------------------------------------------------
// Neighbour list: cell list over the current bounding box, pairs within R1 + R2 + skin.
// History (shear force, slip work) carries over by merging the sorted old and new lists.

namespace {
// Walks the sorted new list (ni, nj) against the sorted old list (oi, oj): match(o, k) for a pair
// in both, drop(o) for an old pair that is not in the new list, in increasing old order.
template <class Match, class Drop>
void merge_sorted(const std::vector<std::int32_t>& oi, const std::vector<std::int32_t>& oj,
                  const std::vector<std::int32_t>& ni, const std::vector<std::int32_t>& nj, Match&& match,
                  Drop&& drop) {
  std::size_t o = 0;
  for (std::size_t k = 0; k < ni.size(); ++k) {
    while (o < oi.size() && (oi[o] < ni[k] || (oi[o] == ni[k] && oj[o] < nj[k]))) drop(o++);
    if (o < oi.size() && oi[o] == ni[k] && oj[o] == nj[k]) match(o++, k);
  }
  for (; o < oi.size(); ++o) drop(o);
}
}  // namespace

void Simulation::rebuild_neighbors() {
  const std::size_t n = p_.size();
  if (skin_ <= 0.0) {
    double rmin = std::numeric_limits<double>::max();
    for (double r : p_.r) rmin = std::min(rmin, r);
    skin_ = settings_.skin > 0.0 ? settings_.skin : (n ? 0.2 * rmin : 0.0);
  }
  // A bond with nothing bonded left whose faces have separated by more than the skin is
  // deleted (the model's keep()); if the balls meet again they form a contact of the forming
  // model (physics.md 2.6).
  each_bond_set([&](auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    set.compact([&](std::size_t k) {
      const std::int32_t i = set.first[k], j = set.second[k];
      const double gap = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
      return M::keep(set.state[k], gap, skin_);
    });
  });
  std::vector<std::int32_t> ni, nj;
  if (n > 1) {
    double xmin = p_.x[0], xmax = p_.x[0], ymin = p_.y[0], ymax = p_.y[0], rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      xmin = std::min(xmin, p_.x[i]); xmax = std::max(xmax, p_.x[i]);
      ymin = std::min(ymin, p_.y[i]); ymax = std::max(ymax, p_.y[i]);
      rmax = std::max(rmax, p_.r[i]);
    }
    double h = 2.0 * rmax + skin_;
    // A runaway ball must not blow up the grid: at most ~4 cells per ball.
    while (((xmax - xmin) / h + 1.0) * ((ymax - ymin) / h + 1.0) > 4.0 * static_cast<double>(n) + 16.0) h *= 2.0;
    const auto ncx = static_cast<std::int64_t>((xmax - xmin) / h) + 1;
    const auto ncy = static_cast<std::int64_t>((ymax - ymin) / h) + 1;
    std::vector<std::int32_t> cell_of(n), start(static_cast<std::size_t>(ncx * ncy) + 1, 0), list(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = std::min<std::int64_t>(static_cast<std::int64_t>((p_.x[i] - xmin) / h), ncx - 1);
      const auto cy = std::min<std::int64_t>(static_cast<std::int64_t>((p_.y[i] - ymin) / h), ncy - 1);
      cell_of[i] = static_cast<std::int32_t>(cy * ncx + cx);
      ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    {
      std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i) list[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
    }
    std::vector<std::int32_t> cand;
    for (std::size_t i = 0; i < n; ++i) {
      cand.clear();
      const std::int64_t cx = cell_of[i] % ncx, cy = cell_of[i] / ncx;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t yy = cy + dy;
        if (yy < 0 || yy >= ncy) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t xx = cx + dx;
          if (xx < 0 || xx >= ncx) continue;
          const auto c = static_cast<std::size_t>(yy * ncx + xx);
          for (std::int32_t q = start[c]; q < start[c + 1]; ++q) {
            const std::int32_t j = list[q];
            if (j <= static_cast<std::int32_t>(i)) continue;
            const double ddx = p_.x[j] - p_.x[i], ddy = p_.y[j] - p_.y[i];
            const double reach = p_.r[i] + p_.r[j] + skin_;
            if (ddx * ddx + ddy * ddy < reach * reach) cand.push_back(j);
          }
        }
      }
      std::sort(cand.begin(), cand.end());
      for (std::int32_t j : cand) { ni.push_back(static_cast<std::int32_t>(i)); nj.push_back(j); }
    }
  }
  // Pairs that are bonds live in their own sets.
  each_bond_set([&](const auto& set) {
    std::vector<std::uint8_t> bonded(ni.size(), 0);
    merge_sorted(set.first, set.second, ni, nj, [&](std::size_t, std::size_t k) { bonded[k] = 1; },
                 [](std::size_t) {});
    std::size_t w = 0;
    for (std::size_t k = 0; k < ni.size(); ++k) {
      if (bonded[k]) continue;
      ni[w] = ni[k]; nj[w] = nj[k]; ++w;
    }
    ni.resize(w); nj.resize(w);
  });
  merge_neighbour_history(ni, nj);
  rebuild_wall_contacts();

  build_adjacency();
  x_ref_ = p_.x; y_ref_ = p_.y; r_ref_ = p_.r;
  for (auto& w : walls_) { w.ref_x0 = w.x0; w.ref_y0 = w.y0; }
  for (auto& c : circles_) {
    c.members.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = p_.x[i] - c.cx, dy = p_.y[i] - c.cy;
      if (dx * dx + dy * dy < c.radius * c.radius) c.members.push_back(static_cast<std::int32_t>(i));
    }
  }
  if (settings_.density_scaling_dt > 0.0) recompute_inertias();
  neighbors_valid_ = true;
  ++rebuilds_;
  if (!dt_fixed_) dt_ = stable_timestep();
}

// The new candidate list (ni, nj) becomes the forming model's set: pairs already in contact keep
// their state, new ones start from form(); stiffnesses follow the current radii and params.
void Simulation::merge_neighbour_history(std::vector<std::int32_t>& ni, std::vector<std::int32_t>& nj) {
  using M = Neighbours::Model;
  auto& set = neighbour_set();
  std::vector<M::State> ns(ni.size(), M::State{});
  merge_sorted(set.first, set.second, ni, nj, [&](std::size_t o, std::size_t k) { ns[k] = set.state[o]; },
               [&](std::size_t o) { dropped_slip_work_ += M::slip_work(set.state[o]); });
  set.first = std::move(ni); set.second = std::move(nj); set.state = std::move(ns);
  for (std::size_t k = 0; k < set.size(); ++k)
    M::rebuild(set.state[k], set.params, p_.r[set.first[k]], p_.r[set.second[k]]);
  set.reset_outputs();
}

void Simulation::rebuild_wall_contacts() {
  const std::size_t n = p_.size();
  // Ball-wall candidates, sorted by (wall, ball), history merged the same way.
  std::vector<std::int32_t> nw, nb;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t i = 0; i < n; ++i) {
      double qx, qy;
      closest_on_segment(walls_[w], p_.x[i], p_.y[i], qx, qy);
      const double d = std::hypot(qx - p_.x[i], qy - p_.y[i]);
      if (d < p_.r[i] + skin_) { nw.push_back(static_cast<std::int32_t>(w)); nb.push_back(static_cast<std::int32_t>(i)); }
    }
  }
  std::vector<double> wfs(nw.size(), 0.0), wslip(nw.size(), 0.0);
  merge_sorted(wc_wall_, wc_ball_, nw, nb, [&](std::size_t o, std::size_t k) { wfs[k] = wc_fs_[o]; wslip[k] = wc_slip_work_[o]; },
               [&](std::size_t o) { dropped_slip_work_ += wc_slip_work_[o]; });
  wc_wall_ = std::move(nw); wc_ball_ = std::move(nb);
  wc_fs_ = std::move(wfs); wc_slip_work_ = std::move(wslip);
  wc_kn_.resize(wc_ball_.size()); wc_ks_.resize(wc_ball_.size());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    wc_kn_[k] = wall_lm_.kn_ball_wall(p_.r[wc_ball_[k]]);
    wc_ks_[k] = wall_lm_.ks_from_kn(wc_kn_[k]);
  }
  wc_fn_out_.assign(wc_ball_.size(), 0.0); wc_fs_out_.assign(wc_ball_.size(), 0.0);
}

void Simulation::build_adjacency() {
  const std::size_t n = p_.size();
  std::size_t nslots = 0;
  each_set([&](auto& set) { set.slot0 = nslots; nslots += set.size(); });
  adj_offset_.assign(n + 1, 0);
  each_set([&](const auto& set) {
    for (std::size_t k = 0; k < set.size(); ++k) { ++adj_offset_[set.first[k] + 1]; ++adj_offset_[set.second[k] + 1]; }
  });
  for (std::size_t i = 1; i <= n; ++i) adj_offset_[i] += adj_offset_[i - 1];
  adj_entry_.assign(2 * nslots, 0);
  std::vector<std::int32_t> fill(adj_offset_.begin(), adj_offset_.end() - 1);
  each_set([&](const auto& set) {  // slot order: each body sums in increasing slot
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::size_t s = set.slot0 + k;
      adj_entry_[fill[set.first[k]]++] = static_cast<std::int32_t>(2 * s);
      adj_entry_[fill[set.second[k]]++] = static_cast<std::int32_t>(2 * s + 1);
    }
  });
  slots_.fx.assign(nslots, 0.0); slots_.fy.assign(nslots, 0.0); slots_.t.assign(2 * nslots, 0.0);
}

// Translational and rotational stiffness each body sees from its contacts (the forming model's
// pairs in the Verlet list, walls, bonds with bending and the shear spring on the lever arm):
// the single-body oscillator bound of physics.md 3.1, used by the timestep and density scaling.
// Order: forming contacts, wall contacts, bonds (fixed, so the sums are reproducible).
void Simulation::body_stiffness(std::vector<double>& kt, std::vector<double>& kr) const {
  const std::size_t n = p_.size();
  kt.assign(n, 0.0);
  kr.assign(n, 0.0);
  auto add = [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const BodyStiffness st = M::stiffness(set.state[k]);
      const std::int32_t i = set.first[k], j = set.second[k];
      kt[i] += st.translational; kt[j] += st.translational;
      kr[i] += st.rotational + st.shear * p_.r[i] * p_.r[i];
      kr[j] += st.rotational + st.shear * p_.r[j] * p_.r[j];
    }
  };
  add(neighbour_set());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    kt[wc_ball_[k]] += wc_kn_[k] + wc_ks_[k];
    kr[wc_ball_[k]] += wc_ks_[k] * p_.r[wc_ball_[k]] * p_.r[wc_ball_[k]];
  }
  each_bond_set(add);
}

// Density scaling (PFC "scaled" mode, physics.md 3.3): inertia raised so that the requested dt
// is stable for each body. Destroys physical time; for quasi-static stages only.
void Simulation::recompute_inertias() {
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  const double f = settings_.density_scaling_dt / settings_.timestep_safety;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.inv_mass[i] = (p_.fixity[i] & 1) ? 0.0 : 1.0 / std::max(p_.mass[i], kt[i] * f * f);
    p_.inv_inertia[i] = (p_.fixity[i] & 2) ? 0.0 : 1.0 / std::max(p_.inertia[i], kr[i] * f * f);
  }
}

double Simulation::stable_timestep() {
  if (!neighbors_valid_) rebuild_neighbors();
  const std::size_t n = p_.size();
  std::vector<double> kt, kr;
  body_stiffness(kt, kr);
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (kt[i] > 0.0 && p_.inv_mass[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_mass[i] * kt[i])));
    if (kr[i] > 0.0 && p_.inv_inertia[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_inertia[i] * kr[i])));
  }
  if (best == std::numeric_limits<double>::max()) {
    // No contact within the skin yet: assume six neighbours of the ball-ball stiffness (the
    // densest 2D arrangement of equal disks).
    double mmin = std::numeric_limits<double>::max(), rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) { mmin = std::min(mmin, p_.mass[i]); rmax = std::max(rmax, p_.r[i]); }
    const LinearParams& lm = neighbour_set().params;
    const double kn = lm.kn_ball_ball(rmax, rmax);
    best = std::sqrt(mmin / (6.0 * (kn + lm.ks_from_kn(kn))));
  }
  return settings_.timestep_safety * best;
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
    const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
    const double d = std::hypot(dx, dy);
    const double nx = dx / d, ny = dy / d;
    const double gap = d - p_.r[i] - p_.r[j];
    const double xc = p_.x[i] + (p_.r[i] + 0.5 * gap) * nx, yc = p_.y[i] + (p_.r[i] + 0.5 * gap) * ny;
    const auto& st = set.state[k];
    for (int e = 0; e < M::parts(st); ++e) {
      const bool ten = (b >> e) & 1, shr = (b >> (4 + e)) & 1;
      if (!ten && !shr) continue;
      const PartGeometry g = M::part_geometry(st, e);
      Crack c;
      c.time = time_;
      c.x = xc - ny * g.offset;  // along t = (-n_y, n_x)
      c.y = yc + nx * g.offset;
      c.length = g.length;
      c.normal_angle = std::atan2(ny, nx);
      c.ball1 = i; c.ball2 = j; c.element = e;
      c.mode = ten ? CrackMode::tension : CrackMode::shear;
      c.stage = stage_;
      (ten ? tension_cracks_ : shear_cracks_) += 1;
      cracks_.push_back(c);
    }
  }
}

std::vector<double> Simulation::pair_gaps() {
  if (!neighbors_valid_) rebuild_neighbors();
  const auto& set = neighbour_set();
  std::vector<double> g(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    const std::int32_t i = set.first[k], j = set.second[k];
    g[k] = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
  }
  return g;
}

void Simulation::restart_clock_and_work() {
  for (auto& c : cracks_) c.time -= time_;
  time_ = 0.0;
  for (auto* v : {&p_.damping_work, &wc_slip_work_}) std::fill(v->begin(), v->end(), 0.0);
  each_set([](auto& set) {
    for (auto& st : set.state) std::decay_t<decltype(set)>::Model::reset_work(st);
  });
  dropped_slip_work_ = dashpot_work_ = 0.0;
  for (auto& wl : walls_) wl.work = 0.0;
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

HybridCounts Simulation::install_bonds(const BondParams& p, double control_gap, double installation_gap,
                                       Rng& rng) {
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
    throw InputError("installation_gap = " + num(installation_gap) + " must be >= control_gap = " + num(control_gap));
  const auto gaps = pair_gaps();
  if (installation_gap > skin_)
    throw InputError("installation_gap = " + num(installation_gap) + " m exceeds the neighbour skin " + num(skin_) +
                     " m: pairs beyond the skin would be missed (raise engine.skin)");
  auto& set = std::get<ContactSet<M>>(sets_);
  const auto& nb = neighbour_set();
  HybridCounts counts;
  std::vector<std::int32_t> ni, nj;
  std::vector<typename M::State> ns;
  // Merge the new bonds into the (sorted) existing set.
  std::size_t f = 0;
  auto keep_old = [&] { ni.push_back(set.first[f]); nj.push_back(set.second[f]); ns.push_back(set.state[f]); ++f; };
  for (std::size_t k = 0; k < nb.size(); ++k) {
    const std::int32_t i = nb.first[k], j = nb.second[k];
    const HybridModel m = classify_hybrid(gaps[k], control_gap, installation_gap);
    if (m == HybridModel::linear) { ++counts.linear; continue; }
    if (m == HybridModel::none) { ++counts.none; continue; }
    ++counts.flat_joint;
    while (f < set.size() && (set.first[f] < i || (set.first[f] == i && set.second[f] < j))) keep_old();
    ni.push_back(i); nj.push_back(j);
    ns.push_back(M::install(bp, p_.r[i], p_.r[j], gaps[k], rng.uniform()));
  }
  while (f < set.size()) keep_old();
  set.params = bp;
  set.first = std::move(ni); set.second = std::move(nj); set.state = std::move(ns);
  set.reset_outputs();
  neighbors_valid_ = false;  // the new bonds leave the forming model's pair list at the rebuild
  forces_valid_ = false;
  if (!dt_fixed_) dt_ = 0.0;
  return counts;
}

void Simulation::compute_forces(double increment_dt) {
  incr_dt_ = increment_dt;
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
          if (set.update(law, p_, slots_, ctx, fused)) record_cracks(set);
        });
      },
      friction_);
  if (!fused) gather_forces();
  finish_forces();
}

void Simulation::gather_forces() {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  const std::int32_t* __restrict off = adj_offset_.data();
  const std::int32_t* __restrict ent = adj_entry_.data();
  const double* __restrict sfx = slots_.fx.data();
  const double* __restrict sfy = slots_.fy.data();
  const double* __restrict st = slots_.t.data();
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict tq = p_.torque.data();
  split_gather_.run(n, n <= kParallelMin, [&](std::int64_t lo, std::int64_t hi, int) {
  for (std::int64_t i = lo; i < hi; ++i) {
    double ax = 0.0, ay = 0.0, at = 0.0;
    for (std::int32_t q = off[i]; q < off[i + 1]; ++q) {
      const std::int32_t e = ent[q];
      const std::int32_t s = e >> 1;
      const double sign = (e & 1) ? 1.0 : -1.0;  // ball 2 gets +F, ball 1 gets -F
      ax += sign * sfx[s];
      ay += sign * sfy[s];
      at += st[e];
    }
    fx[i] = ax; fy[i] = ay; tq[i] = at;
  }
  });
}

void Simulation::finish_forces() {
  if (settings_.track_energy) {
    each_set([&](const auto& set) {
      for (double v : set.dashpot_work) dashpot_work_ += v;  // empty without dashpots
    });
  }
  // Ball-wall contacts: few, serial, added after the ball-ball sums in a fixed order.
  for (auto& wl : walls_) { wl.force_x = wl.force_y = 0.0; wl.active_contacts = 0; wl.stiffness_sum = 0.0; }
  const LinearParams wp = wall_lm_;
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    Wall& wl = walls_[wc_wall_[k]];
    const std::int32_t i = wc_ball_[k];
    double qx, qy;
    closest_on_segment(wl, p_.x[i], p_.y[i], qx, qy);
    const double dx = qx - p_.x[i], dy = qy - p_.y[i];  // n points from the ball to the wall
    const double d = std::hypot(dx, dy);
    const double gap = d - p_.r[i];
    if (gap >= 0.0 || d <= 0.0) { wc_fs_[k] = 0.0; wc_fn_out_[k] = wc_fs_out_[k] = 0.0; continue; }
    const double nx = dx / d, ny = dy / d, tx = -ny, ty = nx;
    const double rc = p_.r[i] + 0.5 * gap;
    const double dvx = wl.vx - p_.vx[i], dvy = wl.vy - p_.vy[i];
    LinearKinematics kin{gap, dvx * nx + dvy * ny, dvx * tx + dvy * ty - rc * p_.w[i], incr_dt_};
    const LinearResult res = update_linear(wc_fs_[k], wc_kn_[k], wc_ks_[k], wp, wall_friction_, kin, p_.mass[i]);
    wc_fs_[k] = res.spring_shear;
    wc_fn_out_[k] = res.normal_force;
    wc_fs_out_[k] = res.shear_force;
    if (settings_.track_energy) { wc_slip_work_[k] += res.slip_work; dashpot_work_ += res.dashpot_work; }
    const double Fx = res.normal_force * nx + res.shear_force * tx;  // on the wall
    const double Fy = res.normal_force * ny + res.shear_force * ty;
    p_.fx[i] -= Fx; p_.fy[i] -= Fy;
    p_.torque[i] += -rc * res.shear_force;
    wl.force_x += Fx; wl.force_y += Fy;
    ++wl.active_contacts;
    wl.stiffness_sum += wc_kn_[k];
  }
  for (auto& wl : walls_) {
    // Compression: the balls push the wall against its inward direction (servo walls) or
    // along either side of its normal (other walls).
    const double L = wl.length();
    const bool servo = wl.motion == WallMotion::servo;
    const double ux = servo ? wl.servo_dir_x : -(wl.y1 - wl.y0) / L;
    const double uy = servo ? wl.servo_dir_y : (wl.x1 - wl.x0) / L;
    const double s = -(wl.force_x * ux + wl.force_y * uy) / (L * kThickness);
    wl.stress = servo ? s : std::fabs(s);
  }
  forces_valid_ = true;
}

void Simulation::update_servos() {
  for (auto& wl : walls_) {
    if (wl.motion != WallMotion::servo) continue;
    const double err = wl.servo_target - wl.stress;
    double v;
    if (wl.stiffness_sum > 0.0) {
      // One cycle changes the wall stress by k_sum v dt / A_w; ask for alpha_s of the error.
      const double gain = wl.servo_gain * wl.length() * kThickness / (wl.stiffness_sum * dt_);
      v = gain * err;
    } else {
      v = err > 0.0 ? wl.servo_max_speed : -wl.servo_max_speed;
    }
    v = std::clamp(v, -wl.servo_max_speed, wl.servo_max_speed);
    wl.vx = v * wl.servo_dir_x;
    wl.vy = v * wl.servo_dir_y;
  }
}

void Simulation::update_circles() {
  // A ball with no active contact (a floater in its pore) is not part of the deforming solid:
  // it keeps its velocity, since local damping needs a force, and one such ball bouncing in its
  // cage drove the sample1 circle strain at a constant +2.6e-4 /s and then -1.0e-4 /s in a hold
  // with no creep mechanism (docs/creep_test.md). The fit uses the balls with at least one
  // active ball-ball contact; a cloud with fewer than 3 such balls (no skeleton) uses them all.
  // A ball held only by stress-free LM contacts at their reference gap (zero force) counts as
  // a floater until it is loaded: it has no restoring force either.
  auto carries = [&](std::int32_t i) {
    for (std::int32_t q = adj_offset_[i]; q < adj_offset_[i + 1]; ++q)
      if (slot_carries_load(static_cast<std::size_t>(adj_entry_[q] >> 1))) return true;
    return false;
  };
  for (auto& c : circles_) {
    auto& use = circle_use_;
    use.resize(c.members.size());
    std::size_t m = 0;
    for (std::size_t q = 0; q < c.members.size(); ++q) { use[q] = carries(c.members[q]) ? 1 : 0; m += use[q]; }
    if (m < 3) { std::fill(use.begin(), use.end(), 1); m = c.members.size(); }
    if (m < 3) { c.strain_rate = {0, 0, 0}; continue; }
    double mx = 0, my = 0, mvx = 0, mvy = 0;
    for (std::size_t q = 0; q < c.members.size(); ++q) {
      if (!use[q]) continue;
      const std::int32_t i = c.members[q];
      mx += p_.x[i]; my += p_.y[i]; mvx += p_.vx[i]; mvy += p_.vy[i];
    }
    const double inv = 1.0 / static_cast<double>(m);
    mx *= inv; my *= inv; mvx *= inv; mvy *= inv;
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero(), B = Eigen::Matrix2d::Zero();
    for (std::size_t q = 0; q < c.members.size(); ++q) {
      if (!use[q]) continue;
      const std::int32_t i = c.members[q];
      const Eigen::Vector2d xt(p_.x[i] - mx, p_.y[i] - my), vt(p_.vx[i] - mvx, p_.vy[i] - mvy);
      A.noalias() += xt * xt.transpose();
      B.noalias() += vt * xt.transpose();
    }
    const Eigen::Matrix2d L = B * A.inverse();  // least-squares velocity gradient
    // Compression positive: shortening (negative gradient) is a positive strain rate.
    c.strain_rate = {-L(0, 0), -L(1, 1), -0.5 * (L(0, 1) + L(1, 0))};
    for (int q = 0; q < 3; ++q) c.strain[q] += c.strain_rate[q] * dt_;
  }
}

// The model's carries_load for the contact in `slot` (sets own consecutive slot ranges).
bool Simulation::slot_carries_load(std::size_t slot) const {
  bool found = false, carries = false;
  each_set([&](const auto& set) {
    if (found || slot < set.slot0 || slot >= set.slot0 + set.size()) return;
    found = true;
    const std::size_t k = slot - set.slot0;
    carries = std::decay_t<decltype(set)>::Model::carries_load(set.state[k], set.fn_out[k]);
  });
  return carries;
}

std::array<double, 3> Simulation::circle_stress(std::size_t k) const {
  const auto& c = circles_.at(k);
  double sxx = 0, syy = 0, sxy = 0;
  for_each_contact([&](const ContactView& v) {
    const double dx = p_.x[v.j] - p_.x[v.i], dy = p_.y[v.j] - p_.y[v.i];
    const double d = std::hypot(dx, dy);
    if (d <= 0.0) return;
    const double nx = dx / d, ny = dy / d;
    const double gap = d - p_.r[v.i] - p_.r[v.j];
    const double xc = p_.x[v.i] + (p_.r[v.i] + 0.5 * gap) * nx, yc = p_.y[v.i] + (p_.r[v.i] + 0.5 * gap) * ny;
    if ((xc - c.cx) * (xc - c.cx) + (yc - c.cy) * (yc - c.cy) >= c.radius * c.radius) return;
    const double Fx = v.fn * nx - v.fs * ny, Fy = v.fn * ny + v.fs * nx;  // on ball 2
    // sigma_ij = (1/V) sum F_i L_j, compression positive with F on ball 2 and L = x2 - x1.
    sxx += Fx * dx; syy += Fy * dy; sxy += 0.5 * (Fx * dy + Fy * dx);
  });
  const double V = kPi * c.radius * c.radius * kThickness;
  return {sxx / V, syy / V, sxy / V};
}

// ------------------------------------------------------------------------------------------
// Stepping

void Simulation::ensure_ready() {
  if (!neighbors_valid_) rebuild_neighbors();
  if (!(dt_ > 0.0)) dt_ = stable_timestep();
  // A refresh after the state was edited (install, radii, walls, restore) must not advance any
  // history: there was no motion since the last cycle, so increments use dt = 0.
  if (!forces_valid_) compute_forces(0.0);
}

void Simulation::step(std::int64_t nsteps) {
  if (p_.size() == 0) throw InputError("step: the simulation has no particles");
  ensure_ready();
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  for (std::int64_t s = 0; s < nsteps; ++s) {
    const double dt = dt_;
    const double alpha = settings_.local_damping;
    const bool energy = settings_.track_energy;
    double* __restrict x = p_.x.data();
    double* __restrict y = p_.y.data();
    double* __restrict vx = p_.vx.data();
    double* __restrict vy = p_.vy.data();
    double* __restrict w = p_.w.data();
    double* __restrict th = p_.theta.data();
    double* __restrict dw = p_.damping_work.data();
    const double* __restrict fx = p_.fx.data();
    const double* __restrict fy = p_.fy.data();
    const double* __restrict tq = p_.torque.data();
    const double* __restrict efx = p_.ext_fx.data();
    const double* __restrict efy = p_.ext_fy.data();
    const double* __restrict etq = p_.ext_torque.data();
    const double* __restrict im = p_.inv_mass.data();
    const double* __restrict ii = p_.inv_inertia.data();
    const double* __restrict xr = x_ref_.data();
    const double* __restrict yr = y_ref_.data();
    const double* __restrict r = p_.r.data();
    const double* __restrict rr = r_ref_.data();
    const std::size_t nt = static_cast<std::size_t>(omp_get_max_threads());
    step_max_.assign(nt * kMaxPad, 0.0);  // a serial run (few balls) writes only slot 0
    double* part = step_max_.data();
    split_step_.run(n, n <= kParallelMin, [&](std::int64_t lo, std::int64_t hi, int t) {
    double max_d2 = 0.0, max_dr = 0.0;
    for (std::int64_t i = lo; i < hi; ++i) {
      double Fx = fx[i] + efx[i], Fy = fy[i] + efy[i], T = tq[i] + etq[i];
      const double vx0 = vx[i], vy0 = vy[i], w0 = w[i];
      double Dx = 0.0, Dy = 0.0, Dt = 0.0;
      if (alpha > 0.0) {
        // Local damping (physics.md 3.2): F - alpha |F| sign(v), per degree of freedom.
        Dx = -alpha * std::fabs(Fx) * ((vx0 > 0) - (vx0 < 0));
        Dy = -alpha * std::fabs(Fy) * ((vy0 > 0) - (vy0 < 0));
        Dt = -alpha * std::fabs(T) * ((w0 > 0) - (w0 < 0));
        Fx += Dx; Fy += Dy; T += Dt;
      }
      vx[i] += Fx * im[i] * dt;
      vy[i] += Fy * im[i] * dt;
      w[i] += T * ii[i] * dt;
      // Damping work at the mid-step velocity (the one consistent with leapfrog).
      if (energy && alpha > 0.0)
        dw[i] -= 0.5 * (Dx * (vx0 + vx[i]) + Dy * (vy0 + vy[i]) + Dt * (w0 + w[i])) * dt;
      x[i] += vx[i] * dt;
      y[i] += vy[i] * dt;
      th[i] += w[i] * dt;
      const double ddx = x[i] - xr[i], ddy = y[i] - yr[i];
      max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
      max_dr = std::max(max_dr, r[i] - rr[i]);
    }
    part[t * kMaxPad] = max_d2;
    part[t * kMaxPad + 1] = max_dr;
    });
    double max_d2 = 0.0, max_dr = 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      max_d2 = std::max(max_d2, part[t * kMaxPad]);
      max_dr = std::max(max_dr, part[t * kMaxPad + 1]);
    }
    double max_wall = 0.0;
    for (auto& wl : walls_) {
      const double ddx = wl.vx * dt, ddy = wl.vy * dt;
      wl.x0 += ddx; wl.y0 += ddy; wl.x1 += ddx; wl.y1 += ddy;
      // Work done by the wall on the balls: -(force of the balls on the wall) . displacement.
      if (energy) wl.work += -(wl.force_x * ddx + wl.force_y * ddy);
      max_wall = std::max(max_wall, std::hypot(wl.x0 - wl.ref_x0, wl.y0 - wl.ref_y0));
    }
    const double max_d = std::sqrt(max_d2);
    if (2.0 * (max_d + max_dr) >= skin_ || max_d + max_dr + max_wall >= skin_) rebuild_neighbors();
    time_ += dt;
    ++steps_;
    compute_forces(dt);
    update_servos();
    update_circles();
    each_set([](auto& set) { set.split.rebalance(); });
    split_gather_.rebalance();
    split_step_.rebalance();
  }
}

// ------------------------------------------------------------------------------------------
// Queries

std::size_t Simulation::lm_active_count() const {
  std::size_t c = 0;
  for (double f : neighbour_set().fn_out) c += (f != 0.0);
  return c;
}
std::size_t Simulation::bond_count() const {
  std::size_t c = 0;
  each_bond_set([&](const auto& set) { c += set.size(); });
  return c;
}
std::size_t Simulation::active_contact_count() const { return lm_active_count() + bond_count(); }
std::size_t Simulation::wall_contact_count() const {
  std::size_t c = 0;
  for (double f : wc_fn_out_) c += (f != 0.0);
  return c;
}

std::vector<std::int32_t> Simulation::contact_counts() const {
  std::vector<std::int32_t> c(p_.size(), 0);
  each_set([&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k)
      if (M::carries_load(set.state[k], set.fn_out[k])) { ++c[set.first[k]]; ++c[set.second[k]]; }
  });
  for (std::size_t k = 0; k < wc_ball_.size(); ++k)
    if (wc_fn_out_[k] != 0.0) ++c[wc_ball_[k]];
  return c;
}

void Simulation::for_each_contact(const std::function<void(const ContactView&)>& f) const {
  int model = 0;
  each_set([&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      if constexpr (M::kFormsOnContact)
        if (set.fn_out[k] == 0.0 && set.fs_out[k] == 0.0) continue;
      const double m = M::kHasMoment ? set.m_out[k] : 0.0;
      f({set.first[k], set.second[k], set.fn_out[k], set.fs_out[k], m, std::is_same_v<M, FlatJointContact>,
         !M::kFormsOnContact, M::bonded_parts(set.state[k]), model});
    }
    ++model;
  });
}

Energy Simulation::energy() const {
  Energy e;
  // Leapfrog velocities lag the positions by half a step; advance them by dt/2 with the
  // current (undamped) forces so kinetic and strain energy refer to the same instant.
  const double h = 0.5 * dt_;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double vx = p_.vx[i] + h * (p_.fx[i] + p_.ext_fx[i]) * p_.inv_mass[i];
    const double vy = p_.vy[i] + h * (p_.fy[i] + p_.ext_fy[i]) * p_.inv_mass[i];
    const double w = p_.w[i] + h * (p_.torque[i] + p_.ext_torque[i]) * p_.inv_inertia[i];
    e.kinetic += 0.5 * p_.mass[i] * (vx * vx + vy * vy) + 0.5 * p_.inertia[i] * w * w;
    e.damping += p_.damping_work[i];
  }
  // Order: forming contacts, wall contacts, bonds (as body_stiffness).
  auto strain = [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::int32_t i = set.first[k], j = set.second[k];
      const double gap = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
      e.strain += M::strain_energy(set.state[k], gap, set.fn_out[k]);
    }
  };
  strain(neighbour_set());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    if (wc_fn_out_[k] == 0.0) continue;
    const Wall& wl = walls_[wc_wall_[k]];
    double qx, qy;
    closest_on_segment(wl, p_.x[wc_ball_[k]], p_.y[wc_ball_[k]], qx, qy);
    const double gap = std::hypot(qx - p_.x[wc_ball_[k]], qy - p_.y[wc_ball_[k]]) - p_.r[wc_ball_[k]];
    const double fns = gap < 0.0 ? -wc_kn_[k] * gap : 0.0;
    e.strain += 0.5 * fns * fns / wc_kn_[k] + 0.5 * wc_fs_[k] * wc_fs_[k] / wc_ks_[k];
  }
  each_bond_set(strain);
  e.slip = dropped_slip_work_;
  auto slip = [&](const auto& set) {
    for (const auto& st : set.state) e.slip += std::decay_t<decltype(set)>::Model::slip_work(st);
  };
  slip(neighbour_set());
  for (double v : wc_slip_work_) e.slip += v;
  each_bond_set(slip);
  e.dashpot = dashpot_work_;
  for (const auto& wl : walls_) e.boundary_work += wl.work;
  return e;
}

}  // namespace creepdem::dem
