// Engine properties: restart equivalence and thread independence, both bitwise.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "test_util.hpp"

using namespace creepdem::dem;
using creepdem::dem::test::bitwise_equal;
using creepdem::dem::test::explicit_lm;
using creepdem::dem::test::make_sim;

namespace {
EngineSettings busy_settings() {
  EngineSettings s;
  s.local_damping = 0.3;
  s.track_energy = true;
  return s;
}

// Frictional, damped, dashpots, a servo wall and a measurement circle: every state path.
Simulation busy_sim() {
  LinearParams lm = explicit_lm(1e7, 5e6);
  lm.normal_damping_ratio = 0.05;
  lm.shear_damping_ratio = 0.05;
  auto sim = make_sim(lm, 0.5, busy_settings(), 0.3);
  // 800 balls: enough pairs and bodies that every loop runs threaded (kParallelMin = 512).
  test::add_random_box(sim, 800, 0.08, 0.06, 0.6e-3, 0.9e-3, 9, 0.3);
  Wall top;
  top.x0 = 0;
  top.y0 = 0.045;
  top.x1 = 0.08;
  top.y1 = 0.045;
  top.motion = WallMotion::servo;
  top.servo_dir_y = -1;
  top.servo_target = 1e5;
  top.servo_max_speed = 0.2;
  sim.add_wall(top);
  sim.add_measurement_circle(0.04, 0.02, 0.01);
  return sim;
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  EXPECT_TRUE(bitwise_equal(p.x, q.x));
  EXPECT_TRUE(bitwise_equal(p.y, q.y));
  EXPECT_TRUE(bitwise_equal(p.vx, q.vx));
  EXPECT_TRUE(bitwise_equal(p.vy, q.vy));
  EXPECT_TRUE(bitwise_equal(p.w, q.w));
  EXPECT_TRUE(bitwise_equal(p.fx, q.fx));
  EXPECT_TRUE(bitwise_equal(p.torque, q.torque));
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.walls().back().y0, b.walls().back().y0);
  EXPECT_EQ(a.circle(0).strain[1], b.circle(0).strain[1]);
  EXPECT_EQ(a.energy().slip, b.energy().slip);
  EXPECT_EQ(a.energy().damping, b.energy().damping);
  // Whole checkpoints equal, key by key.
  const auto ca = a.checkpoint(), cb = b.checkpoint();
  for (const auto& [k, v] : ca.reals) EXPECT_TRUE(bitwise_equal(v, cb.real(k))) << k;
  for (const auto& [k, v] : ca.ints) EXPECT_EQ(v, cb.integer(k)) << k;
}
}  // namespace

TEST(Property, RestartContinuesBitIdentically) {
  auto a = busy_sim();
  a.step(4000);
  const Archive mid = a.checkpoint();
  a.step(4000);
  ASSERT_GT(a.rebuild_count(), 3);

  auto b = make_sim(
      [] {
        LinearParams lm = explicit_lm(1e7, 5e6);
        lm.normal_damping_ratio = 0.05;
        lm.shear_damping_ratio = 0.05;
        return lm;
      }(),
      0.5, busy_settings(), 0.3);
  b.restore(mid);
  b.step(4000);
  expect_same_state(a, b);
}

TEST(Property, RestoreRejectsOtherSettings) {
  auto a = busy_sim();
  a.step(10);
  auto b = make_sim(explicit_lm(1e7, 5e6), 0.5, busy_settings(), 0.3);
  EXPECT_THROW(b.restore(a.checkpoint()), InputError);
}

TEST(Property, OneAndTwoThreadsGiveIdenticalState) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto a = busy_sim();
  a.step(6000);
  omp_set_num_threads(2);
  auto b = busy_sim();
  b.step(6000);
  omp_set_num_threads(saved);
  expect_same_state(a, b);
}

TEST(Property, EnergyBalanceWithFrictionDampingAndMovingWall) {
  // Ek + Es + dissipation - boundary work stays at its initial value (the energy the balls
  // started with); slip work is estimated per step, so allow 2 % of the energy involved.
  auto sim = busy_sim();
  sim.step(1);
  const double e0 = sim.energy().balance_error();
  sim.step(8000);
  const auto e = sim.energy();
  const double scale =
      e.kinetic + e.strain + e.slip + e.damping + e.dashpot + std::fabs(e.boundary_work);
  EXPECT_GT(e.slip, 0.0);
  EXPECT_GT(e.damping, 0.0);
  EXPECT_GT(e.dashpot, 0.0);
  EXPECT_NEAR(e.balance_error(), e0, 0.02 * scale);
}

