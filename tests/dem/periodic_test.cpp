// Periodic x (dem/periodic.hpp): a pair touching across the boundary against the same pair in
// the interior and the closed form of the linear model, momentum in a periodic cell, thread
// and restart bit-identity, and the input checks.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "test_util.hpp"

using namespace creepdem::dem;
using creepdem::dem::test::bitwise_equal;
using creepdem::dem::test::explicit_lm;
using creepdem::dem::test::make_sim;

namespace {
constexpr double kRho = 2700.0;
// Dyadic geometry: every position and branch vector below is exact in binary, so the
// boundary pair's minimum image (x_B - x_A) - L equals the interior branch bit for bit.
constexpr double kL = 0.0625;               // cell length [m]
constexpr double kR = 1.0 / 1024.0;         // radius [m]
constexpr double kDelta = 1.0 / 1048576.0;  // overlap [m]
constexpr double kKn = 1e8, kKs = 5e7;

// Ball A at xa, ball B to its left at distance 2R - delta (through the boundary when
// `across`), both with fixed translation and rotation; B slides along y at speed v.
Simulation pair(bool across, double v) {
  auto sim = make_sim(explicit_lm(kKn, kKs), 0.5);
  sim.set_periodic_x(0.0, kL);
  const double xa = across ? 1.0 / 4096.0 : 0.03125;
  const double xb = xa - (2 * kR - kDelta) + (across ? kL : 0.0);
  sim.add_particle(xa, 0.01, kR, kRho);
  sim.add_particle(xb, 0.01, kR, kRho);
  sim.set_velocity(1, 0.0, v, 0.0);
  sim.set_fixity(0, true, true);
  sim.set_fixity(1, true, true);
  sim.set_timestep(1e-7);
  return sim;
}

constexpr double kBoxPitch = 1.8e-3, kBoxWidth = 22 * kBoxPitch;

// A dense random periodic assembly between two platens, drifting in x so that balls cross
// the boundary: frictional, damped, dashpots, a servo platen and a measurement circle.
Simulation periodic_box(int n) {
  EngineSettings s;
  s.local_damping = 0.2;
  s.track_energy = true;
  LinearParams lm = explicit_lm(1e7, 5e6);
  lm.normal_damping_ratio = 0.05;
  auto sim = make_sim(lm, 0.5, s, 0.3);
  sim.set_periodic_x(0.0, kBoxWidth);
  Rng rng(11, "periodic-box");
  const double rmax = 0.9e-3, pitch = kBoxPitch, width = kBoxWidth;
  const int cols = 22;  // the grid continues through the boundary
  for (int k = 0; k < n; ++k) {
    const int cx = k % cols, cy = k / cols;
    const int id =
        sim.add_particle((cx + 0.5) * pitch, (cy + 0.5) * pitch, rng.uniform(0.85e-3, rmax), kRho);
    sim.set_velocity(id, 0.5 + 0.3 * (2 * rng.uniform() - 1), 0.3 * (2 * rng.uniform() - 1), 0.0);
  }
  const double height = (n / cols + 1) * pitch;
  Wall b;
  b.x0 = -0.01;
  b.x1 = width + 0.01;
  b.y0 = b.y1 = 0.0;
  sim.add_wall(b);
  Wall t = b;
  std::swap(t.x0, t.x1);
  t.y0 = t.y1 = height;
  t.motion = WallMotion::servo;
  t.servo_dir_y = -1;
  t.servo_target = 2e5;
  t.servo_max_speed = 0.2;
  sim.add_wall(t);
  sim.add_measurement_circle(0.5 * width, 0.5 * height, 0.01);
  return sim;
}

void expect_same_checkpoint(const Simulation& a, const Simulation& b) {
  const auto ca = a.checkpoint(), cb = b.checkpoint();
  for (const auto& [k, v] : ca.reals) EXPECT_TRUE(bitwise_equal(v, cb.real(k))) << k;
  for (const auto& [k, v] : ca.ints) EXPECT_EQ(v, cb.integer(k)) << k;
}
}  // namespace

