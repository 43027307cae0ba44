// Engine verification against closed-form solutions; each tolerance is stated with its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_util.hpp"

using namespace creepdem::dem;
using creepdem::dem::test::explicit_lm;
using creepdem::dem::test::make_sim;

namespace {
constexpr double kRho = 2700.0;

struct ImpactResult {
  double duration, restitution;
};

// Two equal disks approaching head-on; duration counts the cycles with an active contact.
ImpactResult run_impact(double damping_ratio, double kn) {
  LinearParams lm = explicit_lm(kn, kn);
  lm.normal_damping_ratio = damping_ratio;
  lm.dashpot_no_tension = false;  // the closed form lets the dashpot pull at the very end
  auto sim = make_sim(lm, 0.5);
  const double R = 1e-3, v = 0.1;
  sim.add_particle(0.0, 0.0, R, kRho);
  sim.add_particle(2 * R + 1e-7, 0.0, R, kRho);
  sim.set_velocity(0, v, 0, 0);
  sim.set_velocity(1, -v, 0, 0);
  const double m = kRho * kPi * R * R, mstar = 0.5 * m;
  const double tc = kPi / std::sqrt(kn / mstar);
  sim.set_timestep(tc / 4000.0);
  int active = 0;
  bool started = false;
  for (int k = 0; k < 200000; ++k) {
    sim.step();
    if (sim.lm_active_count() > 0) {
      ++active;
      started = true;
    } else if (started)
      break;
  }
  const auto& p = sim.particles();
  return {active * sim.timestep(), (p.vx[1] - p.vx[0]) / (2 * v)};
}
}  // namespace

TEST(Verification, ElasticImpactDurationAndRestitution) {
  const double kn = 1e7, m = kRho * kPi * 1e-6;
  const auto r = run_impact(0.0, kn);
  const double tc = kPi * std::sqrt(0.5 * m / kn);  // pi sqrt(m*/kn)
  // Duration is resolved to one cycle (tc/4000): 1e-3 relative covers it.
  EXPECT_NEAR(r.duration / tc, 1.0, 1e-3);
  // Leapfrog is symplectic: the rebound speed equals the approach speed to O(dt^2).
  EXPECT_NEAR(r.restitution, 1.0, 1e-4);
}

TEST(Verification, DampedImpactRestitutionFromDampingRatio) {
  const double kn = 1e7, m = kRho * kPi * 1e-6;
  for (double beta : {0.05, 0.2, 0.5}) {
    const auto r = run_impact(beta, kn);
    const double e = std::exp(-beta * kPi / std::sqrt(1 - beta * beta));
    const double td = kPi / (std::sqrt(kn / (0.5 * m)) * std::sqrt(1 - beta * beta));
    EXPECT_NEAR(r.restitution, e, 2e-3 * e) << "beta " << beta;  // O(dt) dashpot lag
    EXPECT_NEAR(r.duration / td, 1.0, 1e-3) << "beta " << beta;
  }
}

namespace {
struct PushResult {
  double x, vx, spin, accel;  // final position, velocity, spin; mean acceleration over [t/2, t]
};
// A disk pressed on a fixed wall by N and pushed along it by T (loads applied at t = 0).
// A shear dashpot (off while slipping) removes the elastic start-up oscillation.
PushResult push_disk(double T, double N, double mu, bool rotation_fixed, double time,
                     double shear_damping) {
  const double kn = 1e7, R = 1e-3;
  LinearParams lm = explicit_lm(kn, kn);
  lm.shear_damping_ratio = shear_damping;
  auto sim = make_sim(lm, mu, {}, mu);
  Wall w;
  w.x0 = -1.0;
  w.y0 = 0.0;
  w.x1 = 1.0;
  w.y1 = 0.0;
  sim.add_wall(w);
  sim.add_particle(0.0, R - N / kn, R, kRho);  // at the equilibrium overlap
  sim.set_external_load(0, T, -N, 0.0);
  sim.set_fixity(0, false, rotation_fixed);
  sim.set_timestep(0.05 * std::sqrt(kRho * kPi * R * R / kn));
  const auto half = static_cast<std::int64_t>(0.5 * time / sim.timestep());
  sim.step(half);
  const double v1 = sim.particles().vx[0], t1 = sim.time();
  sim.step(half);
  const auto& p = sim.particles();
  return {p.x[0], p.vx[0], p.w[0], (p.vx[0] - v1) / (sim.time() - t1)};
}
}  // namespace

