// Genesis on a tiny specimen: bitwise deterministic from the seed, meets its targets, and the
// cache returns the identical specimen.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "dem/hybrid_assignment.hpp"
#include "helpers.hpp"
#include "io/h5_archive.hpp"
#include "study/genesis.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

TEST(StudyGenesis, SameSeedGivesBitwiseSamePacking) {
  const Study s = tiny_study();
  const Sample a = make_sample(s), b = make_sample(s);
  EXPECT_TRUE(a.checkpoint.reals == b.checkpoint.reals);
  EXPECT_TRUE(a.checkpoint.ints == b.checkpoint.ints);
  EXPECT_EQ(a.gage_left, b.gage_left);
  Study other = s;
  other.seed += 1;
  const Sample c = make_sample(other);
  EXPECT_NE(a.checkpoint.real("particles/x"), c.checkpoint.real("particles/x"));
  EXPECT_NE(packing_cache_key(s), packing_cache_key(other));
}

TEST(StudyGenesis, MeetsItsTargets) {
  const Study s = tiny_study();
  const Sample a = make_sample(s);
  const auto& g = a.report.summary;
  EXPECT_EQ(static_cast<std::int64_t>(g.particles), genesis_particle_count(s.sample));
  EXPECT_LE(std::fabs(g.isotropic_stress - s.genesis.isotropic_stress),
            s.genesis.stress_tolerance * s.genesis.isotropic_stress);
  // Hybrid split: N_FJ is the integer nearest N / (1 + ratio) (dem/hybrid_assignment.hpp).
  const double n = static_cast<double>(g.flat_joints + g.linear_contacts);
  EXPECT_LE(std::fabs(static_cast<double>(g.flat_joints) - n / (1.0 + *s.genesis.target_lm_to_fj)),
            1.0);
  EXPECT_LE(a.report.floaters_left,
            static_cast<std::int64_t>(0.1 * static_cast<double>(g.particles)));
  EXPECT_GT(g.porosity, 0.08);
  EXPECT_LT(g.porosity, 0.3);
  EXPECT_GT(g.mean_coordination, 2.5);
  EXPECT_LT(a.report.equilibrium_ratio, s.genesis.equilibrium_ratio);
  // The lateral walls are gone; the platens remain.
  creepdem::dem::Simulation sim = make_simulation(s);
  sim.restore(a.checkpoint);
  EXPECT_EQ(sim.walls().size(), 2u);
  EXPECT_EQ(sim.fj_count(), g.flat_joints);
}

TEST(StudyGenesis, CacheReturnsTheIdenticalSpecimen) {
  const Study s = tiny_study();
  const std::string dir = temp_dir("genesis-cache");
  const Sample a = make_sample(s, {dir, {}});
  EXPECT_FALSE(a.report.sample_from_cache);
  EXPECT_TRUE(std::filesystem::exists(dir + "/sample-" + sample_cache_key(s) + ".h5"));
  const Sample b = make_sample(s, {dir, {}});
  EXPECT_TRUE(b.report.sample_from_cache);
  EXPECT_TRUE(a.checkpoint.reals == b.checkpoint.reals);
  EXPECT_EQ(a.report.summary.flat_joints, b.report.summary.flat_joints);
  // A bond parameter change reuses the packing but not the specimen.
  Study c = s;
  c.contacts.flat_joint.cohesion *= 1.1;
  EXPECT_EQ(packing_cache_key(c), packing_cache_key(s));
  EXPECT_NE(sample_cache_key(c), sample_cache_key(s));
  const Sample d = make_sample(c, {dir, {}});
  EXPECT_TRUE(d.report.packing_from_cache);
  EXPECT_FALSE(d.report.sample_from_cache);
  std::filesystem::remove_all(dir);
}