TEST(Periodic, PairAcrossTheBoundaryHasTheClosedFormNormalForce) {
  for (bool across : {false, true}) {
    auto sim = pair(across, 0.0);
    sim.step(3);
    ASSERT_EQ(sim.pair_count(), 1u) << across;
    const auto& lm = sim.contact_set<LinearContact>();
    // Linear model (docs/physics.md 1.3): Fn = kn delta; exact here (dyadic delta, |dx| exact).
    EXPECT_EQ(lm.fn_out[0], kKn * kDelta) << across;
    // Ball 2 (B, on the left of A) is pushed to -x, ball 1 (A) to +x.
    // (n = dx / d carries the rounding of 1/d: 4 ulp.)
    EXPECT_DOUBLE_EQ(sim.particles().fx[0], kKn * kDelta) << across;
    EXPECT_DOUBLE_EQ(sim.particles().fx[1], -kKn * kDelta) << across;
    // Strain energy Fn^2 / (2 kn) (same gap through the image).
    EXPECT_NEAR(sim.energy().strain, 0.5 * kKn * kDelta * kDelta,
                1e-12 * 0.5 * kKn * kDelta * kDelta)
        << across;
  }
}

TEST(Periodic, SlidingPairAcrossTheBoundaryMatchesTheInteriorPairBitForBit) {
  auto in = pair(false, 1e-3), out = pair(true, 1e-3);
  const int n = 2000;
  in.step(n);
  out.step(n);
  const auto& a = in.contact_set<LinearContact>();
  const auto& b = out.contact_set<LinearContact>();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a.fn_out[0], b.fn_out[0]);
  EXPECT_EQ(a.fs_out[0], b.fs_out[0]);
  EXPECT_EQ(in.particles().fx[0], out.particles().fx[0]);
  EXPECT_EQ(in.particles().fy[0], out.particles().fy[0]);
  EXPECT_EQ(in.particles().torque[1], out.particles().torque[1]);
  // Closed form while sticking: Fs = ks v t (|Fs| < mu Fn here: 5e7 * 1e-3 * 2e-4 = 10 N
  // against 0.5 * 95 N); the normal turns by v t / 2R = 1e-4 rad, so 1e-6 relative.
  const double fs = kKs * 1e-3 * n * 1e-7;
  EXPECT_NEAR(std::fabs(b.fs_out[0]), fs, 1e-6 * fs);
  // The measurement circle sees the contact point (wrapped into the cell) and the
  // minimum-image branch vector: sigma_xx = Fn |L| / V, compression positive.
  auto c = pair(true, 0.0);
  c.add_measurement_circle(0.058, 0.01, 0.004);  // [0.054, 0.062] m holds the contact point
  c.step(1);
  const double V = kPi * 0.004 * 0.004 * kThickness;
  const double sxx = kKn * kDelta * (2 * kR - kDelta) / V;
  EXPECT_NEAR(c.circle_stress(0)[0], sxx, 1e-12 * sxx);
}

TEST(Periodic, MomentumConservedWhileBallsCrossTheBoundary) {
  // A dense elastic gas between frictionless platens: they push along y only, so the x
  // momentum is conserved; the balls keep colliding, also across the boundary.
  auto sim = make_sim(explicit_lm(1e7, 5e6), 0.5);
  sim.set_periodic_x(0.0, 0.021);
  Wall b;
  b.x0 = -0.005;
  b.x1 = 0.026;
  b.y0 = b.y1 = -1.2e-3;
  sim.add_wall(b);
  b.y0 = b.y1 = 20.1e-3;
  std::swap(b.x0, b.x1);
  sim.add_wall(b);
  Rng rng(3, "periodic-momentum");
  for (int k = 0; k < 100; ++k) {
    const int id =
        sim.add_particle((k % 10) * 2.1e-3, (k / 10) * 2.1e-3, rng.uniform(0.9e-3, 1.1e-3), kRho);
    sim.set_velocity(id, 1.0 + rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-100, 100));
  }
  const auto [px0, py0, s0] = test::momentum(sim.particles());
  std::size_t across = 0;
  for (int chunk = 0; chunk < 100; ++chunk) {
    sim.step(200);
    const auto& lm = sim.contact_set<LinearContact>();
    const auto& p = sim.particles();
    for (std::size_t k = 0; k < lm.size(); ++k)
      across +=
          lm.fn_out[k] != 0.0 && std::fabs(p.x[lm.second[k]] - p.x[lm.first[k]]) > 0.5 * 0.021;
  }
  const auto [px, py, s] = test::momentum(sim.particles());
  // The balls drift ~1 m/s for 20,000 x dt: many periods, wrapped at every rebuild.
  ASSERT_GT(sim.rebuild_count(), 10);
  ASSERT_GT(across, 10u);
  for (double x : sim.particles().x) {
    EXPECT_GT(x, -0.2 * 0.9e-3);  // wrapped: at most the skin outside the cell
    EXPECT_LT(x, 0.021 + 0.2 * 0.9e-3);
  }
  // Forces are exact +-F pairs across the boundary too; only summation round-off remains.
  EXPECT_NEAR(px, px0, 1e-12 * s0);
  (void)py;
  (void)py0;
}

