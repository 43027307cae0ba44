#include "study/standard_tests.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <fmt/core.h>

#include "study/genesis.hpp"

namespace creepdem::study {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGripFraction = 0.1;       // grip depth / specimen height (tension)
constexpr double kLateralWallExtent = 1.2;  // lateral wall length / specimen height (biaxial)

// The study's specimen, restored into an engine ready for a test (clock and work at zero).
struct Prepared {
  Study study;
  Sample sample;
  dem::Simulation sim;
};

Prepared prepare(const Study& study, const ParameterOverrides& o, const RunOptions& opt) {
  Study u = with_overrides(study, o);
  Sample s = make_sample(u, {opt.cache_dir, opt.log});
  dem::Simulation sim = make_simulation(u);
  sim.restore(s.checkpoint);
  sim.restart_clock_and_work();
  sim.set_stress_corrosion(u.contacts.stress_corrosion);
  return {std::move(u), std::move(s), std::move(sim)};
}

double specimen_width(const dem::Simulation& sim, const Sample& s) {
  const auto& p = sim.particles();
  return (p.x[s.gage_right] + p.r[s.gage_right]) - (p.x[s.gage_left] - p.r[s.gage_left]);
}

std::int64_t cracks(const dem::Simulation& sim, dem::CrackMode m) { return sim.crack_count(m); }

// Loads until the peak has passed: `measure` fills stress, strain, strain_circle and
// lateral_stress of a row; `before` adjusts the boundary before each chunk. `sign` turns the
// loading stress into a positive magnitude (-1 in tension); `offset` is subtracted from it for
// the modulus (sigma3 in the biaxial test).
template <class Measure, class Before>
void load_to_failure(dem::Simulation& sim, const LoadingControl& c, double sign, double offset,
                     Measure measure, Before before, StandardTestResult& r) {
  const auto t_wall = Clock::now();
  const double t0 = sim.time();
  const std::int64_t ct0 = cracks(sim, dem::CrackMode::tension),
                     cs0 = cracks(sim, dem::CrackMode::shear);
  const std::int64_t steps0 = sim.step_count();
  double peak = -kInf, peak_strain = 0.0, next_sample = 0.0;
  StandardRow peak_at;
  bool passed = false;
  std::vector<StandardRow> rows;
  auto row_now = [&]() {
    StandardRow row = measure();
    row.t_dem = sim.time() - t0;
    row.tension_cracks = cracks(sim, dem::CrackMode::tension) - ct0;
    row.shear_cracks = cracks(sim, dem::CrackMode::shear) - cs0;
    return row;
  };
  rows.push_back(row_now());
  while (true) {
    before();
    sim.step(c.chunk_steps);
    const StandardRow row = row_now();
    const double v = sign * row.stress, e = std::fabs(row.strain);
    const bool due = row.t_dem >= next_sample;
    if (due) next_sample = (std::floor(row.t_dem / c.sample_interval) + 1.0) * c.sample_interval;
    if (v > peak) {
      peak = v;
      peak_strain = e;
      peak_at = row;
    }
    if (due) rows.push_back(row);
    if (!passed && peak > c.peak_floor && v < (1.0 - c.peak_drop) * peak) passed = true;
    if ((passed && v < (1.0 - c.post_peak_drop) * peak) || e > c.strain_limit) {
      if (rows.back().t_dem != row.t_dem) rows.push_back(row);
      break;
    }
  }
  // The peak row joins the sampled rows in time order (it may fall between samples).
  const auto at = std::lower_bound(rows.begin(), rows.end(), peak_at.t_dem,
                                   [](const StandardRow& a, double t) { return a.t_dem < t; });
  const auto peak_row = static_cast<std::size_t>(at - rows.begin());
  if (at == rows.end() || at->t_dem != peak_at.t_dem) rows.insert(at, peak_at);
  r.peak_stress = peak;
  r.strain_at_peak = peak_strain;
  std::vector<double> x, xc, y;
  for (std::size_t k = 0; k <= peak_row; ++k) {
    x.push_back(std::fabs(rows[k].strain));
    xc.push_back(sign * rows[k].strain_circle);
    y.push_back(sign * rows[k].stress - offset);
  }
  const double dev = peak - offset;
  r.modulus = fit_slope(x, y, 0.1 * dev, 0.5 * dev);
  r.modulus_circle = fit_slope(xc, y, 0.1 * dev, 0.5 * dev);
  r.tension_cracks = rows.back().tension_cracks;
  r.shear_cracks = rows.back().shear_cracks;
  r.series = std::move(rows);
  r.steps = sim.step_count() - steps0;
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t_wall).count();
}

