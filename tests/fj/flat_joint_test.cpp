// Flat-joint contact model against closed forms (docs/flat_joint.md; Potyondy 2012,
// docs/physics.md section 2).
#include "dem/contact_models/flat_joint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <numbers>
#include <stdexcept>

#include "rpt/friction.hpp"

// Counts heap allocations so the no-allocation promise of update_flat_joint is checked.
namespace {
std::size_t g_allocations = 0;
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace creepdem::dem {
namespace {

constexpr double kR = 1e-3;  // ball radius [m]

FlatJointParams rock(int nr) {
  FlatJointParams p;
  p.effective_modulus = 10e9;
  p.stiffness_ratio = 2.0;
  p.tensile_strength = 5e6;
  p.cohesion = 20e6;
  p.friction_angle = 30.0 * std::numbers::pi / 180.0;
  p.radius_multiplier = 1.0;
  p.num_elements = nr;
  p.bonded_fraction = 1.0;
  p.gapped_fraction = 0.0;
  p.initial_gap = 0.0;
  return p;
}

FlatJointState bonded_joint(int nr, double gap0 = 0.0) {
  return install_flat_joint(rock(nr), kR, kR, gap0, false, 0.5);
}

FlatJointState slit_joint(int nr, double gap0 = 0.0) {
  FlatJointParams p = rock(nr);
  p.bonded_fraction = 0.0;
  return install_flat_joint(p, kR, kR, gap0, false, 0.5);
}

FlatJointKinematics at(double gap, double d_shear = 0.0, double d_bend = 0.0) {
  return {gap, d_shear, d_bend, 0.0, 1e-8};
}

std::uint8_t all_bits(int nr) { return static_cast<std::uint8_t>((1u << nr) - 1u); }

const rpt::ConstantFriction kMu{0.5};

// Pulled apart in small prescribed opening steps, every element breaks in tension at
// sigma_t*A (docs/physics.md eq. 2.5-1); the largest tension carried is within 1 % of it.
TEST(FlatJoint, BondedPairBreaksInTensionAtTensileStrengthTimesArea) {
  for (int nr = 1; nr <= kMaxFlatJointElements; ++nr) {
    const double g0 = 2e-7;  // non-zero installation gap: the reference gap must be honoured
    FlatJointState s = bonded_joint(nr, g0);
    const double area = 2.0 * kR;                        // A = 2 R_fj t
    const double expected = s.tensile_strength * area;   // 1e4 N
    const double du = 1e-3 * s.tensile_strength / s.kn;  // 0.1 % of the break opening
    double peak_tension = 0.0;
    bool broke = false;
    for (int i = 1; i <= 2000 && !broke; ++i) {
      const FlatJointResult r = update_flat_joint(s, kMu, at(g0 + i * du));
      if (r.tension_breaks != 0) {
        EXPECT_EQ(r.tension_breaks, all_bits(nr)) << "uniform opening breaks every element";
        EXPECT_EQ(r.shear_breaks, 0);
        EXPECT_EQ(r.normal_force, 0.0) << "broken and open: no tension";
        broke = true;
      } else {
        peak_tension = std::max(peak_tension, -r.normal_force);
      }
    }
    ASSERT_TRUE(broke) << "nr=" << nr;
    EXPECT_NEAR(peak_tension, expected, 0.01 * expected) << "nr=" << nr;
    EXPECT_EQ(count_bonded_elements(s), 0);
  }
}

// Sheared under a fixed compressive stress the bond breaks in shear at (c + sigma tan phi) A
// (docs/physics.md eq. 2.5-2), then slides at the Coulomb limit |Fs_e| = mu F_e.
TEST(FlatJoint, BondedPairBreaksInShearAtCoulombStrengthThenSlides) {
  for (int nr = 1; nr <= kMaxFlatJointElements; ++nr) {
    FlatJointState s = bonded_joint(nr);
    const double sigma_n = 10e6;  // compressive normal stress [Pa]
    const double gap = -sigma_n / s.kn;
    const double area = 2.0 * kR;
    const double tau_c = s.cohesion + sigma_n * s.tan_friction_angle;
    const double expected = tau_c * area;
    const double ds = 1e-3 * tau_c / s.ks;
    double peak = 0.0;
    bool broke = false;
    for (int i = 0; i <= 2000 && !broke; ++i) {
      const FlatJointResult r = update_flat_joint(s, kMu, at(gap, i == 0 ? 0.0 : ds));
      EXPECT_NEAR(r.normal_force, sigma_n * area, 1e-9 * sigma_n * area);
      if (r.shear_breaks != 0) {
        EXPECT_EQ(r.shear_breaks, all_bits(nr)) << "uniform shear breaks every element";
        EXPECT_EQ(r.tension_breaks, 0);
        broke = true;
      } else {
        EXPECT_LE(r.shear_force, 0.0) << "positive d_shear gives a negative force on ball 2";
        peak = std::max(peak, std::abs(r.shear_force));
      }
    }
    ASSERT_TRUE(broke) << "nr=" << nr;
    EXPECT_NEAR(peak, expected, 0.01 * expected) << "nr=" << nr;

    // Keep shearing: every element is at its friction limit and reports sliding.
    for (int i = 0; i < 50; ++i) {
      const FlatJointResult r = update_flat_joint(s, kMu, at(gap, ds));
      EXPECT_EQ(r.slipping, all_bits(nr));
      EXPECT_NEAR(r.shear_force, -kMu.mu * r.normal_force, 1e-9 * r.normal_force);
      for (int e = 0; e < nr; ++e) {
        const double fe = element_load(s, e, gap).normal_force;
        EXPECT_LE(std::abs(s.shear_force[e]), kMu.mu * fe * (1.0 + 1e-12));
        EXPECT_NEAR(s.shear_force[e], -kMu.mu * fe, 1e-9 * fe);
      }
    }
  }
}

// The shear increment of the breaking step is applied exactly once (docs/physics.md 2.5).
TEST(FlatJoint, ShearIncrementAppliedOnceInTheBreakingStep) {
  FlatJointState s = bonded_joint(2);
  const double sigma_n = 10e6;
  const double gap = -sigma_n / s.kn;
  const double kse = s.ks * element_area(s);
  const rpt::ConstantFriction no_cap{1e6};  // friction never binds: the trial force survives
  double before = 0.0;
  for (int i = 0; i < 5000; ++i) {
    before = s.shear_force[0];
    const FlatJointResult r = update_flat_joint(s, no_cap, at(gap, 1e-8));
    if (r.shear_breaks != 0) {
      EXPECT_DOUBLE_EQ(s.shear_force[0], before - kse * 1e-8);
      return;
    }
  }
  FAIL() << "no shear break";
}

// A tension break releases the bond's shear force (docs/physics.md eq. 2.5-1); if part of the
// element is still closed (bending), shear then rebuilds incrementally from zero under friction.
TEST(FlatJoint, TensionBreakReleasesTheBondShearForce) {
  FlatJointState s = bonded_joint(1);
  const double g = 2.0 * s.tensile_strength / s.kn;  // centroid twice past the tensile limit
  const double theta = 4.0 * g / s.half_length;      // ... but closed for x > R_fj/4
  const double ds = 1e-8;
  const FlatJointResult r = update_flat_joint(s, kMu, at(g, ds, theta));
  ASSERT_EQ(r.tension_breaks, 0b1);
  ASSERT_GT(r.normal_force, 0.0) << "the closed quarter still carries compression";
  EXPECT_EQ(r.shear_force, 0.0);
  const FlatJointResult next = update_flat_joint(s, kMu, at(g, ds, 0.0));
  const double kse = s.ks * element_area(s);
  EXPECT_DOUBLE_EQ(next.shear_force, std::max(-kse * ds, -kMu.mu * next.normal_force));
}

// Bonded bending stiffness dM/dtheta = -kn t (2 R_fj)^3 / 12 for any Nr (section 2.3: the
// element's own kn I_e theta term makes the sum exact).
TEST(FlatJoint, BondedBendingStiffnessMatchesClosedFormForAnyNr) {
  for (int nr = 1; nr <= kMaxFlatJointElements; ++nr) {
    FlatJointState s = bonded_joint(nr);
    const double l = 2.0 * s.half_length;
    const double k_rot = s.kn * kFlatJointThickness * l * l * l / 12.0;
    const double dtheta = 1e-5;
    double theta = 0.0;
    for (int i = 0; i < 3; ++i) {
      const FlatJointResult r = update_flat_joint(s, kMu, at(0.0, 0.0, dtheta));
      theta += dtheta;
      EXPECT_NEAR(r.moment, -k_rot * theta, 0.01 * k_rot * theta) << "nr=" << nr;
      EXPECT_NEAR(r.moment, -k_rot * theta, 1e-12 * k_rot * theta) << "exact, nr=" << nr;
      EXPECT_NEAR(r.normal_force, 0.0, 1e-9 * s.kn * l * s.half_length * theta);
      EXPECT_EQ(r.tension_breaks | r.shear_breaks, 0);
    }
    const FlatJointStiffness k = flat_joint_stiffness(s);
    EXPECT_DOUBLE_EQ(k.rotational, k_rot);
    EXPECT_DOUBLE_EQ(k.normal, s.kn * l);
    EXPECT_DOUBLE_EQ(k.shear, s.ks * l);
    EXPECT_DOUBLE_EQ(k.translational, k.normal + k.shear);
  }
}

// Pure bending: the element farthest on the opening side (x < 0 for theta > 0) breaks first,
// when kn*theta*|x_e| reaches sigma_t (section 2.5, stress at the element centroid).
TEST(FlatJoint, BendingBreaksTheOuterOpeningElementFirst) {
  FlatJointState s = bonded_joint(4);
  const double x0 = element_centre(s, 0);  // -0.75 R_fj
  const double theta_break = s.tensile_strength / (s.kn * std::abs(x0));
  const double dtheta = 1e-3 * theta_break;
  for (int i = 1; i <= 2000; ++i) {
    const FlatJointResult r = update_flat_joint(s, kMu, at(0.0, 0.0, dtheta));
    if (r.tension_breaks != 0) {
      EXPECT_EQ(r.tension_breaks, 0b0001);
      EXPECT_NEAR(s.bend_rotation, theta_break, 0.01 * theta_break);
      EXPECT_EQ(count_bonded_elements(s), 3);
      return;
    }
  }
  FAIL() << "no tension break in bending";
}

// Independent fine midpoint-rule integral of p(x) = max(0, kn (theta x - g_s)) over the
// interface, for the unbonded (no-tension) interface (section 2.3).
struct Integral {
  double force, moment;
};
Integral numeric_unbonded(double kn, double r_fj, double g_s, double theta) {
  const int n = 400000;
  const double dx = 2.0 * r_fj / n;
  double f = 0.0, m = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = -r_fj + (i + 0.5) * dx;
    const double p = std::max(0.0, kn * (theta * x - g_s));
    f += p * dx;
    m -= x * p * dx;  // torque on ball 2 of a normal force at x t: (x t) x (p n) = -x p
  }
  return {f * kFlatJointThickness, m * kFlatJointThickness};
}

TEST(FlatJoint, UnbondedPartialContactMatchesNumericalPressureIntegral) {
  const double gs = -3e-7;
  // x0 = g_s/theta is where the gap closes; cover inside an element, on an element boundary,
  // both rotation senses, fully closed and fully open.
  const double x0_over_r[] = {-0.37, 0.61, 0.0, -0.5, 0.93, 3.0, -3.0};
  for (int nr = 1; nr <= kMaxFlatJointElements; ++nr) {
    for (const double q : x0_over_r) {
      for (const double sign : {1.0, -1.0}) {
        FlatJointState s = slit_joint(nr);
        const double x0 = q * sign * s.half_length;
        // g(x0) = 0 with g_s < 0 closed at x = 0 (x0 != 0); for q = 0 use an open centre.
        const double g = q == 0.0 ? 1e-7 : gs;
        const double theta = q == 0.0 ? sign * 4e-4 : g / x0;
        const FlatJointResult r = update_flat_joint(s, kMu, at(g, 0.0, theta));
        const Integral ref = numeric_unbonded(s.kn, s.half_length, g, theta);
        const double scale_f =
            s.kn * 2.0 * s.half_length * (std::abs(g) + std::abs(theta) * s.half_length);
        EXPECT_NEAR(r.normal_force, ref.force, 1e-6 * scale_f) << nr << " " << q << " " << sign;
        EXPECT_NEAR(r.moment, ref.moment, 1e-6 * scale_f * s.half_length)
            << nr << " " << q << " " << sign;
        EXPECT_GE(r.normal_force, 0.0);
      }
    }
  }
  // The numeric reference itself is not trivial: the partial case carries a real moment.
  const Integral partial = numeric_unbonded(5e12, kR, gs, gs / (-0.37 * kR));
  EXPECT_GT(std::abs(partial.moment), 0.1 * partial.force * kR);
}

// The strain energy is the potential of the moment: dW/dtheta = -M (checked by central
// differences on a partly open unbonded interface, where the integral limits move).
TEST(FlatJoint, StrainEnergyIsThePotentialOfForceAndMoment) {
  FlatJointState s = slit_joint(3);
  const double g = -3e-7, theta = g / (-0.37 * kR);
  const FlatJointResult r = update_flat_joint(s, kMu, at(g, 0.0, theta));
  const double h = 1e-4 * theta;
  FlatJointState sp = s, sm = s;
  sp.bend_rotation += h;
  sm.bend_rotation -= h;
  const double dw_dtheta =
      (flat_joint_strain_energy(sp, g) - flat_joint_strain_energy(sm, g)) / (2.0 * h);
  EXPECT_NEAR(dw_dtheta, -r.moment, 1e-6 * std::abs(r.moment));
  const double hg = 1e-4 * std::abs(g);
  const double dw_dg =
      (flat_joint_strain_energy(s, g + hg) - flat_joint_strain_energy(s, g - hg)) / (2.0 * hg);
  EXPECT_NEAR(dw_dg, -r.normal_force, 1e-6 * r.normal_force);  // compression resists closing

  // Bonded closed forms: 0.5 F^2/(kn A) + 0.5 kn I theta^2 + 0.5 Fs^2/(ks A).
  FlatJointState b = bonded_joint(2);
  const double delta = 1e-7, th = 1e-5, ds = 2e-7;
  const FlatJointResult rb = update_flat_joint(b, kMu, at(-delta, ds, th));
  const FlatJointStiffness k = flat_joint_stiffness(b);
  const double w = 0.5 * rb.normal_force * rb.normal_force / k.normal +
                   0.5 * k.rotational * th * th + 0.5 * rb.shear_force * rb.shear_force / k.shear;
  EXPECT_NEAR(flat_joint_strain_energy(b, -delta), w, 1e-12 * w);
}

// Unbonded elements transmit no tension and no shear when open (section 2.3, 2.4); after a
// tension break the element still carries compression when pushed back.
TEST(FlatJoint, UnbondedElementTransmitsNoTension) {
  FlatJointState s = slit_joint(3);
  for (int i = 1; i <= 10; ++i) {
    const FlatJointResult r = update_flat_joint(s, kMu, at(i * 1e-7, 1e-8));
    EXPECT_EQ(r.normal_force, 0.0);
    EXPECT_EQ(r.shear_force, 0.0);
    EXPECT_EQ(r.moment, 0.0);
    for (int e = 0; e < 3; ++e) EXPECT_EQ(s.shear_force[e], 0.0);
  }
  FlatJointState b = bonded_joint(2);
  const double open = 2.0 * b.tensile_strength / b.kn;
  const FlatJointResult broken = update_flat_joint(b, kMu, at(open));
  EXPECT_EQ(broken.tension_breaks, 0b11);
  const FlatJointResult pulled = update_flat_joint(b, kMu, at(10.0 * open));
  EXPECT_EQ(pulled.normal_force, 0.0);
  const double delta = 1e-7;
  const FlatJointResult pushed = update_flat_joint(b, kMu, at(-delta));
  const double expected = b.kn * 2.0 * kR * delta;
  EXPECT_NEAR(pushed.normal_force, expected, 1e-12 * expected);
}

// Signs (docs/physics.md section 0): compression -> Fn > 0; ds > 0 -> Fs < 0 on ball 2; rotating
// ball 2 ccw relative to ball 1 -> a clockwise (negative) restoring moment on ball 2.
TEST(FlatJoint, SignConventions) {
  FlatJointState s = bonded_joint(2);
  const FlatJointResult c = update_flat_joint(s, kMu, at(-1e-7));
  EXPECT_GT(c.normal_force, 0.0);
  const FlatJointResult sh = update_flat_joint(s, kMu, at(-1e-7, 1e-8));
  EXPECT_LT(sh.shear_force, 0.0);
  FlatJointState t = bonded_joint(2);
  const FlatJointResult rot = update_flat_joint(t, kMu, at(0.0, 0.0, 1e-5));
  EXPECT_LT(rot.moment, 0.0);
  // Rotating ball 1 ccw instead is a negative relative rotation: positive moment on ball 2.
  FlatJointState u = slit_joint(4);
  const FlatJointResult rot1 = update_flat_joint(u, kMu, at(-1e-7, 0.0, -1e-4));
  EXPECT_GT(rot1.moment, 0.0);
}

// Newton consistency: describing the same contact from ball 2's side (n -> -n, t -> -t,
// theta_b -> -theta_b, element order reversed, d_shear unchanged) must give the reaction:
// the same Fn and Fs scalars (their vectors flip with n and t) and the opposite moment.
TEST(FlatJoint, RelabellingTheBallsGivesEqualAndOppositeAction) {
  FlatJointState a = bonded_joint(4);
  a.bonded = {1, 0, 1, 1};
  a.element_gap = {0.0, 5e-8, 0.0, 2e-8};
  FlatJointState b = a;
  for (int e = 0; e < 4; ++e) {
    b.bonded[e] = a.bonded[3 - e];
    b.element_gap[e] = a.element_gap[3 - e];
  }
  const double g = -2e-7, theta = 3e-4, ds = 4e-8;
  const FlatJointResult ra = update_flat_joint(a, kMu, at(g, ds, theta));
  const FlatJointResult rb = update_flat_joint(b, kMu, at(g, ds, -theta));
  const double f = std::abs(ra.normal_force);
  ASSERT_GT(f, 0.0);
  EXPECT_NEAR(rb.normal_force, ra.normal_force, 1e-12 * f);
  EXPECT_NEAR(rb.shear_force, ra.shear_force, 1e-12 * f);
  EXPECT_NEAR(rb.moment, -ra.moment, 1e-12 * f * kR);
  EXPECT_GT(std::abs(ra.moment), 1e-3 * f * kR);
}

// Gapped contacts carry nothing until closed by the initial gap g_o (section 2.6).
TEST(FlatJoint, GappedContactClosesAfterInitialGap) {
  FlatJointParams p = rock(3);
  p.bonded_fraction = 0.0;
  p.gapped_fraction = 1.0;
  p.initial_gap = 1e-7;
  FlatJointState s = install_flat_joint(p, kR, kR, 0.0, false, 0.3);
  ASSERT_EQ(s.type, FlatJointType::gapped);
  EXPECT_EQ(update_flat_joint(s, kMu, at(-0.5e-7)).normal_force, 0.0);
  const double expected = s.kn * 2.0 * kR * 0.5e-7;
  EXPECT_NEAR(update_flat_joint(s, kMu, at(-1.5e-7)).normal_force, expected, 1e-9 * expected);
}

TEST(FlatJoint, ParamsValidationListsEveryViolation) {
  EXPECT_TRUE(rock(3).validate().empty());
  FlatJointParams bad;
  bad.effective_modulus = -1.0;
  bad.stiffness_ratio = 0.0;
  bad.tensile_strength = -1.0;
  bad.cohesion = std::nan("");
  bad.friction_angle = 2.0;
  bad.radius_multiplier = 0.0;
  bad.num_elements = 5;
  bad.bonded_fraction = 1.5;
  bad.gapped_fraction = -0.1;
  bad.initial_gap = -1.0;
  const auto v = bad.validate();
  const char* keys[] = {"effective_modulus", "stiffness_ratio", "tensile_strength",
                        "cohesion",          "friction_angle",  "radius_multiplier",
                        "num_elements",      "bonded_fraction", "gapped_fraction",
                        "initial_gap"};
  ASSERT_EQ(v.size(), std::size(keys));
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_NE(v[i].find(std::string("flat_joint.") + keys[i] + " = "), std::string::npos) << v[i];
    EXPECT_NE(v[i].find("must be"), std::string::npos) << v[i];
  }
  EXPECT_NE(v[0].find("-1"), std::string::npos) << "the message carries the value";

  FlatJointParams sum = rock(2);
  sum.bonded_fraction = 0.7;
  sum.gapped_fraction = 0.5;
  sum.initial_gap = 1e-8;
  const auto vs = sum.validate();
  ASSERT_EQ(vs.size(), 1u);
  EXPECT_NE(vs[0].find("bonded_fraction + gapped_fraction"), std::string::npos);

  FlatJointParams zero_gap = rock(2);
  zero_gap.bonded_fraction = 0.5;
  zero_gap.gapped_fraction = 0.2;
  const auto vz = zero_gap.validate();
  ASSERT_EQ(vz.size(), 1u);
  EXPECT_NE(vz[0].find("initial_gap"), std::string::npos);

  EXPECT_THROW((void)install_flat_joint(bad, kR, kR, 0.0, false, 0.5), std::invalid_argument);
  EXPECT_THROW((void)install_flat_joint(rock(2), -kR, kR, 0.0, false, 0.5), std::invalid_argument);
  EXPECT_THROW((void)install_flat_joint(rock(2), kR, kR, 0.0, false, 1.0), std::invalid_argument);
}

// Installation: stiffness and size from the deformability method (sections 2.1, 2.2).
TEST(FlatJoint, InstallSetsGeometryAndStiffness) {
  FlatJointParams p = rock(3);
  p.radius_multiplier = 0.8;
  const double r1 = 1.5e-3, r2 = 0.5e-3, g0 = -1e-7;
  const FlatJointState s = install_flat_joint(p, r1, r2, g0, false, 0.1);
  EXPECT_DOUBLE_EQ(s.reference_gap, g0);
  EXPECT_DOUBLE_EQ(s.kn, p.effective_modulus / (r1 + r2));
  EXPECT_DOUBLE_EQ(s.ks, s.kn / p.stiffness_ratio);
  EXPECT_DOUBLE_EQ(s.half_length, 0.8 * r2);
  EXPECT_DOUBLE_EQ(s.tan_friction_angle, std::tan(p.friction_angle));
  EXPECT_EQ(s.num_elements, 3);
  EXPECT_DOUBLE_EQ(element_centre(s, 0), -s.half_length * 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(element_centre(s, 1), 0.0);
  const FlatJointState w = install_flat_joint(p, r1, -123.0, g0, true, 0.1);
  EXPECT_DOUBLE_EQ(w.kn, p.effective_modulus / r1);
  EXPECT_DOUBLE_EQ(w.half_length, 0.8 * r1);
  // Installed at its current gap, the joint is stress-free.
  FlatJointState z = s;
  const FlatJointResult r = update_flat_joint(z, kMu, at(g0));
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(r.moment, 0.0);
}

// phi_B / phi_G statistics over many deterministic draws: exact for stratified draws, within
// four binomial standard deviations for a fixed-seed pseudo-random stream.
TEST(FlatJoint, InstallRespectsBondedAndGappedFractions) {
  FlatJointParams p = rock(2);
  p.bonded_fraction = 0.6;
  p.gapped_fraction = 0.25;
  p.initial_gap = 3e-8;
  const int n = 20000;
  auto tally = [&](auto draw) {
    int counts[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const FlatJointState s = install_flat_joint(p, kR, kR, 0.0, false, draw(i));
      ++counts[static_cast<int>(s.type)];
      const bool bonded = s.type == FlatJointType::bonded;
      const bool gapped = s.type == FlatJointType::gapped;
      for (int e = 0; e < 2; ++e) {
        EXPECT_EQ(s.bonded[e] != 0, bonded);
        EXPECT_EQ(s.element_gap[e], gapped ? p.initial_gap : 0.0);
      }
    }
    return std::array<double, 3>{counts[0] / double(n), counts[1] / double(n),
                                 counts[2] / double(n)};
  };
  const auto strat = tally([&](int i) { return (i + 0.5) / n; });
  EXPECT_NEAR(strat[0], 0.6, 1.0 / n);
  EXPECT_NEAR(strat[1], 0.25, 1.0 / n);
  EXPECT_NEAR(strat[2], 0.15, 1.0 / n);

  std::uint64_t x = 0x9E3779B97F4A7C15ull;  // splitmix64, fixed seed
  const auto rnd = tally([&](int) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  });
  const double fr[3] = {0.6, 0.25, 0.15};
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(rnd[k], fr[k], 4.0 * std::sqrt(fr[k] * (1.0 - fr[k]) / n)) << k;
}

TEST(FlatJoint, UpdateDoesNotAllocate) {
  FlatJointState s = bonded_joint(4);
  const std::size_t before = g_allocations;
  double sink = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const FlatJointResult r = update_flat_joint(s, kMu, at(i * 1e-9, 1e-8, 1e-6));
    sink += r.normal_force + r.shear_force + r.moment;
  }
  EXPECT_EQ(g_allocations, before);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(count_bonded_elements(s), 0) << "the loop went through breaks and open states";
}

}  // namespace
}  // namespace creepdem::dem
