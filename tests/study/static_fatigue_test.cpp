// Static fatigue (study/static_fatigue.hpp): the ln t_f fit against closed forms, the option
// checks and the CLI's refusals, and the ordering of failure times on the tiny specimen with
// stress corrosion.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "dem/conventions.hpp"
#include "study/static_fatigue.hpp"

using namespace creepdem;
using namespace creepdem::study;
using namespace creepdem::study::testing;
namespace fs = std::filesystem;

namespace {

// The tiny study at 0.5 /s with the stress corrosion of studies/quick_fatigue.toml.
std::string tiny_corroded_text() {
  std::string t = tiny_text();
  replace(t, "loading_strain_rate_per_s = 0.05", "loading_strain_rate_per_s = 0.5");
  replace(t, "[genesis]",
          "[contacts.stress_corrosion]\nrate_MPa_per_s = 80\nexponent = 10\nactivation_ratio = "
          "0.3\n\n[genesis]");
  return t;
}

}  // namespace

// Exact data t = exp(a + b x): the fit returns a and b, and zero standard errors.
TEST(StaticFatigueFit, RecoversTheSlopeOfExactData) {
  const double a = 4.2, b = -17.5;
  std::vector<double> x, t;
  for (double f : {0.7, 0.75, 0.8, 0.85, 0.9, 0.95}) {
    x.push_back(f);
    t.push_back(std::exp(a + b * f));
  }
  const LogTimeFit fit = fit_log_time(x, t);
  EXPECT_NEAR(fit.slope, b, 1e-10);
  EXPECT_NEAR(fit.intercept, a, 1e-10);
  EXPECT_LT(fit.slope_se, 1e-7);
  EXPECT_EQ(fit.points, 6u);
}

// x = 1, 2, 3 and ln t = 1, 3, 2 by hand: xbar 2, Sxx 2, Sxy 1, slope 1/2, intercept 1,
// residuals -1/2, 1, -1/2, SSR 3/2, s^2 = 3/2; se(slope) = sqrt(3/4), se(intercept) =
// sqrt(3/2 (1/3 + 4/2)) = sqrt(7/2).
TEST(StaticFatigueFit, StandardErrorsMatchTheClosedForm) {
  const LogTimeFit fit = fit_log_time({1, 2, 3}, {std::exp(1.0), std::exp(3.0), std::exp(2.0)});
  EXPECT_NEAR(fit.slope, 0.5, 1e-12);
  EXPECT_NEAR(fit.intercept, 1.0, 1e-12);
  EXPECT_NEAR(fit.slope_se, std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(fit.intercept_se, std::sqrt(3.5), 1e-12);
  const LogTimeFit two = fit_log_time({0.8, 0.9}, {1e-2, 1e-3});
  EXPECT_NEAR(two.slope, std::log(1e-3 / 1e-2) / 0.1, 1e-9);
  EXPECT_TRUE(std::isnan(two.slope_se));
  EXPECT_THROW((void)fit_log_time({0.8}, {1.0}), dem::InputError);
  EXPECT_THROW((void)fit_log_time({0.8, 0.8}, {1.0, 2.0}), dem::InputError);
  EXPECT_THROW((void)fit_log_time({0.8, 0.9}, {1.0, 0.0}), dem::InputError);
}

TEST(StaticFatigueOptions, ParseNamesTheTokenThatIsNotANumber) {
  EXPECT_EQ(parse_fractions({"0.75", " 0.85", "9.5e-1"}, "--fractions"),
            (std::vector<double>{0.75, 0.85, 0.95}));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{}, {""}, {"0.8", "x"}, {"0.8abc"}, {"nan?"}}) {
    try {
      (void)parse_fractions(bad, "--fractions");
      ADD_FAILURE() << "accepted " << bad.size() << " token(s)";
    } catch (const dem::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--fractions: "), std::string::npos) << e.what();
    }
  }
}

TEST(StaticFatigueOptions, RefuseFractionsOutsideTheOpenUnitInterval) {
  FatigueOptions o;
  o.max_hold = 0.01;
  o.rate_window = 1e-4;
  o.fractions = {0.7, 0.9};
  EXPECT_NO_THROW(validate_fatigue_options(o, "--fractions"));
  for (const std::vector<double>& bad :
       {std::vector<double>{}, {0.0}, {1.0}, {0.8, -0.1}, {1.5}, {NAN}}) {
    o.fractions = bad;
    try {
      validate_fatigue_options(o, "--fractions");
      ADD_FAILURE() << "accepted " << bad.size() << " fraction(s)";
    } catch (const dem::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--fractions"), std::string::npos) << e.what();
    }
  }
  o.fractions = {0.8};
  o.rate_window = 0.02;  // longer than the cap
  EXPECT_THROW(validate_fatigue_options(o, "--fractions"), dem::InputError);
}

