#pragma once
// Shared wording of validation messages: "<key> = <value>: <constraint>".
#include <sstream>
#include <string>
#include <string_view>

namespace creepdem::rpt::detail {

[[nodiscard]] inline std::string violation(std::string_view key, double value,
                                           std::string_view constraint) {
  std::ostringstream os;
  os.precision(6);
  os << key << " = " << value << ": " << constraint;
  return os.str();
}

[[nodiscard]] inline std::string join_key(std::string_view prefix, std::string_view key) {
  std::string s(prefix);
  if (!s.empty()) s += '.';
  s += key;
  return s;
}

}  // namespace creepdem::rpt::detail
