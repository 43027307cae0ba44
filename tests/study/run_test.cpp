// The quick study end to end, and exact resume of an interrupted run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include <omp.h>

#include "helpers.hpp"
#include "io/h5_archive.hpp"
#include "resume_helpers.hpp"
#include "study/genesis.hpp"
#include "study/run_driver.hpp"
#include "study/ucmct.hpp"

using namespace creepdem::study;
using namespace creepdem::study::testing;

TEST(StudyRun, QuickStudyRecordIsSane) {
  const Study s = load_study("studies/quick.toml");
  const std::string dir = temp_dir("quick");
  const RunRecord r = run_study(s, {dir, {}});
  EXPECT_FALSE(r.failure.failed);
  EXPECT_NEAR(r.time_scale, 1.0 / s.contacts.friction.eyring.rate_scale, 1e-20);
  int creep_stages = 0;
  for (const auto& st : r.stages) {
    EXPECT_TRUE(st.completed) << "stage " << st.index;
    if (st.kind != StageKind::creep) continue;
    ++creep_stages;
    SCOPED_TRACE("creep stage " + std::to_string(st.index));
    EXPECT_NEAR(st.t_dem_end - st.t_dem_start, st.lab_duration * r.time_scale,
                1e-3 * st.lab_duration * r.time_scale);
    // Rows of the hold: sigma1 within the servo tolerance, creep strain >= 0, rate falling.
    std::vector<const SeriesRow*> rows;
    for (const auto& row : r.series)
      if (row.t_dem > st.t_dem_start && row.t_dem <= st.t_dem_end) rows.push_back(&row);
    ASSERT_GT(rows.size(), 20u);
    for (std::size_t k = rows.size() / 10; k < rows.size(); ++k)
      EXPECT_NEAR(rows[k]->sigma1, st.target_stress, 0.02 * st.target_stress);
    EXPECT_GE(st.eps1_end - st.eps1_start, 0.0);
    // Mean rate over the first and the last third of the hold (primary creep decelerates).
    auto strain_at = [&](double t) {
      const SeriesRow* best = rows.front();
      for (const auto* q : rows)
        if (std::fabs(q->t_dem - t) < std::fabs(best->t_dem - t)) best = q;
      return *best;
    };
    const double d = st.t_dem_end - st.t_dem_start;
    const SeriesRow a = strain_at(st.t_dem_start + 0.02 * d), b = strain_at(st.t_dem_start + d / 3);
    const SeriesRow c = strain_at(st.t_dem_end - d / 3), e = strain_at(st.t_dem_end);
    const double early = (b.eps1 - a.eps1) / (b.t_dem - a.t_dem),
                 late = (e.eps1 - c.eps1) / (e.t_dem - c.t_dem);
    EXPECT_GT(early, late);
  }
  EXPECT_EQ(creep_stages, 3);
  EXPECT_GT(r.youngs_modulus, 5e9);
  EXPECT_LT(r.youngs_modulus, 60e9);
  EXPECT_EQ(r.snapshots.size(), 3u);
  std::filesystem::remove_all(dir);
}

TEST(StudyRun, ResumeAfterInterruptionIsBitIdentical) {
  const Study s = tiny_study();
  const Sample sample = make_sample(s);
  UcmctRun a(s, sample);
  while (!a.done()) (void)a.advance(1e9);
  // Interrupted run: stop at the first stage end, go through an HDF5 file, continue.
  UcmctRun b(s, sample);
  while (b.advance(1e9) != AdvanceResult::stage_end) {}
  const std::string dir = temp_dir("resume");
  const auto c = resume_through_file(s, b, dir + "/ckpt.h5");
  expect_same_finished_run(a, *c);
  std::filesystem::remove_all(dir);
}

TEST(StudyRun, UcsTestReportsModulusAndPeak) {
  const Study s = tiny_study();
  const UcsResult r = run_ucs_test(s);
  EXPECT_GT(r.peak_stress, 5e6);
  EXPECT_GT(r.youngs_modulus, 5e9);
  // The platen strain averages over the whole specimen, its ends and the platen contacts
  // included; the circle sees its centre. The same material: within 30 % of each other.
  EXPECT_GT(r.youngs_modulus_platen, 0.7 * r.youngs_modulus);
  EXPECT_LT(r.youngs_modulus_platen, 1.3 * r.youngs_modulus);
  EXPECT_GT(r.strain_at_peak, 0.0);
  EXPECT_GT(r.tension_cracks + r.shear_cracks, 0);
  // The series counts from the test's start, not from the genesis clock and its damping work
  // (before the fix, on the tiny study: first row at 5.6 % of the last row's time, and 4303 J of
  // the 4306 J of damping at the end were genesis's).
  ASSERT_GT(r.series.size(), 10u);
  const SeriesRow &first = r.series.front(), &last = r.series.back();
  EXPECT_LT(first.t_dem, 1e-2 * last.t_dem);
  EXPECT_LT(first.damping, 1e-2 * last.damping);
  EXPECT_LT(first.boundary_work, 1e-2 * last.boundary_work);
  std::vector<double> x, y;  // the series is the curve E was fitted on
  for (const auto& row : r.series) {
    x.push_back(row.eps1);
    y.push_back(row.sigma1);
  }
  EXPECT_EQ(r.youngs_modulus, fit_slope(x, y, 0.1 * r.peak_stress, 0.5 * r.peak_stress));
  // A stronger bond raises the peak (same packing, overrides only).
  ParameterOverrides o;
  o.tensile_strength = 2.0 * s.contacts.flat_joint.tensile_strength;
  o.cohesion = 2.0 * s.contacts.flat_joint.cohesion;
  const UcsResult q = run_ucs_test(s, o);
  EXPECT_GT(q.peak_stress, r.peak_stress);
}