// Steps until the equilibrium of the released assembly: mean unbalanced force below `ratio` of
// the mean contact force, checked every 100 cycles, at most `max_cycles`.
void settle(dem::Simulation& sim, double ratio, std::int64_t max_cycles) {
  for (std::int64_t done = 0; done < max_cycles; done += 100) {
    sim.step(100);
    const auto& p = sim.particles();
    double fu = 0.0;
    std::size_t nb = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixity[i] != 0) continue;
      fu += std::hypot(p.fx[i], p.fy[i]);
      ++nb;
    }
    double fc = 0.0;
    std::size_t nc = 0;
    sim.for_each_contact([&](const dem::Simulation::ContactView& v) {
      if (v.fn != 0.0) {
        fc += std::fabs(v.fn);
        ++nc;
      }
    });
    if (nb == 0 || nc == 0 || fu / static_cast<double>(nb) < ratio * fc / static_cast<double>(nc))
      return;
  }
}

void least_squares(const std::vector<double>& x, const std::vector<double>& y, double& slope,
                   double& intercept, double& r2, const char* what) {
  if (x.size() != y.size() || x.size() < 2)
    throw dem::InputError(std::string(what) + ": needs at least two (sigma3, sigma1) pairs, got " +
                          std::to_string(std::min(x.size(), y.size())));
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
    syy += y[k] * y[k];
  }
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (!(vx > 0.0))
    throw dem::InputError(std::string(what) + ": the confining stresses are all equal");
  slope = cxy / vx;
  intercept = (sy - slope * sx) / n;
  r2 = vy > 0.0 ? cxy * cxy / (vx * vy) : 1.0;
}

}  // namespace

LoadingControl loading_control(const Study& s) {
  LoadingControl c;
  c.strain_rate = s.test.loading_strain_rate;
  c.chunk_steps = s.test.chunk_steps;
  c.servo_gain = s.test.servo_gain;
  c.servo_max_speed_factor = s.test.servo_max_speed_factor;
  c.peak_drop = s.test.failure.peak_drop;
  c.post_peak_drop = s.test.failure.post_peak_drop;
  c.strain_limit = s.test.failure.strain_limit;
  c.sample_interval = s.output.sample_interval;
  return c;
}

StandardTestResult run_tension(dem::Simulation& sim, const std::vector<std::int32_t>& bottom,
                               const std::vector<std::int32_t>& top, double width,
                               const LoadingControl& c, int circle) {
  if (bottom.empty() || top.empty()) throw dem::InputError("tension: empty grip");
  if (!(width > 0.0))
    throw dem::InputError("tension: width = " + std::to_string(width) + ": must be > 0");
  const auto& p = sim.particles();
  auto mean_y = [&](const std::vector<std::int32_t>& g) {
    double s = 0.0;
    for (std::int32_t i : g) s += p.y[static_cast<std::size_t>(i)];
    return s / static_cast<double>(g.size());
  };
  double bottom_top = -kInf, top_bottom = kInf;
  for (std::int32_t i : bottom) bottom_top = std::max(bottom_top, p.y[static_cast<std::size_t>(i)]);
  for (std::int32_t i : top) top_bottom = std::min(top_bottom, p.y[static_cast<std::size_t>(i)]);
  const double gauge = top_bottom - bottom_top;  // centre distance between the grips
  if (!(gauge > 0.0)) throw dem::InputError("tension: the grips overlap");
  const double sep0 = mean_y(top) - mean_y(bottom);
  const double v = 0.5 * c.strain_rate * gauge;
  for (std::int32_t i : bottom) {
    sim.set_fixity(i, true, true);
    sim.set_velocity(i, 0.0, -v, 0.0);
  }
  for (std::int32_t i : top) {
    sim.set_fixity(i, true, true);
    sim.set_velocity(i, 0.0, v, 0.0);
  }
  StandardTestResult r;
  r.kind = "tension";
  r.balls = p.size();
  auto measure = [&]() {
    StandardRow row;
    double fb = 0.0, ft = 0.0;  // y force of the specimen on each grip
    for (std::int32_t i : bottom) fb += p.fy[static_cast<std::size_t>(i)];
    for (std::int32_t i : top) ft += p.fy[static_cast<std::size_t>(i)];
    // In tension the specimen pulls the top grip down (ft < 0) and the bottom one up.
    row.stress = 0.5 * (ft - fb) / width;
    row.strain = -((mean_y(top) - mean_y(bottom)) - sep0) / gauge;
    row.strain_circle = circle >= 0 ? sim.circle(static_cast<std::size_t>(circle)).strain[1] : 0.0;
    return row;
  };
  load_to_failure(
      sim, c, -1.0, 0.0, measure, [] {}, r);
  return r;
}