TEST(Verification, SlidingDiskSticksBelowMuFnAndSlipsAbove) {
  // Rotation fixed. A suddenly applied T overshoots the spring to 2T, so it sticks while
  // 2T < mu N: the displacement stays elastic, |x| <= 2T/ks.
  const double N = 1.0, mu = 0.5, m = kRho * kPi * 1e-6, ks = 1e7, t = 2e-3;
  const auto stick = push_disk(0.45 * mu * N, N, mu, true, t, 0.0);
  EXPECT_LE(std::fabs(stick.x), 2 * 0.45 * mu * N / ks * (1 + 1e-9));
  // Above mu N it slides with a = (T - mu N)/m exactly (the spring stays on the cap).
  const double T = 1.5 * mu * N;
  const auto slip = push_disk(T, N, mu, true, t, 0.0);
  EXPECT_NEAR(slip.accel, (T - mu * N) / m, 1e-9 * T / m);
}

TEST(Verification, RollingDiskThreeMuThreshold) {
  // Uniform disk (I = m R^2 / 2) pushed at its centre: rolls without slip while T <= 3 mu N,
  // accelerating at 2T/(3m); above, it slides with a = (T - mu N)/m.
  const double N = 1.0, mu = 0.2, m = kRho * kPi * 1e-6, t = 4e-3, R = 1e-3;
  const double T1 = 0.8 * 3 * mu * N;
  const auto roll = push_disk(T1, N, mu, false, t, 0.3);
  // The damped start-up leaves a residual oscillation: 0.5 % on the mean acceleration.
  EXPECT_NEAR(roll.accel, 2 * T1 / (3 * m), 0.005 * 2 * T1 / (3 * m));
  EXPECT_NEAR(-roll.spin * R, roll.vx, 0.005 * roll.vx);  // no slip: v = -w R
  const double T2 = 1.5 * 3 * mu * N;
  const auto slide = push_disk(T2, N, mu, false, t, 0.3);
  EXPECT_NEAR(slide.accel, (T2 - mu * N) / m, 1e-9 * T2 / m);
  EXPECT_GT(-slide.spin * R, 0.0);
  EXPECT_LT(-slide.spin * R, 0.9 * slide.vx);  // slipping: contact point moves
}

namespace {
double energy_drift(double safety, std::int64_t steps) {
  EngineSettings s;
  s.timestep_safety = safety;
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.0, s);
  test::add_random_box(sim, 150, 0.03, 0.03, 0.6e-3, 0.9e-3, 11, 0.5);
  sim.step(1);
  const auto e0 = sim.energy();
  const double E0 = e0.kinetic + e0.strain;
  double worst = 0.0;
  for (std::int64_t k = 0; k < steps; k += 100) {
    sim.step(100);
    const auto e = sim.energy();
    worst = std::max(worst, std::fabs(e.kinetic + e.strain - E0) / E0);
  }
  return worst;
}
}  // namespace

TEST(Verification, UndampedAssemblyConservesEnergyAndDriftShrinksWithTimestep) {
  // Frictionless, undamped, fixed walls: Ek + Es is conserved by the exact dynamics. Leapfrog
  // is second order; its error here comes from contact onsets (a force with a kink), so
  // halving dt must cut the worst deviation by well over 2 (measured ~4.8).
  const double d1 = energy_drift(0.4, 100000);
  const double d2 = energy_drift(0.2, 200000);  // same physical time, half the step
  std::printf("energy drift over 1e5 steps: safety 0.4 -> %.3e, safety 0.2 (2e5 steps) -> %.3e\n",
              d1, d2);
  RecordProperty("drift_safety_0_4", std::to_string(d1));
  RecordProperty("drift_safety_0_2", std::to_string(d2));
  EXPECT_LT(d1, 2e-2);
  EXPECT_LT(d2, 0.4 * d1);
}