// Bad --fractions: a named error, a non-zero exit, no genesis and an earlier --out untouched.
TEST(StaticFatigueCli, BadFractionsAreRefusedBeforeAnyRun) {
  const std::string dir = temp_dir("fatigue-cli");
  const std::string study = write(dir + "/tiny.toml", tiny_text());
  fs::create_directories(dir + "/out");
  write(dir + "/out/fatigue.csv", "earlier results\n");
  for (const std::string f : {"0", "1", "0.8,1.2", "-0.5", "abc", "0.8,x", "''"}) {
    const CliResult r =
        creep("fatigue " + study + " --fractions " + f + " --max-hold-dem-s 0.01 --cache " + dir +
                  "/cache --out " + dir + "/out",
              dir);
    EXPECT_NE(r.rc, 0) << f;
    EXPECT_NE(r.err.find("--fractions"), std::string::npos) << f << ": " << r.err;
  }
  EXPECT_NE(creep("fatigue " + study + " --fractions abc --max-hold-dem-s 0.01", dir)
                .err.find("--fractions: 'abc' is not a number"),
            std::string::npos);
  const CliResult cap = creep(
      "fatigue " + study + " --fractions 0.8 --max-hold-dem-s -1 --cache " + dir + "/cache", dir);
  EXPECT_NE(cap.rc, 0);
  EXPECT_NE(cap.err.find("--max-hold-dem-s -1: the hold cap must be finite and > 0"),
            std::string::npos)
      << cap.err;
  const CliResult ucs =
      creep("fatigue " + study + " --fractions 0.8 --max-hold-dem-s 0.01 --ucs-MPa -3 --cache " +
                dir + "/cache",
            dir);
  EXPECT_NE(ucs.rc, 0);
  EXPECT_NE(ucs.err.find("--ucs-MPa -3"), std::string::npos) << ucs.err;
  EXPECT_EQ(read_text(dir + "/out/fatigue.csv"), "earlier results\n");
  EXPECT_FALSE(fs::exists(dir + "/cache"));
  EXPECT_FALSE(fs::exists(dir + "/out.partial"));
  fs::remove_all(dir);
}

// With stress corrosion, a higher stress fraction does not fail later than a lower one. The
// fractions are 0.1 apart or more: on this 90-ball specimen neighbouring fractions 0.05 apart
// can swap (0.70 failed at 22.1 ms, 0.75 at 26.9 ms), specimen noise, docs/static_fatigue.md.
TEST(StaticFatigueProperty, HigherStressFailsNoLaterWithStressCorrosion) {
  const std::string dir = temp_dir("fatigue-property");
  const Study s = parse_study(tiny_corroded_text(), "tiny_fatigue.toml", "studies");
  FatigueOptions o;
  o.fractions = {0.6, 0.7, 0.8};
  o.max_hold = 0.03;
  o.rate_window = o.max_hold / 200.0;
  RunOptions opt;
  opt.cache_dir = dir + "/cache";
  const FatigueResult r = run_static_fatigue(s, o, {}, opt);
  ASSERT_TRUE(r.ucs_measured);
  ASSERT_TRUE(r.stress_corrosion);
  ASSERT_EQ(r.holds.size(), 3u);
  // Ordering time: on the ramp 0, censored beyond the cap.
  auto t_of = [&](const FatigueHold& h) {
    return h.outcome == FatigueOutcome::failed_on_loading ? 0.0
           : h.outcome == FatigueOutcome::censored        ? INFINITY
                                                          : h.t_failure;
  };
  // Not vacuous: the two higher fractions fail in their holds, within the cap.
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(r.holds[k].outcome, FatigueOutcome::failed) << r.holds[k].fraction;
    EXPECT_GT(r.holds[k].t_failure, 0.0);
    EXPECT_LT(r.holds[k].t_failure, o.max_hold);
  }
  for (std::size_t k = 1; k < 3; ++k)
    EXPECT_LE(t_of(r.holds[k]), t_of(r.holds[k - 1]))
        << r.holds[k].fraction << " vs " << r.holds[k - 1].fraction;
  // Censored holds are not fitted: the fit has exactly the failed ones.
  std::size_t failed = 0;
  for (const auto& h : r.holds) failed += h.outcome == FatigueOutcome::failed ? 1 : 0;
  if (failed >= 2) {
    ASSERT_TRUE(r.fit.has_value());
    EXPECT_EQ(r.fit->points, failed);
    EXPECT_LT(r.fit->slope, 0.0);
  }
  const std::string csv = fatigue_csv(r);
  EXPECT_NE(csv.find("0.8,"), std::string::npos) << csv;
  fs::remove_all(dir);
}

// The rate window and stress-loss delay keys of the hold: read in DEM seconds, 0 (absent)
// keeps a 50th (a tenth) of the hold, a negative window is refused with the key named.
TEST(StaticFatigueOptions, RateWindowKeyIsReadAndChecked) {
  EXPECT_EQ(tiny_study().test.failure.creep_rate_window, 0.0);
  EXPECT_EQ(tiny_study().test.failure.stress_loss_delay, 0.0);
  const Study s = parse_study(
      tiny_text() +
          "\n[test.failure]\ncreep_rate_window_dem_s = 2.5e-4\nstress_loss_delay_dem_s = 7.5e-4\n",
      "w.toml", "studies");
  EXPECT_DOUBLE_EQ(s.test.failure.creep_rate_window, 2.5e-4);
  EXPECT_DOUBLE_EQ(s.test.failure.stress_loss_delay, 7.5e-4);
  try {
    (void)parse_study(tiny_text() + "\n[test.failure]\ncreep_rate_window_dem_s = -1\n", "w.toml",
                      "studies");
    ADD_FAILURE() << "accepted a negative window";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("test.failure.creep_rate_window_dem_s"), std::string::npos)
        << e.what();
  }
}
