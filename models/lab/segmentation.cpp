#include "models/lab/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

const char* to_string(StageKind k) {
  switch (k) {
    case StageKind::loading:
      return "loading";
    case StageKind::unloading:
      return "unloading";
    case StageKind::creep_hold:
      return "creep_hold";
    case StageKind::recovery_hold:
      return "recovery_hold";
    case StageKind::other_hold:
      return "hold";
  }
  return "?";
}

std::vector<std::string> SegmentationSettings::validate() const {
  std::vector<std::string> e;
  const auto nonneg = [&e](const char* k, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      e.push_back(std::string("segmentation.") + k + " = " + std::to_string(v) +
                  " must be finite and >= 0 (0 = automatic)");
  };
  nonneg("window", window);
  nonneg("hold_rate_threshold", hold_rate_threshold);
  nonneg("min_hold_duration", min_hold_duration);
  if (!(rate_window_fraction > 0.0 && rate_window_fraction <= 1.0))
    e.push_back("segmentation.rate_window_fraction = " + std::to_string(rate_window_fraction) +
                " must be in (0, 1]");
  if (!(creep_level_fraction >= 0.0 && creep_level_fraction < 1.0))
    e.push_back("segmentation.creep_level_fraction = " + std::to_string(creep_level_fraction) +
                " must be in [0, 1)");
  return e;
}

LocalFit local_linear_fit(const std::vector<double>& t, const std::vector<double>& y, double t_c,
                          double half_window, std::size_t lo, std::size_t hi) {
  const auto first = std::lower_bound(t.begin() + static_cast<long>(lo),
                                      t.begin() + static_cast<long>(hi), t_c - half_window);
  const auto last = std::upper_bound(first, t.begin() + static_cast<long>(hi), t_c + half_window);
  const std::size_t a = static_cast<std::size_t>(first - t.begin());
  const std::size_t b = static_cast<std::size_t>(last - t.begin());
  LocalFit f;
  f.count = b - a;
  if (f.count < 3) return f;
  // Centred sums (u = t - t_c) keep the normal equations well conditioned at t ~ 1e6 s.
  double su = 0, sy = 0, suu = 0, suy = 0;
  for (std::size_t j = a; j < b; ++j) {
    const double u = t[j] - t_c;
    su += u;
    sy += y[j];
    suu += u * u;
    suy += u * y[j];
  }
  const double n = static_cast<double>(f.count);
  const double det = n * suu - su * su;
  if (!(det > 0.0)) {
    f.count = 0;
    return f;
  }
  f.slope = (n * suy - su * sy) / det;
  f.value = (sy - f.slope * su) / n;
  return f;
}

namespace {

struct Run {
  int label;  // 0 hold, +1 loading, -1 unloading
  std::size_t b, e;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::vector<Run> merge_equal(const std::vector<Run>& in) {
  std::vector<Run> out;
  for (const auto& r : in) {
    if (!out.empty() && out.back().label == r.label)
      out.back().e = r.e;
    else
      out.push_back(r);
  }
  return out;
}

double hold_level(const std::vector<double>& s, const Run& r) {
  return median(
      std::vector<double>(s.begin() + static_cast<long>(r.b), s.begin() + static_cast<long>(r.e)));
}

}  // namespace

namespace {

// window_samples: the automatic regression window in median sampling intervals.
SegmentationResult segment_with(const std::vector<double>& t, const std::vector<double>& s,
                                const SegmentationSettings& settings, double window_samples) {
  if (const auto e = settings.validate(); !e.empty()) {
    std::string m = "invalid segmentation settings:";
    for (const auto& x : e) m += "\n  " + x;
    throw InputError(m);
  }
  const std::size_t n = t.size();
  if (n != s.size()) throw InputError("segment_stress: time and stress sizes differ");
  if (n < 5) throw InputError("segment_stress: need at least 5 samples");

  SegmentationResult res;
  std::vector<double> dt(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) dt[i] = t[i + 1] - t[i];
  const double dt_med = median(dt);
  res.window = settings.window > 0.0 ? settings.window : window_samples * dt_med;
  res.min_hold = settings.min_hold_duration > 0.0 ? settings.min_hold_duration : 2.0 * res.window;
  {
    // Robust noise: MAD of first differences (the signal is smooth on the sampling scale).
    std::vector<double> d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) d[i] = s[i + 1] - s[i];
    const double md = median(d);
    for (auto& x : d) x = std::abs(x - md);
    res.noise = 1.4826 * median(d) / std::sqrt(2.0);
  }

