#pragma once
// The one list of friction laws. Kernels are instantiated once per alternative via std::visit
// outside the contact loop. Adding a law: its file pair plus one entry in FrictionLaw; the
// name lookup below picks it up through its kName.
#include <concepts>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "rpt/creep_slip_friction.hpp"
#include "rpt/friction.hpp"
#include "rpt/velocity_friction.hpp"

namespace creepdem::rpt {

// What a contact kernel relies on; checked for every alternative below.
template <class L>
concept FrictionLawType = std::default_initializable<L> && std::copyable<L> &&
    requires(const L& l, double x) {
  { L::kName } -> std::convertible_to<const char*>;
  { l.validate() } -> std::same_as<std::vector<std::string>>;
  { l.max_mu() }
  noexcept->std::same_as<double>;
  { l.update(x, x, x, x, x) }
  noexcept->std::same_as<ShearUpdate>;
};

using FrictionLaw = std::variant<ConstantFriction, RptVelocityFriction, RptCreepSlipFriction>;

namespace detail {
template <class V>
struct AllFrictionLaws;
template <class... L>
struct AllFrictionLaws<std::variant<L...>> {
  static constexpr bool value = (FrictionLawType<L> && ...);
};
}  // namespace detail
static_assert(detail::AllFrictionLaws<FrictionLaw>::value);

// The recommended RPT law for creep stages: stable up to the spring's own timestep limit at
// creep speeds, where the velocity form needs dt orders of magnitude smaller (docs/rpt.md,
// "Default").
using DefaultRptFriction = RptCreepSlipFriction;

// The kName of the held law; inverse of make_friction_law.
[[nodiscard]] std::string to_string(const FrictionLaw& law);
// Every accepted law name, in FrictionLaw order.
[[nodiscard]] std::vector<std::string> friction_law_names();
// The law called `name`, with default parameters. Throws std::invalid_argument naming the
// value and the allowed names.
[[nodiscard]] FrictionLaw make_friction_law(std::string_view name);
// validate() of the held law.
[[nodiscard]] std::vector<std::string> validate(const FrictionLaw& law);

}  // namespace creepdem::rpt
