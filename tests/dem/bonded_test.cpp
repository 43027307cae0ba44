// Engine-level checks of the bonded physics: flat joints inside the cycle, the crack log,
// and RPT friction on a linear contact (the kernels themselves are verified in tests/fj,
// tests/rpt).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "rpt/eyring.hpp"
#include "test_util.hpp"

using namespace creepdem;
using namespace creepdem::dem;
using dem::test::bitwise_equal;
using dem::test::explicit_lm;
using dem::test::make_sim;

namespace {
FlatJointParams fj_params() {
  FlatJointParams p;
  p.effective_modulus = 10e9;
  p.stiffness_ratio = 2.0;
  p.tensile_strength = 5e6;
  p.cohesion = 20e6;
  p.friction_angle = 30.0 * kPi / 180.0;
  p.num_elements = 2;
  return p;
}
}  // namespace

TEST(Bonded, FlatJointPairPulledApartBreaksInTensionAtStrengthTimesArea) {
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  const double R = 1e-3;
  sim.add_particle(0.0, 0.0, R, 2700);
  sim.add_particle(2 * R - 1e-7, 0.0, R, 2700);
  Rng rng(1);
  const auto counts = sim.install_flat_joints(fj_params(), 0.0, 1e-5, rng);
  ASSERT_EQ(counts.flat_joint, 1u);
  ASSERT_EQ(sim.fj_count(), 1u);
  // Pull ball 2 at constant speed, ball 1 held: the joint carries tension until sigma_t.
  sim.set_fixity(0, true, true);
  sim.set_fixity(1, true, true);
  sim.set_velocity(1, 0.02, 0.0, 0.0);  // 2e-11 m per cycle; breaks after ~1e-6 m
  sim.set_timestep(1e-9);
  double min_fn = 0.0;
  for (int k = 0; k < 100000 && sim.cracks().empty(); ++k) {
    sim.step();
    sim.for_each_contact(
        [&](const Simulation::ContactView& c) { min_fn = std::min(min_fn, c.fn); });
  }
  ASSERT_EQ(sim.cracks().size(), 2u);  // both elements, same cycle (uniform opening)
  EXPECT_EQ(sim.cracks()[0].mode, CrackMode::tension);
  EXPECT_EQ(sim.crack_count(CrackMode::tension), 2);
  const double area = 2.0 * R * 1.0;  // interface length 2 lambda R, t = 1 m
  // Largest tension carried before the break: sigma_t A within the opening increment (0.1 %).
  EXPECT_NEAR(-min_fn, 5e6 * area, 0.01 * 5e6 * area);
  // Position: on the line between the balls, at the contact point.
  EXPECT_NEAR(sim.cracks()[0].x, R, 1e-5);
}

TEST(Bonded, HybridAssignmentByGapAndLaterContactsAreLinear) {
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  const double R = 1e-3;
  sim.add_particle(0.0, 0.0, R, 2700);
  sim.add_particle(2 * R - 2e-5, 0.0, R, 2700);   // gap -2e-5 < g_c: flat joint
  sim.add_particle(0.0, 2 * R - 5e-6, R, 2700);   // gap -5e-6 in [g_c, g_o]: linear
  sim.add_particle(-2 * R - 1e-4, 0.0, R, 2700);  // gap 1e-4 > g_o: nothing now
  Rng rng(2);
  const auto c = sim.install_flat_joints(fj_params(), -1e-5, 5e-5, rng);
  EXPECT_EQ(c.flat_joint, 1u);
  EXPECT_EQ(c.linear, 1u);
  EXPECT_GE(c.none, 1u);
  sim.set_timestep(1e-8);
  sim.step(1);
  EXPECT_EQ(sim.fj_count(), 1u);
  EXPECT_EQ(sim.lm_active_count(), 1u);
}

namespace {
// A dense bonded block loaded to partial failure: flat joints, cracks, LM contacts and walls.
Simulation cracking_block(std::uint64_t seed) {
  EngineSettings s;
  s.local_damping = 0.7;
  auto sim = make_sim(explicit_lm(1e8, 5e7), 0.5, s);
  Rng rng(seed, "block");
  const double R = 1e-3;
  // 30 x 20 balls: more bodies and joints than kParallelMin, so the loops run threaded.
  for (int k = 0; k < 600; ++k)
    sim.add_particle((k % 30) * 2 * R * 0.99, (k / 30) * 2 * R * 0.99, R * rng.uniform(0.995, 1.0),
                     2700);
  auto p = fj_params();
  p.tensile_strength = 1e6;
  sim.install_flat_joints(p, -1e-6, 1e-5, rng);
  // Stretch the block: bottom row held, top row pulled up.
  for (int k = 0; k < 30; ++k) {
    sim.set_fixity(k, true, true);
    sim.set_fixity(570 + k, true, true);
    sim.set_velocity(570 + k, 0.0, 0.05, 0.0);
  }
  return sim;
}
}  // namespace

