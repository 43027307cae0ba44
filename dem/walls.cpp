// Walls: ball-wall contacts (linear model), their forces and the wall stresses, motion and servo.
#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::closest_on_segment;
using detail::from_i64;
using detail::merge_sorted;
using detail::num;
using detail::to_i64;

double Wall::length() const { return std::hypot(x1 - x0, y1 - y0); }

Walls::Walls(LinearParams contact, rpt::ConstantFriction friction)
    : lm_(contact), friction_(friction) {
  throw_if_invalid("ball-wall linear contact", lm_.validate("contact.wall"));
  throw_if_invalid("wall friction", friction_.validate());
}

std::int32_t Walls::add(const Wall& w) {
  Wall c = w;
  if (!(c.length() > 0.0)) throw InputError("wall has zero length");
  if (c.motion == WallMotion::servo) {
    const double d = std::hypot(c.servo_dir_x, c.servo_dir_y);
    if (!(d > 0.0)) throw InputError("servo wall needs a non-zero servo direction");
    c.servo_dir_x /= d;
    c.servo_dir_y /= d;
    if (!(c.servo_gain > 0.0 && c.servo_gain < 1.0))
      throw InputError("wall.servo_gain = " + num(c.servo_gain) + ": must be in (0, 1)");
  }
  c.ref_x0 = c.x0;
  c.ref_y0 = c.y0;
  walls_.push_back(c);
  return static_cast<std::int32_t>(walls_.size() - 1);
}

void Walls::remove(std::int32_t w, double& dropped_slip_work) {
  if (w < 0 || static_cast<std::size_t>(w) >= walls_.size())
    throw InputError("remove_wall: no wall " + std::to_string(w));
  walls_.erase(walls_.begin() + w);
  // Keep the other walls' contact histories: drop this wall's contacts, renumber the rest.
  std::size_t k2 = 0;
  for (std::size_t k = 0; k < wc_wall_.size(); ++k) {
    if (wc_wall_[k] == w) {
      dropped_slip_work += wc_slip_work_[k];
      continue;
    }
    wc_wall_[k2] = wc_wall_[k] > w ? wc_wall_[k] - 1 : wc_wall_[k];
    wc_ball_[k2] = wc_ball_[k];
    wc_fs_[k2] = wc_fs_[k];
    wc_slip_work_[k2] = wc_slip_work_[k];
    wc_kn_[k2] = wc_kn_[k];
    wc_ks_[k2] = wc_ks_[k];
    wc_fn_out_[k2] = wc_fn_out_[k];
    wc_fs_out_[k2] = wc_fs_out_[k];
    ++k2;
  }
  for (auto* v : {&wc_wall_, &wc_ball_}) v->resize(k2);
  for (auto* v : {&wc_fs_, &wc_slip_work_, &wc_kn_, &wc_ks_, &wc_fn_out_, &wc_fs_out_})
    v->resize(k2);
}

void Walls::rebuild_contacts(const Particles& p, double skin, double& dropped_slip_work) {
  const std::size_t n = p.size();
  // Ball-wall candidates, sorted by (wall, ball), history merged the same way.
  std::vector<std::int32_t> nw, nb;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t i = 0; i < n; ++i) {
      double qx, qy;
      closest_on_segment(walls_[w], p.x[i], p.y[i], qx, qy);
      const double d = std::hypot(qx - p.x[i], qy - p.y[i]);
      if (d < p.r[i] + skin) {
        nw.push_back(static_cast<std::int32_t>(w));
        nb.push_back(static_cast<std::int32_t>(i));
      }
    }
  }
  std::vector<double> wfs(nw.size(), 0.0), wslip(nw.size(), 0.0);
  merge_sorted(
      wc_wall_, wc_ball_, nw, nb,
      [&](std::size_t o, std::size_t k) {
        wfs[k] = wc_fs_[o];
        wslip[k] = wc_slip_work_[o];
      },
      [&](std::size_t o) { dropped_slip_work += wc_slip_work_[o]; });
  wc_wall_ = std::move(nw);
  wc_ball_ = std::move(nb);
  wc_fs_ = std::move(wfs);
  wc_slip_work_ = std::move(wslip);
  wc_kn_.resize(wc_ball_.size());
  wc_ks_.resize(wc_ball_.size());
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    wc_kn_[k] = lm_.kn_ball_wall(p.r[wc_ball_[k]]);
    wc_ks_[k] = lm_.ks_from_kn(wc_kn_[k]);
  }
  wc_fn_out_.assign(wc_ball_.size(), 0.0);
  wc_fs_out_.assign(wc_ball_.size(), 0.0);
  for (auto& w : walls_) {
    w.ref_x0 = w.x0;
    w.ref_y0 = w.y0;
  }
}

