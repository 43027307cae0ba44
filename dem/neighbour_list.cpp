// Neighbour list: cell list over the current bounding box, pairs within R1 + R2 + skin, bonds
// kept or deleted by their model, the forming model's pairs merged with their history (sorted
// merges), and the CSR adjacency of the slots.
#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::each_bond_set;
using detail::each_set;
using detail::merge_sorted;
using detail::num;

void NeighbourList::prepare(Particles& p, const PeriodicX& px, double requested_skin) {
  const std::size_t n = p.size();
  if (skin_ <= 0.0) {
    double rmin = std::numeric_limits<double>::max();
    for (double r : p.r) rmin = std::min(rmin, r);
    skin_ = requested_skin > 0.0 ? requested_skin : (n ? 0.2 * rmin : 0.0);
  }
  if (px.on()) {
    double rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      p.x[i] = px.wrap(p.x[i]);
      rmax = std::max(rmax, p.r[i]);
    }
    const double reach = 2.0 * rmax + skin_;
    if (!(px.length > 2.0 * reach))
      throw InputError(
          "periodic x: length = " + num(px.length) +
          " m must exceed twice the contact reach 2 (2 R_max + skin) = " + num(2.0 * reach) + " m");
  }
}

void NeighbourList::rebuild(Particles& p, const PeriodicX& px, ContactSets& sets,
                            double& dropped_slip_work) {
  const std::size_t n = p.size();
  auto branch_x = [&](std::int32_t i, std::int32_t j) { return px.image(p.x[j] - p.x[i]); };
  // A bond with nothing bonded left whose faces have separated by more than the skin is
  // deleted (the model's keep()); if the balls meet again they form a contact of the forming
  // model (docs/physics.md 2.6).
  each_bond_set(sets, [&](auto& set) {
    using M = typename std::decay_t<decltype(set)>::Model;
    set.compact([&](std::size_t k) {
      const std::int32_t i = set.first[k], j = set.second[k];
      const double gap = std::hypot(branch_x(i, j), p.y[j] - p.y[i]) - p.r[i] - p.r[j];
      return M::keep(set.state[k], gap, skin_);
    });
  });
  std::vector<std::int32_t> ni, nj;
  if (n > 1) {
    double xmin = p.x[0], xmax = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      xmin = std::min(xmin, p.x[i]);
      xmax = std::max(xmax, p.x[i]);
      ymin = std::min(ymin, p.y[i]);
      ymax = std::max(ymax, p.y[i]);
      rmax = std::max(rmax, p.r[i]);
    }
    const bool per = px.on();
    if (per) {
      xmin = px.x0;
      xmax = px.x0 + px.length;
    }
    double h = 2.0 * rmax + skin_;
    // A runaway ball must not blow up the grid: at most ~4 cells per ball.
    while (((xmax - xmin) / h + 1.0) * ((ymax - ymin) / h + 1.0) >
           4.0 * static_cast<double>(n) + 16.0)
      h *= 2.0;
    // Periodic: whole columns tile the cell (width hx >= h), so column ncx - 1 borders column 0.
    const auto ncx = per ? std::max<std::int64_t>(1, static_cast<std::int64_t>(px.length / h))
                         : static_cast<std::int64_t>((xmax - xmin) / h) + 1;
    const double hx = per ? px.length / static_cast<double>(ncx) : h;
    const auto ncy = static_cast<std::int64_t>((ymax - ymin) / h) + 1;
    std::vector<std::int32_t> cell_of(n), start(static_cast<std::size_t>(ncx * ncy) + 1, 0),
        list(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx =
          std::min<std::int64_t>(static_cast<std::int64_t>((p.x[i] - xmin) / hx), ncx - 1);
      const auto cy =
          std::min<std::int64_t>(static_cast<std::int64_t>((p.y[i] - ymin) / h), ncy - 1);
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
          if (per)
            xx = (xx + ncx) % ncx;
          else if (xx < 0 || xx >= ncx)
            continue;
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
            const double ddx = branch_x(static_cast<std::int32_t>(i), j), ddy = p.y[j] - p.y[i];
            const double reach = p.r[i] + p.r[j] + skin_;
            if (ddx * ddx + ddy * ddy < reach * reach) cand.push_back(j);
          }
        }
      }
      std::sort(cand.begin(), cand.end());
      for (std::int32_t j : cand) {
        ni.push_back(static_cast<std::int32_t>(i));
        nj.push_back(j);
      }
    }
  }
  // Pairs that are bonds live in their own sets.
  each_bond_set(sets, [&](const auto& set) {
    std::vector<std::uint8_t> bonded(ni.size(), 0);
    merge_sorted(
        set.first, set.second, ni, nj, [&](std::size_t, std::size_t k) { bonded[k] = 1; },
        [](std::size_t) {});
    std::size_t w = 0;
    for (std::size_t k = 0; k < ni.size(); ++k) {
      if (bonded[k]) continue;
      ni[w] = ni[k];
      nj[w] = nj[k];
      ++w;
    }
    ni.resize(w);
    nj.resize(w);
  });
  merge_forming_history(sets, p, ni, nj, dropped_slip_work);
  build_adjacency(sets, n);
  x_ref_ = p.x;
  y_ref_ = p.y;
  r_ref_ = p.r;
  valid_ = true;
  ++rebuilds_;
}