// A test started on a prepared specimen counts time and work from its own start: after
// restart_clock_and_work the clock and every accumulated work term read 0, the stored energy
// (kinetic, strain) is unchanged, the energy balance still holds from the new origin, and the
// motion continues bit for bit as in an untouched copy (the clock does not enter the dynamics).
TEST(Property, RestartingTheClockAndWorkLeavesTheMotionUnchanged) {
  auto a = busy_sim();
  a.step(4000);
  auto b = busy_sim();
  b.step(4000);
  const Energy before = b.energy();
  ASSERT_GT(before.damping, 0.0);
  ASSERT_GT(before.slip, 0.0);
  ASSERT_GT(b.time(), 0.0);
  b.restart_clock_and_work();
  const Energy e0 = b.energy();
  EXPECT_EQ(b.time(), 0.0);
  EXPECT_EQ(e0.damping, 0.0);
  EXPECT_EQ(e0.slip, 0.0);
  EXPECT_EQ(e0.dashpot, 0.0);
  EXPECT_EQ(e0.boundary_work, 0.0);
  EXPECT_EQ(e0.kinetic, before.kinetic);
  EXPECT_EQ(e0.strain, before.strain);
  const double t_a = a.time();
  a.step(4000);
  b.step(4000);
  const auto& p = a.particles();
  const auto& q = b.particles();
  EXPECT_TRUE(bitwise_equal(p.x, q.x));
  EXPECT_TRUE(bitwise_equal(p.vy, q.vy));
  EXPECT_TRUE(bitwise_equal(p.w, q.w));
  EXPECT_EQ(a.walls().back().y0, b.walls().back().y0);
  EXPECT_NEAR(b.time(), a.time() - t_a, 1e-12 * a.time());
  const Energy ea = a.energy(), eb = b.energy();
  EXPECT_NEAR(eb.damping, ea.damping - before.damping, 1e-9 * ea.damping);
  EXPECT_NEAR(eb.boundary_work, ea.boundary_work - before.boundary_work,
              1e-9 * std::fabs(ea.boundary_work));
  const double scale =
      eb.kinetic + eb.strain + eb.slip + eb.damping + eb.dashpot + std::fabs(eb.boundary_work);
  EXPECT_NEAR(eb.balance_error(), e0.balance_error(), 0.02 * scale);
}

// Renumbering a history-free packing (what genesis does before bonding) changes only the order
// of the floating-point sums: after 300 cycles every ball is where its old number's twin is,
// to round-off. Packings with history are refused.
TEST(Property, PermutedFrictionlessPackingEvolvesTheSame) {
  auto make = [] {
    auto sim = make_sim(explicit_lm(1e7, 5e6), 0.0, busy_settings(), 0.0);
    test::add_random_box(sim, 800, 0.08, 0.06, 0.6e-3, 0.9e-3, 9, 0.3);
    sim.set_timestep(2e-6);
    sim.step(500);  // balls have met (0.3 m/s over 1 ms) when it is renumbered
    return sim;
  };
  Simulation a = make(), b = make();
  const std::size_t n = a.particles().size();
  std::vector<std::int32_t> order(n);
  for (std::size_t q = 0; q < n; ++q)
    order[q] = static_cast<std::int32_t>((q * 7919) % n);  // 7919 prime, n = 800
  ASSERT_GT(a.lm_active_count(), 0u);
  b.permute_particles(order);
  a.step(300);
  b.step(300);
  double worst = 0.0, scale = 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const auto o = static_cast<std::size_t>(order[q]);
    worst = std::max({worst, std::fabs(b.particles().x[q] - a.particles().x[o]),
                      std::fabs(b.particles().y[q] - a.particles().y[o])});
    scale = std::max(scale, std::hypot(a.particles().vx[o], a.particles().vy[o]) * a.time());
    EXPECT_EQ(b.particles().r[q], a.particles().r[o]);
  }
  EXPECT_GT(scale, 1e-6);         // the balls did move
  EXPECT_LT(worst, 1e-9 * 0.08);  // positions agree to ~1e-9 of the box
  EXPECT_NEAR(b.energy().kinetic, a.energy().kinetic, 1e-9 * a.energy().kinetic + 1e-30);

  std::vector<std::int32_t> bad = order;
  bad[0] = bad[1];
  EXPECT_THROW(b.permute_particles(bad), InputError);
  auto frictional = make_sim(explicit_lm(1e7, 5e6), 0.5, busy_settings(), 0.0);
  test::add_random_box(frictional, 800, 0.08, 0.06, 0.6e-3, 0.9e-3, 9, 0.3);
  frictional.set_timestep(2e-6);
  frictional.step(500);
  EXPECT_THROW(frictional.permute_particles(order), InputError);  // shear springs loaded
}