StandardTestResult run_tension_test(const Study& study, const ParameterOverrides& o,
                                    const RunOptions& opt) {
  Prepared pr = prepare(study, o, opt);
  auto& sim = pr.sim;
  const double width = specimen_width(sim, pr.sample);
  const auto& w = sim.walls();
  const double yb = w[kBottomPlaten].y0, yt = w[kTopPlaten].y0, h = yt - yb;
  const double cx =
      0.5 * ((sim.particles().x[pr.sample.gage_left]) + sim.particles().x[pr.sample.gage_right]);
  const auto circle = static_cast<int>(
      sim.add_measurement_circle(cx, 0.5 * (yb + yt), pr.study.test.measurement_radius));
  sim.remove_wall(kTopPlaten);
  sim.remove_wall(kBottomPlaten);
  std::vector<std::int32_t> bottom, top;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] - p.r[i] < yb + kGripFraction * h)
      bottom.push_back(static_cast<std::int32_t>(i));
    else if (p.y[i] + p.r[i] > yt - kGripFraction * h)
      top.push_back(static_cast<std::int32_t>(i));
  }
  LoadingControl c = loading_control(pr.study);
  c.peak_floor = 0.05 * pr.study.contacts.flat_joint.tensile_strength;
  StandardTestResult r = run_tension(sim, bottom, top, width, c, circle);
  r.genesis = pr.sample.report.summary;
  return r;
}

