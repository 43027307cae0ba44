// Not a test: prints steady sliding speed error and velocity oscillation of the 1-DOF block
// against dt for both RPT laws (the numbers quoted in docs/rpt.md). Run by hand:
//   build-rpt/tests/rpt/rpt_dt_sweep
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "rpt/friction_laws.hpp"
#include "tests/rpt/block_driver.hpp"

using namespace creepdem::rpt;
using creepdem::rpt::testing::BlockSetup;
using creepdem::rpt::testing::run_block;

int main() {
  RptVelocityParams vp;
  vp.eyring.rate_scale = 1e10;
  RptCreepParams cp;
  cp.eyring.rate_scale = 1e10;
  const RptVelocityFriction vel(vp);
  const RptCreepSlipFriction creep(cp);
  const EyringLaw& law = vel.law();
  BlockSetup s;
  const double omega = std::sqrt(s.ks / s.mass);
  std::printf("# m=%g kg N=%g N ks=%g N/m S=%g alpha0*S=%.4g m/s beta=%.4f spring limit 2/omega=%.4g s\n",
              s.mass, s.normal_force, s.ks, vp.eyring.rate_scale, law.alpha(), law.beta(),
              2.0 / omega);
  for (double tau : {0.05, 0.1, 0.15, 0.2}) {
    s.tau = tau;
    const double v_star = law.rate_sinh(tau);
    const double c = s.normal_force / (law.beta() * std::hypot(v_star, 2.0 * law.alpha()));
    const double dt_vel = 2.0 * s.mass / c;
    const double zeta = std::sqrt(s.ks * s.mass) / (2.0 * c);
    std::printf("\n# tau=%.2f v*=%.4g m/s  velocity-form limit 2m/c=%.4g s  zeta=%.3g  "
                "creep bias/dt = ks/(2c) = %.4g 1/s\n",
                tau, v_star, dt_vel, zeta, s.ks / (2.0 * c));
    std::printf("# %-10s %-12s %-12s %-12s %-12s\n", "dt[s]", "vel_err", "vel_osc", "creep_err",
                "creep_osc");
    for (double dt : {1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 2e-7, 3e-7, 5e-7, 7e-7, 1e-6, 1.5e-6, 2e-6,
                      3e-6, 5e-6, 6e-6, 6.3e-6, 6.5e-6, 7e-6, 1e-5, 3e-5}) {
      s.dt = dt;
      const double t_relax = 30.0 / (zeta * omega) + 30.0 * s.mass / c;
      s.window_start = std::max(2e-4, std::min(t_relax, 5e-3));
      s.t_end = 2.0 * s.window_start;
      if (s.t_end / dt > 2e7) continue;
      const auto rv = run_block(vel, s);
      const auto rc = run_block(creep, s);
      auto err = [&](const creepdem::rpt::testing::BlockResult& r) {
        return r.finite ? r.mean_speed / v_star - 1.0 : NAN;
      };
      auto osc = [&](const creepdem::rpt::testing::BlockResult& r) {
        return r.finite ? (r.max_speed - r.min_speed) / v_star : NAN;
      };
      std::printf("  %-10.3g %-12.4g %-12.4g %-12.4g %-12.4g\n", dt, err(rv), osc(rv), err(rc),
                  osc(rc));
    }
  }
  return 0;
}
