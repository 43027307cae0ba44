#include "models/model_registry.hpp"

#include "models/burgers.hpp"
#include "models/damage_burgers.hpp"
#include "models/errors.hpp"
#include "models/transient.hpp"

namespace creepdem::models {

std::vector<std::string> model_names() {
  return {"burgers",       "norton_burgers", "damage_burgers", "power_transient",
          "log_transient", "lubby2",         "prony"};
}

std::unique_ptr<CreepModel> make_model(const std::string& name) {
  if (name == "burgers") return std::make_unique<BurgersModel>(MaxwellDashpot::linear);
  if (name == "norton_burgers") return std::make_unique<BurgersModel>(MaxwellDashpot::norton);
  if (name == "damage_burgers") return std::make_unique<DamageBurgersModel>();
  if (name == "power_transient") return std::make_unique<PowerTransientModel>();
  if (name == "log_transient") return std::make_unique<LogTransientModel>();
  if (name == "lubby2") return std::make_unique<Lubby2Model>();
  if (name == "prony") return std::make_unique<PronyModel>();
  std::string known;
  for (const auto& n : model_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown model '" + name + "' (known: " + known + ")");
}

}  // namespace creepdem::models