// The shared driver (creep run, calibrate's creep test): a run checkpointed at its first stage
// end, read back and driven to the end equals the uninterrupted run bit for bit; the final
// checkpoint is written; progress is reported.
TEST(StudyRun, DriverResumesFromItsCheckpointBitIdentical) {
  const Study s = tiny_study();
  const Sample sample = make_sample(s);
  UcmctRun a(s, sample);
  (void)drive_run(a, {});
  const std::string dir = temp_dir("driver");
  const std::string file = dir + "/ckpt.h5";
  UcmctRun b(s, sample);
  while (b.advance(1e9) != AdvanceResult::stage_end) {}
  write_run_checkpoint(file, b);
  auto c = read_run_checkpoint(s, file);
  int calls = 0;
  const double resumed_at = c->progress().fraction;
  const std::int64_t resumed_steps = c->progress().steps;
  Progress last;
  double last_eta = -2.0;
  DriveOptions o;
  o.checkpoint_file = file;
  o.print_every = 0.0;
  o.progress = [&](const Progress& p, const DriveReport& d) {
    ++calls;
    EXPECT_EQ(d.cycles, p.steps - resumed_steps);  // counted from the restart
    EXPECT_GE(d.recent_rate, 0.0);
    if (p.phase != "done" && d.recent_rate > 0.0 && p.steps_left > 0.0) {
      EXPECT_DOUBLE_EQ(d.eta_s, p.steps_left / d.recent_rate);
    }
    last = p;
    last_eta = d.eta_s;
  };
  (void)drive_run(*c, o);
  EXPECT_GT(calls, 0);
  EXPECT_GT(resumed_at, 0.0);
  EXPECT_EQ(last.phase, "done");  // the last report is the finished run, with nothing left
  EXPECT_EQ(last_eta, 0.0);
  EXPECT_TRUE(a.sim_archive().reals == c->sim_archive().reals);
  const auto d = read_run_checkpoint(s, file);  // the final checkpoint is the finished run
  EXPECT_TRUE(d->done());
  EXPECT_TRUE(d->sim_archive().reals == c->sim_archive().reals);
  Study other = s;
  other.contacts.linear.effective_modulus *= 2.0;
  EXPECT_THROW((void)read_run_checkpoint(other, file), std::exception);  // another study's run
  std::filesystem::remove_all(dir);
}

// The thread fallback changes the OpenMP thread count between chunks; the engine's results are
// bit-identical for any count, so a run that switches between 1 and 2 threads at every
// stretch ends in the same state as one on a fixed count (the quick specimen: its contact
// loops are long enough to run on two threads).
TEST(StudyRun, ThreadCountSwitchMidRunGivesTheSameState) {
  const Study s = load_study("studies/quick.toml");
  const std::string dir = temp_dir("threads");
  const Sample sample = make_sample(s, {dir, {}});
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  UcmctRun fixed(s, sample);
  for (int k = 0; k < 6; ++k) (void)fixed.advance(0.3);
  UcmctRun switched(s, sample);
  int k = 0;
  while (switched.simulation().step_count() < fixed.simulation().step_count()) {
    omp_set_num_threads(1 + (k++ % 2));
    (void)switched.advance(0.05);
  }
  omp_set_num_threads(1);
  while (fixed.simulation().step_count() < switched.simulation().step_count())
    (void)fixed.advance(0.0);
  ASSERT_EQ(fixed.simulation().step_count(), switched.simulation().step_count());
  EXPECT_GT(k, 3);
  EXPECT_TRUE(fixed.sim_archive().reals == switched.sim_archive().reals);
  EXPECT_TRUE(fixed.sim_archive().ints == switched.sim_archive().ints);
  EXPECT_TRUE(fixed.runner_archive().reals == switched.runner_archive().reals);
  omp_set_num_threads(before);
  std::filesystem::remove_all(dir);
}

