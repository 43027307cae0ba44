#pragma once
// The one list of friction laws. Kernels are instantiated once per alternative via std::visit
// outside the contact loop.
#include <variant>

#include "rpt/friction.hpp"

namespace creepdem::rpt {

using FrictionLaw = std::variant<ConstantFriction>;

}  // namespace creepdem::rpt
