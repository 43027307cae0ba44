// EffectBurgersModel: every effect at its neutral value is Burgers, and each effect on its own
// matches its closed form under constant stress.
#include <gtest/gtest.h>

#include <cmath>

#include "models/burgers_closed_form.hpp"
#include "models/effect_burgers.hpp"
#include "models/errors.hpp"
#include "models/simulate.hpp"

namespace {

namespace m = creepdem::models;

constexpr double kEm = 8e9, kEtaM = 2e15, kEk = 2e10, kEtaK = 1e14, kSigma = 20e6;

m::LoadHistory jump_history() {
  return {m::PiecewiseLinear({0.0, 0.0, 1e5}, {0.0, kSigma, kSigma}), {}};
}

std::vector<double> times() {
  std::vector<double> t;
  for (double x = 0.0; x <= 1e5; x += 5e3) t.push_back(x);
  return t;
}

double burgers(double t) {
  return m::burgers_strain(kEm, kEtaM, kEk, kEtaK, jump_history().stress, t);
}

m::SimulationSettings tight() {
  m::SimulationSettings s;
  s.relative_tolerance = 1e-11;
  s.strain_absolute_tolerance = 1e-15;
  return s;
}

TEST(EffectBurgers, AllEffectsNeutralIsBurgers) {
  m::EffectSwitches on{true, true, true, true, true, true};
  const m::EffectBurgersModel model(on, m::EffectSettings{});
  EXPECT_EQ(model.name(), "burgers+seating+norton+damage+arrhenius+degradation+drift");
  // Neutral: a = 0, n = 1, A_D at its lower bound, Q = 0, tau_d huge, no drift or offset.
  const std::vector<double> p{kEm, kEtaM, kEk, kEtaK, 0.0, 3e6, 1.0, 1e-40, 0.0, 1e14, 0.0, 0.0};
  ASSERT_TRUE(model.validate(p).empty());
  const auto t = times();
  const auto r = m::simulate(model, p, jump_history(), t, tight());
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(r.strain[i], burgers(t[i]), 1e-7 * std::abs(burgers(t[i])) + 1e-12) << t[i];
}

TEST(EffectBurgers, EachEffectMatchesItsClosedForm) {
  const auto t = times();
  const m::EffectSettings set{};
  {  // seating: elastic strain (1/E)[s + s_c ln((1 - a e^{-s/s_c})/(1 - a))]
    m::EffectSwitches on;
    on.seating = true;
    const double a = 0.4, sc = 5e6;
    const auto r =
        m::simulate(m::EffectBurgersModel(on, set),
                    std::vector<double>{kEm, kEtaM, kEk, kEtaK, a, sc}, jump_history(), t, tight());
    const double extra = sc * std::log((1 - a * std::exp(-kSigma / sc)) / (1 - a)) / kEm;
    for (std::size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(r.strain[i], burgers(t[i]) + extra, 1e-9) << t[i];
  }
  {  // degradation: eps_Mv = sigma tau/eta (e^{t/tau} - 1)
    m::EffectSwitches on;
    on.degradation = true;
    const double tau = 4e4;
    const auto r =
        m::simulate(m::EffectBurgersModel(on, set),
                    std::vector<double>{kEm, kEtaM, kEk, kEtaK, tau}, jump_history(), t, tight());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double lin = kSigma * t[i] / kEtaM;
      const double deg = kSigma * tau / kEtaM * std::expm1(t[i] / tau);
      EXPECT_NEAR(r.strain[i], burgers(t[i]) - lin + deg, 1e-9) << t[i];
    }
  }
  {  // Norton about sigma_ref: rate (sigma/eta)(sigma/sigma_ref)^(n-1)
    m::EffectSwitches on;
    on.norton = true;
    const double n = 2.5;
    const auto r =
        m::simulate(m::EffectBurgersModel(on, set), std::vector<double>{kEm, kEtaM, kEk, kEtaK, n},
                    jump_history(), t, tight());
    const double f = std::pow(kSigma / set.norton_reference_stress, n - 1.0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double lin = kSigma * t[i] / kEtaM;
      EXPECT_NEAR(r.strain[i], burgers(t[i]) + (f - 1.0) * lin, 1e-9) << t[i];
    }
  }
  {  // drift and offset are additive
    m::EffectSwitches on;
    on.drift = true;
    const auto r = m::simulate(m::EffectBurgersModel(on, set),
                               std::vector<double>{kEm, kEtaM, kEk, kEtaK, 1e-9, 2e-4},
                               jump_history(), t, tight());
    for (std::size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(r.strain[i], burgers(t[i]) + 1e-9 * t[i] + 2e-4, 1e-9) << t[i];
  }
  {  // Arrhenius at constant T: every viscous term runs with viscosities times exp(Q/R(1/T-1/T0))
    m::EffectSwitches on;
    on.arrhenius = true;
    m::LoadHistory h = jump_history();
    const double temp = 303.15, q = 50e3;
    h.temperature = m::PiecewiseLinear({0.0, 1e5}, {temp, temp});
    const auto r = m::simulate(m::EffectBurgersModel(on, set),
                               std::vector<double>{kEm, kEtaM, kEk, kEtaK, q}, h, t, tight());
    const double f = std::exp(q / m::kGasConstant * (1 / temp - 1 / set.reference_temperature));
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = m::burgers_strain(kEm, kEtaM * f, kEk, kEtaK * f, h.stress, t[i]);
      EXPECT_NEAR(r.strain[i], e, 1e-9) << t[i];
    }
  }
}

TEST(EffectBurgers, InvalidSettingsNameTheKey) {
  m::EffectSettings s;
  s.damage_exponent = -1.0;
  try {
    const m::EffectBurgersModel model(m::EffectSwitches{}, s);
    FAIL() << "expected InputError";
  } catch (const m::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("effects.damage_exponent"), std::string::npos);
  }
}

}  // namespace

