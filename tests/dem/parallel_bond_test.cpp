// Linear parallel bond (dem/contact_models/parallel_bond.hpp) against the closed forms of
// Potyondy & Cundall (2004) eqs. 10-11: bond tension, shear and bending strength and the bond's
// normal and bending stiffness, first on the kernel, then inside the engine (hybrid assignment,
// crack log, checkpoint restart). Strength tolerances: one loading increment (1e-4 of the
// strength), since a bond breaks in the first update past its strength.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "test_util.hpp"

using namespace creepdem;
using namespace creepdem::dem;
using dem::test::bitwise_equal;
using dem::test::explicit_lm;
using dem::test::make_sim;

namespace {

constexpr double kR = 1e-3;  // ball radius [m]

ParallelBondParams pb_params() {
  ParallelBondParams p;
  p.effective_modulus = 10e9;
  p.stiffness_ratio = 2.0;
  p.bond_effective_modulus = 20e9;
  p.bond_stiffness_ratio = 2.5;
  p.tensile_strength = 10e6;
  p.cohesion = 20e6;
  p.friction_angle = 0.0;
  p.radius_multiplier = 0.8;
  return p;
}

// A frame with the given gap and relative shear rate; spins w1, w2.
PairMotion motion(double gap, double ds_dot, double w1, double w2) {
  PairMotion m{};
  m.frame = {1.0, 0.0, gap, kR + 0.5 * gap, kR + 0.5 * gap, 0.0, ds_dot};
  m.w1 = w1;
  m.w2 = w2;
  m.m1 = m.m2 = 1.0;
  return m;
}

const ContactStepContext kCtx{1.0, false, StressCorrosionParams{}};
const rpt::ConstantFriction kNoFriction{0.0};

struct Section {
  double rb, a, i, kn_bar, ks_bar;
};
Section section(const ParallelBondParams& p) {
  const double rb = p.radius_multiplier * kR;
  const double kn_bar = p.bond_effective_modulus / (2.0 * kR);
  return {rb, 2.0 * rb, 2.0 / 3.0 * rb * rb * rb, kn_bar, kn_bar / p.bond_stiffness_ratio};
}

}  // namespace

TEST(ParallelBond, ValidateNamesKeyValueAndConstraint) {
  ParallelBondParams p = pb_params();
  p.tensile_strength = -1.0;
  p.radius_multiplier = 0.0;
  const auto e = p.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("parallel_bond.tensile_strength = -1: must be finite and >= 0"),
            std::string::npos)
      << e[0];
  EXPECT_NE(e[1].find("parallel_bond.radius_multiplier = 0"), std::string::npos) << e[1];
  EXPECT_THROW((void)ParallelBondContact::install(p, kR, kR, 0.0, 0.5), InputError);
}

TEST(ParallelBond, NormalAndBendingStiffnessAreKnBarTimesAreaAndInertia) {
  const auto p = pb_params();
  const Section s = section(p);
  auto st = ParallelBondContact::install(p, kR, kR, 0.0, 0.5);
  // Opening by 1e-9 m (linear part open): F_n = -kn_bar A delta.
  PairResult r = ParallelBondContact::update(st, p, kNoFriction, motion(1e-9, 0.0, 0.0, 0.0), kCtx);
  EXPECT_NEAR(r.normal_force, -s.kn_bar * s.a * 1e-9, 1e-12 * s.kn_bar * s.a * 1e-9);
  EXPECT_EQ(r.moment, 0.0);
  // Relative rotation theta = 1e-7 rad (w2 dt): M on ball 2 = -kn_bar I theta.
  st = ParallelBondContact::install(p, kR, kR, 0.0, 0.5);
  r = ParallelBondContact::update(st, p, kNoFriction, motion(0.0, 0.0, 0.0, 1e-7), kCtx);
  const double kb = s.kn_bar * s.i;  // bending stiffness kn_bar I [N m/rad]
  EXPECT_NEAR(-r.moment / 1e-7, kb, 1e-12 * kb);
  EXPECT_EQ(r.breaks, 0);
  // The time-step stiffness adds the bond's kn_bar A, ks_bar A and kn_bar I.
  const BodyStiffness k = ParallelBondContact::stiffness(st);
  EXPECT_NEAR(k.rotational, kb, 1e-12 * kb);
  EXPECT_NEAR(k.translational, st.kn + st.ks + (s.kn_bar + s.ks_bar) * s.a, 1e-6);
}

