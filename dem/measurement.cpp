// Measurement circles (strain rate fit, stress) and contact queries for output.
#include "dem/simulation.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::num;

std::size_t Simulation::add_measurement_circle(double cx, double cy, double radius) {
  if (!(radius > 0.0)) throw InputError("measurement circle radius = " + num(radius) + ": must be > 0");
  if (periodic_.on() && (cx - radius < periodic_.x0 || cx + radius > periodic_.x0 + periodic_.length))
    throw InputError("measurement circle at x = " + num(cx) + " m, radius " + num(radius) +
                     " m, crosses the periodic cell [" + num(periodic_.x0) + ", " +
                     num(periodic_.x0 + periodic_.length) + ") m");
  MeasurementCircle c;
  c.cx = cx; c.cy = cy; c.radius = radius;
  circles_.push_back(c);
  neighbors_valid_ = false;  // membership is set at the next rebuild
  return circles_.size() - 1;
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
    const double dx = branch_x(v.i, v.j), dy = p_.y[v.j] - p_.y[v.i];  // minimum image if periodic
    const double d = std::hypot(dx, dy);
    if (d <= 0.0) return;
    const double nx = dx / d, ny = dy / d;
    const double gap = d - p_.r[v.i] - p_.r[v.j];
    double xc = p_.x[v.i] + (p_.r[v.i] + 0.5 * gap) * nx;
    const double yc = p_.y[v.i] + (p_.r[v.i] + 0.5 * gap) * ny;
    if (periodic_.on()) xc = periodic_.wrap(xc);  // circles lie inside the cell
    if ((xc - c.cx) * (xc - c.cx) + (yc - c.cy) * (yc - c.cy) >= c.radius * c.radius) return;
    const double Fx = v.fn * nx - v.fs * ny, Fy = v.fn * ny + v.fs * nx;  // on ball 2
    // sigma_ij = (1/V) sum F_i L_j, compression positive with F on ball 2 and L = x2 - x1.
    sxx += Fx * dx; syy += Fy * dy; sxy += 0.5 * (Fx * dy + Fy * dx);
  });
  const double V = kPi * c.radius * c.radius * kThickness;
  return {sxx / V, syy / V, sxy / V};
}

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

}  // namespace creepdem::dem
