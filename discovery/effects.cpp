#include "discovery/effects.hpp"

#include "models/errors.hpp"

namespace creepdem::discovery {

const std::vector<EffectInfo>& effect_library() {
  static const std::vector<EffectInfo> lib{
      {Effect::seating, "seating",
       "stress-dependent stiffness E(s) = E_M (1 - a exp(-s/s_c)) (seating / crack closure)",
       "seating_amplitude", "-", false, 0.0, 2},
      {Effect::norton, "norton", "power-law (Norton) Maxwell viscosity, rate ~ s^n",
       "norton_exponent", "-", false, 1.0, 1},
      {Effect::damage, "damage", "Kachanov damage on the Maxwell dashpot (tertiary creep)",
       "damage_rate", "1/s", true, 0.0, 1},
      {Effect::arrhenius, "arrhenius", "temperature: Arrhenius factor on all viscosities",
       "activation_energy", "J/mol", false, 0.0, 1},
      {Effect::degradation, "degradation",
       "time-dependent degradation eta_M(t) = eta_M exp(-t/tau_d) (stress-corrosion analogue)",
       "degradation_time", "s", true, 0.0, 1},
      {Effect::drift, "drift", "measurement: gauge drift linear in time plus offset", "drift_rate",
       "1/s", false, 0.0, 2},
      {Effect::power_transient, "power_transient",
       "power-law (Andrade) transient eps_tr = A (s/s_ref)^n (t/1 h)^m, strain hardening",
       "transient_amplitude", "-", true, 0.0, 2},
      {Effect::stress_transient, "stress_transient",
       "stress-dependent transient (LUBBY2 Kelvin unit): E_K, eta_K x exp(k (s - s_ref)/1 MPa)",
       "kelvin_modulus_exponent", "-", false, 0.0, 2},
  };
  return lib;
}

const EffectInfo& info(Effect e) {
  for (const auto& i : effect_library())
    if (i.effect == e) return i;
  throw models::InputError("unknown effect");
}

Effect parse_effect(const std::string& key) {
  std::string known;
  for (const auto& i : effect_library()) {
    if (key == i.key) return i.effect;
    known += (known.empty() ? "" : ", ") + std::string(i.key);
  }
  throw models::InputError("unknown effect '" + key + "' (known: " + known + ")");
}

models::EffectSwitches switches_for(const std::string& base, std::optional<Effect> e) {
  models::EffectSwitches s;
  if (base == "norton_burgers")
    s.norton = true;
  else if (base != "burgers")
    throw models::InputError("unknown base model '" + base + "' (known: burgers, norton_burgers)");
  if (!e) return s;
  switch (*e) {
    case Effect::seating:
      s.seating = true;
      break;
    case Effect::norton:
      s.norton = true;
      break;
    case Effect::damage:
      s.damage = true;
      break;
    case Effect::arrhenius:
      s.arrhenius = true;
      break;
    case Effect::degradation:
      s.degradation = true;
      break;
    case Effect::drift:
      s.drift = true;
      break;
    case Effect::power_transient:
      s.power_transient = true;
      break;
    case Effect::stress_transient:
      s.stress_transient = true;
      break;
  }
  return s;
}

}  // namespace creepdem::discovery
