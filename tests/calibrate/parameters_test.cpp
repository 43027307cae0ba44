// The table of study parameters and responses (calibrate/dem/parameters.hpp): every entry
// round-trips (key <-> name, user unit <-> SI, applied to a study and read back), and an unknown
// name is refused by the library and by both CLIs (calibrate, sweep) with a message naming it
// and listing the valid ones. No DEM run.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "calibrate/dem/calibration_file.hpp"
#include "calibrate/dem/dem_model.hpp"
#include "calibrate/dem/lm_ratio_sweep.hpp"
#include "calibrate/dem/parameters.hpp"
#include "calibrate/errors.hpp"
#include "study/study_file.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using namespace creepdem;
using namespace creepdem::calibrate::dem;

namespace {

study::Study quick() { return study::load_study("studies/quick.toml"); }

// A value inside the entry's range that no sample study uses.
double probe_value(const StudyParameter& p) {
  switch (p.range) {
    case Range::positive:
      return 3.25;
    case Range::non_negative:
      return 0.4375;
    case Range::any:
      return -0.0625;
  }
  return 1.0;
}

TEST(StudyParameters, KeysAndNamesAreUniqueAndSuffixed) {
  std::set<std::string> keys, names;
  for (const auto& p : study_parameters()) {
    EXPECT_TRUE(keys.insert(p.key).second) << p.key;
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    // The key is the SI name with the user unit as suffix (dimensionless: no suffix).
    const std::string want =
        std::string(p.name) + (p.user_unit[0] ? std::string("_") + p.user_unit : "");
    EXPECT_EQ(p.key, want);
    EXPECT_GT(p.to_si, 0.0) << p.key;
    EXPECT_NE(std::string(p.field), "") << p.key;
  }
  for (const auto& r : study_responses()) EXPECT_TRUE(keys.insert(r.key).second) << r.key;
}

TEST(StudyParameters, EveryEntryRoundTrips) {
  const study::Study base = quick();
  for (const auto& p : study_parameters()) {
    SCOPED_TRACE(p.key);
    ASSERT_EQ(find_parameter_by_key(p.key), &p);
    ASSERT_EQ(find_parameter_by_name(p.name), &p);
    const double user = probe_value(p);
    const double si = user * p.to_si;
    EXPECT_DOUBLE_EQ(si / p.to_si, user);
    // Applied by name, the study runs with exactly that SI value, and only this entry changed.
    const study::Study s = apply_parameters(base, {{p.name, si}});
    EXPECT_EQ(p.value(s), si);
    for (const auto& q : study_parameters()) {
      if (&q == &p) continue;
      const bool coupled =
          (std::string(p.name) == "control_gap" &&
           std::string(q.name) == "target_lm_to_fj_ratio") ||
          (std::string(p.name) == "target_lm_to_fj_ratio" && std::string(q.name) == "control_gap");
      if (coupled) continue;  // each replaces the other (documented)
      const double before = q.value(base), after = q.value(s);
      EXPECT_TRUE(before == after || (std::isnan(before) && std::isnan(after)))
          << "changed " << q.key;
    }
    // The UCS models see the same value (their table subset).
    if (p.ucs) {
      EXPECT_EQ(p.value(apply_parameters(base, {{p.name, si}}, /*ucs_only=*/true)), si);
    }
    // The report unit undoes the conversion.
    const ReportUnit u = report_unit(p.name);
    EXPECT_STREQ(u.label, p.user_unit);
    EXPECT_DOUBLE_EQ(si * u.factor, user);
    // The sweep reads the same entry.
    const SweepParameter* sp = find_sweep_parameter(p.key);
    ASSERT_NE(sp, nullptr);
    EXPECT_EQ(sp->name, p.name);
    EXPECT_EQ(sp->to_si, p.to_si);
  }
  // Both LM-ratio special cases: 0 means g_c = g_i, a given g_c drops the target ratio.
  const study::Study zero = apply_parameters(base, {{"target_lm_to_fj_ratio", 0.0}});
  EXPECT_EQ(zero.genesis.control_gap.value_or(-1.0), base.genesis.installation_gap);
  EXPECT_FALSE(zero.genesis.target_lm_to_fj.has_value());
  EXPECT_EQ(find_parameter_by_name("target_lm_to_fj_ratio")->value(zero), 0.0);
  const study::Study gap = apply_parameters(base, {{"control_gap", 2e-6}});
  EXPECT_FALSE(gap.genesis.target_lm_to_fj.has_value());
  // E* sets LM and FJ and pins the packing to the study's stiffness.
  const study::Study e = apply_parameters(base, {{"effective_modulus", 51e9}});
  EXPECT_EQ(e.contacts.linear.effective_modulus, 51e9);
  EXPECT_EQ(e.contacts.flat_joint.effective_modulus, 51e9);
  EXPECT_EQ(e.genesis.packing_modulus.value_or(-1.0), base.contacts.linear.effective_modulus);
}

// A parallel-bond study: the modulus and strength entries act on its [contacts.parallel_bond]
// section (the installed bond model), not on the unused flat-joint defaults, and read back.
TEST(StudyParameters, BondEntriesActOnTheInstalledBondModel) {
  const study::Study base = study::load_study("studies/quick_parallel_bond.toml");
  ASSERT_TRUE(base.contacts.parallel_bond.has_value());
  const study::Study s = apply_parameters(
      base, {{"effective_modulus", 41e9}, {"cohesion", 7e6}, {"tensile_strength", 5e6}},
      /*ucs_only=*/true);
  const auto& pb = *s.contacts.parallel_bond;
  EXPECT_EQ(pb.effective_modulus, 41e9);
  EXPECT_EQ(pb.bond_effective_modulus, 41e9);
  EXPECT_EQ(pb.cohesion, 7e6);
  EXPECT_EQ(pb.tensile_strength, 5e6);
  EXPECT_EQ(s.contacts.linear.effective_modulus, 41e9);
  // The flat-joint section (not installed) is left as it was.
  EXPECT_EQ(s.contacts.flat_joint.cohesion, base.contacts.flat_joint.cohesion);
  EXPECT_EQ(s.contacts.flat_joint.tensile_strength, base.contacts.flat_joint.tensile_strength);
  EXPECT_EQ(s.contacts.flat_joint.effective_modulus, base.contacts.flat_joint.effective_modulus);
  EXPECT_EQ(find_parameter_by_name("cohesion")->value(s), 7e6);
  EXPECT_EQ(find_parameter_by_name("tensile_strength")->value(s), 5e6);
  EXPECT_EQ(find_parameter_by_name("effective_modulus")->value(s), 41e9);
  // Unchanged entries read the study's own parallel-bond values.
  EXPECT_EQ(find_parameter_by_name("cohesion")->value(base), base.contacts.parallel_bond->cohesion);
}

TEST(StudyParameters, ResponsesRoundTrip) {
  for (const auto& r : study_responses()) {
    SCOPED_TRACE(r.key);
    ASSERT_EQ(find_response_by_key(r.key), &r);
    const ReportUnit u = report_unit(r.name);
    EXPECT_STREQ(u.label, r.user_unit);
    EXPECT_DOUBLE_EQ(7.5 * r.to_si * u.factor, 7.5);
  }
  // Every target the [calibration] reader accepts is a response of the UCS model.
  DemUcsModel m(quick(), "", 1);
  std::set<std::string> responses;
  for (const auto& r : m.responses()) responses.insert(r.name);
  for (const auto& r : study_responses()) EXPECT_EQ(responses.count(r.name), 1u) << r.name;
}

TEST(StudyParameters, ModelsDeclareTheTable) {
  DemUcsModel ucs(quick(), "", 1);
  DemCreepModel creep(quick(), {});
  std::size_t n_ucs = 0;
  for (const auto& p : study_parameters()) n_ucs += p.ucs ? 1 : 0;
  ASSERT_EQ(ucs.parameters().size(), n_ucs);
  ASSERT_EQ(creep.parameters().size(), study_parameters().size());
  for (const auto& info : creep.parameters()) {
    const StudyParameter* p = find_parameter_by_name(info.name);
    ASSERT_NE(p, nullptr) << info.name;
    EXPECT_EQ(info.unit, p->si_unit);
    EXPECT_EQ(info.physical_lower, p->range == Range::any ? -INFINITY : 0.0) << info.name;
  }
}

TEST(StudyParameters, UnknownNameIsAnErrorListingTheValidOnes) {
  const study::Study base = quick();
  try {
    (void)apply_parameters(base, {{"porosity", 0.1}});
    FAIL() << "no error";
  } catch (const calibrate::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'porosity'"), std::string::npos) << m;
    for (const auto& p : study_parameters()) EXPECT_NE(m.find(p.name), std::string::npos) << m;
  }
  // The UCS models take a subset: temperature is refused there, naming what they take.
  try {
    (void)apply_parameters(base, {{"temperature", 300.0}}, /*ucs_only=*/true);
    FAIL() << "no error";
  } catch (const calibrate::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'temperature' for the UCS test"), std::string::npos) << m;
    EXPECT_NE(m.find("control_gap"), std::string::npos) << m;
  }
  // A model evaluation with an unknown name is an error, not an infeasible point (and no DEM
  // run: the name is checked first).
  DemUcsModel ucs(base, "", 1);
  EXPECT_THROW((void)ucs.evaluate({{"porosity", 0.1}}, 1), calibrate::InputError);
  DemCreepModel creep(base, {});
  EXPECT_THROW((void)creep.evaluate({{"porosity", 0.1}}, 1), calibrate::InputError);
  // The [calibration] reader lists the valid keys.
  try {
    (void)read_calibration(R"([calibration]
[calibration.targets]
peak_stress_MPa = 30
[calibration.parameters.porosity_percent]
initial = 1
)",
                           "t.toml");
    FAIL() << "no error";
  } catch (const CalibrationFileError& e) {
    const std::string m = e.what();
    EXPECT_NE(
        m.find("t.toml:4: unknown parameter 'calibration.parameters.porosity_percent' (allowed: " +
               parameter_keys(/*ucs_only=*/true) + ")"),
        std::string::npos)
        << m;
  }
}

