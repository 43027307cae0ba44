#pragma once
// Helpers shared by the translation units of Simulation (not part of the public API).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "dem/conventions.hpp"
#include "dem/simulation.hpp"

namespace creepdem::dem::detail {

inline constexpr std::size_t kMaxPad = 8;  // per-thread partial maxima one cache line apart

inline std::string num(double v) { return format_value(v); }

// f(set) for every contact set in registry order; bond sets only (after the forming model).
template <class Sets, class F>
void each_set(Sets& sets, F&& f) {
  std::apply([&](auto&... s) { (f(s), ...); }, sets);
}
template <class Sets, class F>
void each_bond_set(Sets& sets, F&& f) {
  each_set(sets, [&](auto& s) {
    if constexpr (!std::decay_t<decltype(s)>::Model::kFormsOnContact) f(s);
  });
}

template <class T>
std::vector<std::int64_t> to_i64(const std::vector<T>& v) {
  return std::vector<std::int64_t>(v.begin(), v.end());
}
template <class T>
std::vector<T> from_i64(const std::vector<std::int64_t>& v) {
  std::vector<T> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [](std::int64_t q) { return static_cast<T>(q); });
  return out;
}

// Closest point of segment (x0,y0)-(x1,y1) to (px,py).
inline void closest_on_segment(const Wall& w, double px, double py, double& qx, double& qy) {
  const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
  const double len2 = ex * ex + ey * ey;
  double s = len2 > 0.0 ? ((px - w.x0) * ex + (py - w.y0) * ey) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  qx = w.x0 + s * ex;
  qy = w.y0 + s * ey;
}

// Walks the sorted new list (ni, nj) against the sorted old list (oi, oj): match(o, k) for a pair
// in both, drop(o) for an old pair that is not in the new list, in increasing old order.
template <class Match, class Drop>
void merge_sorted(const std::vector<std::int32_t>& oi, const std::vector<std::int32_t>& oj,
                  const std::vector<std::int32_t>& ni, const std::vector<std::int32_t>& nj,
                  Match&& match, Drop&& drop) {
  std::size_t o = 0;
  for (std::size_t k = 0; k < ni.size(); ++k) {
    while (o < oi.size() && (oi[o] < ni[k] || (oi[o] == ni[k] && oj[o] < nj[k]))) drop(o++);
    if (o < oi.size() && oi[o] == ni[k] && oj[o] == nj[k]) match(o++, k);
  }
  for (; o < oi.size(); ++o) drop(o);
}

}  // namespace creepdem::dem::detail
