// The engine parts on their own (dem/neighbour_list.hpp, walls.hpp, integrator.hpp,
// measurement.hpp), each against an independent computation: a brute-force pair search, the
// linear wall contact in closed form, the servo law, the leapfrog update of a ball under a
// constant force, the single-body stable step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "dem/integrator.hpp"
#include "dem/measurement.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/walls.hpp"

namespace creepdem::dem {
namespace {

void add_ball(Particles& p, double x, double y, double r, double density = 2600.0) {
  const double m = density * kPi * r * r * kThickness;
  for (auto* v : {&p.vx, &p.vy, &p.w, &p.theta, &p.fx, &p.fy, &p.torque, &p.damping_work, &p.ext_fx,
                  &p.ext_fy, &p.ext_torque})
    v->push_back(0.0);
  p.x.push_back(x);
  p.y.push_back(y);
  p.r.push_back(r);
  p.mass.push_back(m);
  p.inertia.push_back(0.5 * m * r * r);
  p.inv_mass.push_back(1.0 / m);
  p.inv_inertia.push_back(1.0 / (0.5 * m * r * r));
  p.fixity.push_back(0);
}

Particles random_balls(std::size_t n, double width, double height, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> ux(0.0, width), uy(0.0, height), ur(0.5e-3, 1.0e-3);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) add_ball(p, ux(gen), uy(gen), ur(gen));
  return p;
}

// Every pair i < j with centre distance below R_i + R_j + skin, sorted by (i, j); minimum image
// in x when `px` is on.
std::vector<std::pair<std::int32_t, std::int32_t>> brute_force_pairs(const Particles& p,
                                                                     double skin,
                                                                     const PeriodicX& px) {
  std::vector<std::pair<std::int32_t, std::int32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[j] - p.x[i];
      if (px.on()) dx -= px.length * std::round(dx / px.length);
      const double dy = p.y[j] - p.y[i], reach = p.r[i] + p.r[j] + skin;
      if (dx * dx + dy * dy < reach * reach)
        out.emplace_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  return out;
}

std::vector<std::pair<std::int32_t, std::int32_t>> forming_pairs(const ContactSets& sets) {
  const auto& s = std::get<0>(sets);
  std::vector<std::pair<std::int32_t, std::int32_t>> out;
  for (std::size_t k = 0; k < s.size(); ++k) out.emplace_back(s.first[k], s.second[k]);
  return out;
}

TEST(NeighbourList, CellListFindsExactlyTheBruteForcePairs) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    Particles p = random_balls(400, 0.04, 0.03, seed);
    ContactSets sets;
    NeighbourList nl;
    double dropped = 0.0;
    const PeriodicX none{};
    nl.prepare(p, none, 0.3e-3);
    nl.rebuild(p, none, sets, dropped);
    const auto expected = brute_force_pairs(p, 0.3e-3, none);
    EXPECT_GT(expected.size(), 200u);  // a dense cloud: the comparison covers many cells
    EXPECT_EQ(forming_pairs(sets), expected) << "seed " << seed;
    EXPECT_TRUE(nl.valid());
    EXPECT_EQ(nl.rebuild_count(), 1);
    EXPECT_EQ(nl.reference_x(), p.x);
  }
}

TEST(NeighbourList, PeriodicCellListFindsTheMinimumImagePairs) {
  Particles p = random_balls(400, 0.04, 0.03, 7);
  ContactSets sets;
  NeighbourList nl;
  double dropped = 0.0;
  const PeriodicX px{0.0, 0.04};
  nl.prepare(p, px, 0.3e-3);
  nl.rebuild(p, px, sets, dropped);
  const auto pairs = forming_pairs(sets);
  EXPECT_EQ(pairs, brute_force_pairs(p, 0.3e-3, px));
  std::size_t across = 0;  // pairs that touch only through the boundary
  for (const auto& [i, j] : pairs) across += std::fabs(p.x[j] - p.x[i]) > 0.02;
  EXPECT_GT(across, 0u);
}