TEST(Verification, LinearMomentumConservedToRoundOff) {
  auto sim = make_sim(explicit_lm(1e7, 5e6), 0.5);
  Rng rng(3, "momentum");
  for (int k = 0; k < 100; ++k) {
    const int id =
        sim.add_particle((k % 10) * 2.1e-3, (k / 10) * 2.1e-3, rng.uniform(0.9e-3, 1.1e-3), kRho);
    sim.set_velocity(id, rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-100, 100));
  }
  const auto [px0, py0, s0] = test::momentum(sim.particles());
  sim.step(20000);
  const auto [px, py, s] = test::momentum(sim.particles());
  ASSERT_GT(sim.rebuild_count(), 1);
  // Forces are applied as exact +-F pairs; only summation round-off remains (~1e-16 per op).
  EXPECT_NEAR(px, px0, 1e-12 * s0);
  EXPECT_NEAR(py, py0, 1e-12 * s0);
}

TEST(Verification, ServoWallHoldsTargetStress) {
  EngineSettings s;
  s.local_damping = 0.7;
  auto sim = make_sim(explicit_lm(1e8, 1e8), 0.5, s);
  const double R = 1e-3, width = 20 * 2 * R, target = 1e6;
  Rng rng(5, "servo");
  for (int k = 0; k < 200; ++k)
    sim.add_particle(R + (k % 20) * 2 * R, R + (k / 20) * 2 * R + 1e-5, R * rng.uniform(0.95, 1.0),
                     kRho);
  Wall w;
  w.x0 = 0;
  w.y0 = 0;
  w.x1 = width;
  w.y1 = 0;
  sim.add_wall(w);
  w.x0 = width;
  w.y0 = 0;
  w.x1 = width;
  w.y1 = 0.05;
  sim.add_wall(w);
  w.x0 = 0;
  w.y0 = 0.05;
  w.x1 = 0;
  w.y1 = 0;
  sim.add_wall(w);
  Wall top;
  top.x0 = 0;
  top.y0 = 20 * R + 2e-4;
  top.x1 = width;
  top.y1 = top.y0;
  top.motion = WallMotion::servo;
  top.servo_dir_x = 0;
  top.servo_dir_y = -1;
  top.servo_target = target;
  top.servo_gain = 0.5;
  top.servo_max_speed = 0.05;
  const int t = sim.add_wall(top);
  sim.step(60000);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step(50);
    worst = std::max(worst, std::fabs(sim.walls()[t].stress - target) / target);
  }
  EXPECT_LT(worst, 0.01);
}

TEST(Verification, MeasurementCircleReturnsImposedAffineStrainRate) {
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  const double L00 = 1e-3, L01 = 2e-4, L10 = 5e-4, L11 = -3e-3;
  for (int k = 0; k < 400; ++k) {
    const double x = (k % 20) * 3e-3, y = (k / 20) * 3e-3;  // 3 mm apart: no contacts
    const int id = sim.add_particle(x, y, 1e-3, kRho);
    sim.set_velocity(id, 0.01 + L00 * x + L01 * y, -0.02 + L10 * x + L11 * y, 0.0);
  }
  const auto c = sim.add_measurement_circle(0.03, 0.03, 0.02);
  const double dt = 1e-9;
  sim.set_timestep(dt);
  sim.step(1);
  const auto& m = sim.circle(c);
  ASSERT_GT(m.members.size(), 100u);
  // Exact for an affine field, except that the positions moved by v dt before the fit:
  // relative error |L| dt = 3e-12; tolerance 1e-10 relative.
  EXPECT_NEAR(m.strain_rate[0], -L00, 1e-10 * std::fabs(L00));
  EXPECT_NEAR(m.strain_rate[1], -L11, 1e-10 * std::fabs(L11));
  EXPECT_NEAR(m.strain_rate[2], -0.5 * (L01 + L10), 1e-10 * std::fabs(L01 + L10));
  EXPECT_NEAR(m.strain[1], -L11 * dt, 1e-10 * std::fabs(L11) * dt);
}