TEST(Periodic, OneAndTwoThreadsAndARestartGiveIdenticalState) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto a = periodic_box(800);
  a.step(2000);
  const Archive mid = a.checkpoint();
  a.step(2000);
  omp_set_num_threads(2);
  auto b = periodic_box(800);
  b.step(4000);
  omp_set_num_threads(saved);
  ASSERT_GT(a.rebuild_count(), 3);
  ASSERT_GT(a.pair_count(), 600u);  // the contact loop runs threaded (kParallelMin = 512)
  expect_same_checkpoint(a, b);
  // A restored simulation takes the period from the checkpoint (never set here).
  LinearParams lm = explicit_lm(1e7, 5e6);
  lm.normal_damping_ratio = 0.05;
  EngineSettings s;
  s.local_damping = 0.2;
  s.track_energy = true;
  auto c = make_sim(lm, 0.5, s, 0.3);
  c.restore(mid);
  EXPECT_EQ(c.periodic_x().length, kBoxWidth);
  c.step(2000);
  expect_same_checkpoint(a, c);
}

TEST(Periodic, InputChecks) {
  auto sim = make_sim(explicit_lm(1e7, 5e6), 0.5);
  EXPECT_THROW(sim.set_periodic_x(0.0, -1.0), InputError);
  EXPECT_THROW(sim.set_periodic_x(NAN, 1.0), InputError);
  sim.add_particle(0.001, 0.0, 1e-3, kRho);
  sim.add_particle(0.0035, 0.0, 1e-3, kRho);
  // 2 (2 R + skin) = 2 (2 mm + 0.2 mm) = 4.4 mm > 4 mm: one pair could touch through two images.
  sim.set_periodic_x(0.0, 0.004);
  try {
    sim.step(1);
    ADD_FAILURE() << "a cell narrower than twice the contact reach was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("twice the contact reach"), std::string::npos) << e.what();
  }
  sim.set_periodic_x(0.0, 0.01);
  EXPECT_THROW(sim.add_measurement_circle(0.009, 0.0, 0.002), InputError);  // crosses x = 0.01
  EXPECT_NO_THROW(sim.step(1));
  // Old checkpoints (no period) are refused by their format name.
  Archive old = sim.checkpoint();
  old.texts["format"] = "creepdem-dem-checkpoint-2";
  auto other = make_sim(explicit_lm(1e7, 5e6), 0.5);
  try {
    other.restore(old);
    ADD_FAILURE() << "an old-format checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("creepdem-dem-checkpoint-2"), std::string::npos)
        << e.what();
  }
}

TEST(Periodic, FlatJointsAcrossTheBoundaryAreThreadIndependent) {
  auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    auto sim = periodic_box(800);
    FlatJointParams p;
    p.effective_modulus = 1e7;
    p.stiffness_ratio = 2.0;
    p.tensile_strength = 2e4;
    p.cohesion = 4e4;
    p.friction_angle = 30.0 * kPi / 180.0;
    p.num_elements = 2;
    Rng rng(5, "periodic-fj");
    // Pairs of the start grid closer than 0.1 mm are bonded (the skin is 0.17 mm).
    const auto counts = sim.install_flat_joints(p, 1e-4, 1.5e-4, rng);
    sim.step(2500);
    omp_set_num_threads(saved);
    return std::pair{std::move(sim), counts.flat_joint};
  };
  auto [a, fj] = run(1);
  auto [b, fj2] = run(2);
  ASSERT_GT(fj, 600u);  // the bond loop runs threaded
  EXPECT_EQ(fj, fj2);
  std::size_t across = 0;
  const auto& p = a.particles();
  for (std::size_t k = 0; k < a.fj_count(); ++k)
    across += std::fabs(p.x[a.fj_second()[k]] - p.x[a.fj_first()[k]]) > 0.5 * kBoxWidth;
  EXPECT_GT(across, 10u);
  EXPECT_GT(a.cracks().size(), 0u);
  for (const auto& c : a.cracks()) {  // crack positions are wrapped into the cell
    EXPECT_GE(c.x, 0.0);
    EXPECT_LT(c.x, kBoxWidth);
  }
  expect_same_checkpoint(a, b);
}
