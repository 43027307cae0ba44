// Verification of the CVODE path against closed forms (docs/physics.md eqs. 6.1-1, 6.2-1;
// damage_burgers.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/model_registry.hpp"
#include "models/simulate.hpp"

namespace creepdem::models {
namespace {

// Salt-like parameters: tau_K = eta_K/E_K = 1e4 s.
const BurgersParams kBurgers{8e9, 2e16, 5e9, 5e13};

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

double closed_constant(const BurgersParams& p, double s, double t) {
  // docs/physics.md eq. 6.1-1
  return s / p.maxwell_modulus + s * t / p.maxwell_viscosity +
         s / p.kelvin_modulus * (1.0 - std::exp(-p.kelvin_modulus * t / p.kelvin_viscosity));
}

TEST(ModelsBurgersCvode, ConstantStressMatchesClosedForm) {
  const BurgersModel model;
  const double s = 10e6;
  const LoadHistory h{PiecewiseLinear({0.0}, {s}), {}};
  const auto times = linspace(0.0, 3e5, 61);
  const auto p = kBurgers.to_vector();
  const auto r = simulate(model, p, h, times);
  ASSERT_EQ(r.times.size(), times.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double ref = closed_constant(kBurgers, s, times[i]);
    worst = std::max(worst, std::abs(r.strain[i] - ref) / ref);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_FALSE(r.failed);
}

TEST(ModelsBurgersCvode, SteppedLoadingMatchesBoltzmannSuperposition) {
  const BurgersModel model;
  // Steps 0 -> 5 -> 12 -> 4 MPa at t = 0, 1e5, 2e5 s: superposition of jumps (eq. 6.2-1).
  const std::vector<double> ts{0.0, 1e5, 1e5, 2e5, 2e5};
  const std::vector<double> vs{5e6, 5e6, 12e6, 12e6, 4e6};
  const LoadHistory h{PiecewiseLinear(ts, vs), {}};
  const auto times = linspace(0.0, 3e5, 121);
  const auto p = kBurgers.to_vector();
  const auto r = simulate(model, p, h, times);
  ASSERT_EQ(r.times.size(), times.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    double ref = closed_constant(kBurgers, 5e6, t);
    if (t >= 1e5) ref += closed_constant(kBurgers, 7e6, t - 1e5);
    if (t >= 2e5) ref += closed_constant(kBurgers, -8e6, t - 2e5);
    worst = std::max(worst, std::abs(r.strain[i] - ref) / std::abs(ref));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(ModelsBurgersCvode, RampsAndHoldsMatchClosedFormSuperposition) {
  const BurgersModel model;
  // Ramp to 10 MPa in 1000 s, hold, unload to 2 MPa in 500 s, hold.
  const PiecewiseLinear stress({0.0, 1000.0, 1e5, 1.005e5, 2e5}, {0.0, 10e6, 10e6, 2e6, 2e6});
  const LoadHistory h{stress, {}};
  const auto times = linspace(10.0, 2e5, 200);
  const auto p = kBurgers.to_vector();
  const auto r = simulate(model, p, h, times);
  ASSERT_EQ(r.times.size(), times.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double ref =
        burgers_strain(kBurgers.maxwell_modulus, kBurgers.maxwell_viscosity,
                       kBurgers.kelvin_modulus, kBurgers.kelvin_viscosity, stress, times[i]);
    worst = std::max(worst, std::abs(r.strain[i] - ref) / std::abs(ref));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(ModelsBurgersClosedForm, JumpSuperpositionEqualsConstantStressFormula) {
  const PiecewiseLinear stress({0.0}, {7e6});
  for (double t : {0.0, 1.0, 1e3, 1e5}) {
    const double a = burgers_strain(kBurgers.maxwell_modulus, kBurgers.maxwell_viscosity,
                                    kBurgers.kelvin_modulus, kBurgers.kelvin_viscosity, stress, t);
    EXPECT_NEAR(a, closed_constant(kBurgers, 7e6, t), 1e-12 * std::abs(a));
  }
}

TEST(ModelsDamageBurgers, FailsAtAnalyticTime) {
  const DamageBurgersModel model;
  const DamageBurgersParams dp{8e9, 2e16, 5e9, 5e13, 1e-9, 3.0};
  const double s = 20e6;
  const double tf = damage_failure_time(dp, s);  // 1/((r+1) A sigma^r) = 31250 s
  ASSERT_NEAR(tf, 1.0 / (4.0 * 1e-9 * 8000.0), 1e-9 * tf);
  const LoadHistory h{PiecewiseLinear({0.0}, {s}), {}};
  const auto times = linspace(0.0, 2.0 * tf, 101);
  const auto p = dp.to_vector();
  SimulationSettings set;
  set.damage_margin = 1e-4;  // D_f = 1 - 1e-4: t(D_f) = t_f (1 - 1e-4^(r+1)) = t_f (1 - 1e-16)
  const auto r = simulate(model, p, h, times, set);
  ASSERT_TRUE(r.failed);
  EXPECT_EQ(r.failure_reason, "damage");
  EXPECT_NEAR(r.failure_time, tf, 1e-6 * tf);
  // Trajectory before failure follows the closed form D(t) and strain(t).
  ASSERT_GT(r.times.size(), 10u);
  for (std::size_t i = 0; i < r.times.size(); ++i) {
    EXPECT_NEAR(r.states[i][2], damage_closed_form_damage(dp, s, r.times[i]), 1e-7);
    const double ref = damage_closed_form_strain(dp, s, r.times[i]);
    EXPECT_NEAR(r.strain[i], ref, 1e-6 * ref);
  }
  EXPECT_LT(r.times.back(), tf);
}

TEST(ModelsDamageBurgers, StrainRateRunawayEventFires) {
  const DamageBurgersModel model;
  // tau_K = 100 s, so near t_f = 31250 s only the damaged Maxwell dashpot contributes:
  // rate = sigma/(eta_M (1 - D)) = 1e-7 at 1 - D = 1e-2, i.e. t = t_f (1 - 1e-8).
  const DamageBurgersParams dp{8e9, 2e16, 5e9, 5e11, 1e-9, 3.0};
  const double s = 20e6;
  const LoadHistory h{PiecewiseLinear({0.0}, {s}), {}};
  const double tf = damage_failure_time(dp, s);
  SimulationSettings set;
  set.max_strain_rate = 1e-7;
  const auto times = linspace(0.0, 2.0 * tf, 51);
  const auto r = simulate(model, dp.to_vector(), h, times, set);
  ASSERT_TRUE(r.failed);
  EXPECT_EQ(r.failure_reason, "strain_rate");
  EXPECT_LT(r.failure_time, tf);
  // Closed-form event time: 1 - D = sigma/(eta_M cap) and 1 - D = (1 - t/t_f)^(1/(r+1)).
  const double intact = s / (dp.maxwell_viscosity * 1e-7);
  const double t_event = tf * (1.0 - std::pow(intact, dp.damage_exponent + 1.0));
  EXPECT_NEAR(r.failure_time, t_event, 1e-6 * tf);
}

TEST(ModelsNortonBurgers, LinearExponentEqualsLinearBurgers) {
  // n = 1, A_N = sigma_u/eta_M reproduces the linear Maxwell dashpot exactly.
  const BurgersModel linear(MaxwellDashpot::linear), norton(MaxwellDashpot::norton);
  const std::vector<double> pl = kBurgers.to_vector();
  const std::vector<double> pn{kBurgers.maxwell_modulus,
                               kReferenceStress / kBurgers.maxwell_viscosity, 1.0,
                               kBurgers.kelvin_modulus, kBurgers.kelvin_viscosity};
  const LoadHistory h{PiecewiseLinear({0.0, 100.0, 1e5, 1.001e5}, {0.0, 8e6, 8e6, 1e6}), {}};
  const auto times = linspace(50.0, 2e5, 80);
  const auto a = simulate(linear, pl, h, times);
  const auto b = simulate(norton, pn, h, times);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(a.strain[i], b.strain[i], 1e-8 * a.strain[i]);
}

TEST(ModelsNortonBurgers, SteadyRateFollowsPowerLaw) {
  const BurgersModel norton(MaxwellDashpot::norton);
  const std::vector<double> pn{8e9, 1e-12, 4.0, 5e9, 5e13};
  const LoadHistory h{PiecewiseLinear({0.0}, {10e6}), {}};
  const std::vector<double> times{1e6};
  const auto r = simulate(norton, pn, h, times);
  // Kelvin rate after 100 tau_K is exp(-100) smaller; the remainder is A (sigma/sigma_u)^n.
  // Tolerance: the Kelvin-state error (~rtol * eps_K) times E_K/eta_K, far below 1e-6 relative.
  EXPECT_NEAR(r.strain_rate[0], 1e-12 * std::pow(10.0, 4.0), 1e-6 * 1e-8);
}

TEST(ModelsArrhenius, ViscosityFactorScalesTime) {
  // With a constant temperature T, the factor f rescales time: eps_T(t) = eps_T0(t/f) minus the
  // elastic part, which is rate-independent.
  const BurgersModel model;
  SimulationSettings set;
  set.arrhenius = ArrheniusLaw{54000.0, 294.15};
  const double temp = 333.15;
  const double f = set.arrhenius->viscosity_factor(temp);
  EXPECT_NEAR(f, std::exp(54000.0 / kGasConstant * (1.0 / 333.15 - 1.0 / 294.15)), 1e-15);
  const LoadHistory hot{PiecewiseLinear({0.0}, {10e6}), PiecewiseLinear({0.0}, {temp})};
  const LoadHistory ref{PiecewiseLinear({0.0}, {10e6}), {}};
  const auto p = kBurgers.to_vector();
  const std::vector<double> t_hot{1e4, 5e4};
  const std::vector<double> t_ref{1e4 / f, 5e4 / f};
  const auto a = simulate(model, p, hot, t_hot, set);
  const auto b = simulate(model, p, ref, t_ref, set);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(a.strain[i], b.strain[i], 1e-8 * a.strain[i]);
}

TEST(ModelsSimulate, InvalidParametersNameKeyAndBound) {
  const BurgersModel model;
  const std::vector<double> bad{-1.0, 2e16, 5e9, 5e13};
  const LoadHistory h{PiecewiseLinear({0.0}, {1e6}), {}};
  const std::vector<double> times{1.0};
  try {
    (void)simulate(model, bad, h, times);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("burgers.maxwell_modulus = -1"), std::string::npos);
  }
  EXPECT_THROW((void)make_model("nope"), InputError);
}

}  // namespace
}  // namespace creepdem::models
