// Confined creep (test.confining_stress): the UCMCT with servoed lateral walls, its sigma3
// column, and the DEM reference reader that compare and discover use on it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "helpers.hpp"
#include "models/report/reference.hpp"
#include "study/record_io.hpp"
#include "study/results.hpp"
#include "study/study_file.hpp"
#include "study/ucmct.hpp"

using namespace creepdem;
using namespace creepdem::study;

namespace {
Study confined(double sigma3_mpa) {
  std::string t = study::testing::tiny_text();
  study::testing::replace(
      t, "initial_stress_MPa = 0.5 ",
      "initial_stress_MPa = 0.5\nconfining_stress_MPa = " + std::to_string(sigma3_mpa) + " ");
  return parse_study(t, "tiny_confined.toml", "studies");
}
}  // namespace

TEST(ConfinedCreep, LateralStressHeldDuringEveryHold) {
  const double s3 = 2e6;
  const Study s = confined(2.0);
  ASSERT_DOUBLE_EQ(s.test.confining_stress, s3);
  const RunRecord r = run_study(s, {study::testing::temp_dir("confined"), {}});
  int holds = 0;
  for (const auto& st : r.stages) {
    if (st.kind != StageKind::creep) continue;
    ++holds;
    double mean = 0, worst = 0;
    std::size_t n = 0;
    for (const auto& row : r.series) {
      if (row.t_dem < st.t_dem_start || row.t_dem > st.t_dem_end) continue;
      const double e = std::fabs(row.sigma3 - s3) / s3;
      mean += e;
      worst = std::max(worst, e);
      ++n;
    }
    ASSERT_GT(n, 5u);
    // Within 1 % on average over the hold, 5 % at any sampled row (crack waves).
    EXPECT_LT(mean / static_cast<double>(n), 0.01) << "stage " << st.index;
    EXPECT_LT(worst, 0.05) << "stage " << st.index;
    EXPECT_GT(st.eps1_end - st.eps1_start, 0.0) << "stage " << st.index;  // it creeps
  }
  EXPECT_EQ(holds, 3);
  // The DEM reference reader sees a triaxial record: sigma3 present, compare uses the deviator.
  const auto dir = study::testing::temp_dir("confined-out");
  write_outputs(dir, r);
  const auto ref = models::make_reference_reader("dem", dir + "/results.h5", "")->read();
  ASSERT_TRUE(ref.record.has_confining());
  const auto q = ref.record.deviator();
  ASSERT_EQ(q.size(), ref.record.size());
  const std::size_t last = q.size() - 1;
  EXPECT_NEAR(q[last], ref.record.axial_stress[last] - ref.record.confining_stress[last], 1e-6);
}

TEST(ConfinedCreep, UniaxialUnlessTheStudyGivesSigma3) {
  const Study s = parse_study(study::testing::tiny_text(), "tiny.toml", "studies");
  EXPECT_EQ(s.test.confining_stress, 0.0);
}

TEST(ConfinedCreep, StudyAndScheduleSigma3MustAgreeAndStayBelowTheFirstStage) {
  std::string t = study::testing::tiny_text();
  study::testing::replace(t, "initial_stress_MPa = 0.5 ",
                          "initial_stress_MPa = 0.5\nconfining_stress_MPa = 4.0 ");
  try {
    (void)parse_study(t, "bad.toml", "studies");
    FAIL() << "sigma3 above the first stage accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("confining_stress_MPa"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
  }
  std::string n = study::testing::tiny_text();
  study::testing::replace(n, "initial_stress_MPa = 0.5 ",
                          "initial_stress_MPa = 0.5\nconfining_stress_MPa = -1 ");
  EXPECT_THROW((void)parse_study(n, "neg.toml", "studies"), StudyError);
}