void Walls::add_forces(Particles& p, double increment_dt, bool track_energy, double& dashpot_work) {
  // Ball-wall contacts: few, serial, added after the ball-ball sums in a fixed order.
  for (auto& wl : walls_) {
    wl.force_x = wl.force_y = 0.0;
    wl.active_contacts = 0;
    wl.stiffness_sum = 0.0;
  }
  const LinearParams wp = lm_;
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    Wall& wl = walls_[wc_wall_[k]];
    const std::int32_t i = wc_ball_[k];
    double qx, qy;
    closest_on_segment(wl, p.x[i], p.y[i], qx, qy);
    const double dx = qx - p.x[i], dy = qy - p.y[i];  // n points from the ball to the wall
    const double d = std::hypot(dx, dy);
    const double gap = d - p.r[i];
    if (gap >= 0.0 || d <= 0.0) {
      wc_fs_[k] = 0.0;
      wc_fn_out_[k] = wc_fs_out_[k] = 0.0;
      continue;
    }
    const double nx = dx / d, ny = dy / d, tx = -ny, ty = nx;
    const double rc = p.r[i] + 0.5 * gap;
    const double dvx = wl.vx - p.vx[i], dvy = wl.vy - p.vy[i];
    LinearKinematics kin{gap, dvx * nx + dvy * ny, dvx * tx + dvy * ty - rc * p.w[i], increment_dt};
    const LinearResult res =
        update_linear(wc_fs_[k], wc_kn_[k], wc_ks_[k], wp, friction_, kin, p.mass[i]);
    wc_fs_[k] = res.spring_shear;
    wc_fn_out_[k] = res.normal_force;
    wc_fs_out_[k] = res.shear_force;
    if (track_energy) {
      wc_slip_work_[k] += res.slip_work;
      dashpot_work += res.dashpot_work;
    }
    const double Fx = res.normal_force * nx + res.shear_force * tx;  // on the wall
    const double Fy = res.normal_force * ny + res.shear_force * ty;
    p.fx[i] -= Fx;
    p.fy[i] -= Fy;
    p.torque[i] += -rc * res.shear_force;
    wl.force_x += Fx;
    wl.force_y += Fy;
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
}

double Walls::move(double dt, bool track_energy) {
  double max_wall = 0.0;
  for (auto& wl : walls_) {
    const double ddx = wl.vx * dt, ddy = wl.vy * dt;
    wl.x0 += ddx;
    wl.y0 += ddy;
    wl.x1 += ddx;
    wl.y1 += ddy;
    // Work done by the wall on the balls: -(force of the balls on the wall) . displacement.
    if (track_energy) wl.work += -(wl.force_x * ddx + wl.force_y * ddy);
    max_wall = std::max(max_wall, std::hypot(wl.x0 - wl.ref_x0, wl.y0 - wl.ref_y0));
  }
  return max_wall;
}

void Walls::update_servos(double dt) {
  for (auto& wl : walls_) {
    if (wl.motion != WallMotion::servo) continue;
    const double err = wl.servo_target - wl.stress;
    double v;
    if (wl.stiffness_sum > 0.0) {
      // One cycle changes the wall stress by k_sum v dt / A_w; ask for alpha_s of the error.
      const double gain = wl.servo_gain * wl.length() * kThickness / (wl.stiffness_sum * dt);
      v = gain * err;
    } else {
      v = err > 0.0 ? wl.servo_max_speed : -wl.servo_max_speed;
    }
    v = std::clamp(v, -wl.servo_max_speed, wl.servo_max_speed);
    wl.vx = v * wl.servo_dir_x;
    wl.vy = v * wl.servo_dir_y;
  }
}

