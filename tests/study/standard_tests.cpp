// The standard bonded-material tests (study/standard_tests.hpp): the boundary conditions on
// cases with a closed form, the envelope fits on exact data, and the three tests on the quick
// specimen.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "helpers.hpp"
#include "study/standard_tests.hpp"
#include "study/study_file.hpp"

using namespace creepdem;
using namespace creepdem::study;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A square lattice of equal balls (spacing 2R), every touching pair a flat joint. Under a
// vertical pull each column is a chain of springs kn A = (E*/2R)(2R t) = E* t in series at a
// spacing 2R, and the horizontal joints carry nothing (no Poisson effect in a square lattice):
// sigma = E* eps exactly (docs/flat_joint.md, kn = E*/(R1+R2)).
dem::Simulation lattice(int cols, int rows, double R, double e_star,
                        std::vector<std::int32_t>& bottom, std::vector<std::int32_t>& top,
                        int grip_rows) {
  dem::EngineSettings es;
  es.local_damping = 0.7;
  dem::LinearParams lm;
  lm.effective_modulus = e_star;
  lm.stiffness_ratio = 2.0;
  dem::Simulation sim(es, lm, rpt::FrictionLaw{rpt::ConstantFriction{0.5}}, lm,
                      rpt::ConstantFriction{0.0});
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const auto id = sim.add_particle((2 * i + 1) * R, (2 * j + 1) * R, R, 2700.0);
      if (j < grip_rows) bottom.push_back(id);
      if (j >= rows - grip_rows) top.push_back(id);
    }
  dem::FlatJointParams fp;
  fp.effective_modulus = e_star;
  fp.stiffness_ratio = 2.0;
  fp.tensile_strength = 1e12;  // elastic: nothing breaks before the strain limit
  fp.cohesion = 1e12;
  fp.num_elements = 2;
  dem::Rng rng(3, "lattice");
  sim.step(1);  // builds the neighbour list, so every touching pair is present
  const auto c = sim.install_flat_joints(fp, 0.01 * R, 0.01 * R, rng);
  EXPECT_EQ(c.flat_joint, static_cast<std::size_t>((cols - 1) * rows + cols * (rows - 1)));
  return sim;
}

}  // namespace

TEST(StandardTests, ElasticLatticeInTensionCarriesEStarTimesStrain) {
  const double R = 1e-3, e_star = 20e9;
  std::vector<std::int32_t> bottom, top;
  auto sim = lattice(6, 12, R, e_star, bottom, top, 2);
  LoadingControl c;
  c.strain_rate = 0.05;
  c.strain_limit = 1e-3;  // elastic lattice: the run ends here
  c.sample_interval = 1e-4;
  const auto r = run_tension(sim, bottom, top, 6 * 2.0 * R, c);
  ASSERT_GT(r.series.size(), 20u);
  // The ramp's secant at the end: sigma / eps = E* within 1 % (the loading wave is gone).
  const auto& last = r.series.back();
  EXPECT_LT(last.strain, -0.9e-3);
  EXPECT_NEAR(last.stress / last.strain, e_star, 0.01 * e_star);
  EXPECT_NEAR(r.modulus, e_star, 0.01 * e_star);
  EXPECT_EQ(r.tension_cracks + r.shear_cracks, 0);
}

