// [test] hold_acceleration K (quasi-static holds): each hold runs at K times the RPT rate
// scale for a K-th of its DEM time while the lab clock keeps the schedule. Checked on the quick
// specimen (375 balls) against the unaccelerated run: the hold's DEM length and lab length
// (closed form), creep strain per hold, the steps saved; on the tiny one, exact resume inside
// an accelerated hold, and the input checks.
//
// Not quasi-static, not accelerable: on the tiny specimen (about 90 balls) the holds creep
// with late exponents -0.22 ... -0.24 instead of the quick specimen's -0.83 ... -0.87, and K = 4
// gives 35-40 % less creep per hold; the convergence study decides K for each study.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "helpers.hpp"
#include "resume_helpers.hpp"
#include "study/genesis.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

namespace {

std::string accelerated_text(const std::string& k, std::string t = tiny_text()) {
  replace(t, "continue_to_failure = false",
          "continue_to_failure = false\nhold_acceleration = " + k);
  return t;
}

Study accelerated(double k) {
  return parse_study(accelerated_text(std::to_string(k)), "tiny.toml", "studies");
}

struct Finished {
  RunRecord record;
  double dt = 0;  // the test's step at the end
};

Finished run_to_end(const Study& s, const Sample& sample) {
  UcmctRun r(s, sample);
  while (!r.done()) (void)r.advance(1e9);
  return {r.finish(), r.simulation().timestep()};
}

// Rows of one stage record by DEM time (as the report assigns them).
std::vector<const SeriesRow*> rows_of(const RunRecord& r, const StageRecord& st) {
  std::vector<const SeriesRow*> out;
  for (const auto& row : r.series)
    if (row.stage == st.index && row.t_dem >= st.t_dem_start && row.t_dem <= st.t_dem_end)
      out.push_back(&row);
  return out;
}

}  // namespace

TEST(HoldAcceleration, HoldsTakeAKthOfTheDemTimeWhileTheLabClockKeepsTheSchedule) {
  constexpr double k = 4.0;
  const Study base = load_study("studies/quick.toml");
  const Study fast = parse_study(accelerated_text("4", read_text("studies/quick.toml")),
                                 "studies/quick.toml", "studies");
  ASSERT_EQ(fast.test.hold_acceleration, k);
  EXPECT_EQ(sample_cache_key(base), sample_cache_key(fast));  // the same specimen
  const Sample sample = make_sample(base);
  const Finished a = run_to_end(base, sample), b = run_to_end(fast, sample);
  EXPECT_EQ(a.record.hold_acceleration, 1.0);
  EXPECT_EQ(b.record.hold_acceleration, k);
  EXPECT_EQ(a.record.time_scale, b.record.time_scale);
  const double ts = b.record.time_scale;
  ASSERT_EQ(a.record.stages.size(), b.record.stages.size());
  // A stage ends at the first chunk end past its length: one chunk of slack.
  const double chunk = fast.test.chunk_steps * b.dt;
  int holds = 0;
  double hold_dem_a = 0;
  for (std::size_t s = 0; s < b.record.stages.size(); ++s) {
    const StageRecord &sa = a.record.stages[s], &sb = b.record.stages[s];
    SCOPED_TRACE("stage " + std::to_string(sb.index) +
                 (sb.kind == StageKind::creep ? " creep" : " loading"));
    ASSERT_EQ(sa.kind, sb.kind);
    const auto rb = rows_of(b.record, sb);
    ASSERT_GE(rb.size(), 2u);
    const double dem = sb.t_dem_end - sb.t_dem_start, lab = rb.back()->t_lab - rb.front()->t_lab;
    if (sb.kind != StageKind::creep) {
      // Ramps keep the study's time scale.
      EXPECT_NEAR(lab, (rb.back()->t_dem - rb.front()->t_dem) / ts, 1e-9 * lab);
      continue;
    }
    ++holds;
    hold_dem_a += sa.t_dem_end - sa.t_dem_start;
    // DEM length lab_duration * ts / K; lab length lab_duration (closed form of the map).
    EXPECT_GE(dem, sb.lab_duration * ts / k * (1.0 - 1e-12));
    EXPECT_LE(dem, sb.lab_duration * ts / k + chunk * (1.0 + 1e-9));
    EXPECT_NEAR(lab, k * (rb.back()->t_dem - rb.front()->t_dem) / ts, 1e-9 * lab);
    EXPECT_NEAR(lab, sb.lab_duration, k * chunk / ts * (1.0 + 1e-9));
    // As many rows per hold as without acceleration (sample interval / K; log rows alike).
    const auto ra = rows_of(a.record, sa);
    EXPECT_NEAR(static_cast<double>(rb.size()), static_cast<double>(ra.size()),
                0.1 * static_cast<double>(ra.size()));
    // Creep strain per hold: the quasi-static result, within 2 % of the unaccelerated run's
    // (measured: -0.04, -0.13, +0.34 %; docs/performance.md, "Quasi-static holds").
    const double ca = sa.eps1_end - sa.eps1_start, cb = sb.eps1_end - sb.eps1_start;
    ASSERT_GT(ca, 0.0);
    EXPECT_NEAR(cb, ca, 0.02 * ca) << "creep " << cb << " vs " << ca;
  }
  EXPECT_EQ(holds, 3);
  // The lab clock never runs backwards and ends where the unaccelerated one does.
  for (std::size_t i = 1; i < b.record.series.size(); ++i)
    ASSERT_GE(b.record.series[i].t_lab, b.record.series[i - 1].t_lab) << "row " << i;
  EXPECT_NEAR(b.record.series.back().t_lab, a.record.series.back().t_lab,
              0.01 * a.record.series.back().t_lab);
  // The steps saved: (1 - 1/K) of the holds' steps (the step moves a little at rebuilds).
  const double saved = static_cast<double>(a.record.steps - b.record.steps);
  EXPECT_NEAR(saved, (1.0 - 1.0 / k) * hold_dem_a / a.dt,
              0.05 * (1.0 - 1.0 / k) * hold_dem_a / a.dt);
}