std::size_t Walls::contact_count() const {
  std::size_t c = 0;
  for (double f : wc_fn_out_) c += (f != 0.0);
  return c;
}

void Walls::add_contact_counts(std::vector<std::int32_t>& per_ball) const {
  for (std::size_t k = 0; k < wc_ball_.size(); ++k)
    if (wc_fn_out_[k] != 0.0) ++per_ball[wc_ball_[k]];
}

void Walls::add_stiffness(const Particles& p, std::vector<double>& kt,
                          std::vector<double>& kr) const {
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    kt[wc_ball_[k]] += wc_kn_[k] + wc_ks_[k];
    kr[wc_ball_[k]] += wc_ks_[k] * p.r[wc_ball_[k]] * p.r[wc_ball_[k]];
  }
}

void Walls::add_strain_energy(const Particles& p, double& strain) const {
  for (std::size_t k = 0; k < wc_ball_.size(); ++k) {
    if (wc_fn_out_[k] == 0.0) continue;
    const Wall& wl = walls_[wc_wall_[k]];
    double qx, qy;
    closest_on_segment(wl, p.x[wc_ball_[k]], p.y[wc_ball_[k]], qx, qy);
    const double gap = std::hypot(qx - p.x[wc_ball_[k]], qy - p.y[wc_ball_[k]]) - p.r[wc_ball_[k]];
    const double fns = gap < 0.0 ? -wc_kn_[k] * gap : 0.0;
    strain += 0.5 * fns * fns / wc_kn_[k] + 0.5 * wc_fs_[k] * wc_fs_[k] / wc_ks_[k];
  }
}

void Walls::add_slip_work(double& slip) const {
  for (double v : wc_slip_work_) slip += v;
}

void Walls::add_boundary_work(double& work) const {
  for (const auto& wl : walls_) work += wl.work;
}

void Walls::reset_work() {
  std::fill(wc_slip_work_.begin(), wc_slip_work_.end(), 0.0);
  for (auto& wl : walls_) wl.work = 0.0;
}

bool Walls::has_shear_history() const {
  return std::any_of(wc_fs_.begin(), wc_fs_.end(), [](double v) { return v != 0.0; });
}

void Walls::clear_contacts(double& dropped_slip_work) {
  for (double v : wc_slip_work_) dropped_slip_work += v;
  for (auto* v : {&wc_wall_, &wc_ball_}) v->clear();
  for (auto* v : {&wc_kn_, &wc_ks_, &wc_fs_, &wc_slip_work_, &wc_fn_out_, &wc_fs_out_}) v->clear();
}

void Walls::save(Archive& a) const {
  a.ints["wall_contacts/wall"] = to_i64(wc_wall_);
  a.ints["wall_contacts/ball"] = to_i64(wc_ball_);
  a.reals["wall_contacts/kn"] = wc_kn_;
  a.reals["wall_contacts/ks"] = wc_ks_;
  a.reals["wall_contacts/fs"] = wc_fs_;
  a.reals["wall_contacts/slip_work"] = wc_slip_work_;
  a.reals["wall_contacts/fn_out"] = wc_fn_out_;
  a.reals["wall_contacts/fs_out"] = wc_fs_out_;
  write_fields(a, "walls", walls_, kWallFields);
  a.ints["walls/count"] = {static_cast<std::int64_t>(walls_.size())};
}

void Walls::load(const Archive& a) {
  wc_wall_ = from_i64<std::int32_t>(a.integer("wall_contacts/wall"));
  wc_ball_ = from_i64<std::int32_t>(a.integer("wall_contacts/ball"));
  wc_kn_ = a.real("wall_contacts/kn");
  wc_ks_ = a.real("wall_contacts/ks");
  wc_fs_ = a.real("wall_contacts/fs");
  wc_slip_work_ = a.real("wall_contacts/slip_work");
  wc_fn_out_ = a.real("wall_contacts/fn_out");
  wc_fs_out_ = a.real("wall_contacts/fs_out");
  walls_.assign(static_cast<std::size_t>(a.integer("walls/count").at(0)), Wall{});
  read_fields(a, "walls", walls_, kWallFields);
}

}  // namespace creepdem::dem
