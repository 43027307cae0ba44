// Disk cache (restart reuse, truncated last line) and worker-count independence.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "calibrate/cache.hpp"
#include "calibrate/evaluator.hpp"
#include "synthetic_problems.hpp"

namespace creepdem::calibrate {
namespace {

using testing::kProblemA;

std::string temp_path(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("creepdem-cal-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p.string();
}

void expect_identical(const CalibrationResult& a, const CalibrationResult& b) {
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].parameters, b.trace[i].parameters) << i;  // exact doubles
    EXPECT_EQ(a.trace[i].evaluation.responses, b.trace[i].evaluation.responses) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.trace[i].misfit),
              std::bit_cast<std::uint64_t>(b.trace[i].misfit))
        << i;
  }
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.responses, b.responses);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

class CacheStrategies : public ::testing::TestWithParam<std::string> {};

TEST_P(CacheStrategies, RestartReusesEveryEvaluation) {
  SyntheticRockModel inner;
  testing::CountingModel model(inner);
  auto o = testing::quiet_options(GetParam());
  o.cache_path = temp_path("cache-" + GetParam() + ".jsonl");
  const auto first = run_calibration(testing::tied_problem(kProblemA), model, o);
  const std::size_t runs = model.calls.load();
  EXPECT_EQ(runs, first.evaluations);
  EXPECT_EQ(first.model_runs, first.evaluations);
  const auto second = run_calibration(testing::tied_problem(kProblemA), model, o);
  EXPECT_EQ(model.calls.load(), runs);  // zero new model runs
  EXPECT_EQ(second.model_runs, 0u);
  expect_identical(first, second);
  for (const auto& t : second.trace) EXPECT_TRUE(t.from_cache);
}

INSTANTIATE_TEST_SUITE_P(CalibrateCache, CacheStrategies,
                         ::testing::Values("staged", "joint", "nlopt"));

TEST(CalibrateCache, TruncatedLastLineIsDroppedAndAppendingContinues) {
  const std::string path = temp_path("truncated.jsonl");
  SyntheticRockModel model;
  const std::string id = model.cache_identity();
  EvaluationRequest r1{{{"cohesion", 1e7}, {"effective_modulus", 3e10}}, 3};
  EvaluationRequest r2{{{"cohesion", std::nextafter(1e7, 2e7)}, {"effective_modulus", 3e10}},
                       3};  // next double up
  ASSERT_NE(r1.parameters.at("cohesion"), r2.parameters.at("cohesion"));
  const Evaluation e1 = model.evaluate(r1.parameters, r1.specimen_seed);
  {
    EvaluationCache c(path);
    c.store(id, r1, e1);
    EXPECT_FALSE(c.find(id, r2).has_value());                  // exact bits, not "close"
    EXPECT_FALSE(c.find(id, {r1.parameters, 4}).has_value());  // other specimen
    EXPECT_FALSE(c.find(id + "x", r1).has_value());            // other code version
  }
  {
    std::ofstream out(path, std::ios::app);
    out << "{\"key\":\"00\",\"identity\":\"synth";  // a write cut short by a kill
  }
  {
    EvaluationCache c(path);
    EXPECT_EQ(c.size(), 1u);
    EXPECT_EQ(c.skipped_lines(), 1u);
    const auto hit = c.find(id, r1);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->responses, e1.responses);
    c.store(id, r2, model.evaluate(r2.parameters, r2.specimen_seed));
  }
  EvaluationCache c(path);
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(c.skipped_lines(), 0u);
}

TEST(CalibrateParallel, ResultsDoNotDependOnWorkerCount) {
  SyntheticRockModel model;
  for (const std::string strategy : {"staged", "joint"}) {
    auto o = testing::quiet_options(strategy);
    o.staged.probes = 2;  // batch rounds in the staged strategy
    o.workers = 1;
    const auto one = run_calibration(testing::tied_problem(kProblemA), model, o);
    for (std::size_t w : {2u, 4u}) {
      o.workers = w;
      const auto many = run_calibration(testing::tied_problem(kProblemA), model, o);
      expect_identical(one, many);
    }
    EXPECT_TRUE(one.converged) << strategy;
  }
}