StandardTestResult run_brazilian_test(const Study& study, const ParameterOverrides& o,
                                      const RunOptions& opt) {
  Prepared pr = prepare(study, o, opt);
  auto& sim = pr.sim;
  auto& walls = sim.walls();
  const double yb = walls[kBottomPlaten].y0, yt = walls[kTopPlaten].y0;
  const double width = specimen_width(sim, pr.sample);
  const auto& p0 = sim.particles();
  const double xl = p0.x[pr.sample.gage_left] - p0.r[pr.sample.gage_left];
  const double cx = xl + 0.5 * width, cy = 0.5 * (yb + yt);
  const double radius = 0.5 * std::min(width, yt - yb);
  std::vector<std::uint8_t> keep(p0.size(), 0);
  double rmax = 0.0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    rmax = std::max(rmax, p0.r[i]);
    keep[i] = std::hypot(p0.x[i] - cx, p0.y[i] - cy) + p0.r[i] <= radius ? 1 : 0;
    kept += keep[i];
  }
  // Only the largest cluster of balls bonded to each other inside is kept: balls held by
  // linear contacts or by bonds to the outside, and small bonded islands, would be loose once
  // cut (on the quick specimen this drops 5 of 121 balls).
  {
    std::vector<std::int32_t> root(p0.size());
    for (std::size_t i = 0; i < root.size(); ++i) root[i] = static_cast<std::int32_t>(i);
    auto find = [&root](std::int32_t i) {
      while (root[static_cast<std::size_t>(i)] != i)
        i = root[static_cast<std::size_t>(i)] =
            root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
      return i;
    };
    const auto& fj0 = sim.flat_joints();
    for (std::size_t k = 0; k < fj0.size(); ++k) {
      const std::int32_t i = sim.fj_first()[k], j = sim.fj_second()[k];
      if (keep[static_cast<std::size_t>(i)] && keep[static_cast<std::size_t>(j)] &&
          dem::count_bonded_elements(fj0[k]) > 0)
        root[static_cast<std::size_t>(find(i))] = find(j);
    }
    std::vector<std::size_t> size(p0.size(), 0);
    for (std::size_t i = 0; i < p0.size(); ++i)
      if (keep[i]) ++size[static_cast<std::size_t>(find(static_cast<std::int32_t>(i)))];
    const auto biggest =
        static_cast<std::int32_t>(std::max_element(size.begin(), size.end()) - size.begin());
    kept = 0;
    for (std::size_t i = 0; i < p0.size(); ++i) {
      keep[i] = keep[i] && find(static_cast<std::int32_t>(i)) == biggest;
      kept += keep[i];
    }
  }
  // Cut: the bonds across the disc boundary go (as a saw cut would; not logged as cracks),
  // the outside balls are parked, fixed and apart, beyond the right end of the platens.
  sim.cut_bonds([&](std::int32_t i, std::int32_t j) {
    return !(keep[static_cast<std::size_t>(i)] && keep[static_cast<std::size_t>(j)]);
  });
  const double x_park = std::max(walls[kBottomPlaten].x1, walls[kBottomPlaten].x0) + 4.0 * rmax;
  const double pitch = 3.0 * rmax;
  const auto per_column = std::max<std::int64_t>(1, static_cast<std::int64_t>((yt - yb) / pitch));
  std::int64_t parked = 0;
  {
    auto& p = sim.mutable_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (keep[i]) continue;
      p.x[i] = x_park + pitch * static_cast<double>(parked / per_column);
      p.y[i] = yb + pitch * static_cast<double>(parked % per_column);
      ++parked;
    }
  }
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (!keep[i]) {
      sim.set_fixity(static_cast<std::int32_t>(i), true, true);
      sim.set_velocity(static_cast<std::int32_t>(i), 0.0, 0.0, 0.0);
    }
  // Platens away while the cut disc settles, then brought to its top and bottom.
  for (std::int32_t k : {kBottomPlaten, kTopPlaten}) {
    auto& w = sim.walls()[static_cast<std::size_t>(k)];
    w.motion = dem::WallMotion::fixed;
    w.vx = w.vy = 0.0;
    w.y0 = w.y1 = k == kTopPlaten ? yt + 4.0 * rmax : yb - 4.0 * rmax;
  }
  sim.invalidate_neighbors();
  settle(sim, pr.study.genesis.equilibrium_ratio, pr.study.genesis.max_equilibrium_cycles);
  // The released disc may keep a rigid drift from the cut (local damping acts on unbalanced
  // forces only): the test starts from rest.
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) sim.set_velocity(static_cast<std::int32_t>(i), 0.0, 0.0, 0.0);
  const auto& p = sim.particles();
  double top = -kInf, bot = kInf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!keep[i]) continue;
    top = std::max(top, p.y[i] + p.r[i]);
    bot = std::min(bot, p.y[i] - p.r[i]);
  }
  const double diameter = 2.0 * radius;
  const LoadingControl c0 = loading_control(pr.study);
  const double v = 0.5 * c0.strain_rate * diameter;
  for (std::int32_t k : {kBottomPlaten, kTopPlaten}) {
    auto& w = sim.walls()[static_cast<std::size_t>(k)];
    w.y0 = w.y1 = k == kTopPlaten ? top : bot;
    w.motion = dem::WallMotion::velocity;
    w.vy = k == kTopPlaten ? -v : v;
  }
  sim.invalidate_neighbors();
  const double gap0 = top - bot;
  StandardTestResult r;
  r.kind = "brazilian";
  r.diameter = diameter;
  r.balls = kept;
  LoadingControl c = c0;
  c.peak_floor = 0.05 * pr.study.contacts.flat_joint.tensile_strength;
  auto measure = [&]() {
    const auto& w = sim.walls();
    StandardRow row;
    const double f = 0.5 * (w[kTopPlaten].force_y - w[kBottomPlaten].force_y);  // per metre
    row.stress = 2.0 * f / (std::numbers::pi * diameter * dem::kFlatJointThickness);
    row.strain = (gap0 - (w[kTopPlaten].y0 - w[kBottomPlaten].y0)) / diameter;
    return row;
  };
  load_to_failure(
      sim, c, 1.0, 0.0, measure, [] {}, r);
  r.peak_force = r.peak_stress * std::numbers::pi * diameter * dem::kFlatJointThickness / 2.0;
  r.genesis = pr.sample.report.summary;
  return r;
}