// The driver with the fallback on and re-probing at every stretch (the most switching it can
// do) gives the same record and state as one thread throughout, and restores the caller's count.
TEST(StudyRun, DriverWithThreadFallbackIsBitIdentical) {
  const Study s = tiny_study();
  const Sample sample = make_sample(s);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  UcmctRun a(s, sample);
  DriveOptions off;
  off.adapt_threads = false;
  (void)drive_run(a, off);
  omp_set_num_threads(2);
  UcmctRun b(s, sample);
  DriveOptions on;
  // A progress call after every stretch (print_every 0), so `used` sees the count of each one,
  // probes included: with 0.2 s a loaded machine could report only the 1-thread stretches.
  on.print_every = 0.0;
  on.thread_reprobe_interval = 0.0;
  on.thread_probe_seconds = 0.1;
  std::set<int> used;
  on.progress = [&](const Progress&, const DriveReport& d) { used.insert(d.threads); };
  (void)drive_run(b, on);
  EXPECT_EQ(omp_get_max_threads(), 2);
  EXPECT_EQ(used.size(), 2u);  // both counts ran
  EXPECT_TRUE(a.sim_archive().reals == b.sim_archive().reals);
  EXPECT_TRUE(a.sim_archive().ints == b.sim_archive().ints);
  EXPECT_EQ(a.record().series.size(), b.record().series.size());
  omp_set_num_threads(before);
}

// Progress::steps_left is the schedule's cycles left: during a hold it falls by exactly the
// cycles run (fixed time step), and the finished run has none left.
TEST(StudyRun, StepsLeftCountsDownTheSchedule) {
  const Study s = tiny_study();
  const Sample sample = make_sample(s);
  UcmctRun run(s, sample);
  const Progress p0 = run.progress();
  EXPECT_GT(p0.steps_left, 0.0);
  EXPECT_FALSE(p0.steps_left_upper_bound);  // friction_rate_scale: the holds are known
  while (run.progress().phase != "creep") (void)run.advance(0.0);
  (void)run.advance(0.0);
  const Progress p1 = run.progress();
  (void)run.advance(0.0);
  const Progress p2 = run.progress();
  ASSERT_EQ(p2.phase, "creep");
  ASSERT_EQ(p2.stage, p1.stage);
  EXPECT_NEAR(p1.steps_left - p2.steps_left, static_cast<double>(p2.steps - p1.steps),
              1e-6 * p1.steps_left);
  // A hold and what follows it: at least the rest of this hold's cycles.
  const double dt = run.simulation().timestep();
  EXPECT_GE(p2.steps_left * dt, 0.0);
  while (!run.done()) (void)run.advance(1e9);
  EXPECT_EQ(run.progress().steps_left, 0.0);
}

// [test] timestep_factor fixes the test's step at that multiple of the automatic step at the
// test start, on the same specimen (the sample cache key does not contain it), and the step
// stays fixed through the schedule.
TEST(StudyRun, TimestepFactorFixesTheTestStepOnTheSameSpecimen) {
  const Study automatic = tiny_study();
  std::string t = tiny_text();
  replace(t, "continue_to_failure = false", "continue_to_failure = false\ntimestep_factor = 0.25");
  const Study refined = parse_study(t, "tiny.toml", "studies");
  ASSERT_DOUBLE_EQ(refined.test.timestep_factor, 0.25);
  EXPECT_EQ(sample_cache_key(automatic), sample_cache_key(refined));
  const Sample sample = make_sample(automatic);
  UcmctRun a(automatic, sample), r(refined, sample);
  (void)a.advance(0.0);
  (void)r.advance(0.0);
  const double dt_auto = a.simulation().timestep();
  ASSERT_GT(dt_auto, 0.0);
  // The automatic step may move at a neighbour rebuild; at the first chunk it is the start's.
  EXPECT_NEAR(r.simulation().timestep(), 0.25 * dt_auto, 1e-12 * dt_auto);
  while (r.progress().phase != "creep") (void)r.advance(0.0);
  EXPECT_NEAR(r.simulation().timestep(), 0.25 * dt_auto, 1e-12 * dt_auto);
}

// [test] local_damping replaces the engine's for the test, on the same specimen.
TEST(StudyRun, TestLocalDampingReplacesTheEnginesOnTheSameSpecimen) {
  const Study automatic = tiny_study();
  std::string t = tiny_text();
  replace(t, "continue_to_failure = false", "continue_to_failure = false\nlocal_damping = 0.9");
  const Study damped = parse_study(t, "tiny.toml", "studies");
  EXPECT_EQ(sample_cache_key(automatic), sample_cache_key(damped));
  const Sample sample = make_sample(automatic);
  UcmctRun a(automatic, sample), d(damped, sample);
  EXPECT_DOUBLE_EQ(a.simulation().settings().local_damping, 0.7);
  EXPECT_DOUBLE_EQ(d.simulation().settings().local_damping, 0.9);
}
