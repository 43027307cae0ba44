// Walls: ball-wall contacts (linear model), their forces and the wall stresses, and the servo.
#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::closest_on_segment;
using detail::merge_sorted;
using detail::num;

double Wall::length() const { return std::hypot(x1 - x0, y1 - y0); }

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

std::size_t Simulation::wall_contact_count() const {
  std::size_t c = 0;
  for (double f : wc_fn_out_) c += (f != 0.0);
  return c;
}

}  // namespace creepdem::dem
