#include "models/creep_model.hpp"

#include <cmath>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

std::vector<std::string> CreepModel::validate(std::span<const double> p) const {
  const auto specs = parameters();
  std::vector<std::string> errors;
  if (p.size() != specs.size()) {
    errors.push_back(name() + ": expected " + std::to_string(specs.size()) + " parameters, got " +
                     std::to_string(p.size()));
    return errors;
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& s = specs[i];
    if (!std::isfinite(p[i]) || p[i] < s.lower || p[i] > s.upper) {
      std::ostringstream m;
      m << name() << "." << s.name << " = " << p[i] << " " << s.unit << " must be finite and in ["
        << s.lower << ", " << s.upper << "]";
      errors.push_back(m.str());
    }
  }
  return errors;
}

void CreepModel::require_valid(std::span<const double> p) const {
  const auto errors = validate(p);
  if (errors.empty()) return;
  std::string msg = "invalid parameters:";
  for (const auto& e : errors) msg += "\n  " + e;
  throw InputError(msg);
}

std::vector<std::string> CreepModel::parameter_names() const {
  std::vector<std::string> names;
  for (const auto& s : parameters()) names.push_back(s.name);
  return names;
}

std::vector<double> CreepModel::typical_parameters() const {
  std::vector<double> v;
  for (const auto& s : parameters()) v.push_back(s.typical);
  return v;
}

}  // namespace creepdem::models