  std::vector<double> slope(n, 0.0);
  double max_abs = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const LocalFit f = local_linear_fit(t, s, t[i], 0.5 * res.window, 0, n);
    slope[i] = f.count >= 3 ? f.slope : 0.0;
    max_abs = std::max(max_abs, std::abs(slope[i]));
  }
  res.rate_threshold =
      settings.hold_rate_threshold > 0.0 ? settings.hold_rate_threshold : 0.1 * max_abs;

  std::vector<Run> runs;
  for (std::size_t i = 0; i < n; ++i) {
    const int lab = std::abs(slope[i]) < res.rate_threshold ? 0 : (slope[i] > 0 ? 1 : -1);
    if (!runs.empty() && runs.back().label == lab)
      runs.back().e = i + 1;
    else
      runs.push_back({lab, i, i + 1});
  }
  const auto t_of = [&](std::size_t idx) { return idx < n ? t[idx] : t[n - 1]; };

  // Short holds are pauses inside ramps.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Run& r = runs[k];
    if (r.label != 0 || runs.size() == 1) continue;
    if (t_of(r.e) - t[r.b] >= res.min_hold) continue;
    r.label = (k > 0 && runs[k - 1].label != 0) ? runs[k - 1].label
              : (k + 1 < runs.size())           ? runs[k + 1].label
                                                : r.label;
  }
  runs = merge_equal(runs);

  double s_min = *std::min_element(s.begin(), s.end());
  double s_max = *std::max_element(s.begin(), s.end());
  const double blip = std::max(6.0 * res.noise, 0.01 * (s_max - s_min));
  // Ramps that do not change the stress beyond the noise band are blips inside holds.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Run& r = runs[k];
    if (r.label == 0) continue;
    double change = 0.0;
    if (k > 0 && k + 1 < runs.size() && runs[k - 1].label == 0 && runs[k + 1].label == 0) {
      change = std::abs(hold_level(s, runs[k + 1]) - hold_level(s, runs[k - 1]));
    } else {
      const auto [mn, mx] = std::minmax_element(s.begin() + static_cast<long>(r.b),
                                                s.begin() + static_cast<long>(r.e));
      change = *mx - *mn;
    }
    if (change < blip) r.label = 0;
  }
  runs = merge_equal(runs);

  // Move ramp ends to where the raw signal leaves / enters the neighbouring hold bands.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].label == 0) continue;
    const bool has_prev = k > 0 && runs[k - 1].label == 0;
    const bool has_next = k + 1 < runs.size() && runs[k + 1].label == 0;
    const double la = has_prev ? hold_level(s, runs[k - 1]) : s[runs[k].b];
    const double lb = has_next ? hold_level(s, runs[k + 1]) : s[runs[k].e - 1];
    const double band = std::max(4.0 * res.noise, 0.005 * std::abs(lb - la));
    std::size_t b = runs[k].b, e = runs[k].e;
    if (has_prev) {
      while (b > runs[k - 1].b + 1 && std::abs(s[b - 1] - la) > band) --b;
      while (b + 1 < e && std::abs(s[b] - la) <= band) ++b;
    }
    if (has_next) {
      while (e > b + 1 && std::abs(s[e - 1] - lb) <= band) --e;
      while (e + 1 < runs[k + 1].e && std::abs(s[e] - lb) > band) ++e;
    }
    runs[k].b = b;
    runs[k].e = e;
    if (has_prev) runs[k - 1].e = b;
    if (has_next) runs[k + 1].b = e;
  }

  std::vector<double> levels;
  for (const auto& r : runs)
    if (r.label == 0 && r.e > r.b) levels.push_back(hold_level(s, r));
  const double baseline =
      std::min(levels.empty() ? s[0] : *std::min_element(levels.begin(), levels.end()), s[0]);
  const double top = levels.empty() ? s_max : *std::max_element(levels.begin(), levels.end());
  const double range = top - baseline;

  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    if (r.e <= r.b) continue;
    Stage st;
    st.begin = r.b;
    st.end = r.e;
    st.t_begin = t[r.b];
    st.t_end = t_of(r.e);
    if (r.label == 0) {
      st.level = hold_level(s, r);
      const int prev = res.stages.empty() ? 0
                                          : (res.stages.back().kind == StageKind::loading     ? 1
                                             : res.stages.back().kind == StageKind::unloading ? -1
                                                                                              : 0);
      if (prev > 0 && st.level - baseline > settings.creep_level_fraction * range)
        st.kind = StageKind::creep_hold;
      else if (prev < 0)
        st.kind = StageKind::recovery_hold;
      else
        st.kind = StageKind::other_hold;
    } else {
      st.kind = r.label > 0 ? StageKind::loading : StageKind::unloading;
      st.level = s[r.e - 1];
    }
    res.stages.push_back(st);
  }
  return res;
}

}  // namespace