TEST(Verification, MeasurementCircleStressOfUniformSquareLattice) {
  // Square lattice of equal disks, overlap delta in x and y: every contact carries
  // Fn = kn delta, and the average stress is Fn / a (a = 2R - delta, t = 1 m) in xx and yy.
  const double kn = 1e8, R = 1e-3, delta = 1e-6, a = 2 * R - delta;
  auto sim = make_sim(explicit_lm(kn, kn), 0.5);
  const int n = 60;
  for (int k = 0; k < n * n; ++k) sim.add_particle((k % n) * a, (k / n) * a, R, kRho);
  const auto c = sim.add_measurement_circle(0.5 * (n - 1) * a, 0.5 * (n - 1) * a, 20 * a);
  sim.set_timestep(1e-9);
  sim.step(1);
  const auto s = sim.circle_stress(c);
  const double exact = kn * delta / a;
  // Contacts counted by whether their point lies inside: boundary sampling error ~ 2a/Rc.
  EXPECT_NEAR(s[0], exact, 0.05 * exact);
  EXPECT_NEAR(s[1], exact, 0.05 * exact);
  EXPECT_NEAR(s[2], 0.0, 1e-6 * exact);
}

// Bonded triangular lattice of equal disks under an affine strain: the closed-form elastic
// constants of a lattice with normal and shear springs. Why: it pins the chain from E* to the
// macroscopic modulus (deformability method, FJ area, stress measure) on a packing whose answer
// is known, so the E/E* of random packings (docs/creep_test.md) is a property of the network,
// not of the contact law. Derivation: per node area A0 = (sqrt3/2) d^2 and three bonds per node;
// the strain energy (1/A0) sum_3 [Kn d^2 (n.e.n)^2 + Ks d^2 (t.e.n)^2]/2 gives
//   C11 = (sqrt3/4)(3 Kn + Ks)/t,   C12 = (sqrt3/4)(Kn - Ks)/t,
// with Kn = E* 2R t/(2R) = E* t (A = 2 R_fj t, L = 2R, lambda = 1) and Ks = Kn/kappa*. For
// kappa* = 1.8 this is a uniaxial-stress modulus E = C11 - C12^2/C11 = 1.516 E*.
namespace {
// Triangular lattice of equal touching disks (spacing 2R), every pair a bonded flat joint that
// cannot break; ball (skip_col, skip_row) is left out when given. Returns the FJ count.
struct LatticeStrength {
  double tensile = 1e12, cohesion = 1e12, friction_angle = 0.5;  // default: elastic, nothing breaks
};
std::size_t add_bonded_lattice(Simulation& sim, int nx, int ny, double R, double Estar,
                               double kappa, int skip_col = -1, int skip_row = -1,
                               LatticeStrength strength = {}) {
  const double d = 2 * R;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c)
      if (c != skip_col || r != skip_row)
        sim.add_particle((c + 0.5 * (r % 2)) * d, r * d * std::sqrt(3.0) / 2, R, kRho);
  FlatJointParams fp;
  fp.effective_modulus = Estar;
  fp.stiffness_ratio = kappa;
  fp.tensile_strength = strength.tensile;
  fp.cohesion = strength.cohesion;
  fp.friction_angle = strength.friction_angle;
  fp.num_elements = 2;
  Rng rng(1, "lattice");
  const double gi = 1e-9 * R;  // the lattice pairs touch (gap ~ round-off)
  return sim.install_flat_joints(fp, gi, gi, rng).flat_joint;
}
}  // namespace