// The new candidate list (ni, nj) becomes the forming model's set: pairs already in contact keep
// their state, new ones start from form(); stiffnesses follow the current radii and params.
void NeighbourList::merge_forming_history(ContactSets& sets, const Particles& p,
                                          std::vector<std::int32_t>& ni,
                                          std::vector<std::int32_t>& nj,
                                          double& dropped_slip_work) {
  auto& set = std::get<0>(sets);
  using M = typename std::decay_t<decltype(set)>::Model;
  std::vector<typename M::State> ns(ni.size(), typename M::State{});
  merge_sorted(
      set.first, set.second, ni, nj, [&](std::size_t o, std::size_t k) { ns[k] = set.state[o]; },
      [&](std::size_t o) { dropped_slip_work += M::slip_work(set.state[o]); });
  set.first = std::move(ni);
  set.second = std::move(nj);
  set.state = std::move(ns);
  for (std::size_t k = 0; k < set.size(); ++k)
    M::rebuild(set.state[k], set.params, p.r[set.first[k]], p.r[set.second[k]]);
  set.reset_outputs();
}

void NeighbourList::build_adjacency(ContactSets& sets, std::size_t n) {
  std::size_t nslots = 0;
  each_set(sets, [&](auto& set) {
    set.slot0 = nslots;
    nslots += set.size();
  });
  adj_offset_.assign(n + 1, 0);
  each_set(sets, [&](const auto& set) {
    for (std::size_t k = 0; k < set.size(); ++k) {
      ++adj_offset_[set.first[k] + 1];
      ++adj_offset_[set.second[k] + 1];
    }
  });
  for (std::size_t i = 1; i <= n; ++i) adj_offset_[i] += adj_offset_[i - 1];
  adj_entry_.assign(2 * nslots, 0);
  std::vector<std::int32_t> fill(adj_offset_.begin(), adj_offset_.end() - 1);
  each_set(sets, [&](const auto& set) {  // slot order: each body sums in increasing slot
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::size_t s = set.slot0 + k;
      adj_entry_[fill[set.first[k]]++] = static_cast<std::int32_t>(2 * s);
      adj_entry_[fill[set.second[k]]++] = static_cast<std::int32_t>(2 * s + 1);
    }
  });
  slots_.fx.assign(nslots, 0.0);
  slots_.fy.assign(nslots, 0.0);
  slots_.t.assign(2 * nslots, 0.0);
}

void NeighbourList::gather(Particles& p) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const std::int32_t* __restrict off = adj_offset_.data();
  const std::int32_t* __restrict ent = adj_entry_.data();
  const double* __restrict sfx = slots_.fx.data();
  const double* __restrict sfy = slots_.fy.data();
  const double* __restrict st = slots_.t.data();
  double* __restrict fx = p.fx.data();
  double* __restrict fy = p.fy.data();
  double* __restrict tq = p.torque.data();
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
      fx[i] = ax;
      fy[i] = ay;
      tq[i] = at;
    }
  });
}

// The model's carries_load for the contacts of ball i (sets own consecutive slot ranges).
bool NeighbourList::carries_load(const ContactSets& sets, std::int32_t i) const {
  for (std::int32_t q = adj_offset_[i]; q < adj_offset_[i + 1]; ++q) {
    const std::size_t slot = static_cast<std::size_t>(adj_entry_[q] >> 1);
    bool found = false, carries = false;
    each_set(sets, [&](const auto& set) {
      if (found || slot < set.slot0 || slot >= set.slot0 + set.size()) return;
      found = true;
      const std::size_t k = slot - set.slot0;
      carries = std::decay_t<decltype(set)>::Model::carries_load(set.state[k], set.fn_out[k]);
    });
    if (carries) return true;
  }
  return false;
}

void NeighbourList::add_ball(double x, double y, double r) {
  x_ref_.push_back(x);
  y_ref_.push_back(y);
  r_ref_.push_back(r);
  valid_ = false;
}

void NeighbourList::permute(const std::vector<std::int32_t>& order) {
  for (auto* v : {&x_ref_, &y_ref_, &r_ref_}) {
    const auto old = *v;
    for (std::size_t q = 0; q < order.size(); ++q)
      (*v)[q] = old[static_cast<std::size_t>(order[q])];
  }
  valid_ = false;
}

void NeighbourList::save(Archive& a) const {
  a.reals["clock/skin"] = {skin_};
  a.units["clock/skin"] = "m";
  a.ints["clock/rebuilds"] = {rebuilds_};
  a.reals["reference/x"] = x_ref_;
  a.reals["reference/y"] = y_ref_;
  a.reals["reference/r"] = r_ref_;
}

void NeighbourList::load(const Archive& a, bool valid) {
  skin_ = a.real("clock/skin").at(0);
  rebuilds_ = a.integer("clock/rebuilds").at(0);
  x_ref_ = a.real("reference/x");
  y_ref_ = a.real("reference/y");
  r_ref_ = a.real("reference/r");
  valid_ = valid;
}

}  // namespace creepdem::dem
