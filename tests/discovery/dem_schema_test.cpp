// The study schema of the DEM path: the optional [contacts.stress_corrosion] table (read into
// dem::StressCorrosionParams, SI), its file:line errors and unknown-key rejection, and the
// ParameterOverrides a DEM fit varies. No DEM run.
#include <gtest/gtest.h>

#include <string>

#include "discovery/dem_base.hpp"
#include "models/errors.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

namespace {

namespace st = creepdem::study;

std::string quick_text() {
  const st::Study s = st::load_study(std::string(CREEPDEM_SOURCE_DIR) + "/studies/quick.toml");
  return s.text;
}

// quick.toml with `table` inserted ahead of [genesis]; returns the text and the table's line.
std::string with_table(const std::string& table, int* line = nullptr) {
  std::string t = quick_text();
  const auto pos = t.find("\n[genesis]");
  if (line) {
    int n = 1;
    for (std::size_t i = 0; i <= pos; ++i) n += t[i] == '\n';
    *line = n;  // line of the table header
  }
  t.insert(pos + 1, table + "\n");
  return t;
}

st::Study parse(const std::string& text) {
  return st::parse_study(text, "s.toml", std::string(CREEPDEM_SOURCE_DIR) + "/studies");
}

std::string all(const st::StudyError& e) {
  std::string m;
  for (const auto& x : e.messages()) m += x + "\n";
  return m;
}

TEST(DemSchema, StressCorrosionOffWithoutTable) {
  const st::Study s = parse(quick_text());
  EXPECT_FALSE(s.contacts.stress_corrosion.enabled);
}

TEST(DemSchema, StressCorrosionTableInSI) {
  const st::Study s = parse(with_table(
      "[contacts.stress_corrosion]\nrate_MPa_per_s = 80\nexponent = 10\nactivation_ratio = 0.3"));
  const auto& p = s.contacts.stress_corrosion;
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.rate, 80e6);
  EXPECT_DOUBLE_EQ(p.exponent, 10.0);
  EXPECT_DOUBLE_EQ(p.activation_ratio, 0.3);
  EXPECT_TRUE(p.validate().empty());
}

TEST(DemSchema, StressCorrosionErrorsNameFileLineKeyAndConstraint) {
  int line = 0;
  const std::string text = with_table(
      "[contacts.stress_corrosion]\nrate_MPa_per_s = -1\nactivation_ratio = 1.0\nexpo = 3", &line);
  try {
    (void)parse(text);
    FAIL() << "expected StudyError";
  } catch (const st::StudyError& e) {
    const std::string m = all(e);
    EXPECT_NE(
        m.find("s.toml:" + std::to_string(line + 1) +
               ":18: key 'contacts.stress_corrosion.rate_MPa_per_s' = -1: must be finite and >= 0"),
        std::string::npos)
        << m;
    EXPECT_NE(m.find("s.toml:" + std::to_string(line + 2) +
                     ":20: key 'contacts.stress_corrosion.activation_ratio' = 1: must be finite "
                     "and >= 0 and < 1"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("key 'contacts.stress_corrosion.exponent' is missing"), std::string::npos)
        << m;
    EXPECT_NE(m.find("s.toml:" + std::to_string(line + 3) +
                     ":1: key 'contacts.stress_corrosion.expo' is not part of the schema"),
              std::string::npos)
        << m;
    EXPECT_EQ(e.messages().size(), 4u) << m;
  }
}

TEST(DemSchema, OverridesSetCorrosionAndTemperatureOnly) {
  const st::Study s = parse(quick_text());
  st::ParameterOverrides o;
  creepdem::dem::StressCorrosionParams p;
  p.enabled = true;
  p.rate = 1e7;
  p.exponent = 5;
  p.activation_ratio = 0.2;
  o.stress_corrosion = p;
  o.temperature = 310.0;
  const st::Study u = st::with_overrides(s, o);
  EXPECT_TRUE(u.contacts.stress_corrosion.enabled);
  EXPECT_DOUBLE_EQ(u.contacts.stress_corrosion.rate, 1e7);
  EXPECT_DOUBLE_EQ(u.contacts.friction.eyring.temperature, 310.0);
  EXPECT_DOUBLE_EQ(u.contacts.flat_joint.tensile_strength, s.contacts.flat_joint.tensile_strength);
  const st::Study same = st::with_overrides(s, {});
  EXPECT_FALSE(same.contacts.stress_corrosion.enabled);
  EXPECT_DOUBLE_EQ(same.contacts.friction.eyring.temperature,
                   s.contacts.friction.eyring.temperature);
}

TEST(DemSchema, BaseOptionsTakeTheStudysExponentAndRatio) {
  const st::Study s = parse(with_table(
      "[contacts.stress_corrosion]\nrate_MPa_per_s = 1\nexponent = 7\nactivation_ratio = 0.4"));
  const auto o = creepdem::discovery::dem_base_options_for(s);
  EXPECT_DOUBLE_EQ(o.corrosion_exponent, 7.0);
  EXPECT_DOUBLE_EQ(o.corrosion_activation_ratio, 0.4);
  creepdem::discovery::DemBaseOptions bad;
  bad.rate_upper = bad.rate_lower;
  bad.corrosion_activation_ratio = 1.0;
  EXPECT_EQ(bad.validate().size(), 2u);
}

}  // namespace

namespace {

// The base fit's options are checked before any DEM run; messages name the option.
TEST(DemBaseFitOptions, BadBudgetAndUnknownStrengthAreRefusedNamingTheOption) {
  namespace d = creepdem::discovery;
  const auto study =
      creepdem::study::load_study(std::string(CREEPDEM_SOURCE_DIR) + "/studies/quick.toml");
  const creepdem::models::LabRecord empty;  // never read: the options fail first
  for (int runs : {-1, 0, 2, 1001}) {
    d::DemBaseFitOptions o;
    o.max_runs = runs;
    EXPECT_FALSE(o.validate().empty()) << runs;
    try {
      (void)d::fit_dem_base(study, empty, {}, o, {});
      ADD_FAILURE() << "max_runs " << runs << " accepted";
    } catch (const creepdem::models::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--base-fit-runs) = " + std::to_string(runs)),
                std::string::npos)
          << e.what();
    }
  }
  d::DemBaseFitOptions ok;
  EXPECT_TRUE(ok.validate().empty());
  ok.max_runs = 3;
  EXPECT_TRUE(ok.validate().empty());
  ok.strength_key = "cohesion";  // the SI name, not the key
  try {
    (void)d::fit_dem_base(study, empty, {}, ok, {});
    ADD_FAILURE() << "unknown strength key accepted";
  } catch (const creepdem::models::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'cohesion'"), std::string::npos) << m;
    EXPECT_NE(m.find("cohesion_MPa, tensile_strength_MPa"), std::string::npos)
        << m;  // the table's keys
  }
  d::DemBaseFitOptions bad_bracket;
  bad_bracket.strength_lower = 1.2;
  EXPECT_FALSE(bad_bracket.validate().empty());
}

}  // namespace
