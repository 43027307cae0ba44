// Checkpoint and restart: every piece of state that influences later cycles goes into the
// archive, so a restored simulation continues bit-identically. Contact sets, walls, circles
// and cracks are written from their field lists (dem/archive_fields.hpp): one array per field.
#include <algorithm>
#include <cmath>

#include "dem/archive_fields.hpp"
#include "dem/checkpoint_check.hpp"
#include "dem/simulation.hpp"
#include "dem/simulation_detail.hpp"

namespace creepdem::dem {

using detail::from_i64;
using detail::to_i64;

namespace {
std::vector<double> settings_vector(const EngineSettings& s, const LinearParams& a,
                                    const LinearParams& b, double wall_mu) {
  return {s.timestep_safety,
          s.skin,
          s.track_energy ? 1.0 : 0.0,
          s.density_scaling_dt,
          a.effective_modulus,
          a.stiffness_ratio,
          a.normal_stiffness,
          a.shear_stiffness,
          a.normal_damping_ratio,
          a.shear_damping_ratio,
          a.dashpot_no_tension ? 1.0 : 0.0,
          b.effective_modulus,
          b.stiffness_ratio,
          b.normal_stiffness,
          b.shear_stiffness,
          b.normal_damping_ratio,
          b.shear_damping_ratio,
          b.dashpot_no_tension ? 1.0 : 0.0,
          wall_mu};
}
}  // namespace

Archive Simulation::checkpoint() const {
  Archive a;
  a.texts["format"] = kCheckpointFormat;
  a.reals["settings/values"] =
      settings_vector(settings_, neighbour_set().params, walls_.contact(), walls_.friction().mu);
  a.texts["settings/friction_law"] = rpt::to_string(friction_);
  // Stress corrosion can be switched between cycles, so it is state, not a fixed setting.
  const auto& sc = settings_.stress_corrosion;
  a.reals["state/stress_corrosion"] = {sc.enabled ? 1.0 : 0.0, sc.rate, sc.exponent,
                                       sc.activation_ratio};
  a.reals["state/local_damping"] = {settings_.local_damping};
  a.ints["settings/friction_law_index"] = {static_cast<std::int64_t>(friction_.index())};
  a.reals["boundary/periodic_x"] = {periodic_.x0, periodic_.length};
  a.units["boundary/periodic_x"] = "m";
  a.reals["energy/dropped_slip_work"] = {dropped_slip_work_};
  a.reals["energy/dashpot_work"] = {dashpot_work_};
  a.ints["clock/stage"] = {stage_};
  a.ints["clock/flags"] = {nl_.valid() ? 1 : 0, forces_valid_ ? 1 : 0, integ_.fixed() ? 1 : 0};
  integ_.save(a);
  nl_.save(a);

  Particles::each_real(p_, [&](const char* k, const std::vector<double>& v) {
    a.reals[std::string("particles/") + k] = v;
  });
  a.units["particles/x"] = "m";
  a.units["particles/y"] = "m";
  a.units["particles/r"] = "m";
  a.units["particles/vx"] = "m/s";
  a.units["particles/vy"] = "m/s";
  a.units["particles/omega"] = "rad/s";
  a.units["particles/mass"] = "kg";
  a.units["particles/fx"] = "N";
  a.units["particles/fy"] = "N";
  a.units["particles/torque"] = "N m";
  a.ints["particles/fixity"] = to_i64(p_.fixity);

  each_set([&](const auto& set) { set.save(a); });
  walls_.save(a);

  write_fields(a, "cracks", cracks_, kCrackFields);
  a.ints["cracks/counts"] = {tension_cracks_, shear_cracks_};

  circles_.save(a);
  return a;
}

void Simulation::restore(const Archive& a) {
  check_archive_indices(a);
  if (a.text("format") != kCheckpointFormat)
    throw InputError("restore: checkpoint format '" + a.text("format") + "' is not " +
                     kCheckpointFormat + " (written by another version; rerun from the start)");
  if (a.real("settings/values") != settings_vector(settings_, neighbour_set().params,
                                                   walls_.contact(), walls_.friction().mu) ||
      a.integer("settings/friction_law_index").at(0) !=
          static_cast<std::int64_t>(friction_.index()))
    throw InputError("restore: the checkpoint was written with other engine or contact settings");
  {
    const auto& sc = a.real("state/stress_corrosion");
    StressCorrosionParams p;
    p.enabled = sc.at(0) != 0.0;
    p.rate = sc.at(1);
    p.exponent = sc.at(2);
    p.activation_ratio = sc.at(3);
    settings_.stress_corrosion = p;
    settings_.local_damping = a.real("state/local_damping").at(0);
  }
  {
    const auto& px = a.real("boundary/periodic_x");
    if (px.size() != 2)
      throw InputError("restore: boundary/periodic_x has " + std::to_string(px.size()) +
                       " values, expected 2 (x0, length)");
    if (!std::isfinite(px[0]) || !(px[1] >= 0.0) || !std::isfinite(px[1]))
      throw InputError("restore: boundary/periodic_x = (" + std::to_string(px[0]) + ", " +
                       std::to_string(px[1]) +
                       "): x0 must be finite and the length finite and >= 0");
    periodic_.x0 = px[0];
    periodic_.length = px[1];
  }
  dropped_slip_work_ = a.real("energy/dropped_slip_work").at(0);
  dashpot_work_ = a.real("energy/dashpot_work").at(0);
  stage_ = static_cast<std::int32_t>(a.integer("clock/stage").at(0));
  const auto& flags = a.integer("clock/flags");

  Particles::each_real(p_, [&](const char* k, std::vector<double>& v) {
    v = a.real(std::string("particles/") + k);
  });
  p_.fixity = from_i64<std::uint8_t>(a.integer("particles/fixity"));

  each_set([&](auto& set) { set.load(a); });

  walls_.load(a);

  cracks_.assign(a.real("cracks/time").size(), Crack{});
  read_fields(a, "cracks", cracks_, kCrackFields);
  const auto& cc = a.integer("cracks/counts");
  tension_cracks_ = cc.at(0);
  shear_cracks_ = cc.at(1);

  circles_.load(a);
  nl_.load(a, flags.at(0) != 0);
  nl_.build_adjacency(sets_, p_.size());
  forces_valid_ = flags.at(1) != 0;
  integ_.load(a, flags.at(2) != 0);
}

}  // namespace creepdem::dem
