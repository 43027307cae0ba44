// Checkpoint and restart: every piece of state that influences later cycles goes into the
// archive, so a restored simulation continues bit-identically.
#include <algorithm>

#include "dem/checkpoint_check.hpp"
#include "dem/simulation.hpp"

namespace creepdem::dem {

namespace {
template <class T>
std::vector<std::int64_t> to_i64(const std::vector<T>& v) {
  return std::vector<std::int64_t>(v.begin(), v.end());
}
template <class T>
std::vector<T> from_i64(const std::vector<std::int64_t>& v) {
  std::vector<T> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [](std::int64_t q) { return static_cast<T>(q); });
  return out;
}
std::vector<double> settings_vector(const EngineSettings& s, const LinearParams& a, const LinearParams& b,
                                    double wall_mu) {
  return {s.timestep_safety, s.skin, s.track_energy ? 1.0 : 0.0, s.density_scaling_dt,
          a.effective_modulus, a.stiffness_ratio, a.normal_stiffness, a.shear_stiffness,
          a.normal_damping_ratio, a.shear_damping_ratio, a.dashpot_no_tension ? 1.0 : 0.0,
          b.effective_modulus, b.stiffness_ratio, b.normal_stiffness, b.shear_stiffness,
          b.normal_damping_ratio, b.shear_damping_ratio, b.dashpot_no_tension ? 1.0 : 0.0, wall_mu};
}
}  // namespace