TEST(Bonded, CrackLogSurvivesCheckpointRestartBitIdentically) {
  auto a = cracking_block(3);
  a.step(300);
  const Archive mid = a.checkpoint();
  a.step(600);
  ASSERT_GT(a.cracks().size(), 5u);
  auto b = make_sim(explicit_lm(1e8, 5e7), 0.5, [] {
    EngineSettings s;
    s.local_damping = 0.7;
    return s;
  }());
  b.restore(mid);
  b.step(600);
  ASSERT_EQ(a.cracks().size(), b.cracks().size());
  for (std::size_t k = 0; k < a.cracks().size(); ++k) {
    EXPECT_EQ(a.cracks()[k].time, b.cracks()[k].time);
    EXPECT_EQ(a.cracks()[k].x, b.cracks()[k].x);
    EXPECT_EQ(a.cracks()[k].ball1, b.cracks()[k].ball1);
    EXPECT_EQ(a.cracks()[k].mode, b.cracks()[k].mode);
  }
  EXPECT_TRUE(bitwise_equal(a.particles().x, b.particles().x));
  EXPECT_TRUE(bitwise_equal(a.particles().w, b.particles().w));
}

TEST(Bonded, FlatJointRunIsThreadIndependent) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto a = cracking_block(4);
  a.step(900);
  omp_set_num_threads(2);
  auto b = cracking_block(4);
  b.step(900);
  omp_set_num_threads(saved);
  ASSERT_GT(a.cracks().size(), 5u);
  EXPECT_EQ(a.cracks().size(), b.cracks().size());
  EXPECT_TRUE(bitwise_equal(a.particles().x, b.particles().x));
  EXPECT_TRUE(bitwise_equal(a.particles().torque, b.particles().torque));
}

namespace {
// One LM contact under a constant normal force N and shear force tau*N: a small disk (rotation
// fixed) on a large fixed disk, so the contact normal hardly turns while it slides. Local
// damping kills the elastic transient; at steady sliding the unbalanced force is ~0, so the
// damping does not bias the speed. Returns the mean sliding speed over the second half.
double steady_slide_speed(const rpt::FrictionLaw& law, double tau, double dt) {
  EngineSettings s;
  s.local_damping = 0.7;
  Simulation sim(s, explicit_lm(1e7, 1e7), law, explicit_lm(1e7, 1e7), rpt::ConstantFriction{0.5});
  const double Rb = 0.1, r = 1e-3, N = 1.0;
  sim.add_particle(0.0, -Rb, Rb, 2700);
  sim.set_fixity(0, true, true);
  sim.add_particle(0.0, r - N / 1e7, r, 2700);
  sim.set_fixity(1, false, true);
  sim.set_external_load(1, tau * N, -N, 0.0);
  sim.set_timestep(dt);
  const auto n = static_cast<std::int64_t>(2e-3 / dt);
  sim.step(n);
  const double x1 = sim.particles().x[1], t1 = sim.time();
  sim.step(n);
  return (sim.particles().x[1] - x1) / (sim.time() - t1);
}
}  // namespace

TEST(Bonded, LinearContactSlidesAtTheEyringRateInBothForms) {
  rpt::EyringParams ep;
  ep.rate_scale = 1e6;  // time acceleration so that sliding is measurable in 4 ms of DEM time
  const rpt::EyringLaw eyring(ep);
  const double tau = 0.3;
  const double v_exact = eyring.rate_sinh(tau);  // 2 alpha0 S sinh(beta tau)
  rpt::RptVelocityParams vp;
  vp.eyring = ep;
  rpt::RptCreepParams cp;
  cp.eyring = ep;
  for (const rpt::FrictionLaw& law : {rpt::FrictionLaw{rpt::RptVelocityFriction(vp)},
                                      rpt::FrictionLaw{rpt::RptCreepSlipFriction(cp)}}) {
    for (double dt : {2e-7, 1e-7}) {
      const double v = steady_slide_speed(law, tau, dt);
      EXPECT_NEAR(v, v_exact, 0.02 * v_exact) << rpt::to_string(law) << " dt " << dt;
    }
  }
}

