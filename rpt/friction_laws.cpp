#include "rpt/friction_laws.hpp"

#include <cstddef>
#include <stdexcept>
#include <utility>

namespace creepdem::rpt {

namespace {

template <std::size_t... I>
bool emplace_by_name(FrictionLaw& out, std::string_view name, std::index_sequence<I...>) {
  return ((name == std::variant_alternative_t<I, FrictionLaw>::kName ? (out.emplace<I>(), true)
                                                                     : false) ||
          ...);
}

}  // namespace

std::string to_string(const FrictionLaw& law) {
  return std::visit([](const auto& l) { return std::string(l.kName); }, law);
}

std::vector<std::string> friction_law_names() {
  return []<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<std::string>{std::variant_alternative_t<I, FrictionLaw>::kName...};
  }
  (std::make_index_sequence<std::variant_size_v<FrictionLaw>>{});
}

FrictionLaw make_friction_law(std::string_view name) {
  FrictionLaw out;
  if (emplace_by_name(out, name, std::make_index_sequence<std::variant_size_v<FrictionLaw>>{})) {
    return out;
  }
  std::string allowed;
  for (const auto& n : friction_law_names()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown friction law '" + std::string(name) +
                              "'; allowed: " + allowed);
}

std::vector<std::string> validate(const FrictionLaw& law) {
  return std::visit([](const auto& l) { return l.validate(); }, law);
}

}  // namespace creepdem::rpt