namespace {

// The two transient effects: neutral is Burgers; on, each matches its closed form under
// constant stress (power-law transient added to Burgers; Kelvin unit with the stress-scaled
// modulus and viscosity).
TEST(EffectBurgers, TransientEffectsNeutralAndClosedForm) {
  const auto t = times();
  const m::EffectSettings set{};  // sigma_ref = 10 MPa, n = 1
  m::EffectSwitches both;
  both.power_transient = both.stress_transient = true;
  {
    const m::EffectBurgersModel model(both, set);
    EXPECT_EQ(model.name(), "burgers+power_transient+stress_transient");
    const std::vector<double> p{kEm, kEtaM, kEk, kEtaK, 1e-12, 0.3, 0.0, 0.0};
    const auto r = m::simulate(model, p, jump_history(), t, tight());
    for (std::size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(r.strain[i], burgers(t[i]), 1e-7 * std::abs(burgers(t[i])) + 1e-11) << t[i];
  }
  {
    m::EffectSwitches on;
    on.power_transient = true;
    const double a = 3e-4, mm = 0.3;
    const auto r =
        m::simulate(m::EffectBurgersModel(on, set),
                    std::vector<double>{kEm, kEtaM, kEk, kEtaK, a, mm}, jump_history(), t, tight());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e =
          burgers(t[i]) + a * (kSigma / set.norton_reference_stress) * std::pow(t[i] / 3600.0, mm);
      EXPECT_NEAR(r.strain[i], e, 1e-7 * e) << t[i];
    }
  }
  {
    m::EffectSwitches on;
    on.stress_transient = true;
    const double ke = -0.05, kv = 0.03;
    const auto r = m::simulate(m::EffectBurgersModel(on, set),
                               std::vector<double>{kEm, kEtaM, kEk, kEtaK, ke, kv}, jump_history(),
                               t, tight());
    const double ds = (kSigma - set.norton_reference_stress) / 1e6;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = m::burgers_strain(kEm, kEtaM, kEk * std::exp(ke * ds),
                                         kEtaK * std::exp(kv * ds), jump_history().stress, t[i]);
      EXPECT_NEAR(r.strain[i], e, 1e-7 * e) << t[i];
    }
  }
}

}  // namespace
