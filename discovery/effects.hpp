#pragma once
// The library of candidate effects: each a named, physically meaningful, parametrised extension
// that can be switched on in the base model (models/effect_burgers.hpp gives the equations).
#include <optional>
#include <string>
#include <vector>

#include "models/effect_burgers.hpp"

namespace creepdem::discovery {

enum class Effect {
  seating,
  norton,
  damage,
  arrhenius,
  degradation,
  drift,
  power_transient,
  stress_transient
};

struct EffectInfo {
  Effect effect;
  const char* key;        // "seating", ... (CLI, JSON)
  const char* title;      // one line for the report
  const char* parameter;  // the parameter reported and recovered in tests
  const char* unit;
  bool log_neutral;      // neutral value is a bound of a log-scale parameter (size by ratio)
  double neutral;        // neutral value of `parameter` for signed effects
  int extra_parameters;  // parameters the effect adds to the base model
};

[[nodiscard]] const std::vector<EffectInfo>& effect_library();
[[nodiscard]] const EffectInfo& info(Effect e);
// Throws models::InputError naming the known keys.
[[nodiscard]] Effect parse_effect(const std::string& key);
// Switches of base + effect; base "norton_burgers" already has the Norton dashpot.
[[nodiscard]] models::EffectSwitches switches_for(const std::string& base,
                                                  std::optional<Effect> effect);

}  // namespace creepdem::discovery
