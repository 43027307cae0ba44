#include "calibrate/dem/parameters.hpp"

#include <cmath>
#include <limits>
#include <variant>

#include "calibrate/errors.hpp"
#include "study/ucmct.hpp"

namespace creepdem::calibrate::dem {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Through study::with_overrides, so that calibration, sweeps and run_ucs_test apply a value
// the same way (E* also pins the packing stiffness there).
template <std::optional<double> study::ParameterOverrides::*Field>
void override_field(study::Study& s, double v) {
  study::ParameterOverrides o;
  o.*Field = v;
  s = study::with_overrides(std::move(s), o);
}

void apply_ratio(study::Study& s, double v) {
  if (v == 0.0) {
    // No solved g_c gives an empty LM set; g_c = g_i makes every installed pair a flat joint.
    s.genesis.target_lm_to_fj.reset();
    s.genesis.control_gap = s.genesis.installation_gap;
  } else {
    s.genesis.control_gap.reset();
    s.genesis.target_lm_to_fj = v;
  }
}

double ratio_of(const study::Study& s) {
  if (s.genesis.target_lm_to_fj) return *s.genesis.target_lm_to_fj;
  if (s.genesis.control_gap && *s.genesis.control_gap == s.genesis.installation_gap) return 0.0;
  return kNaN;  // a given g_c: the ratio is known only after genesis
}

// A field of the bond model the study installs (flat joint, parallel or viscous bond).
template <class Get>
double bond_value(const study::Study& s, Get get) {
  return std::visit(get, s.contacts.bonds());
}

const StudyParameter kParameters[] = {
    {"effective_modulus_GPa", "effective_modulus", "Pa", "GPa", 1e9, Range::positive, true,
     "contacts.linear.effective_modulus and the bond model's "
     "(contacts.flat_joint.effective_modulus, "
     "or contacts.parallel_bond.effective_modulus and bond_effective_modulus, the same in "
     "contacts.viscous_bond)",
     override_field<&study::ParameterOverrides::effective_modulus>,
     [](const study::Study& s) {
       return bond_value(s, [](const auto& b) { return b.effective_modulus; });
     }},
    {"cohesion_MPa", "cohesion", "Pa", "MPa", 1e6, Range::non_negative, true,
     "contacts.flat_joint.cohesion (contacts.parallel_bond.cohesion, "
     "contacts.viscous_bond.cohesion)",
     override_field<&study::ParameterOverrides::cohesion>,
     [](const study::Study& s) { return bond_value(s, [](const auto& b) { return b.cohesion; }); }},
    {"tensile_strength_MPa", "tensile_strength", "Pa", "MPa", 1e6, Range::non_negative, true,
     "contacts.flat_joint.tensile_strength (contacts.parallel_bond.tensile_strength, "
     "contacts.viscous_bond.tensile_strength)",
     override_field<&study::ParameterOverrides::tensile_strength>,
     [](const study::Study& s) {
       return bond_value(s, [](const auto& b) { return b.tensile_strength; });
     }},
    {"control_gap_mm", "control_gap", "m", "mm", 1e-3, Range::any, true,
     "genesis.control_gap (replaces genesis.target_lm_to_fj_ratio)",
     override_field<&study::ParameterOverrides::control_gap>,
     [](const study::Study& s) { return s.genesis.control_gap.value_or(kNaN); }},
    {"target_lm_to_fj_ratio", "target_lm_to_fj_ratio", "", "", 1.0, Range::non_negative, false,
     "genesis.target_lm_to_fj_ratio (replaces genesis.control_gap; 0 sets g_c = g_i)", apply_ratio,
     ratio_of},
    {"temperature_K", "temperature", "K", "K", 1.0, Range::positive, false,
     "contacts.friction.eyring.temperature",
     override_field<&study::ParameterOverrides::temperature>,
     [](const study::Study& s) { return s.contacts.friction.eyring.temperature; }},
    // The particle friction (Table 4's 30 deg: mu = tan 30 deg): the RPT laws' static cap, the
    // constant law's coefficient. It also acts in genesis, so each value is a new specimen.
    {"mu_max", "mu_max", "", "", 1.0, Range::positive, true,
     "contacts.friction.mu_max (contacts.friction.mu for law = \"constant\")",
     [](study::Study& s, double v) {
       (s.contacts.friction.law == "constant" ? s.contacts.friction.mu
                                              : s.contacts.friction.mu_max) = v;
     },
     [](const study::Study& s) {
       return s.contacts.friction.law == "constant" ? s.contacts.friction.mu
                                                    : s.contacts.friction.mu_max;
     }},
    // dF of the Eyring law (rpt/eyring.hpp): the creep rate scales with exp(-dF / RT).
    {"activation_energy_kJ_per_mol", "activation_energy", "J/mol", "kJ_per_mol", 1e3,
     Range::positive, false, "contacts.friction.eyring.activation_energy",
     [](study::Study& s, double v) { s.contacts.friction.eyring.activation_energy = v; },
     [](const study::Study& s) { return s.contacts.friction.eyring.activation_energy; }},
};

const StudyResponse kResponses[] = {
    {"youngs_modulus_GPa", "youngs_modulus", "Pa", "GPa", 1e9, true},
    {"youngs_modulus_platen_GPa", "youngs_modulus_platen", "Pa", "GPa", 1e9, true},
    {"peak_stress_MPa", "peak_stress", "Pa", "MPa", 1e6, true},
    // The LM ratio's band is absolute (points), so it has no percent band.
    {"lm_to_fj_ratio", "lm_to_fj_ratio", "", "", 1.0, false},
};

std::string names(bool ucs_only) {
  std::string s;
  for (const auto& p : kParameters)
    if (p.ucs || !ucs_only) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

}  // namespace

std::span<const StudyParameter> study_parameters() { return kParameters; }

const StudyParameter* find_parameter_by_key(std::string_view key) {
  for (const auto& p : kParameters)
    if (key == p.key) return &p;
  return nullptr;
}

const StudyParameter* find_parameter_by_name(std::string_view name) {
  for (const auto& p : kParameters)
    if (name == p.name) return &p;
  return nullptr;
}

std::string parameter_keys(bool ucs_only) {
  std::string s;
  for (const auto& p : kParameters)
    if (p.ucs || !ucs_only) s += (s.empty() ? "" : ", ") + std::string(p.key);
  return s;
}

study::Study apply_parameters(study::Study s, const std::map<std::string, double>& si,
                              bool ucs_only) {
  for (const auto& [name, v] : si) {
    const StudyParameter* p = find_parameter_by_name(name);
    if (p == nullptr || (ucs_only && !p->ucs))
      throw InputError("unknown parameter '" + name + "'" + (ucs_only ? " for the UCS test" : "") +
                       " (valid: " + names(ucs_only) + ")");
    p->apply(s, v);
  }
  return s;
}

std::vector<ParameterInfo> parameter_infos(bool ucs_only) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<ParameterInfo> out;
  for (const auto& p : kParameters)
    if (p.ucs || !ucs_only)
      out.push_back({p.name, p.si_unit, p.range == Range::any ? -inf : 0.0, inf});
  return out;
}

std::span<const StudyResponse> study_responses() { return kResponses; }

const StudyResponse* find_response_by_key(std::string_view key) {
  for (const auto& r : kResponses)
    if (key == r.key) return &r;
  return nullptr;
}

ReportUnit report_unit(std::string_view name) {
  for (const auto& p : kParameters)
    if (name == p.name) return {p.user_unit, 1.0 / p.to_si};
  for (const auto& r : kResponses)
    if (name == r.name) return {r.user_unit, 1.0 / r.to_si};
  return {"", 1.0};
}

}  // namespace creepdem::calibrate::dem