TEST(ConfinedCreep, ResumeFromACheckpointIsBitIdentical) {
  // The confining walls and their servo state live in the engine checkpoint.
  const Study s = confined(2.0);
  const Sample sample = make_sample(s);
  UcmctRun a(s, sample);
  while (!a.done()) (void)a.advance(1e9);
  UcmctRun b(s, sample);
  while (b.advance(1e9) != AdvanceResult::stage_end) {}
  UcmctRun c(s, b.sim_archive(), b.runner_archive(), b.record());
  while (!c.done()) (void)c.advance(1e9);
  const auto fa = a.sim_archive(), fc = c.sim_archive();
  EXPECT_TRUE(fa.reals == fc.reals);
  const RunRecord ra = a.finish(), rc = c.finish();
  ASSERT_EQ(ra.series.size(), rc.series.size());
  for (std::size_t k = 0; k < ra.series.size(); ++k)
    EXPECT_EQ(ra.series[k].sigma3, rc.series[k].sigma3);
}

// The UCS modulus is fitted on the deviator (the triaxial convention): a record whose sigma1 =
// sigma3 + E eps above a 3 MPa deviator, with a stiffer start below it (consolidation), gives E
// exactly. Fitting sigma1 over [0.1, 0.5] of the sigma1 peak instead (the uniaxial rule) would
// reach into the start (deviator 1.5 MPa at sigma3 = 5 MPa) and miss E.
TEST(ConfinedCreep, UcsModulusIsTheDeviatorSlopeBetween10And50PercentOfItsPeak) {
  const double E = 30e9, s3 = 5e6, q_peak = 60e6;
  RunRecord r;
  r.peak_stress = s3 + q_peak;
  for (int i = 0; i <= 400; ++i) {
    SeriesRow row;
    row.t_dem = i;
    const double q = q_peak * i / 400.0;
    // Below 3 MPa the curve is three times stiffer; above it linear with slope E.
    const double q0 = 3e6;
    row.eps1 = q < q0 ? q / (3 * E) : q0 / (3 * E) + (q - q0) / E;
    row.sigma1 = s3 + q;
    row.sigma3 = s3;
    r.series.push_back(row);
  }
  EXPECT_NEAR(ucs_modulus(r, &SeriesRow::eps1), E, 1e-9 * E);
  // Uniaxial (sigma3 = 0), the same curve: the rule is the sigma1 window, unchanged.
  for (auto& row : r.series) {
    row.sigma1 -= s3;
    row.sigma3 = 0;
  }
  r.peak_stress = q_peak;
  EXPECT_NEAR(ucs_modulus(r, &SeriesRow::eps1), E, 1e-9 * E);
}

// The calibration's UCS runs keep the study's sigma3: run_ucs_test on a confined study holds the
// lateral stress, reaches a higher peak than unconfined, and its modulus is the deviator's.
TEST(ConfinedCreep, UcsTestOfAConfinedStudyIsAConfinedCompressionTest) {
  const Study u = parse_study(study::testing::tiny_text(), "tiny.toml", "studies");
  const Study c = confined(2.0);
  const UcsResult a = run_ucs_test(u), b = run_ucs_test(c);
  ASSERT_GT(b.series.size(), 10u);
  double mean = 0;
  int n = 0;
  for (const auto& row : b.series) {
    if (row.sigma1 > b.peak_stress * 0.9) break;  // before the peak region
    if (row.sigma1 < 2.5e6) continue;             // consolidated
    mean += row.sigma3;
    ++n;
  }
  ASSERT_GT(n, 3);
  EXPECT_NEAR(mean / n, 2e6, 0.05 * 2e6);
  EXPECT_GT(b.peak_stress, a.peak_stress);
  EXPECT_GT(b.youngs_modulus, 0.0);
  std::vector<double> x, y;
  double s3p = 0, best = -1;
  for (const auto& row : b.series) {
    x.push_back(row.eps1);
    y.push_back(row.sigma1 - row.sigma3);
    if (row.sigma1 > best) {
      best = row.sigma1;
      s3p = row.sigma3;
    }
  }
  const double q = b.peak_stress - s3p;
  EXPECT_EQ(b.youngs_modulus, fit_slope(x, y, 0.1 * q, 0.5 * q));
}