Archive Simulation::checkpoint() const {
  Archive a;
  a.texts["format"] = "creepdem-dem-checkpoint-1";
  a.reals["settings/values"] = settings_vector(settings_, lm_, wall_lm_, wall_friction_.mu);
  a.texts["settings/friction_law"] = rpt::to_string(friction_);
  // Stress corrosion can be switched between cycles, so it is state, not a fixed setting.
  const auto& sc = settings_.stress_corrosion;
  a.reals["state/stress_corrosion"] = {sc.enabled ? 1.0 : 0.0, sc.rate, sc.exponent, sc.activation_ratio};
  a.reals["state/local_damping"] = {settings_.local_damping};
  a.ints["settings/friction_law_index"] = {static_cast<std::int64_t>(friction_.index())};
  a.reals["clock/time"] = {time_};
  a.reals["clock/dt"] = {dt_};
  a.reals["clock/skin"] = {skin_};
  a.reals["energy/dropped_slip_work"] = {dropped_slip_work_};
  a.reals["energy/dashpot_work"] = {dashpot_work_};
  a.ints["clock/steps"] = {steps_};
  a.ints["clock/rebuilds"] = {rebuilds_};
  a.ints["clock/stage"] = {stage_};
  a.ints["clock/flags"] = {neighbors_valid_ ? 1 : 0, forces_valid_ ? 1 : 0, dt_fixed_ ? 1 : 0};
  a.units["clock/time"] = "s"; a.units["clock/dt"] = "s"; a.units["clock/skin"] = "m";

  Particles::each_real(p_, [&](const char* k, const std::vector<double>& v) { a.reals[std::string("particles/") + k] = v; });
  a.units["particles/x"] = "m"; a.units["particles/y"] = "m"; a.units["particles/r"] = "m";
  a.units["particles/vx"] = "m/s"; a.units["particles/vy"] = "m/s"; a.units["particles/omega"] = "rad/s";
  a.units["particles/mass"] = "kg"; a.units["particles/fx"] = "N"; a.units["particles/fy"] = "N";
  a.units["particles/torque"] = "N m";
  a.ints["particles/fixity"] = to_i64(p_.fixity);
  a.reals["reference/x"] = x_ref_; a.reals["reference/y"] = y_ref_; a.reals["reference/r"] = r_ref_;

  a.ints["pairs/i"] = to_i64(pair_i_); a.ints["pairs/j"] = to_i64(pair_j_);
  a.reals["pairs/kn"] = pair_kn_; a.reals["pairs/ks"] = pair_ks_;
  a.reals["pairs/fs"] = pair_fs_; a.reals["pairs/slip_work"] = pair_slip_work_;
  a.reals["pairs/rgap"] = pair_rgap_; a.units["pairs/rgap"] = "m";
  a.reals["pairs/fn_out"] = pair_fn_out_; a.reals["pairs/fs_out"] = pair_fs_out_;
  a.units["pairs/fs"] = "N"; a.units["pairs/kn"] = "N/m";

  a.ints["wall_contacts/wall"] = to_i64(wc_wall_); a.ints["wall_contacts/ball"] = to_i64(wc_ball_);
  a.reals["wall_contacts/kn"] = wc_kn_; a.reals["wall_contacts/ks"] = wc_ks_;
  a.reals["wall_contacts/fs"] = wc_fs_; a.reals["wall_contacts/slip_work"] = wc_slip_work_;
  a.reals["wall_contacts/fn_out"] = wc_fn_out_; a.reals["wall_contacts/fs_out"] = wc_fs_out_;

  {
    // Flat joints: 16 reals and 6 integers per contact (order below).
    std::vector<double> fr;
    std::vector<std::int64_t> fi;
    for (const auto& st : fj_state_) {
      const double v[] = {st.reference_gap, st.bend_rotation, st.half_length, st.kn, st.ks,
                          st.tensile_strength, st.cohesion, st.tan_friction_angle};
      fr.insert(fr.end(), std::begin(v), std::end(v));
      fr.insert(fr.end(), st.element_gap.begin(), st.element_gap.end());
      fr.insert(fr.end(), st.shear_force.begin(), st.shear_force.end());
      fi.push_back(st.num_elements);
      fi.push_back(static_cast<std::int64_t>(st.type));
      fi.insert(fi.end(), st.bonded.begin(), st.bonded.end());
    }
    a.ints["flat_joints/i"] = to_i64(fj_i_); a.ints["flat_joints/j"] = to_i64(fj_j_);
    a.reals["flat_joints/state"] = fr; a.ints["flat_joints/flags"] = fi;
    a.reals["flat_joints/fn_out"] = fj_fn_out_; a.reals["flat_joints/fs_out"] = fj_fs_out_;
    a.reals["flat_joints/m_out"] = fj_m_out_;
    // Crack log: 5 reals (time, x, y, length, normal angle), 5 ints (ball1, ball2, element, mode, stage).
    std::vector<double> cr;
    std::vector<std::int64_t> ci;
    for (const auto& c : cracks_) {
      const double v[] = {c.time, c.x, c.y, c.length, c.normal_angle};
      cr.insert(cr.end(), std::begin(v), std::end(v));
      const std::int64_t u[] = {c.ball1, c.ball2, c.element, static_cast<std::int64_t>(c.mode), c.stage};
      ci.insert(ci.end(), std::begin(u), std::end(u));
    }
    a.reals["cracks/reals"] = cr; a.ints["cracks/ints"] = ci;
    a.ints["cracks/counts"] = {tension_cracks_, shear_cracks_};
  }
  std::vector<double> wr;
  std::vector<std::int64_t> wi;
  for (const auto& w : walls_) {
    const double v[] = {w.x0, w.y0, w.x1, w.y1, w.vx, w.vy, w.servo_dir_x, w.servo_dir_y,
                        w.servo_target, w.servo_gain, w.servo_max_speed, w.force_x, w.force_y,
                        w.stress, w.stiffness_sum, w.work, w.ref_x0, w.ref_y0};
    wr.insert(wr.end(), std::begin(v), std::end(v));
    wi.push_back(static_cast<std::int64_t>(w.motion));
    wi.push_back(w.active_contacts);
  }
  a.reals["walls/state"] = wr;  // 18 values per wall, in the order written above
  a.ints["walls/motion_contacts"] = wi;

  std::vector<double> cr;
  std::vector<std::int64_t> coff{0}, cmem;
  for (const auto& c : circles_) {
    const double v[] = {c.cx, c.cy, c.radius, c.strain[0], c.strain[1], c.strain[2],
                        c.strain_rate[0], c.strain_rate[1], c.strain_rate[2]};
    cr.insert(cr.end(), std::begin(v), std::end(v));
    cmem.insert(cmem.end(), c.members.begin(), c.members.end());
    coff.push_back(static_cast<std::int64_t>(cmem.size()));
  }
  a.reals["circles/state"] = cr;
  a.ints["circles/member_offsets"] = coff;
  a.ints["circles/members"] = cmem;
  return a;
}