TEST(Verification, BondedTriangularLatticeElasticConstants) {
  const double R = 1e-3, d = 2 * R, Estar = 30e9, kappa = 1.8;
  auto sim = make_sim(explicit_lm(1e8, 1e8), 0.5);
  const int nx = 30, ny = 30;
  ASSERT_EQ(add_bonded_lattice(sim, nx, ny, R, Estar, kappa),
            static_cast<std::size_t>(3 * nx * ny - 2 * nx - 2 * ny + 1))
      << "every lattice bond";
  std::vector<std::int32_t> interior;  // balls 3 rows/columns away from the edge
  for (int r = 3; r < ny - 3; ++r)
    for (int c = 3; c < nx - 3; ++c) interior.push_back(r * nx + c);
  const double dt = 1e-9, e = 1e-7;  // compressive strain along x, tiny so geometry stays linear
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(sim.particles().size()); ++i)
    sim.set_velocity(i, -e / dt * sim.particles().x[i], 0.0, 0.0);
  sim.set_timestep(dt);
  sim.step(1);  // forces are zero before the step, so the move is exactly x -> (1 - e) x
  // Stress from the six bonds of each interior ball: sigma = (1/(2 A0)) sum F (x) l (every bond
  // is shared by two nodes); exact for an affine field, no boundary sampling.
  std::vector<char> in(sim.particles().size(), 0);
  for (auto i : interior) in[i] = 1;
  const auto& p = sim.particles();
  double sxx = 0, syy = 0, sxy = 0;
  sim.for_each_contact([&](const Simulation::ContactView& v) {
    const double w = 0.5 * (in[v.i] + in[v.j]);
    if (w == 0) return;
    const double dx = p.x[v.j] - p.x[v.i], dy = p.y[v.j] - p.y[v.i], l = std::hypot(dx, dy);
    const double nxv = dx / l, nyv = dy / l;
    const double Fx = v.fn * nxv - v.fs * nyv, Fy = v.fn * nyv + v.fs * nxv;
    sxx += w * Fx * dx;
    syy += w * Fy * dy;
    sxy += w * 0.5 * (Fx * dy + Fy * dx);
  });
  const double A = interior.size() * std::sqrt(3.0) / 2 * d * d;  // t = 1 m
  sxx /= A;
  syy /= A;
  sxy /= A;
  const double Kn = Estar, Ks = Estar / kappa;
  const double C11 = std::sqrt(3.0) / 4 * (3 * Kn + Ks), C12 = std::sqrt(3.0) / 4 * (Kn - Ks);
  // Tolerance 1e-5: the strain is 1e-7, so geometric nonlinearity is ~1e-7 relative; the rest
  // is round-off of the 1e-9 R gaps at installation.
  EXPECT_NEAR(sxx / e, C11, 1e-5 * C11);
  EXPECT_NEAR(syy / e, C12, 1e-5 * C11);
  EXPECT_NEAR(sxy / e, 0.0, 1e-5 * C11);
  const double E = C11 - C12 * C12 / C11;
  EXPECT_NEAR(E / Estar, 1.516, 1e-3);  // the number quoted in docs/creep_test.md
}