// The release runs with the friction law, so every Eyring parameter is part of the specimen:
// each listed field (kEyringFields, whose size check catches an unlisted member) changes the
// sample key and leaves the packing key alone.
TEST(StudyGenesis, EveryEyringFieldIsInTheSampleKey) {
  const Study s = tiny_study();
  int n = 0;
  creepdem::dem::for_each_field(kEyringFields, [&](const auto& f) {
    Study t = s;
    t.contacts.friction.eyring.*f.member *= 1.25;
    EXPECT_NE(sample_cache_key(t), sample_cache_key(s)) << f.name;
    EXPECT_EQ(packing_cache_key(t), packing_cache_key(s)) << f.name;
    ++n;
  });
  EXPECT_EQ(n, 5);
}

TEST(StudyGenesis, Fnv1aKnownValues) {
  // FNV-1a 64 reference values (Fowler, Noll, Vo; offset basis 14695981039346656037).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
}

// A calibration that varies E* keeps the packing (genesis.packing_modulus): the same packing
// key, the same hybrid assignment (same gaps), a different specimen that restores under the
// new contact settings and whose ball-ball stiffness is the new one.
TEST(StudyGenesis, EffectiveModulusOverrideKeepsThePacking) {
  const Study s = tiny_study();
  ParameterOverrides o;
  o.effective_modulus = 1.5 * s.contacts.linear.effective_modulus;
  const Study t = with_overrides(s, o);
  ASSERT_TRUE(t.genesis.packing_modulus.has_value());
  EXPECT_EQ(*t.genesis.packing_modulus, s.contacts.linear.effective_modulus);
  EXPECT_EQ(packing_cache_key(t), packing_cache_key(s));
  EXPECT_NE(sample_cache_key(t), sample_cache_key(s));
  const std::string dir = temp_dir("genesis-pkmod");
  const Sample a = make_sample(s, {dir, {}});
  const Sample b = make_sample(t, {dir, {}});
  EXPECT_TRUE(b.report.packing_from_cache);
  EXPECT_EQ(a.report.summary.flat_joints, b.report.summary.flat_joints);
  EXPECT_EQ(a.report.summary.linear_contacts, b.report.summary.linear_contacts);
  EXPECT_EQ(a.report.summary.control_gap, b.report.summary.control_gap);
  creepdem::dem::Simulation sim = make_simulation(t);
  sim.restore(b.checkpoint);  // throws if the checkpoint carried the packing stiffness
  creepdem::dem::Simulation old = make_simulation(s);
  EXPECT_THROW(old.restore(b.checkpoint), std::exception);
  std::filesystem::remove_all(dir);
}

// The packing depends only on what its key holds: made fresh (no shared cache) for a study whose
// bonded E* differs, it is the packing of the study itself, bit for bit. The radius search once
// clamped its stiffness estimate with contacts.linear instead of the packing modulus, so the
// calibrated sample1 study made another packing under the same key than its calibration did.
TEST(StudyGenesis, PackingIgnoresTheBondedModulusAsItsKeyDoes) {
  const Study s = tiny_study();
  const std::string d1 = temp_dir("genesis-pk1"), d2 = temp_dir("genesis-pk2");
  const std::string file = "/packing-" + packing_cache_key(s) + ".h5";
  (void)make_sample(s, {d1, {}});
  for (const double f : {0.01, 100.0}) {
    SCOPED_TRACE(f);
    ParameterOverrides o;
    o.effective_modulus = f * s.contacts.linear.effective_modulus;
    const Study t = with_overrides(s, o);
    ASSERT_EQ(packing_cache_key(t), packing_cache_key(s));
    std::filesystem::remove_all(d2);
    std::filesystem::create_directories(d2);
    (void)make_sample(t, {d2, {}});
    const auto a = creepdem::io::read_archive(d1 + file, "/sim"),
               b = creepdem::io::read_archive(d2 + file, "/sim");
    EXPECT_EQ(a.real("particles/x"), b.real("particles/x"));
    EXPECT_EQ(a.real("particles/r"), b.real("particles/r"));
  }
  std::filesystem::remove_all(d1);
  std::filesystem::remove_all(d2);
}

