// Neighbour list: cell list over the current bounding box, pairs within R1 + R2 + skin, bonds
// kept or deleted by their model, the forming model's pairs merged with their history (sorted
// merges), and the CSR adjacency of the slots.
#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::merge_sorted;

void Simulation::rebuild_neighbors() {
  const std::size_t n = p_.size();
  if (skin_ <= 0.0) {
    double rmin = std::numeric_limits<double>::max();
    for (double r : p_.r) rmin = std::min(rmin, r);
    skin_ = settings_.skin > 0.0 ? settings_.skin : (n ? 0.2 * rmin : 0.0);
  }
  if (periodic_.on()) {
    double rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      p_.x[i] = periodic_.wrap(p_.x[i]);
      rmax = std::max(rmax, p_.r[i]);
    }
    check_periodic_cell(rmax);
  }
  // A bond with nothing bonded left whose faces have separated by more than the skin is
  // deleted (the model's keep()); if the balls meet again they form a contact of the forming
  // model (docs/physics.md 2.6).
  each_bond_set([&](auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    set.compact([&](std::size_t k) {
      const std::int32_t i = set.first[k], j = set.second[k];
      const double gap = std::hypot(branch_x(i, j), p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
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
    const bool per = periodic_.on();
    if (per) { xmin = periodic_.x0; xmax = periodic_.x0 + periodic_.length; }
    double h = 2.0 * rmax + skin_;
    // A runaway ball must not blow up the grid: at most ~4 cells per ball.
    while (((xmax - xmin) / h + 1.0) * ((ymax - ymin) / h + 1.0) > 4.0 * static_cast<double>(n) + 16.0) h *= 2.0;
    // Periodic: whole columns tile the cell (width hx >= h), so column ncx - 1 borders column 0.
    const auto ncx = per ? std::max<std::int64_t>(1, static_cast<std::int64_t>(periodic_.length / h))
                         : static_cast<std::int64_t>((xmax - xmin) / h) + 1;
    const double hx = per ? periodic_.length / static_cast<double>(ncx) : h;
    const auto ncy = static_cast<std::int64_t>((ymax - ymin) / h) + 1;
    std::vector<std::int32_t> cell_of(n), start(static_cast<std::size_t>(ncx * ncy) + 1, 0), list(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = std::min<std::int64_t>(static_cast<std::int64_t>((p_.x[i] - xmin) / hx), ncx - 1);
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
    std::int64_t cols[3];
    for (std::size_t i = 0; i < n; ++i) {
      cand.clear();
      const std::int64_t cx = cell_of[i] % ncx, cy = cell_of[i] / ncx;
      // The neighbouring columns, each once (a periodic grid of 1 or 2 columns has fewer).
      int ncol = 0;
      if (per && ncx < 3) {
        for (std::int64_t xx = 0; xx < ncx; ++xx) cols[ncol++] = xx;
      } else {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          std::int64_t xx = cx + dx;
          if (per) xx = (xx + ncx) % ncx;
          else if (xx < 0 || xx >= ncx) continue;
          cols[ncol++] = xx;
        }
      }
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t yy = cy + dy;
        if (yy < 0 || yy >= ncy) continue;
        for (int q0 = 0; q0 < ncol; ++q0) {
          const auto c = static_cast<std::size_t>(yy * ncx + cols[q0]);
          for (std::int32_t q = start[c]; q < start[c + 1]; ++q) {
            const std::int32_t j = list[q];
            if (j <= static_cast<std::int32_t>(i)) continue;
            const double ddx = branch_x(static_cast<std::int32_t>(i), j), ddy = p_.y[j] - p_.y[i];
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

void Simulation::set_periodic_x(double x0, double length) {
  if (!std::isfinite(x0) || !(length >= 0.0) || !std::isfinite(length))
    throw InputError("periodic x: x0 = " + detail::num(x0) + " m, length = " + detail::num(length) +
                     " m: x0 must be finite and length finite and >= 0");
  periodic_.x0 = length > 0.0 ? x0 : 0.0;
  periodic_.length = length;
  neighbors_valid_ = false;
  forces_valid_ = false;
}

void Simulation::check_periodic_cell(double rmax) const {
  const double reach = 2.0 * rmax + skin_;
  if (!(periodic_.length > 2.0 * reach))
    throw InputError("periodic x: length = " + detail::num(periodic_.length) + " m must exceed twice the contact reach 2 (2 R_max + skin) = " +
                     detail::num(2.0 * reach) + " m");
  for (const auto& c : circles_)
    if (c.cx - c.radius < periodic_.x0 || c.cx + c.radius > periodic_.x0 + periodic_.length)
      throw InputError("periodic x: measurement circle at x = " + detail::num(c.cx) + " m, radius " + detail::num(c.radius) +
                       " m, crosses the periodic cell [" + detail::num(periodic_.x0) + ", " +
                       detail::num(periodic_.x0 + periodic_.length) + ") m");
}

std::vector<double> Simulation::pair_gaps() {
  if (!neighbors_valid_) rebuild_neighbors();
  const auto& set = neighbour_set();
  std::vector<double> g(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    const std::int32_t i = set.first[k], j = set.second[k];
    g[k] = std::hypot(branch_x(i, j), p_.y[j] - p_.y[i]) - p_.r[i] - p_.r[j];
  }
  return g;
}

}  // namespace creepdem::dem
