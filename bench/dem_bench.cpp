// dem-bench: whole-engine cost per contact-step on a reference packing, printed as one JSON
// object. Protocol (docs/performance.md, "How to reproduce"): platens above and below the packing
// move toward each other at 0.003 m/s each, lateral sides free, LM with E* = 34.15 GPa,
// kappa* = 1.8, mu = 0.577, no damping, rho = 2737, timestep from the stable-step estimate.
// --model flatjoint puts flat joints on every pair within the installation gap; --model hybrid
// puts them where g < g_c (g_c solved for LM/FJ = 17.5 %) with RPT creep-slip friction.
// The LAMMPS conditions of scripts/bench_lammps.sh: --lateral periodic --period 0.0621
// --platens disks --stiffness constant --timestep <its dt> (x periodic, the top and bottom 3 mm
// of disks moving as rigid platens, kn = 34.15e9 N/m and ks = kn / 1.8 for every pair).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

#include "dem/packing_io.hpp"
#include "dem/simulation.hpp"
#include "rpt/friction_laws.hpp"
#include "study/drive_control.hpp"

using namespace creepdem;

namespace {
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"creepdem engine benchmark"};
  std::string packing, model = "linear", lateral = "free", platens = "walls",
                       stiffness = "deformability";
  long steps = 2000, warmup = 200;
  int threads = 1;
  double damping = 0.0, period = 0.0, timestep = 0.0;
  bool adapt = false;
  app.add_option("--packing", packing, "CSV x,y,r in metres")->required();
  app.add_option("--model", model, "linear | flatjoint | hybrid")
      ->check(CLI::IsMember({"linear", "flatjoint", "hybrid"}));
  app.add_option("--steps", steps, "timed cycles")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "untimed cycles first")->check(CLI::NonNegativeNumber);
  app.add_option("--lateral", lateral,
                 "free (the protocol) | walls (fixed side walls) | servo (side walls held at the "
                 "packing's 3.7 MPa) | periodic (x periodic with --period, as LAMMPS)")
      ->check(CLI::IsMember({"free", "walls", "servo", "periodic"}));
  app.add_option("--period", period,
                 "x period [m] for --lateral periodic (the shared packings: 0.0621 for 4k); the "
                 "cell starts at x = 0")
      ->check(CLI::PositiveNumber);
  app.add_option("--platens", platens,
                 "walls (the protocol) | disks (the disks within 3 mm of the bottom and top edge "
                 "move as rigid platens, as in scripts/bench_lammps.sh)")
      ->check(CLI::IsMember({"walls", "disks"}));
  app.add_option("--stiffness", stiffness,
                 "deformability (kn = E* 2 min(R) / (R1 + R2), the protocol) | constant (kn = "
                 "34.15e9 N/m for every pair, LAMMPS gran/hooke)")
      ->check(CLI::IsMember({"deformability", "constant"}));
  app.add_option("--timestep", timestep,
                 "fixed timestep [s] (default: the stable estimate, updated at every rebuild)")
      ->check(CLI::PositiveNumber);
  app.add_option("--damping", damping, "local damping coefficient (protocol: 0)")
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_flag("--adapt-threads", adapt,
               "the run driver's fallback under load (study/drive_control.hpp): between --threads "
               "and 1, re-measured every 10 s");
  CLI11_PARSE(app, argc, argv);
  if ((lateral == "periodic") != (period > 0.0)) {
    std::fprintf(stderr,
                 "dem-bench: --period is required with --lateral periodic and only allowed with it "
                 "(got --lateral %s, --period %g)\n",
                 lateral.c_str(), period);
    return 2;
  }
  try {
    omp_set_num_threads(threads);
    const auto disks = dem::read_packing_csv(packing);
    dem::LinearParams lm;
    lm.effective_modulus = 34.15e9;
    lm.stiffness_ratio = 1.8;
    if (stiffness == "constant") {
      lm.normal_stiffness = 34.15e9;
      lm.shear_stiffness = 34.15e9 / 1.8;
    }
    dem::LinearParams wall = lm;
    rpt::FrictionLaw law = rpt::ConstantFriction{0.577};
    if (model == "hybrid") law = rpt::RptCreepSlipFriction(rpt::RptCreepParams{});
    dem::EngineSettings settings;
    settings.local_damping = damping;
    dem::Simulation sim(settings, lm, law, wall, rpt::ConstantFriction{0.0});
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& d : disks) {
      sim.add_particle(d.x, d.y, d.r, 2737.0);
      xmin = std::min(xmin, d.x - d.r);
      xmax = std::max(xmax, d.x + d.r);
      ymin = std::min(ymin, d.y - d.r);
      ymax = std::max(ymax, d.y + d.r);
    }
    if (lateral == "periodic") sim.set_periodic_x(0.0, period);
    if (platens == "walls") {
      dem::Wall bottom;
      bottom.x0 = xmin - 1e-3;
      bottom.x1 = xmax + 1e-3;
      bottom.y0 = bottom.y1 = ymin;
      bottom.motion = dem::WallMotion::velocity;
      bottom.vy = 0.003;
      dem::Wall top = bottom;
      top.y0 = top.y1 = ymax;
      top.vy = -0.003;
      std::swap(top.x0, top.x1);
      sim.add_wall(bottom);
      sim.add_wall(top);
    } else {
      // A fixed degree of freedom keeps the velocity it is given (Simulation::set_fixity).
      std::size_t platen_disks = 0;
      for (std::size_t i = 0; i < disks.size(); ++i) {
        const double v =
            disks[i].y <= ymin + 3e-3 ? 0.003 : (disks[i].y >= ymax - 3e-3 ? -0.003 : 0.0);
        if (v == 0.0) continue;
        sim.set_velocity(static_cast<std::int32_t>(i), 0.0, v, 0.0);
        sim.set_fixity(static_cast<std::int32_t>(i), true, true);
        ++platen_disks;
      }
      if (platen_disks == 0)
        throw std::runtime_error(
            "--platens disks: no disk within 3 mm of the packing's bottom or top");
    }
    if (timestep > 0.0) sim.set_timestep(timestep);
    if (lateral != "free" && lateral != "periodic") {
      dem::Wall left;
      left.x0 = left.x1 = xmin;
      left.y0 = ymax + 1e-3;
      left.y1 = ymin - 1e-3;
      dem::Wall right;
      right.x0 = right.x1 = xmax;
      right.y0 = ymin - 1e-3;
      right.y1 = ymax + 1e-3;
      if (lateral == "servo") {
        for (auto* w : {&left, &right}) {
          w->motion = dem::WallMotion::servo;
          w->servo_target = 3.7e6;
          w->servo_max_speed = 1.0;
        }
        left.servo_dir_x = 1.0;
        right.servo_dir_x = -1.0;
      }
      sim.add_wall(left);
      sim.add_wall(right);
    }
    std::size_t fj = 0;
    if (model != "linear") {
      dem::FlatJointParams fp;
      fp.effective_modulus = 34.15e9;
      fp.stiffness_ratio = 1.8;
      fp.tensile_strength = 26.85e6;
      fp.cohesion = 49.48e6;
      fp.friction_angle = 30.0 * dem::kPi / 180.0;
      fp.num_elements = 2;
      const double g_o = 0.05e-3;
      const auto gaps = sim.pair_gaps();
      const double g_c = model == "flatjoint" ? std::numeric_limits<double>::max() / 2
                                              : dem::solve_control_gap(gaps, g_o, 0.175);
      dem::Rng rng(1, "bench");
      fj = sim.install_flat_joints(fp, std::min(g_c, g_o), g_o, rng).flat_joint;
    }
    sim.step(warmup);
    const auto rebuilds0 = sim.rebuild_count();
    double contacts_sum = 0.0;
    const long chunk = adapt ? 100 : std::max(1L, steps / 10);
    // With --adapt-threads the count changes between stretches as in study::drive_run
    // (stretches of 2 s, probes of 0.5 s, re-probes every 10 s to fit a short benchmark).
    study::ThreadGovernor governor(threads, 10.0, 0.5);
    double thread_steps = 0.0;  // sum of threads x steps, for the mean count used
    const auto t0 = std::chrono::steady_clock::now();
    auto now = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    for (long done = 0; done < steps;) {
      const int nt = adapt ? governor.threads() : threads;
      if (nt != omp_get_max_threads()) omp_set_num_threads(nt);
      const double s0 = now(), len = adapt ? governor.stretch_seconds(2.0) : 0.0;
      long ran = 0;
      do {
        const long n = std::min(chunk, steps - done);
        sim.step(n);
        done += n;
        ran += n;
        contacts_sum +=
            static_cast<double>(sim.active_contact_count() + sim.wall_contact_count()) * n;
      } while (adapt && done < steps && now() - s0 < len);
      thread_steps += static_cast<double>(nt) * static_cast<double>(ran);
      if (adapt) governor.record(nt, now() - s0, ran, now());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double contacts = contacts_sum / static_cast<double>(steps);
    const std::size_t contacts_end = sim.active_contact_count() + sim.wall_contact_count();
    std::printf(
        "{\"packing\": \"%s\", \"model\": \"%s\", \"lateral\": \"%s\", \"platens\": \"%s\", "
        "\"stiffness\": \"%s\", "
        "\"threads\": %d, \"adapt_threads\": %s, "
        "\"mean_threads\": %.2f, \"thread_switches\": %d, \"particles\": %zu, "
        "\"contacts\": %.1f, \"contacts_end\": %zu, \"flat_joints\": %zu, \"verlet_pairs\": %zu, "
        "\"steps\": %ld, "
        "\"timestep_s\": %.4e, \"rebuilds\": %lld, \"seconds\": %.4f, "
        "\"ns_per_contact_step\": %.2f, \"ns_per_particle_step\": %.2f, \"cpu\": \"%s\"}\n",
        packing.c_str(), model.c_str(), lateral.c_str(), platens.c_str(), stiffness.c_str(),
        threads, adapt ? "true" : "false", thread_steps / static_cast<double>(steps),
        governor.switches(), sim.particles().size(), contacts, contacts_end, fj, sim.pair_count(),
        steps, sim.timestep(), static_cast<long long>(sim.rebuild_count() - rebuilds0), seconds,
        1e9 * seconds / (contacts * static_cast<double>(steps)),
        1e9 * seconds / (static_cast<double>(sim.particles().size()) * static_cast<double>(steps)),
        cpu_model().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem-bench: %s\n", e.what());
    return 1;
  }
}
