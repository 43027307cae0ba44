// Measurement circles (strain rate fit, stress), the contact view for output, and Simulation's
// contact queries.
#include "dem/measurement.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "dem/simulation.hpp"
#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::num;

namespace {
bool crosses(const MeasurementCircle& c, const PeriodicX& px) {
  return px.on() && (c.cx - c.radius < px.x0 || c.cx + c.radius > px.x0 + px.length);
}
std::string crossing(const MeasurementCircle& c, const PeriodicX& px) {
  return "measurement circle at x = " + num(c.cx) + " m, radius " + num(c.radius) +
         " m, crosses the periodic cell [" + num(px.x0) + ", " + num(px.x0 + px.length) + ") m";
}
}  // namespace

std::size_t Measurement::add(double cx, double cy, double radius, const PeriodicX& px) {
  if (!(radius > 0.0))
    throw InputError("measurement circle radius = " + num(radius) + ": must be > 0");
  MeasurementCircle c;
  c.cx = cx;
  c.cy = cy;
  c.radius = radius;
  if (crosses(c, px)) throw InputError(crossing(c, px));
  circles_.push_back(c);
  return circles_.size() - 1;
}

void Measurement::check_inside(const PeriodicX& px) const {
  for (const auto& c : circles_)
    if (crosses(c, px)) throw InputError("periodic x: " + crossing(c, px));
}

void Measurement::rebuild_members(const Particles& p) {
  const std::size_t n = p.size();
  for (auto& c : circles_) {
    c.members.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = p.x[i] - c.cx, dy = p.y[i] - c.cy;
      if (dx * dx + dy * dy < c.radius * c.radius)
        c.members.push_back(static_cast<std::int32_t>(i));
    }
  }
}

void Measurement::update(const Particles& p, const NeighbourList& nl, const ContactSets& sets,
                         double dt) {
  // A ball with no active contact (a floater in its pore) is not part of the deforming solid:
  // it keeps its velocity, since local damping needs a force, and one such ball bouncing in its
  // cage drove the sample1 circle strain at a constant +2.6e-4 /s and then -1.0e-4 /s in a hold
  // with no creep mechanism (docs/creep_test.md). The fit uses the balls with at least one
  // active ball-ball contact; a cloud with fewer than 3 such balls (no skeleton) uses them all.
  // A ball held only by stress-free LM contacts at their reference gap (zero force) counts as
  // a floater until it is loaded: it has no restoring force either.
  auto carries = [&](std::int32_t i) { return nl.carries_load(sets, i); };
  for (auto& c : circles_) {
    auto& use = use_;
    use.resize(c.members.size());
    std::size_t m = 0;
    for (std::size_t q = 0; q < c.members.size(); ++q) {
      use[q] = carries(c.members[q]) ? 1 : 0;
      m += use[q];
    }
    if (m < 3) {
      std::fill(use.begin(), use.end(), 1);
      m = c.members.size();
    }
    if (m < 3) {
      c.strain_rate = {0, 0, 0};
      continue;
    }
    double mx = 0, my = 0, mvx = 0, mvy = 0;
    for (std::size_t q = 0; q < c.members.size(); ++q) {
      if (!use[q]) continue;
      const std::int32_t i = c.members[q];
      mx += p.x[i];
      my += p.y[i];
      mvx += p.vx[i];
      mvy += p.vy[i];
    }
    const double inv = 1.0 / static_cast<double>(m);
    mx *= inv;
    my *= inv;
    mvx *= inv;
    mvy *= inv;
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero(), B = Eigen::Matrix2d::Zero();
    for (std::size_t q = 0; q < c.members.size(); ++q) {
      if (!use[q]) continue;
      const std::int32_t i = c.members[q];
      const Eigen::Vector2d xt(p.x[i] - mx, p.y[i] - my), vt(p.vx[i] - mvx, p.vy[i] - mvy);
      A.noalias() += xt * xt.transpose();
      B.noalias() += vt * xt.transpose();
    }
    const Eigen::Matrix2d L = B * A.inverse();  // least-squares velocity gradient
    // Compression positive: shortening (negative gradient) is a positive strain rate.
    c.strain_rate = {-L(0, 0), -L(1, 1), -0.5 * (L(0, 1) + L(1, 0))};
    for (int q = 0; q < 3; ++q) c.strain[q] += c.strain_rate[q] * dt;
  }
}