StandardTestResult run_biaxial_test(const Study& study, double sigma3, const ParameterOverrides& o,
                                    const RunOptions& opt) {
  if (!(sigma3 >= 0.0) || !std::isfinite(sigma3))
    throw dem::InputError("biaxial: confining stress = " + std::to_string(sigma3) +
                          " Pa: must be finite and >= 0");
  Prepared pr = prepare(study, o, opt);
  auto& sim = pr.sim;
  const LoadingControl c0 = loading_control(pr.study);
  const auto& w0 = sim.walls();
  const double yb = w0[kBottomPlaten].y0, yt = w0[kTopPlaten].y0, h_start = yt - yb;
  const auto& p = sim.particles();
  const double cx = 0.5 * (p.x[pr.sample.gage_left] + p.x[pr.sample.gage_right]);
  sim.add_measurement_circle(cx, 0.5 * (yb + yt), pr.study.test.measurement_radius);
  const bool confined = sigma3 > 0.0;
  std::int32_t left = -1, right = -1;
  const double vmax = c0.servo_max_speed_factor * 0.5 * c0.strain_rate * h_start;
  if (confined) {
    double xmin = kInf, xmax = -kInf;
    for (std::size_t i = 0; i < p.size(); ++i) {
      xmin = std::min(xmin, p.x[i] - p.r[i]);
      xmax = std::max(xmax, p.x[i] + p.r[i]);
    }
    const double ext = 0.5 * (kLateralWallExtent - 1.0) * h_start;
    for (int side = 0; side < 2; ++side) {
      dem::Wall w;
      w.x0 = w.x1 = side == 0 ? xmin : xmax;
      w.y0 = yb - ext;
      w.y1 = yt + ext;
      w.motion = dem::WallMotion::servo;
      w.servo_dir_x = side == 0 ? 1.0 : -1.0;
      w.servo_gain = c0.servo_gain;
      w.servo_max_speed = vmax;
      (side == 0 ? left : right) = sim.add_wall(w);
    }
  }
  auto gap = [&] {
    const auto& w = sim.walls();
    return w[kTopPlaten].y0 - w[kBottomPlaten].y0;
  };
  auto width = [&] {
    if (confined) {
      const auto& w = sim.walls();
      return w[static_cast<std::size_t>(right)].x0 - w[static_cast<std::size_t>(left)].x0;
    }
    return specimen_width(sim, pr.sample);
  };
  auto axial = [&] {
    const auto& w = sim.walls();
    return 0.5 * (w[kTopPlaten].force_y - w[kBottomPlaten].force_y) / width();
  };
  auto lateral = [&] {
    if (!confined) return 0.0;
    const auto& w = sim.walls();
    return 0.5 *
           (w[static_cast<std::size_t>(right)].force_x -
            w[static_cast<std::size_t>(left)].force_x) /
           gap();
  };
  // The engine's wall stress is force over the wall length; the targets are over the specimen.
  auto hold_lateral = [&] {
    if (!confined) return;
    auto& w = sim.walls();
    for (std::int32_t k : {left, right}) {
      auto& wl = w[static_cast<std::size_t>(k)];
      wl.servo_target = sigma3 * gap() / wl.length();
    }
  };
  if (confined) {
    // Consolidation: platens and walls servoed to sigma3 until all are within the tolerance.
    for (std::int32_t k : {kBottomPlaten, kTopPlaten}) {
      auto& wl = sim.walls()[static_cast<std::size_t>(k)];
      wl.motion = dem::WallMotion::servo;
      wl.servo_dir_x = 0.0;
      wl.servo_dir_y = k == kTopPlaten ? -1.0 : 1.0;
      wl.servo_gain = c0.servo_gain;
      wl.servo_max_speed = vmax;
    }
    std::int64_t cycles = 0;
    for (; cycles < c0.max_consolidation_cycles; cycles += c0.chunk_steps) {
      hold_lateral();
      for (std::int32_t k : {kBottomPlaten, kTopPlaten}) {
        auto& wl = sim.walls()[static_cast<std::size_t>(k)];
        wl.servo_target = sigma3 * width() / wl.length();
      }
      sim.step(c0.chunk_steps);
      if (std::fabs(axial() - sigma3) <= c0.consolidation_tolerance * sigma3 &&
          std::fabs(lateral() - sigma3) <= c0.consolidation_tolerance * sigma3)
        break;
    }
    if (cycles >= c0.max_consolidation_cycles)
      throw std::runtime_error(
          fmt::format("biaxial: consolidation to sigma3 = {:.4g} MPa not reached in {} cycles "
                      "(axial {:.4g} MPa, lateral {:.4g} MPa)",
                      sigma3 / 1e6, cycles, axial() / 1e6, lateral() / 1e6));
  }
  const double h0 = gap();
  const double v = 0.5 * c0.strain_rate * h0;
  for (std::int32_t k : {kBottomPlaten, kTopPlaten}) {
    auto& wl = sim.walls()[static_cast<std::size_t>(k)];
    wl.motion = dem::WallMotion::velocity;
    wl.vx = 0.0;
    wl.vy = k == kTopPlaten ? -v : v;
  }
  StandardTestResult r;
  r.kind = "biaxial";
  r.confining_stress = sigma3;
  r.balls = p.size();
  LoadingControl c = c0;
  c.peak_floor = sigma3 + 10.0 * pr.study.genesis.isotropic_stress;
  auto measure = [&]() {
    StandardRow row;
    row.stress = axial();
    row.strain = (h0 - gap()) / h0;
    row.strain_circle = sim.circle(0).strain[1];
    row.lateral_stress = lateral();
    return row;
  };
  load_to_failure(sim, c, 1.0, sigma3, measure, hold_lateral, r);
  if (confined) {
    std::size_t n = 0;
    for (const auto& row : r.series) {
      const double e = std::fabs(row.lateral_stress - sigma3) / sigma3;
      r.mean_lateral_error += e;
      ++n;
      r.max_lateral_error = std::max(r.max_lateral_error, e);
      if (row.tension_cracks + row.shear_cracks == 0)
        r.max_lateral_error_uncracked = std::max(r.max_lateral_error_uncracked, e);
      if (row.stress >= r.peak_stress) break;
    }
    r.mean_lateral_error /= static_cast<double>(std::max<std::size_t>(1, n));
  }
  r.genesis = pr.sample.report.summary;
  return r;
}

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3,
                                const std::vector<double>& sigma1) {
  MohrCoulombFit f;
  least_squares(sigma3, sigma1, f.slope, f.intercept, f.r2, "Mohr-Coulomb fit");
  if (!(f.slope > 1.0))
    throw dem::InputError("Mohr-Coulomb fit: slope d sigma1 / d sigma3 = " +
                          std::to_string(f.slope) + ": must be > 1 (a positive friction angle)");
  // q = (1 + sin phi) / (1 - sin phi)  =>  sin phi = (q - 1) / (q + 1).
  const double s = (f.slope - 1.0) / (f.slope + 1.0);
  f.friction_angle = std::asin(s);
  f.cohesion = f.intercept * (1.0 - s) / (2.0 * std::cos(f.friction_angle));
  return f;
}