TEST(NeighbourList, HistoryIsCarriedOverAndADroppedPairBooksItsSlipWork) {
  Particles p;
  add_ball(p, 0.0, 0.0, 1e-3);
  add_ball(p, 2.1e-3, 0.0, 1e-3);  // gap 0.1 mm < skin
  add_ball(p, 4.2e-3, 0.0, 1e-3);
  ContactSets sets;
  NeighbourList nl;
  double dropped = 0.0;
  nl.prepare(p, {}, 0.2e-3);
  nl.rebuild(p, {}, sets, dropped);
  auto& s = std::get<0>(sets);
  ASSERT_EQ(s.size(), 2u);
  s.state[0].fs = 3.0;
  s.state[0].slip_work = 0.25;
  s.state[1].fs = -2.0;
  s.state[1].slip_work = 0.5;
  p.x[2] = 10e-3;  // pair (1, 2) leaves the reach
  nl.rebuild(p, {}, sets, dropped);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s.state[0].fs, 3.0);
  EXPECT_EQ(s.state[0].slip_work, 0.25);
  EXPECT_EQ(dropped, 0.5);
  EXPECT_TRUE(nl.due(0.0, 0.15e-3, 0.0));  // 2 (d + dr) >= skin
  EXPECT_FALSE(nl.due(0.05e-3, 0.0, 0.05e-3));
  EXPECT_TRUE(nl.due(0.05e-3, 0.0, 0.16e-3));  // d + wall >= skin
}

Walls explicit_walls() {
  LinearParams lm;
  lm.normal_stiffness = 1e7;
  lm.shear_stiffness = 5e6;
  return Walls(lm, rpt::ConstantFriction{0.5});
}

TEST(Walls, OverlappingBallGetsKnTimesOverlapAndTheWallItsStress) {
  Walls walls = explicit_walls();
  Wall w;
  w.x0 = -0.01;
  w.x1 = 0.01;  // horizontal wall at y = 0, length 0.02 m
  walls.add(w);
  Particles p;
  const double r = 1e-3, overlap = 2e-6;
  add_ball(p, 0.0, r - overlap, r);  // resting on the wall from above
  double dropped = 0.0, dashpot = 0.0;
  walls.rebuild_contacts(p, 0.2e-3, dropped);
  walls.add_forces(p, 0.0, false, dashpot);
  const double fn = 1e7 * overlap;
  EXPECT_NEAR(p.fy[0], fn, 1e-12 * fn);
  EXPECT_EQ(p.fx[0], 0.0);
  EXPECT_NEAR(walls.list()[0].force_y, -fn, 1e-12 * fn);
  EXPECT_NEAR(walls.list()[0].stress, fn / (0.02 * kThickness), 1e-9 * fn / 0.02);
  EXPECT_EQ(walls.contact_count(), 1u);
  double strain = 0.0;
  walls.add_strain_energy(p, strain);
  EXPECT_NEAR(strain, 0.5 * 1e7 * overlap * overlap, 1e-9 * 0.5 * 1e7 * overlap * overlap);
}

TEST(Walls, ServoVelocityFollowsTheStressErrorAndItsSpeedLimit) {
  Walls walls = explicit_walls();
  Wall w;
  w.x0 = -0.01;
  w.x1 = 0.01;
  w.motion = WallMotion::servo;
  w.servo_dir_x = 0.0;
  w.servo_dir_y = 2.0;  // normalised by add()
  w.servo_target = 1e6;
  w.servo_gain = 0.5;
  w.servo_max_speed = 1.0;
  walls.add(w);
  Wall& s = walls.list()[0];
  EXPECT_EQ(s.servo_dir_y, 1.0);
  s.stress = 0.4e6;
  s.stiffness_sum = 2e7;
  const double dt = 1e-3;
  walls.update_servos(dt);
  // v = alpha_s A_w (target - stress) / (k_sum dt) along the servo direction.
  const double v = 0.5 * 0.02 * kThickness * 0.6e6 / (2e7 * dt);
  ASSERT_LT(v, 1.0);
  EXPECT_NEAR(s.vy, v, 1e-12 * v);
  EXPECT_EQ(s.vx, 0.0);
  s.stiffness_sum = 0.0;  // no contact: full speed towards the target
  walls.update_servos(dt);
  EXPECT_EQ(s.vy, 1.0);
  const double moved = walls.move(dt, false);
  EXPECT_EQ(moved, dt);
}