TEST(StandardTests, MohrCoulombFitRecoversCohesionAndFrictionAngle) {
  const double c = 12e6, phi = 35 * kDeg;
  const double q = (1 + std::sin(phi)) / (1 - std::sin(phi)),
               s0 = 2 * c * std::cos(phi) / (1 - std::sin(phi));
  std::vector<double> s3{0, 2e6, 5e6, 10e6, 20e6}, s1;
  for (double x : s3) s1.push_back(s0 + q * x);
  const auto f = fit_mohr_coulomb(s3, s1);
  EXPECT_NEAR(f.cohesion, c, 1e-6 * c);
  EXPECT_NEAR(f.friction_angle, phi, 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_THROW((void)fit_mohr_coulomb({5e6, 5e6}, {50e6, 51e6}), dem::InputError);
  EXPECT_THROW((void)fit_mohr_coulomb({0, 5e6}, {50e6, 40e6}), dem::InputError);  // falling: no phi
}

TEST(StandardTests, HoekBrownFitRecoversMiAndSigmaC) {
  const double sc = 90e6, mi = 14;
  std::vector<double> s3{0, 2e6, 5e6, 10e6, 20e6}, s1;
  for (double x : s3) s1.push_back(x + sc * std::sqrt(mi * x / sc + 1));
  const auto f = fit_hoek_brown(s3, s1);
  EXPECT_NEAR(f.sigma_c, sc, 1e-6 * sc);
  EXPECT_NEAR(f.m_i, mi, 1e-6 * mi);
  EXPECT_THROW((void)fit_hoek_brown({1e6}, {50e6}), dem::InputError);
}

namespace {
// studies/quick.toml loaded at 0.5 /s instead of 0.05 /s: ten times fewer cycles, still
// ~500 wave transits of the 40 mm specimen before the peak.
Study quick() {
  std::string t = study::testing::read_text("studies/quick.toml");
  study::testing::replace(t, "loading_strain_rate_per_s = 0.05", "loading_strain_rate_per_s = 0.5");
  return parse_study(t, "quick_fast.toml", "studies");
}

// The quick-specimen runs, shared by the tests below (each costs ~1e5 cycles).
class QuickSpecimen : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Study s = quick();
    const RunOptions o{study::testing::temp_dir("standard"), {}};
    unconfined_ = new StandardTestResult(run_biaxial_test(s, 0.0, {}, o));
    confined_ = new StandardTestResult(run_biaxial_test(s, 5e6, {}, o));
    tension_ = new StandardTestResult(run_tension_test(s, {}, o));
    brazilian_ = new StandardTestResult(run_brazilian_test(s, {}, o));
  }
  static void TearDownTestSuite() {
    for (auto* p : {unconfined_, confined_, tension_, brazilian_}) delete p;
  }
  static inline StandardTestResult *unconfined_ = nullptr, *confined_ = nullptr,
                                   *tension_ = nullptr, *brazilian_ = nullptr;
};
}  // namespace

TEST_F(QuickSpecimen, ConfinedLateralStressHeldAndStrengthRises) {
  const auto& u = *unconfined_;
  const auto& b = *confined_;
  ASSERT_GT(u.peak_stress, 0.0);
  ASSERT_GT(b.series.size(), 10u);
  // The servoed walls hold sigma3 = 5 MPa within 1 % on average up to the peak, and at every
  // sampled row before the first crack (a crack's stress wave reaches the walls for a few chunks).
  EXPECT_LT(b.mean_lateral_error, 0.01) << b.mean_lateral_error;
  EXPECT_LT(b.max_lateral_error_uncracked, 0.01) << b.max_lateral_error_uncracked;
  EXPECT_NEAR(b.series.front().stress, 5e6, 0.01 * 5e6);  // consolidated to sigma3 axially too
  // Confinement raises the peak by more than sigma3 (a frictional material: q > 1).
  EXPECT_GT(b.peak_stress - u.peak_stress, 5e6) << u.peak_stress << " " << b.peak_stress;
  // The two-point envelope has a positive friction angle and a cohesion below the UCS.
  const auto mc = fit_mohr_coulomb({0.0, 5e6}, {u.peak_stress, b.peak_stress});
  EXPECT_GT(mc.friction_angle, 0.0);
  EXPECT_LT(mc.cohesion, u.peak_stress);
}

TEST_F(QuickSpecimen, TensionIsATensileFailureWellBelowTheUcs) {
  const auto& t = *tension_;
  const Study s = quick();
  EXPECT_GT(t.peak_stress, 0.0);
  EXPECT_LT(t.peak_stress, s.contacts.flat_joint.tensile_strength);
  EXPECT_GT(t.tension_cracks, t.shear_cracks);
  EXPECT_GT(unconfined_->peak_stress / t.peak_stress, 2.0);
  EXPECT_LT(t.series.back().stress, 0.0);  // tension is negative (compression positive)
}

TEST_F(QuickSpecimen, BrazilianDiscIsCutFromTheSpecimenAndFailsInTension) {
  const auto& z = *brazilian_;
  const Study s = quick();
  // The disc (D = width) holds about pi/4 W/H of the balls; its strength is tensile.
  const double w = s.sample.width, h = s.sample.height;
  EXPECT_NEAR(z.diameter, w, 0.1 * w);
  const double share = static_cast<double>(z.balls) / static_cast<double>(z.genesis.particles);
  EXPECT_NEAR(share, std::numbers::pi / 4 * w / h, 0.1);
  EXPECT_GT(z.peak_stress, 0.0);
  EXPECT_LT(z.peak_stress, unconfined_->peak_stress);
  EXPECT_GT(z.tension_cracks, 0);
  EXPECT_NEAR(z.peak_force, z.peak_stress * std::numbers::pi * z.diameter / 2.0,
              1e-9 * z.peak_force);
}

TEST(StandardTests, BadConfiningStressIsRejectedBeforeAnyRun) {
  EXPECT_THROW((void)run_biaxial_test(load_study("studies/quick.toml"), -1e6, {}, {}),
               dem::InputError);
}