void Simulation::restore(const Archive& a) {
  check_archive_indices(a);
  if (a.text("format") != "creepdem-dem-checkpoint-1")
    throw InputError("restore: unknown checkpoint format '" + a.text("format") + "'");
  if (a.real("settings/values") != settings_vector(settings_, lm_, wall_lm_, wall_friction_.mu) ||
      a.integer("settings/friction_law_index").at(0) != static_cast<std::int64_t>(friction_.index()))
    throw InputError("restore: the checkpoint was written with other engine or contact settings");
  {
    const auto& sc = a.real("state/stress_corrosion");
    StressCorrosionParams p;
    p.enabled = sc.at(0) != 0.0; p.rate = sc.at(1); p.exponent = sc.at(2); p.activation_ratio = sc.at(3);
    settings_.stress_corrosion = p;
    settings_.local_damping = a.real("state/local_damping").at(0);
  }
  time_ = a.real("clock/time").at(0);
  dt_ = a.real("clock/dt").at(0);
  skin_ = a.real("clock/skin").at(0);
  dropped_slip_work_ = a.real("energy/dropped_slip_work").at(0);
  dashpot_work_ = a.real("energy/dashpot_work").at(0);
  steps_ = a.integer("clock/steps").at(0);
  rebuilds_ = a.integer("clock/rebuilds").at(0);
  stage_ = static_cast<std::int32_t>(a.integer("clock/stage").at(0));
  const auto& flags = a.integer("clock/flags");

  Particles::each_real(p_, [&](const char* k, std::vector<double>& v) { v = a.real(std::string("particles/") + k); });
  p_.fixity = from_i64<std::uint8_t>(a.integer("particles/fixity"));
  x_ref_ = a.real("reference/x"); y_ref_ = a.real("reference/y"); r_ref_ = a.real("reference/r");

  pair_i_ = from_i64<std::int32_t>(a.integer("pairs/i"));
  pair_j_ = from_i64<std::int32_t>(a.integer("pairs/j"));
  pair_kn_ = a.real("pairs/kn"); pair_ks_ = a.real("pairs/ks");
  pair_fs_ = a.real("pairs/fs"); pair_slip_work_ = a.real("pairs/slip_work");
  // Checkpoints from before reference gaps existed had none: g_r = 0 is what they ran with.
  if (a.reals.count("pairs/rgap")) pair_rgap_ = a.real("pairs/rgap");
  else pair_rgap_.assign(pair_i_.size(), 0.0);
  if (pair_rgap_.size() != pair_i_.size()) throw InputError("restore: pairs/rgap has a size other than pairs/i");
  pair_fn_out_ = a.real("pairs/fn_out"); pair_fs_out_ = a.real("pairs/fs_out");
  pair_dashpot_work_.assign(pair_i_.size(), 0.0);

  wc_wall_ = from_i64<std::int32_t>(a.integer("wall_contacts/wall"));
  wc_ball_ = from_i64<std::int32_t>(a.integer("wall_contacts/ball"));
  wc_kn_ = a.real("wall_contacts/kn"); wc_ks_ = a.real("wall_contacts/ks");
  wc_fs_ = a.real("wall_contacts/fs"); wc_slip_work_ = a.real("wall_contacts/slip_work");
  wc_fn_out_ = a.real("wall_contacts/fn_out"); wc_fs_out_ = a.real("wall_contacts/fs_out");

  {
    fj_i_ = from_i64<std::int32_t>(a.integer("flat_joints/i"));
    fj_j_ = from_i64<std::int32_t>(a.integer("flat_joints/j"));
    const auto& fr = a.real("flat_joints/state");
    const auto& fi = a.integer("flat_joints/flags");
    constexpr std::size_t nr = 8 + 2 * kMaxFlatJointElements, ni = 2 + kMaxFlatJointElements;
    if (fr.size() != nr * fj_i_.size() || fi.size() != ni * fj_i_.size())
      throw InputError("restore: flat-joint arrays have inconsistent sizes");
    fj_state_.assign(fj_i_.size(), FlatJointState{});
    for (std::size_t k = 0; k < fj_state_.size(); ++k) {
      auto& st = fj_state_[k];
      const double* v = &fr[nr * k];
      st.reference_gap = v[0]; st.bend_rotation = v[1]; st.half_length = v[2]; st.kn = v[3]; st.ks = v[4];
      st.tensile_strength = v[5]; st.cohesion = v[6]; st.tan_friction_angle = v[7];
      for (int e = 0; e < kMaxFlatJointElements; ++e) {
        st.element_gap[e] = v[8 + e];
        st.shear_force[e] = v[8 + kMaxFlatJointElements + e];
        st.bonded[e] = static_cast<std::uint8_t>(fi[ni * k + 2 + e]);
      }
      st.num_elements = static_cast<std::uint8_t>(fi[ni * k]);
      st.type = static_cast<FlatJointType>(fi[ni * k + 1]);
    }
    fj_fn_out_ = a.real("flat_joints/fn_out"); fj_fs_out_ = a.real("flat_joints/fs_out");
    fj_m_out_ = a.real("flat_joints/m_out");
    fj_breaks_.assign(fj_i_.size(), 0);
    const auto& cr = a.real("cracks/reals");
    const auto& ci = a.integer("cracks/ints");
    cracks_.assign(ci.size() / 5, Crack{});
    for (std::size_t k = 0; k < cracks_.size(); ++k) {
      auto& c = cracks_[k];
      c.time = cr.at(5 * k); c.x = cr[5 * k + 1]; c.y = cr[5 * k + 2]; c.length = cr[5 * k + 3]; c.normal_angle = cr[5 * k + 4];
      c.ball1 = static_cast<std::int32_t>(ci[5 * k]); c.ball2 = static_cast<std::int32_t>(ci[5 * k + 1]);
      c.element = static_cast<std::int32_t>(ci[5 * k + 2]); c.mode = static_cast<CrackMode>(ci[5 * k + 3]);
      c.stage = static_cast<std::int32_t>(ci[5 * k + 4]);
    }
    const auto& cc = a.integer("cracks/counts");
    tension_cracks_ = cc.at(0); shear_cracks_ = cc.at(1);
  }
  const auto& wr = a.real("walls/state");
  const auto& wi = a.integer("walls/motion_contacts");
  walls_.assign(wi.size() / 2, Wall{});
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    Wall& w = walls_[k];
    const double* v = &wr.at(18 * k);
    w.x0 = v[0]; w.y0 = v[1]; w.x1 = v[2]; w.y1 = v[3]; w.vx = v[4]; w.vy = v[5];
    w.servo_dir_x = v[6]; w.servo_dir_y = v[7]; w.servo_target = v[8]; w.servo_gain = v[9];
    w.servo_max_speed = v[10]; w.force_x = v[11]; w.force_y = v[12]; w.stress = v[13];
    w.stiffness_sum = v[14]; w.work = v[15]; w.ref_x0 = v[16]; w.ref_y0 = v[17];
    w.motion = static_cast<WallMotion>(wi[2 * k]);
    w.active_contacts = static_cast<int>(wi[2 * k + 1]);
  }

  const auto& cr = a.real("circles/state");
  const auto& coff = a.integer("circles/member_offsets");
  const auto& cmem = a.integer("circles/members");
  circles_.assign(coff.size() - 1, MeasurementCircle{});
  for (std::size_t k = 0; k < circles_.size(); ++k) {
    auto& c = circles_[k];
    const double* v = &cr.at(9 * k);
    c.cx = v[0]; c.cy = v[1]; c.radius = v[2];
    c.strain = {v[3], v[4], v[5]};
    c.strain_rate = {v[6], v[7], v[8]};
    c.members.assign(cmem.begin() + coff[k], cmem.begin() + coff[k + 1]);
  }
  build_adjacency();
  neighbors_valid_ = flags.at(0) != 0;
  forces_valid_ = flags.at(1) != 0;
  dt_fixed_ = flags.at(2) != 0;
}

}  // namespace creepdem::dem