std::array<double, 3> Measurement::stress(std::size_t k, const Particles& p, const PeriodicX& px,
                                          const ContactSets& sets) const {
  const auto& c = circles_.at(k);
  double sxx = 0, syy = 0, sxy = 0;
  for_each_contact(sets, [&](const ContactView& v) {
    const double dx = px.image(p.x[v.j] - p.x[v.i]),
                 dy = p.y[v.j] - p.y[v.i];  // minimum image if periodic
    const double d = std::hypot(dx, dy);
    if (d <= 0.0) return;
    const double nx = dx / d, ny = dy / d;
    const double gap = d - p.r[v.i] - p.r[v.j];
    double xc = p.x[v.i] + (p.r[v.i] + 0.5 * gap) * nx;
    const double yc = p.y[v.i] + (p.r[v.i] + 0.5 * gap) * ny;
    if (px.on()) xc = px.wrap(xc);  // circles lie inside the cell
    if ((xc - c.cx) * (xc - c.cx) + (yc - c.cy) * (yc - c.cy) >= c.radius * c.radius) return;
    const double Fx = v.fn * nx - v.fs * ny, Fy = v.fn * ny + v.fs * nx;  // on ball 2
    // sigma_ij = (1/V) sum F_i L_j, compression positive with F on ball 2 and L = x2 - x1.
    sxx += Fx * dx;
    syy += Fy * dy;
    sxy += 0.5 * (Fx * dy + Fy * dx);
  });
  const double V = kPi * c.radius * c.radius * kThickness;
  return {sxx / V, syy / V, sxy / V};
}

void Measurement::save(Archive& a) const {
  write_fields(a, "circles", circles_, kCircleFields);
  std::vector<std::int64_t> coff{0}, cmem;
  for (const auto& c : circles_) {
    cmem.insert(cmem.end(), c.members.begin(), c.members.end());
    coff.push_back(static_cast<std::int64_t>(cmem.size()));
  }
  a.ints["circles/member_offsets"] = coff;
  a.ints["circles/members"] = cmem;
}

void Measurement::load(const Archive& a) {
  const auto& coff = a.integer("circles/member_offsets");
  const auto& cmem = a.integer("circles/members");
  if (coff.empty()) throw InputError("restore: circles/member_offsets is empty");
  circles_.assign(coff.size() - 1, MeasurementCircle{});
  read_fields(a, "circles", circles_, kCircleFields);
  for (std::size_t k = 0; k < circles_.size(); ++k)
    circles_[k].members.assign(cmem.begin() + coff[k], cmem.begin() + coff[k + 1]);
}

void for_each_contact(const ContactSets& sets, const std::function<void(const ContactView&)>& f) {
  int model = 0;
  detail::each_set(sets, [&](const auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    for (std::size_t k = 0; k < set.size(); ++k) {
      if constexpr (M::kFormsOnContact)
        if (set.fn_out[k] == 0.0 && set.fs_out[k] == 0.0) continue;
      const double m = M::kHasMoment ? set.m_out[k] : 0.0;
      f({set.first[k], set.second[k], set.fn_out[k], set.fs_out[k], m,
         std::is_same_v<M, FlatJointContact>, !M::kFormsOnContact, M::bonded_parts(set.state[k]),
         model});
    }
    ++model;
  });
}

// ------------------------------------------------------------------------------------------
// Simulation's contact queries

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
      if (M::carries_load(set.state[k], set.fn_out[k])) {
        ++c[set.first[k]];
        ++c[set.second[k]];
      }
  });
  walls_.add_contact_counts(c);
  return c;
}

void Simulation::for_each_contact(const std::function<void(const ContactView&)>& f) const {
  dem::for_each_contact(sets_, f);
}

}  // namespace creepdem::dem
