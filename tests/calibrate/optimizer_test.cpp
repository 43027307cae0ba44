// Every NLopt algorithm and Ceres on a smooth, noise-free problem with a known optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calibrate/calibration.hpp"

namespace creepdem::calibrate {
namespace {

// a = p + 0.2 q^2, b = q (1 + 0.1 p): monotone, coupled, unique root at (p, q) = (0.3, 0.6).
class SmoothModel final : public Model {
 public:
  Evaluation evaluate(const std::map<std::string, double>& x, std::uint64_t) override {
    const double p = x.at("p"), q = x.at("q");
    return {{{"a", p + 0.2 * q * q}, {"b", q * (1.0 + 0.1 * p)}}, true, ""};
  }
  std::string cache_identity() const override { return "smooth-1"; }
  std::vector<ParameterInfo> parameters() const override {
    return {{"p", "", 0.0}, {"q", "", 0.0}};
  }
  std::vector<ResponseInfo> responses() const override { return {{"a", ""}, {"b", ""}}; }
};

constexpr double kP = 0.3, kQ = 0.6;

CalibrationProblem smooth_problem() {
  CalibrationProblem pr;
  pr.parameters = {{"p", 0.8, 0.05, 1.0, true, false}, {"q", 0.2, 0.05, 1.0, true, true}};
  // Tolerances far below what is checked, so the optimiser's own stopping rules decide.
  pr.targets = {{"a", kP + 0.2 * kQ * kQ, 1.0, 1e-9, 0.0},
                {"b", kQ * (1.0 + 0.1 * kP), 1.0, 1e-9, 0.0}};
  return pr;
}

struct Case {
  const char* algorithm;
  std::size_t budget;
  double tolerance;  // on p and q
};

class NloptAlgorithms : public ::testing::TestWithParam<Case> {};

TEST_P(NloptAlgorithms, FindsTheKnownOptimum) {
  const Case c = GetParam();
  SmoothModel model;
  CalibrationOptions o;
  o.strategy = "nlopt";
  o.nlopt.algorithm = c.algorithm;
  o.nlopt.xtol_rel = 1e-8;
  o.max_evaluations = c.budget;
  o.noise_seeds = 0;
  o.identifiability = false;
  const auto r = run_calibration(smooth_problem(), model, o);
  std::printf("%-10s evaluations %zu p %.6f q %.6f  %s\n", c.algorithm, r.evaluations,
              r.parameters.at("p"), r.parameters.at("q"), r.termination.c_str());
  EXPECT_NEAR(r.parameters.at("p"), kP, c.tolerance);
  EXPECT_NEAR(r.parameters.at("q"), kQ, c.tolerance);
  EXPECT_LE(r.evaluations, c.budget);
}

// Local methods to 1e-3 in 300 evaluations; the stochastic global ones to 2e-2 in 4000.
INSTANTIATE_TEST_SUITE_P(CalibrateOptimizer, NloptAlgorithms,
                         ::testing::Values(Case{"bobyqa", 300, 1e-3}, Case{"cobyla", 300, 1e-3},
                                           Case{"neldermead", 300, 1e-3}, Case{"sbplx", 300, 1e-3},
                                           Case{"crs2_lm", 4000, 2e-2}, Case{"esch", 4000, 2e-2},
                                           Case{"isres", 4000, 2e-2}),
                         [](const auto& info) { return std::string(info.param.algorithm); });

TEST(CalibrateOptimizer, CeresFindsTheKnownOptimum) {
  SmoothModel model;
  CalibrationOptions o;
  o.strategy = "joint";
  o.max_evaluations = 100;
  o.noise_seeds = 0;
  o.identifiability = true;
  const auto r = run_calibration(smooth_problem(), model, o);
  std::printf("ceres evaluations %zu p %.8f q %.8f  %s\n", r.evaluations_to_converge,
              r.parameters.at("p"), r.parameters.at("q"), r.termination.c_str());
  // Gauss-Newton with a 5 % central-difference step still converges to the exact root.
  EXPECT_NEAR(r.parameters.at("p"), kP, 1e-6);
  EXPECT_NEAR(r.parameters.at("q"), kQ, 1e-6);
  EXPECT_TRUE(r.identifiability.identifiable);
}

TEST(CalibrateOptimizer, NloptNamesRoundTrip) {
  const auto names = nlopt_algorithm_names();
  ASSERT_EQ(names.size(), 7u);
  for (const auto& n : names) {
    NloptOptions o;
    o.algorithm = n;
    EXPECT_TRUE(o.validate().empty()) << n;
  }
  EXPECT_TRUE(is_global_nlopt_algorithm("isres"));
  EXPECT_FALSE(is_global_nlopt_algorithm("bobyqa"));
}

}  // namespace
}  // namespace creepdem::calibrate