// A run stopped inside an accelerated hold and resumed from its checkpoint ends bit-identical
// to the uninterrupted one: the accelerated friction law and the lab-clock offset come back.
TEST(HoldAcceleration, ResumeInsideAnAcceleratedHoldIsBitIdentical) {
  const Study fast = accelerated(4.0);
  const Sample sample = make_sample(fast);
  UcmctRun a(fast, sample);
  while (!a.done()) (void)a.advance(1e9);
  UcmctRun b(fast, sample);
  // Into the second hold, so that one accelerated hold has already ended.
  int holds_seen = 0;
  std::string last;
  while (holds_seen < 2 || b.progress().t_dem - b.record().stages.back().t_dem_start < 1e-4) {
    (void)b.advance(0.0);
    const std::string phase = b.progress().phase;
    if (phase == "creep" && last != "creep") ++holds_seen;
    last = phase;
    ASSERT_FALSE(b.done());
  }
  const std::string dir = temp_dir("hold-acceleration-resume");
  const auto c = resume_through_file(fast, b, dir + "/ckpt.h5");
  expect_same_finished_run(a, *c);
  std::filesystem::remove_all(dir);
}

TEST(HoldAcceleration, BadValuesAreRejectedNamingTheKey) {
  for (const std::string bad : {"0.5", "0", "-2", "inf", "nan", "2e6", "\"fast\""}) {
    SCOPED_TRACE(bad);
    try {
      (void)parse_study(accelerated_text(bad), "tiny.toml", "studies");
      ADD_FAILURE() << "accepted hold_acceleration = " << bad;
    } catch (const StudyError& e) {
      EXPECT_NE(std::string(e.what()).find("test.hold_acceleration"), std::string::npos)
          << e.what();
    }
  }
  // The stage-1 search would measure the accelerated scale.
  std::string t = accelerated_text("4");
  replace(t, "mode = \"friction_rate_scale\"   # t_DEM / t_lab = 1 / rate_scale",
          "mode = \"lab_stage1_creep_strain\"\nlab_stage1_creep_strain = 1e-6\nmax_stage1_dem_s = "
          "0.01");
  try {
    (void)parse_study(t, "tiny.toml", "studies");
    ADD_FAILURE() << "accepted hold_acceleration with lab_stage1_creep_strain";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("lab_stage1_creep_strain"), std::string::npos) << e.what();
  }
  EXPECT_EQ(accelerated(1.0).test.hold_acceleration, 1.0);
  EXPECT_EQ(tiny_study().test.hold_acceleration, 1.0);
}