TEST(Bonded, StressCorrosionBreaksAHeldBondAtThePredictedTime) {
  // A bonded pair held at a fixed opening: constant element tension sigma < sigma_t0. The
  // strength decays by d s/dt = -b1 exp(b2 sigma / s) (sigma >= a s), so the bond breaks when
  // s reaches sigma, at t_f = integral from sigma to s0 of ds / (b1 exp(b2 sigma / s)).
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  const double R = 1e-3;
  sim.add_particle(0.0, 0.0, R, 2700);
  sim.add_particle(2 * R - 1e-7, 0.0, R, 2700);
  Rng rng(1);
  sim.install_flat_joints(fj_params(), 0.0, 1e-5, rng);
  sim.set_fixity(0, true, true);
  sim.set_fixity(1, true, true);
  // Opening that gives sigma = 0.6 sigma_t0: kn = E*/L per area.
  const double kn = 10e9 / (2 * R), s0 = 5e6, sigma = 0.6 * s0;
  sim.mutable_particles().x[1] += sigma / kn;
  StressCorrosionParams sc;
  sc.enabled = true;
  sc.rate = 2e8;
  sc.exponent = 4.0;
  sc.activation_ratio = 0.2;
  sim.set_stress_corrosion(sc);
  const double dt = 1e-7;
  sim.set_timestep(dt);
  for (int k = 0; k < 200000 && sim.cracks().empty(); ++k) sim.step();
  ASSERT_FALSE(sim.cracks().empty());
  double tf = 0.0;  // midpoint quadrature, 1e5 intervals
  const int n = 100000;
  for (int q = 0; q < n; ++q) {
    const double s = sigma + (s0 - sigma) * (q + 0.5) / n;
    tf += (s0 - sigma) / n / (sc.rate * std::exp(sc.exponent * sigma / s));
  }
  // The break is detected in the cycle after the strength falls below sigma: one dt late.
  EXPECT_NEAR(sim.cracks()[0].time, tf, 0.005 * tf + 2 * dt);
  EXPECT_EQ(sim.cracks()[0].mode, CrackMode::tension);
}

namespace {
// Normal force of the single ball-ball LM pair (0 when it carries none).
double pair_normal_force(const Simulation& sim) {
  double fn = 0.0;
  sim.for_each_contact([&](const Simulation::ContactView& c) {
    if (!c.flat_joint) fn = c.fn;
  });
  return fn;
}
// Moves ball 1 (fixed) along x by `dx` in `n` cycles of the fixed timestep.
void slide_ball(Simulation& sim, double dx, int n) {
  sim.set_velocity(1, dx / (n * sim.timestep()), 0.0, 0.0);
  sim.step(n);
  sim.set_velocity(1, 0.0, 0.0, 0.0);
}
}  // namespace

// A linear pair made stress-free at an overlap d0 (PFC reference gap) carries kn (d - d0) while
// d > d0 and nothing below; once the balls separate it forgets d0, and a new touch loads it from
// zero overlap. The reference survives a checkpoint. Closed form: F = kn max(0, d - d_ref).
TEST(Bonded, StressFreeLinearPairCarriesOnlyTheOverlapBeyondItsReference) {
  const double kn = 1e7, R = 1e-3, d0 = 2e-5, d = 1e-6;
  auto sim = make_sim(explicit_lm(kn, kn), 0.5);
  sim.add_particle(0.0, 0.0, R, 2700);
  sim.add_particle(2 * R - d0, 0.0, R, 2700);
  sim.set_fixity(0, true, true);
  sim.set_fixity(1, true, true);
  sim.set_timestep(1e-8);
  sim.step(1);
  const double tol = 1e-6 * kn * d0;                  // round-off of the positions
  EXPECT_NEAR(pair_normal_force(sim), kn * d0, tol);  // absolute: kn x overlap
  EXPECT_EQ(sim.make_linear_contacts_stress_free(), 1u);
  sim.step(1);
  EXPECT_NEAR(pair_normal_force(sim), 0.0, tol);
  slide_ball(sim, -d, 1000);  // press by d beyond the reference
  EXPECT_NEAR(pair_normal_force(sim), kn * d, tol);
  const Archive mid = sim.checkpoint();
  slide_ball(sim, 2 * d, 1000);  // back to d0 - d: still overlapping, but no force
  EXPECT_NEAR(pair_normal_force(sim), 0.0, tol);
  EXPECT_EQ(sim.lm_active_count(), 0u);
  slide_ball(sim, d0, 1000);      // apart (gap d): the reference is forgotten
  slide_ball(sim, -2 * d, 1000);  // touch again, overlap d from zero
  EXPECT_NEAR(pair_normal_force(sim), kn * d, tol);

  auto b = make_sim(explicit_lm(kn, kn), 0.5);
  b.restore(mid);
  EXPECT_NEAR(pair_normal_force(b), kn * d, tol);
  slide_ball(b, -d, 1000);
  EXPECT_NEAR(pair_normal_force(b), 2 * kn * d, tol);  // the reference came back with the state
}
