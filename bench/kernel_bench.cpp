// Google Benchmark of the contact kernels alone (no neighbour search, no integration): the
// cost floor of one contact update.
#include <benchmark/benchmark.h>

#include <vector>

#include "dem/contact_models/flat_joint.hpp"
#include "dem/contact_models/linear.hpp"
#include "dem/rng.hpp"
#include "rpt/friction_laws.hpp"

using namespace creepdem;

namespace {
template <class Law>
void run_linear(benchmark::State& state, const Law& law) {
  const int n = 8192;
  dem::Rng rng(1);
  std::vector<double> gap(n), dsd(n), fs(n, 0.0), out(n);
  for (int k = 0; k < n; ++k) {
    gap[k] = -rng.uniform(0, 1e-6);
    dsd[k] = rng.uniform(-1e-3, 1e-3);
  }
  dem::LinearParams p;
  p.normal_stiffness = 3.4e10;
  p.shear_stiffness = 1.9e10;
  for (auto _ : state) {
    for (int k = 0; k < n; ++k) {
      const auto r = dem::update_linear(fs[k], 3.4e10, 1.9e10, p, law,
                                        dem::LinearKinematics{gap[k], 0.0, dsd[k], 1e-7}, 1e-3);
      fs[k] = r.spring_shear;
      out[k] = r.normal_force;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_LinearConstant(benchmark::State& s) { run_linear(s, rpt::ConstantFriction{0.577}); }
void BM_LinearRptCreep(benchmark::State& s) {
  run_linear(s, rpt::RptCreepSlipFriction(rpt::RptCreepParams{}));
}
void BM_LinearRptVelocity(benchmark::State& s) {
  run_linear(s, rpt::RptVelocityFriction(rpt::RptVelocityParams{}));
}

void BM_FlatJoint(benchmark::State& state) {
  const int n = 4096;
  dem::FlatJointParams p;
  p.effective_modulus = 34.15e9;
  p.stiffness_ratio = 1.8;
  p.tensile_strength = 26.85e6;
  p.cohesion = 49.48e6;
  p.friction_angle = 0.5236;
  p.num_elements = 2;
  dem::Rng rng(2);
  std::vector<dem::FlatJointState> st(n);
  std::vector<double> gap(n);
  for (int k = 0; k < n; ++k) {
    gap[k] = -rng.uniform(0, 1e-6);
    st[k] = dem::install_flat_joint(p, 0.7e-3, 0.8e-3, gap[k], false, 0.5);
  }
  const rpt::ConstantFriction law{0.577};
  double acc = 0;
  for (auto _ : state) {
    for (int k = 0; k < n; ++k) {
      const auto r = dem::update_flat_joint(
          st[k], law, dem::FlatJointKinematics{gap[k], 1e-12, 1e-10, 1e-5, 1e-7});
      acc += r.normal_force;
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
}  // namespace

BENCHMARK(BM_LinearConstant);
BENCHMARK(BM_LinearRptCreep);
BENCHMARK(BM_LinearRptVelocity);
BENCHMARK(BM_FlatJoint);
BENCHMARK_MAIN();
