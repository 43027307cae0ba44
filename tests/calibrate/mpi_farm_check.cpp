// Run under mpirun -n 2: the same calibrations and sweep through the MPI farm and in a single
// process must agree bit for bit. Exit code 0 on every rank when they do.
#include <bit>
#include <cstdio>
#include <cstring>

#include "calibrate/mpi_farm.hpp"
#include "calibrate/sweep.hpp"
#include "synthetic_problems.hpp"

using namespace creepdem::calibrate;

namespace {

int compare(const CalibrationResult& a, const CalibrationResult& b, const char* label) {
  int bad = 0;
  if (a.trace.size() != b.trace.size()) {
    std::printf("%s: trace length %zu vs %zu\n", label, a.trace.size(), b.trace.size());
    return 1;
  }
  for (std::size_t i = 0; i < a.trace.size(); ++i)
    if (a.trace[i].parameters != b.trace[i].parameters ||
        a.trace[i].evaluation.responses != b.trace[i].evaluation.responses)
      ++bad;
  if (a.parameters != b.parameters || a.responses != b.responses) ++bad;
  std::printf("%s: %zu evaluations, converged %d/%d, %d differences\n", label, a.evaluations,
              a.converged, b.converged, bad);
  return bad == 0 && a.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession session(argc, argv);
  SyntheticRockModel model;
  MpiFarm farm(model);
  if (!farm.is_root()) {
    farm.serve();
    return 0;
  }
  int failures = 0;
  std::printf("MPI farm with %d ranks\n", session.size());
  for (const std::string strategy : {"staged", "joint"}) {
    auto o = testing::quiet_options(strategy);
    const auto single = run_calibration(testing::tied_problem(testing::kProblemB), model, o);
    o.executor = &farm;
    const auto farmed = run_calibration(testing::tied_problem(testing::kProblemB), model, o);
    failures += compare(single, farmed, strategy.c_str());
  }
  SweepSpec s;
  s.parameter = "control_gap";
  s.values = {0.0, 1e-5, 2e-5, 3e-5, 4e-5};
  s.specimen_seeds = {1, 2, 3};
  SerialExecutor serial;
  const auto a = run_sweep(s, model, serial, nullptr);
  const auto b = run_sweep(s, model, farm, nullptr);
  int sweep_bad = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    if (a.rows[i].evaluation.responses != b.rows[i].evaluation.responses) ++sweep_bad;
  std::printf("sweep: %zu rows, %d differences\n", a.rows.size(), sweep_bad);
  failures += sweep_bad;
  farm.shutdown();
  std::printf(failures == 0 ? "MPI farm matches the single-process run\n" : "MPI farm MISMATCH\n");
  return failures == 0 ? 0 : 1;
}