TEST(ParallelBond, BreaksInTensionAtTensileStrengthTimesArea) {
  const auto p = pb_params();
  const Section s = section(p);
  auto st = ParallelBondContact::install(p, kR, kR, 0.0, 0.5);
  const double strength = p.tensile_strength * s.a;     // sigma_c_bar A
  const double h = 1e-4 * strength / (s.kn_bar * s.a);  // opening increment: 1e-4 of the strength
  double last = 0.0;
  int k = 1;
  for (; k < 20000; ++k) {
    const PairResult r =
        ParallelBondContact::update(st, p, kNoFriction, motion(k * h, 0.0, 0.0, 0.0), kCtx);
    if (r.breaks) {
      EXPECT_EQ(r.breaks, 1);  // tension bit
      EXPECT_EQ(r.normal_force, 0.0);
      break;
    }
    last = -r.normal_force;
  }
  ASSERT_LT(k, 20000);
  EXPECT_LE(last, strength);
  EXPECT_GE(last, strength * (1.0 - 1.01e-4));
  EXPECT_EQ(st.bonded, 0);
}

TEST(ParallelBond, BreaksInShearAtCohesionPlusFrictionTimesArea) {
  for (const double phi_deg : {0.0, 30.0}) {
    ParallelBondParams p = pb_params();
    p.friction_angle = phi_deg * kPi / 180.0;
    const Section s = section(p);
    auto st = ParallelBondContact::install(p, kR, kR, 0.0, 0.5);
    // Fixed compression by delta: sigma_n = kn_bar delta; the linear part carries its own
    // normal force but, frictionless, no shear.
    const double delta = 1e-8;
    const double sigma_n = s.kn_bar * delta;
    const double strength = (p.cohesion + sigma_n * std::tan(p.friction_angle)) * s.a;
    const double v = 1e-4 * strength / (s.ks_bar * s.a);  // shear increment per update (dt = 1)
    double last = 0.0;
    int k = 1;
    for (; k < 20000; ++k) {
      const PairResult r =
          ParallelBondContact::update(st, p, kNoFriction, motion(-delta, v, 0.0, 0.0), kCtx);
      if (r.breaks) {
        EXPECT_EQ(r.breaks, 1 << 4) << phi_deg;  // shear bit
        break;
      }
      last = std::fabs(r.shear_force);
    }
    ASSERT_LT(k, 20000) << phi_deg;
    EXPECT_LE(last, strength) << phi_deg;
    EXPECT_GE(last, strength * (1.0 - 1.01e-4)) << phi_deg;
  }
}

TEST(ParallelBond, BreaksInBendingWhenMomentReachesStrengthTimesIOverR) {
  const auto p = pb_params();
  const Section s = section(p);
  auto st = ParallelBondContact::install(p, kR, kR, 0.0, 0.5);
  const double m_break = p.tensile_strength * s.i / s.rb;  // |M| R_bar / I = sigma_c_bar
  const double dtheta = 1e-4 * m_break / (s.kn_bar * s.i);
  double last = 0.0;
  int k = 1;
  for (; k < 20000; ++k) {
    const PairResult r =
        ParallelBondContact::update(st, p, kNoFriction, motion(0.0, 0.0, 0.0, dtheta), kCtx);
    if (r.breaks) {
      EXPECT_EQ(r.breaks, 1);  // bending breaks in tension (sigma_max)
      EXPECT_EQ(r.moment, 0.0);
      break;
    }
    last = std::fabs(r.moment);
  }
  ASSERT_LT(k, 20000);
  EXPECT_LE(last, m_break);
  EXPECT_GE(last, m_break * (1.0 - 1.01e-4));
}

