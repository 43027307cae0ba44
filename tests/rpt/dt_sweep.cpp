// Not a test: prints the numbers quoted in docs/rpt.md. Run by hand:
//   build-rpt/tests/rpt/rpt_dt_sweep
// Part 1 simulates the 1-DOF block of block_test.cpp for both laws over dt and prints the
// relative error of the steady speed against v* = 2 alpha0 S sinh(beta tau), the velocity
// oscillation over the averaging window (max - min) / v*, and for creep slip the error its
// discrete closed form predicts. Part 2 evaluates the closed-form limits for a DEM-sized disk.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "rpt/friction_laws.hpp"
#include "tests/rpt/block_driver.hpp"

using namespace creepdem::rpt;
using creepdem::rpt::testing::BlockResult;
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
  std::printf(
      "# Part 1: m=%g kg N=%g N ks=%g N/m S=%g alpha0*S=%.4g m/s beta=%.4f, "
      "spring limit 2/omega=%.4g s\n",
      s.mass, s.normal_force, s.ks, vp.eyring.rate_scale, law.alpha(), law.beta(), 2.0 / omega);
  for (double tau : {0.05, 0.1, 0.15, 0.2}) {
    s.tau = tau;
    const double n = s.normal_force, b = law.beta() / n;
    const double v_star = law.rate_sinh(tau);
    const double c = n / (law.beta() * std::hypot(v_star, 2.0 * law.alpha()));
    const double zeta = std::sqrt(s.ks * s.mass) / (2.0 * c);
    const double kappa_per_dt = 2.0 * law.alpha() * s.ks * b;
    const double dt_runaway = -std::log(std::tanh(0.5 * law.beta() * tau)) / kappa_per_dt;
    std::printf(
        "\n# tau=%.2f v*=%.4g m/s zeta=%.3g | velocity limit 2m/c=%.4g s | creep "
        "runaway %.4g s, bias ks dt/(2c)=%.4g*dt\n",
        tau, v_star, zeta, 2.0 * s.mass / c, dt_runaway, s.ks / (2.0 * c));
    std::printf("# %-9s %-11s %-11s %-11s %-11s %-11s\n", "dt[s]", "vel_err", "vel_osc",
                "creep_err", "creep_osc", "creep_pred");
    for (double dt : {1e-9, 1e-8, 1e-7, 2e-7, 5e-7, 7e-7, 1e-6, 2e-6, 3e-6, 5e-6, 6e-6, 6.3e-6,
                      6.5e-6, 1e-5, 3e-5}) {
      s.dt = dt;
      const double t_relax = 30.0 / (zeta * omega) + 30.0 * s.mass / c;
      s.window_start = std::max(2e-4, std::min(t_relax, 5e-3));
      s.t_end = 2.0 * s.window_start;
      const BlockResult rv = run_block(vel, s), rc = run_block(creep, s);
      auto err = [&](const BlockResult& r) { return r.finite ? r.mean_speed / v_star - 1 : NAN; };
      auto osc = [&](const BlockResult& r) {
        return r.finite ? (r.max_speed - r.min_speed) / v_star : NAN;
      };
      const double y = std::tanh(0.5 * b * tau * n) * std::exp(kappa_per_dt * dt);
      const double pred =
          y < 1.0 ? (2.0 * std::atanh(y) / b - tau * n) / (s.ks * dt) / v_star - 1.0 : INFINITY;
      std::printf("  %-9.3g %-11.4g %-11.4g %-11.4g %-11.4g %-11.4g\n", dt, err(rv), osc(rv),
                  err(rc), osc(rc), pred);
    }
  }

  // Part 2: 1 mm-radius disk (rho = 2650 kg/m3, t = 1 m), N = 1 kN, ks = 1 GN/m. In the exp
  // regime v >> alpha0 S the limits depend on the sliding speed only, not on S.
  const double m = 2650.0 * M_PI * 1e-6, n = 1e3, ks = 1e9, beta = law.beta();
  std::printf("\n# Part 2: m=%.3g kg N=%g N ks=%g N/m, spring limit 2 sqrt(m/ks)=%.3g s\n", m, n,
              ks, 2.0 * std::sqrt(m / ks));
  std::printf("# %-8s %-16s %-18s %-18s\n", "v[m/s]", "vel dt<2m*beta*v/N",
              "creep dt<N/(beta ks v)", "creep bias at 1e-7 s");
  for (double v : {1e-9, 1e-6, 1e-4, 1e-3, 1e-2}) {
    std::printf("  %-8.0e %-18.3g %-22.3g %-18.3g\n", v, 2.0 * m * beta * v / n,
                n / (beta * ks * v), 0.5 * beta * ks * v * 1e-7 / n);
  }
  return 0;
}