// Strength of the bonded lattice in uniaxial strain, x -> (1 - e) x with every ball moved
// affinely and not rotating. Why: it checks the chain from the kinematics to the element
// strength rule in a multi-bond setting, where the specimen-level strength of the random
// packings (docs/creep_test.md, sessions 6 and 9) comes from. Closed form: a bond along
// n = (cos a, sin a) of length d sees the normal strain -e cos^2 a and the shear displacement
// e d cos a sin a, so its elements carry the compressive stress sigma_c = E* e cos^2 a and the
// shear stress tau = (E*/kappa*) e |cos a sin a| (kn = E*/d per area, ks = kn/kappa*). The
// horizontal bonds (a = 0) carry no shear and cannot fail in compression; the +-60 deg bonds fail
// in shear when tau = c + sigma_c tan(phi):
//   e* = c / (E* (sqrt3/(4 kappa*) - tan(phi)/4)).
TEST(Verification, BondedTriangularLatticeFailsInShearAtTheClosedFormStrain) {
  const double R = 1e-3, Estar = 30e9, kappa = 1.8, c = 1e6;
  for (const double phi : {0.0, 30.0 * kPi / 180.0}) {
    auto sim = make_sim(explicit_lm(1e8, 1e8), 0.5);
    const int nx = 12, ny = 12;
    LatticeStrength st;  // tensile strength stays out of reach (the default)
    st.cohesion = c;
    st.friction_angle = phi;
    const std::size_t bonds = add_bonded_lattice(sim, nx, ny, R, Estar, kappa, -1, -1, st);
    const double e_star = c / (Estar * (std::sqrt(3.0) / (4 * kappa) - std::tan(phi) / 4));
    const double dt = 1e-9, rate = e_star / (2e4 * dt);  // 2e4 steps to e*
    const auto n = static_cast<std::int32_t>(sim.particles().size());
    for (std::int32_t i = 0; i < n; ++i) {
      sim.set_fixity(i, true, true);
      sim.set_velocity(i, -rate * sim.particles().x[i], 0.0, 0.0);
    }
    sim.set_timestep(dt);
    std::int64_t k = 0;
    while (sim.cracks().empty() && k < 40000) {
      sim.step();
      ++k;
    }
    ASSERT_FALSE(sim.cracks().empty()) << "phi " << phi;
    // The forces of step k see the positions after k - 1 moves.
    const double e_break = rate * dt * static_cast<double>(k - 1);
    // Tolerance 1e-3: the step is 5e-5 of e*, and the geometry changes by e* ~ 1e-4 relative.
    EXPECT_NEAR(e_break / e_star, 1.0, 1e-3) << "phi " << phi;
    // Every inclined bond breaks in that step, both elements, in shear; no horizontal one.
    const std::size_t horizontal = static_cast<std::size_t>(ny * (nx - 1));
    EXPECT_EQ(sim.cracks().size(), 2 * (bonds - horizontal)) << "phi " << phi;
    EXPECT_EQ(sim.crack_count(CrackMode::shear),
              static_cast<std::int64_t>(2 * (bonds - horizontal)));
    std::printf("lattice shear failure, phi %.0f deg: e = %.6e, closed form %.6e\n",
                phi * 180 / kPi, e_break, e_star);
  }
}

// A floater (no contact) inside the circle must not bias the strain rate of the solid around
// it. Why: local damping needs a force, so a floater keeps its speed; in a sample1 hold one
// such ball made the circle strain drift at 2.6e-4 /s with nothing creeping.
TEST(Verification, MeasurementCircleIgnoresAFloaterInItsPore) {
  const double R = 1e-3, d = 2 * R;
  const int nx = 20, ny = 20, hole_c = 10, hole_r = 10;
  auto sim = make_sim(explicit_lm(1e8, 1e8), 0.5);
  add_bonded_lattice(sim, nx, ny, R, 30e9, 1.8, hole_c, hole_r);
  const double hx = (hole_c + 0.5 * (hole_r % 2)) * d, hy = hole_r * d * std::sqrt(3.0) / 2;
  const std::int32_t floater = sim.add_particle(hx, hy, 0.5 * R, kRho);  // free in the hole
  const double L00 = -2e-3, L11 = 1e-3;  // affine field of the lattice [1/s]
  const auto& p = sim.particles();
  for (std::int32_t i = 0; i < floater; ++i)
    sim.set_velocity(i, L00 * (p.x[i] - hx), L11 * (p.y[i] - hy), 0.0);
  sim.set_velocity(floater, 0.05, -0.03, 0.0);  // fast, as a floater bouncing in its cage
  const auto c = sim.add_measurement_circle(hx, hy, 8 * R);
  sim.set_timestep(1e-10);
  sim.step(1);
  const auto& m = sim.circle(c);
  ASSERT_GT(m.members.size(), 40u);
  // Exact for the affine skeleton up to |L| dt ~ 1e-13 relative motion; tolerance 1e-8
  // relative. With the floater in the fit the yy rate read -8.9e-3 /s instead of -1e-3 /s.
  EXPECT_NEAR(m.strain_rate[0], -L00, 1e-8 * std::fabs(L00));
  EXPECT_NEAR(m.strain_rate[1], -L11, 1e-8 * std::fabs(L11));
  EXPECT_NEAR(m.strain_rate[2], 0.0, 1e-8 * std::fabs(L00));
}