TEST(ParallelBond, EnginePairPulledApartBreaksAtStrengthAndLogsOneCrack) {
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  sim.add_particle(0.0, 0.0, kR, 2700);
  sim.add_particle(2 * kR - 1e-7, 0.0, kR, 2700);
  Rng rng(1);
  const auto counts = sim.install_bonds(BondParams{pb_params()}, 0.0, 1e-5, rng);
  ASSERT_EQ(counts.flat_joint, 1u);
  ASSERT_EQ(sim.contact_set<ParallelBondContact>().size(), 1u);
  ASSERT_EQ(sim.fj_count(), 0u);
  sim.set_fixity(0, true, true);
  sim.set_fixity(1, true, true);
  const double v = 0.02, dt = 1e-9;
  sim.set_velocity(1, v, 0.0, 0.0);
  sim.set_timestep(dt);
  double min_fn = 0.0;
  for (int k = 0; k < 200000 && sim.cracks().empty(); ++k) {
    sim.step();
    sim.for_each_contact(
        [&](const Simulation::ContactView& c) { min_fn = std::min(min_fn, c.fn); });
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  EXPECT_EQ(sim.cracks()[0].mode, CrackMode::tension);
  const Section s = section(pb_params());
  EXPECT_NEAR(sim.cracks()[0].length, 2.0 * s.rb, 1e-15);
  EXPECT_NEAR(sim.cracks()[0].x, kR, 1e-5);
  // Tension carried before the break: sigma_c_bar A within one step's opening increment.
  const double strength = pb_params().tensile_strength * s.a;
  EXPECT_LE(-min_fn, strength);
  EXPECT_GE(-min_fn, strength - s.kn_bar * s.a * v * dt * 1.01);
  // Broken and separated beyond the skin (0.2 R): the bond is deleted at a rebuild.
  sim.set_velocity(1, 1000.0, 0.0, 0.0);  // 1e-6 m per step
  sim.step(600);
  EXPECT_EQ(sim.contact_set<ParallelBondContact>().size(), 0u);
}

TEST(ParallelBond, HybridAssignmentKeepsLinearContactsBesideBonds) {
  auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
  sim.add_particle(0.0, 0.0, kR, 2700);
  sim.add_particle(2 * kR - 1e-6, 0.0, kR, 2700);         // gap -1e-6: bonded
  sim.add_particle(4 * kR - 1e-6 + 2e-6, 0.0, kR, 2700);  // gap +2e-6 to ball 1: linear
  Rng rng(1);
  const auto c = sim.install_bonds(BondParams{pb_params()}, 0.0, 5e-6, rng);
  EXPECT_EQ(c.flat_joint, 1u);
  EXPECT_EQ(c.linear, 1u);
  sim.step(1);
  EXPECT_EQ(sim.contact_set<ParallelBondContact>().size(), 1u);
  EXPECT_EQ(sim.pair_count(), 1u);  // the linear pair stays in the forming model's list
  int bonds = 0;
  sim.for_each_contact([&](const Simulation::ContactView& v) {
    bonds += v.bond;
    if (v.bond) {
      EXPECT_EQ(v.bonded, 1);
      EXPECT_FALSE(v.flat_joint);
    }
  });
  EXPECT_EQ(bonds, 1);
}

TEST(ParallelBond, CheckpointRestartContinuesBitIdentically) {
  auto build = [] {
    auto sim = make_sim(explicit_lm(1e7, 1e7), 0.5);
    sim.add_particle(0.0, 0.0, kR, 2700);
    sim.add_particle(2 * kR - 1e-7, 0.0, kR, 2700);
    sim.set_fixity(0, true, true);
    sim.set_timestep(1e-9);
    return sim;
  };
  auto a = build();
  Rng rng(1);
  (void)a.install_bonds(BondParams{pb_params()}, 0.0, 1e-5, rng);
  a.set_velocity(1, 0.01, 0.004, 3.0);  // opening, shear and bending together
  a.step(500);
  const Archive mid = a.checkpoint();
  a.step(40000);
  auto b = build();
  b.restore(mid);
  b.step(40000);
  EXPECT_EQ(a.cracks().size(), b.cracks().size());
  EXPECT_TRUE(bitwise_equal(a.particles().x, b.particles().x));
  EXPECT_TRUE(bitwise_equal(a.particles().w, b.particles().w));
  EXPECT_TRUE(bitwise_equal(a.particles().torque, b.particles().torque));
  const auto ca = a.checkpoint(), cb = b.checkpoint();
  EXPECT_EQ(ca.reals, cb.reals);
  EXPECT_EQ(ca.ints, cb.ints);
}

namespace {
// 30 x 20 parallel-bonded balls beside linear contacts (the wider gaps), stretched: more
// contacts than kParallelMin, so the loops run threaded, and bonds break.
Simulation stretched_pb_block() {
  EngineSettings s;
  s.local_damping = 0.7;
  auto sim = make_sim(explicit_lm(1e8, 5e7), 0.5, s);
  Rng rng(5, "block");
  for (int k = 0; k < 600; ++k)
    sim.add_particle((k % 30) * 2 * kR * 0.99, (k / 30) * 2 * kR * 0.99,
                     kR * rng.uniform(0.995, 1.0), 2700);
  auto p = pb_params();
  p.tensile_strength = 1e6;
  (void)sim.install_bonds(BondParams{p}, -1.2e-5, 1e-5, rng);
  for (int k = 0; k < 30; ++k) {
    sim.set_fixity(k, true, true);
    sim.set_fixity(570 + k, true, true);
    sim.set_velocity(570 + k, 0.0, 0.05, 0.0);
  }
  return sim;
}
}  // namespace

TEST(ParallelBond, BondedBlockIsThreadIndependent) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto a = stretched_pb_block();
  a.step(1500);
  omp_set_num_threads(2);
  auto b = stretched_pb_block();
  b.step(1500);
  omp_set_num_threads(saved);
  ASSERT_GT(a.contact_set<ParallelBondContact>().size(), 512u);
  ASSERT_GT(a.pair_count(), 0u);  // linear contacts beside the bonds
  ASSERT_GT(a.cracks().size(), 0u);
  ASSERT_EQ(a.cracks().size(), b.cracks().size());
  for (std::size_t k = 0; k < a.cracks().size(); ++k)
    EXPECT_EQ(a.cracks()[k].time, b.cracks()[k].time);
  const auto ca = a.checkpoint(), cb = b.checkpoint();
  EXPECT_EQ(ca.reals, cb.reals);
  EXPECT_EQ(ca.ints, cb.ints);
}