TEST(Integrator, ConstantForceGivesTheLeapfrogPositions) {
  Particles p;
  add_ball(p, 0.0, 0.0, 1e-3);
  p.ext_fx[0] = 2.0;
  p.ext_fy[0] = -1.0;
  p.ext_torque[0] = 1e-6;
  ContactSets sets;
  NeighbourList nl;
  double dropped = 0.0;
  nl.prepare(p, {}, 0.2e-3);
  nl.rebuild(p, {}, sets, dropped);
  Integrator integ;
  const double dt = 1e-6;
  integ.set_fixed(dt);
  const int n = 50;
  Integrator::Motion m;
  for (int k = 0; k < n; ++k) {
    m = integ.advance(p, nl, 0.0, false);
    integ.tick(dt);
  }
  // v_n = n a dt, x_n = a dt^2 n (n + 1) / 2 (velocity first, then position).
  const double ax = 2.0 * p.inv_mass[0], ay = -1.0 * p.inv_mass[0], al = 1e-6 * p.inv_inertia[0];
  EXPECT_NEAR(p.vx[0], n * ax * dt, 1e-12 * std::fabs(n * ax * dt));
  EXPECT_NEAR(p.x[0], ax * dt * dt * n * (n + 1) / 2.0,
              1e-12 * std::fabs(ax * dt * dt * n * (n + 1) / 2.0));
  EXPECT_NEAR(p.y[0], ay * dt * dt * n * (n + 1) / 2.0,
              1e-12 * std::fabs(ay * dt * dt * n * (n + 1) / 2.0));
  EXPECT_NEAR(p.theta[0], al * dt * dt * n * (n + 1) / 2.0,
              1e-12 * std::fabs(al * dt * dt * n * (n + 1) / 2.0));
  EXPECT_NEAR(m.max_displacement, std::hypot(p.x[0], p.y[0]), 1e-15);
  EXPECT_EQ(m.max_radius_growth, 0.0);
  EXPECT_EQ(integ.steps(), n);
  EXPECT_NEAR(integ.time(), n * dt, 1e-18);
}

TEST(Integrator, StableStepIsSafetyTimesTheSmallestSingleBodyPeriod) {
  Particles p;
  add_ball(p, 0.0, 0.0, 1e-3);
  add_ball(p, 0.01, 0.0, 2e-3);
  const std::vector<double> kt{4e7, 1e7}, kr{1.0, 1e-3};
  LinearParams lm;
  lm.normal_stiffness = 1e7;
  lm.shear_stiffness = 5e6;
  double expected = 1e300;
  for (std::size_t i = 0; i < 2; ++i) {
    expected = std::min(expected, std::sqrt(p.mass[i] / kt[i]));
    expected = std::min(expected, std::sqrt(p.inertia[i] / kr[i]));
  }
  EXPECT_NEAR(Integrator::stable_step(p, kt, kr, lm, 0.8), 0.8 * expected, 1e-12 * expected);
  // No stiffness at all: six neighbours of kn + ks on the lightest ball.
  const std::vector<double> zero(2, 0.0);
  const double six = std::sqrt(p.mass[0] / (6.0 * (1e7 + 5e6)));
  EXPECT_NEAR(Integrator::stable_step(p, zero, zero, lm, 0.8), 0.8 * six, 1e-12 * six);
  EXPECT_THROW(Integrator().set_fixed(0.0), InputError);
}

TEST(Measurement, MembersAreTheBallsInsideAndACircleAcrossThePeriodicCellIsRefused) {
  Particles p;
  add_ball(p, 0.0, 0.0, 1e-3);
  add_ball(p, 0.004, 0.0, 1e-3);
  add_ball(p, 0.006, 0.0, 1e-3);
  Measurement m;
  m.add(0.0, 0.0, 0.005, {});
  m.rebuild_members(p);
  EXPECT_EQ(m.circle(0).members, (std::vector<std::int32_t>{0, 1}));
  EXPECT_THROW(m.add(0.0, 0.0, 0.0, {}), InputError);
  EXPECT_THROW(m.add(0.001, 0.0, 0.002, PeriodicX{0.0, 0.01}), InputError);
  EXPECT_THROW(m.check_inside(PeriodicX{0.0, 0.01}), InputError);  // circle 0 reaches x < 0
}

}  // namespace
}  // namespace creepdem::dem