SegmentationResult segment_stress(const std::vector<double>& t, const std::vector<double>& s,
                                  const SegmentationSettings& settings) {
  SegmentationResult r = segment_with(t, s, settings, 20.0);
  // A logger slower than a twentieth of the holds (e.g. every 10 min for 3-h holds) leaves no
  // creep hold longer than the automatic minimum (2 windows of 20 samples): retry with 5 samples.
  const bool creep = std::any_of(r.stages.begin(), r.stages.end(),
                                 [](const Stage& st) { return st.kind == StageKind::creep_hold; });
  if (!creep && settings.window == 0.0 && settings.min_hold_duration == 0.0)
    r = segment_with(t, s, settings, 5.0);
  return r;
}

std::vector<StageSummary> analyse_stages(const LabRecord& rec, const SegmentationResult& seg,
                                         const SegmentationSettings& settings) {
  const std::vector<double> s = rec.deviator();
  const auto& t = rec.time;
  const auto& eps = rec.axial_strain;
  std::vector<StageSummary> out;
  double last_loading_modulus = std::numeric_limits<double>::quiet_NaN();
  double last_loading_r2 = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < seg.stages.size(); ++k) {
    const Stage& st = seg.stages[k];
    StageSummary m;
    m.index = k + 1;
    m.kind = st.kind;
    m.t_begin = st.t_begin;
    m.t_end = st.t_end;
    m.level = st.level;
    m.stress_begin = s[st.begin];
    m.stress_end = s[st.end - 1];
    m.peak_stress = *std::max_element(s.begin() + static_cast<long>(st.begin),
                                      s.begin() + static_cast<long>(st.end));
    m.modulus = m.modulus_r2 = std::numeric_limits<double>::quiet_NaN();
    m.rate_initial = m.rate_final = m.rate_min = std::numeric_limits<double>::quiet_NaN();
    if (!is_hold(st.kind)) {
      // Include the sample before the ramp so short (few-sample) ramps keep their start point.
      const std::size_t b = st.begin > 0 ? st.begin - 1 : st.begin;
      const double s0 = s[b], s1 = s[st.end - 1];
      const double lo = std::min(s0, s1) + 0.1 * std::abs(s1 - s0);
      const double hi = std::max(s0, s1) - 0.1 * std::abs(s1 - s0);
      double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
      std::size_t c = 0;
      for (std::size_t i = b; i < st.end; ++i) {
        if (s[i] < lo || s[i] > hi) continue;
        sx += eps[i];
        sy += s[i];
        sxx += eps[i] * eps[i];
        sxy += eps[i] * s[i];
        syy += s[i] * s[i];
        ++c;
      }
      if (c >= 3) {
        const double nn = static_cast<double>(c);
        const double vxx = sxx - sx * sx / nn, vxy = sxy - sx * sy / nn, vyy = syy - sy * sy / nn;
        if (vxx > 0.0 && vyy > 0.0) {
          m.modulus = vxy / vxx;
          m.modulus_r2 = vxy * vxy / (vxx * vyy);
        }
      }
      if (st.kind == StageKind::loading) {
        last_loading_modulus = m.modulus;
        last_loading_r2 = m.modulus_r2;
      }
    } else {
      const double dur = st.t_end - st.t_begin;
      const double hw = 0.5 * settings.rate_window_fraction * dur;
      const double t_last = t[st.end - 1];
      const LocalFit f0 = local_linear_fit(t, eps, st.t_begin + hw, hw, st.begin, st.end);
      const LocalFit f1 = local_linear_fit(t, eps, t_last - hw, hw, st.begin, st.end);
      const LocalFit g0 = local_linear_fit(t, eps, st.t_begin, hw, st.begin, st.end);
      const LocalFit g1 = local_linear_fit(t, eps, t_last, hw, st.begin, st.end);
      if (f0.count >= 3) m.rate_initial = f0.slope;
      if (f1.count >= 3) m.rate_final = f1.slope;
      m.creep_strain =
          (g0.count >= 3 && g1.count >= 3) ? g1.value - g0.value : eps[st.end - 1] - eps[st.begin];
      if (!rec.lateral_strain.empty())
        m.lateral_creep_strain = rec.lateral_strain[st.end - 1] - rec.lateral_strain[st.begin];
      double rmin = std::numeric_limits<double>::infinity();
      double t_at_min = 0.0;
      for (int j = 0; j <= 40; ++j) {
        const double tc = st.t_begin + hw + (t_last - st.t_begin - 2.0 * hw) * j / 40.0;
        const LocalFit f = local_linear_fit(t, eps, tc, hw, st.begin, st.end);
        if (f.count >= 3 && f.slope < rmin) {
          rmin = f.slope;
          t_at_min = tc;
        }
      }
      if (std::isfinite(rmin)) m.rate_min = rmin;
      if (st.kind == StageKind::creep_hold) {
        m.modulus = last_loading_modulus;
        m.modulus_r2 = last_loading_r2;
        // A negative minimum is rate noise (strain noise moving either way in a hold): its size
        // is then the floor the final rate must clear, and the final rate must also beat the
        // initial (primary) rate, so a run-away after a noisy hold counts and noise does not.
        const bool noisy = m.rate_min <= 0.0;
        const double floor = std::abs(m.rate_min);
        m.accelerating = std::isfinite(m.rate_final) && std::isfinite(m.rate_min) && floor > 0.0 &&
                         m.rate_final > 3.0 * floor && (!noisy || m.rate_final > m.rate_initial) &&
                         t_at_min < t_last - 2.0 * hw;
      }
    }
    out.push_back(m);
  }
  return out;
}