class ThrowingModel final : public Model {
 public:
  Evaluation evaluate(const std::map<std::string, double>& p, std::uint64_t) override {
    if (p.at("x") > 0.5) throw std::runtime_error("mesh failed at x=" + std::to_string(p.at("x")));
    return {{{"y", p.at("x")}}, true, ""};
  }
  std::string cache_identity() const override { return "throwing"; }
  std::vector<ParameterInfo> parameters() const override { return {{"x", "", 0.0}}; }
  std::vector<ResponseInfo> responses() const override { return {{"y", ""}}; }
};

TEST(CalibrateParallel, ModelExceptionsReachTheCaller) {
  ThrowingModel m;
  ThreadPoolExecutor pool(3);
  std::vector<EvaluationRequest> batch;
  for (double x : {0.1, 0.2, 0.7, 0.3}) batch.push_back({{{"x", x}}, 1});
  EXPECT_THROW((void)pool.evaluate(m, batch), std::runtime_error);
  batch.erase(batch.begin() + 2);
  const auto out = pool.evaluate(m, batch);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].responses.at("y"), 0.3);  // result i belongs to request i
}

// A long batch stores each result the moment it exists and reports progress as it goes: when one
// item throws, the disk cache still holds every item that finished (before, a batch was stored
// only once complete, so a kill or an error lost all of it).
TEST(CalibrateCache, FinishedEvaluationsOfABatchSurviveAFailureInIt) {
  const std::string path = temp_path("partial-batch.jsonl");
  ThrowingModel m;
  CalibrationProblem problem;
  problem.parameters = {{"x", 0.1, 0.0, 1.0, true, false}};
  problem.targets = {{"y", 0.5, 1.0, 0.0, 0.0}};
  const ParameterSpace space(problem);
  ThreadPoolExecutor pool(2);
  std::vector<std::size_t> reported;
  {
    EvaluationCache cache(path);
    Evaluator ev(problem, space, m, pool, &cache, 10,
                 [&](const ProgressReport& p) { reported.push_back(p.evaluations); });
    EXPECT_THROW((void)ev.evaluate({{0.1}, {0.2}, {0.7}, {0.3}}, 1, "batch"), std::runtime_error);
  }
  EXPECT_EQ(reported, (std::vector<std::size_t>{1, 2, 3}));  // one line per finished run
  EvaluationCache reopened(path);
  EXPECT_EQ(reopened.size(), 3u);
  for (double x : {0.1, 0.2, 0.3}) {
    const auto hit = reopened.find(m.cache_identity(), {{{"x", x}}, 1});
    ASSERT_TRUE(hit.has_value()) << x;
    EXPECT_EQ(hit->responses.at("y"), x);
  }
  EXPECT_FALSE(reopened.find(m.cache_identity(), {{{"x", 0.7}}, 1}).has_value());
}

// Records the executor's concurrency hint and the hint in force during each evaluation.
class HintModel final : public Model {
 public:
  Evaluation evaluate(const std::map<std::string, double>& p, std::uint64_t) override {
    seen_max = std::max(seen_max.load(), hint.load());
    return {{{"y", p.at("x")}}, true, ""};
  }
  void set_concurrent_evaluations(std::size_t n) override { hint = n; }
  std::string cache_identity() const override { return "hint"; }
  std::vector<ParameterInfo> parameters() const override { return {{"x", "", 0.0}}; }
  std::vector<ResponseInfo> responses() const override { return {{"y", ""}}; }
  std::atomic<std::size_t> hint{0}, seen_max{0};
};

// A lone evaluation (a Newton step) is told it runs alone, so the DEM model can give it every
// core; a full batch is told the worker count.
TEST(CalibrateParallel, ExecutorTellsTheModelHowManyEvaluationsRunAtOnce) {
  HintModel m;
  ThreadPoolExecutor pool(2);
  (void)pool.evaluate(m, {{{{"x", 0.1}}, 1}});
  EXPECT_EQ(m.hint.load(), 1u);
  EXPECT_EQ(m.seen_max.load(), 1u);
  std::vector<EvaluationRequest> batch;
  for (double x : {0.1, 0.2, 0.3}) batch.push_back({{{"x", x}}, 1});
  (void)pool.evaluate(m, batch);
  EXPECT_EQ(m.hint.load(), 2u);
  EXPECT_EQ(m.seen_max.load(), 2u);
  ThreadPoolExecutor big(5);
  (void)big.evaluate(m, batch);
  EXPECT_EQ(m.hint.load(), 3u);  // never more than the batch
}

}  // namespace
}  // namespace creepdem::calibrate
