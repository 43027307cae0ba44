#pragma once
// Models by keyword, so CLIs and TOML files can name them: "burgers", "norton_burgers",
// "damage_burgers", and the transient models of transient.hpp: "power_transient",
// "log_transient", "lubby2", "prony" (5 Kelvin units, fixed times 1e2 ... 1e6 s).
#include <memory>
#include <string>
#include <vector>

#include "models/creep_model.hpp"

namespace creepdem::models {

[[nodiscard]] std::vector<std::string> model_names();
// Throws InputError naming the known models when the keyword is unknown.
[[nodiscard]] std::unique_ptr<CreepModel> make_model(const std::string& name);

}  // namespace creepdem::models