namespace {
std::string num(double v, int prec = 6) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}
}  // namespace

std::string stage_table_csv(const std::vector<StageSummary>& st) {
  std::ostringstream o;
  o << "stage,kind,t_begin_h,t_end_h,duration_h,stress_begin_MPa,stress_end_MPa,level_MPa,"
       "peak_MPa,modulus_GPa,modulus_r2,creep_strain_pct,lateral_creep_strain_pct,"
       "rate_initial_per_s,rate_final_per_s,rate_min_per_s,accelerating\n";
  for (const auto& m : st) {
    o << m.index << "," << to_string(m.kind) << "," << num(m.t_begin / 3600) << ","
      << num(m.t_end / 3600) << "," << num((m.t_end - m.t_begin) / 3600) << ","
      << num(m.stress_begin / 1e6) << "," << num(m.stress_end / 1e6) << "," << num(m.level / 1e6)
      << "," << num(m.peak_stress / 1e6) << "," << num(m.modulus / 1e9) << ","
      << num(m.modulus_r2, 4) << "," << (is_hold(m.kind) ? num(m.creep_strain * 100) : "") << ","
      << (is_hold(m.kind) ? num(m.lateral_creep_strain * 100) : "") << "," << num(m.rate_initial, 4)
      << "," << num(m.rate_final, 4) << "," << num(m.rate_min, 4) << ","
      << (m.accelerating ? "yes" : "no") << "\n";
  }
  return o.str();
}

std::string stage_table_markdown(const std::vector<StageSummary>& st) {
  std::ostringstream o;
  o << "| # | kind | t0 [h] | t1 [h] | level [MPa] | peak [MPa] | E [GPa] | creep strain [%] | "
       "final rate [1/s] | min rate [1/s] | accelerating |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : st) {
    o << "| " << m.index << " | " << to_string(m.kind) << " | " << num(m.t_begin / 3600, 4) << " | "
      << num(m.t_end / 3600, 4) << " | " << num(m.level / 1e6, 4) << " | "
      << num(m.peak_stress / 1e6, 4) << " | " << num(m.modulus / 1e9, 3) << " | "
      << (is_hold(m.kind) ? num(m.creep_strain * 100, 4) : "") << " | " << num(m.rate_final, 3)
      << " | " << num(m.rate_min, 3) << " | " << (m.accelerating ? "yes" : "no") << " |\n";
  }
  return o.str();
}

}  // namespace creepdem::models