TEST(StudyParameters, InfeasibilityIsOnlyTheDocumentedErrors) {
  const auto note_of = [](auto thrower) -> std::string {
    try {
      thrower();
    } catch (...) {
      return infeasible_point_note();
    }
    return "";
  };
  EXPECT_EQ(note_of([] { throw std::runtime_error("genesis: could not place ball 3"); }),
            "genesis: could not place ball 3");
  EXPECT_EQ(note_of([] { throw creepdem::dem::InputError("tensile_strength = -1: must be >= 0"); }),
            "tensile_strength = -1: must be >= 0");
  EXPECT_THROW((void)note_of([] { throw std::logic_error("bug"); }), std::logic_error);
  EXPECT_THROW((void)note_of([] { throw std::out_of_range("map::at"); }), std::out_of_range);
  EXPECT_THROW((void)note_of([] {
                 throw fs::filesystem_error("disk", std::make_error_code(std::errc::io_error));
               }),
               fs::filesystem_error);
  EXPECT_THROW((void)note_of([] { throw 42; }), int);
}

#if defined(CALIBRATE_EXE) && defined(SWEEP_EXE)
int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(StudyParameters, EachCliRefusesAnUnknownNameListingTheValidOnes) {
  const fs::path dir = calibrate::testing::temp_dir("parameters-cli");
  const fs::path err = dir / "stderr.txt";
  // sweep --parameter
  EXPECT_EQ(
      run(std::string(SWEEP_EXE) +
          " studies/quick.toml --validate --parameter porosity --values 1 2> " + err.string()),
      2);
  std::string m = calibrate::testing::read(err);
  EXPECT_NE(m.find("--parameter = 'porosity': not a sweepable parameter (one of " +
                   parameter_keys() + ")"),
            std::string::npos)
      << m;
  // sweep --test ucs with a creep-only key
  EXPECT_EQ(run(std::string(SWEEP_EXE) +
                " studies/quick.toml --validate --test ucs --parameter temperature_K "
                "--values 300 2> " +
                err.string()),
            2);
  m = calibrate::testing::read(err);
  EXPECT_NE(
      m.find("--parameter = temperature_K: not available with --test ucs (the UCS model takes " +
             parameter_keys(true) + ")"),
      std::string::npos)
      << m;
  // calibrate: [calibration.parameters.<unknown>] in the study
  std::string text = calibrate::testing::read("studies/quick_calibrate.toml");
  const std::string from = "[calibration.parameters.cohesion_MPa]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "[calibration.parameters.porosity_percent]");
  const fs::path study = dir / "bad.toml";
  { std::ofstream(study) << text; }
  EXPECT_EQ(
      run(std::string(CALIBRATE_EXE) + " " + study.string() + " --validate 2> " + err.string()), 2);
  m = calibrate::testing::read(err);
  EXPECT_NE(m.find("unknown parameter 'calibration.parameters.porosity_percent' (allowed: " +
                   parameter_keys(true) + ")"),
            std::string::npos)
      << m;
  fs::remove_all(dir);
}
#endif

}  // namespace