HoekBrownFit fit_hoek_brown(const std::vector<double>& sigma3, const std::vector<double>& sigma1) {
  std::vector<double> y(sigma1.size());
  for (std::size_t k = 0; k < sigma1.size() && k < sigma3.size(); ++k)
    y[k] = std::pow(sigma1[k] - sigma3[k], 2);
  double slope = 0, intercept = 0;
  HoekBrownFit f;
  least_squares(sigma3, y, slope, intercept, f.r2, "Hoek-Brown fit");
  if (!(intercept > 0.0))
    throw dem::InputError("Hoek-Brown fit: intercept sigma_c^2 = " + std::to_string(intercept) +
                          " Pa^2: must be > 0");
  f.sigma_c = std::sqrt(intercept);
  f.m_i = slope / f.sigma_c;
  return f;
}

std::string standard_series_csv(const std::vector<StandardTestResult>& results) {
  std::ostringstream o;
  o << "test,sigma3_MPa,t_dem_s,stress_MPa,strain,strain_circle,lateral_stress_MPa,tension_cracks,"
       "shear_cracks\n";
  for (const auto& r : results)
    for (const auto& row : r.series)
      o << fmt::format("{},{:.6g},{:.9e},{:.9g},{:.9e},{:.9e},{:.9g},{},{}\n", r.kind,
                       r.confining_stress / 1e6, row.t_dem, row.stress / 1e6, row.strain,
                       row.strain_circle, row.lateral_stress / 1e6, row.tension_cracks,
                       row.shear_cracks);
  return o.str();
}

}  // namespace creepdem::study