// Regression: on the quick specimen with seed 1 the radius search once bracketed the target
// with a transient reading (531 kPa while balls still flew after a radius change, the settled
// packing carrying none) and bisected onto it for 600 increments, failing at 0 MPa. Now the
// collapsed bracket is re-measured in equilibrium and the search meets the tolerance.
TEST(StudyGenesis, TransientHighReadingDoesNotTrapTheStressSearch) {
  Study s = load_study("studies/quick.toml");
  s.seed = 1;
  const Sample a = make_sample(s);
  EXPECT_LE(std::fabs(a.report.summary.isotropic_stress - s.genesis.isotropic_stress),
            s.genesis.stress_tolerance * s.genesis.isotropic_stress);
  EXPECT_GT(a.report.summary.linear_contacts, 0u);
}

// A packing far softer than the material (overlaps ~1e4 times the material's at sigma_0, the
// reading of the seed's g_c = -3.085e-2 mm in docs/creep_test.md, "The seed's network"): with
// absolute linear contacts the bonding step loads every touching LM pair with kn x overlap, and the
// release breaks the flat joints; with stress_free_linear_contacts the specimen comes out of
// genesis intact, as it does at the material's own packing stiffness.
TEST(StudyGenesis, SoftPackingNeedsStressFreeLinearContacts) {
  Study s = tiny_study();
  s.genesis.packing_modulus = 1.5e-4 * s.contacts.linear.effective_modulus;
  auto cracks_after_genesis = [](const Study& st, std::size_t& fj) {
    const Sample a = make_sample(st);
    creepdem::dem::Simulation sim = make_simulation(st);
    sim.restore(a.checkpoint);
    fj = a.report.summary.flat_joints;  // installed (a broken joint that opens is deleted)
    return sim.cracks().size();
  };
  std::size_t fj_abs = 0, fj_free = 0;
  const std::size_t broken = cracks_after_genesis(s, fj_abs);
  s.genesis.stress_free_linear_contacts = true;
  const std::size_t intact = cracks_after_genesis(s, fj_free);
  std::printf("soft packing: %zu joints; cracks at release %zu (absolute LM), %zu (stress-free)\n",
              fj_abs, broken, intact);
  EXPECT_EQ(fj_abs, fj_free);  // same packing, same assignment
  // One crack per broken element; the tiny study's joints have 2 elements.
  EXPECT_GT(broken, fj_abs) << "absolute LM: " << broken << " cracks in " << fj_abs << " joints";
  EXPECT_EQ(intact, 0u);
  // The stress-free LM pairs touch at zero force and still count as contacts: nothing broke or
  // separated, so the coordination is that of the installed pairs.
  const Sample b = make_sample(s);
  const auto& g = b.report.summary;
  const double installed = 2.0 * static_cast<double>(g.flat_joints + g.linear_contacts) /
                           static_cast<double>(g.particles);
  std::printf("stress-free: mean coordination %.4f, installed pairs give %.4f\n",
              g.mean_coordination, installed);
  EXPECT_NEAR(g.mean_coordination, installed, 0.02 * installed);
  EXPECT_NE(sample_cache_key(s), [&] {
    Study t = s;
    t.genesis.stress_free_linear_contacts = false;
    return sample_cache_key(t);
  }());
}

// A specimen that is still moving after genesis.max_equilibrium_cycles is a clear failure, not
// a log line before a test on a moving packing: here no release cycle is allowed, so the
// ratio stays at its start value 1 (>= kMaxReleasedEquilibriumRatio).
TEST(StudyGenesis, ASpecimenOutOfEquilibriumAfterReleaseIsAnError) {
  std::string t = creepdem::study::testing::tiny_text();
  creepdem::study::testing::replace(t, "[genesis]\n", "[genesis]\nmax_equilibrium_cycles = 0\n");
  const Study s = parse_study(t, "tiny.toml", "studies");
  const std::string dir = creepdem::study::testing::temp_dir("genesis-eq");
  try {
    (void)make_sample(s, {dir, {}});
    ADD_FAILURE() << "a specimen out of equilibrium was accepted";
  } catch (const creepdem::dem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not in equilibrium: equilibrium ratio 1 after 0 cycles"), std::string::npos)
        << m;
    EXPECT_NE(m.find("must be < 0.1"), std::string::npos) << m;
  }
  std::filesystem::remove_all(dir);
}
