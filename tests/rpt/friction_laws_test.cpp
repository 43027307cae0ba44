// The FrictionLaw list: names, factory, to_string, validation through the variant.
#include "rpt/friction_laws.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace creepdem::rpt {
namespace {

TEST(RptFrictionLaws, NamesInVariantOrder) {
  const std::vector<std::string> expect{"constant", "rpt_velocity", "rpt_creep"};
  EXPECT_EQ(friction_law_names(), expect);
}

TEST(RptFrictionLaws, FactoryAndToStringRoundTrip) {
  for (const auto& name : friction_law_names()) {
    const FrictionLaw law = make_friction_law(name);
    EXPECT_EQ(to_string(law), name);
    EXPECT_TRUE(validate(law).empty()) << name;
  }
  EXPECT_TRUE(std::holds_alternative<RptVelocityFriction>(make_friction_law("rpt_velocity")));
  EXPECT_TRUE(std::holds_alternative<RptCreepSlipFriction>(make_friction_law("rpt_creep")));
  EXPECT_TRUE(std::holds_alternative<ConstantFriction>(make_friction_law("constant")));
}

TEST(RptFrictionLaws, DefaultRptLawIsCreepSlip) {
  EXPECT_STREQ(DefaultRptFriction::kName, "rpt_creep");
}

TEST(RptFrictionLaws, UnknownNameThrowsWithNameAndChoices) {
  try {
    (void)make_friction_law("rpt");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown friction law 'rpt'; allowed: constant, rpt_velocity, rpt_creep");
  }
}

TEST(RptFrictionLaws, ValidateThroughVariant) {
  RptCreepParams p;
  p.mu_max = 0.0;
  const FrictionLaw law = RptCreepSlipFriction(p);
  const auto e = validate(law);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("friction.mu_max = 0"), std::string::npos);
  EXPECT_EQ(validate(FrictionLaw{ConstantFriction{-1.0}}).size(), 1u);
}

// Every law answers through the same call the kernels make, without allocation or throw.
TEST(RptFrictionLaws, AllLawsCapAtMaxMu) {
  for (const auto& name : friction_law_names()) {
    FrictionLaw law = make_friction_law(name);
    if (auto* c = std::get_if<ConstantFriction>(&law)) c->mu = 0.6;
    std::visit(
        [&](const auto& l) {
          static_assert(noexcept(l.update(1.0, 1.0, 1.0, 1.0, 1.0)));
          const auto r = l.update(1e6, 1e3, 1e3, 1e9, 1e-12);
          EXPECT_TRUE(r.slipping) << name;
          EXPECT_NEAR(r.shear_force, l.max_mu() * 1e3, 1e-9) << name;
        },
        law);
  }
}

}  // namespace
}  // namespace creepdem::rpt
