#include "calibrate/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "calibrate/errors.hpp"

namespace creepdem::calibrate {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

namespace {

std::string key(const std::string& section, const std::string& name, const std::string& field) {
  return section + "." + name + "." + field;
}

template <class T>
const T* find_by_name(const std::vector<T>& v, const std::string& name) {
  for (const auto& x : v)
    if (x.name == name) return &x;
  return nullptr;
}

std::string join_names(const auto& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x.name;
  return s;
}

}  // namespace

std::vector<std::string> CalibrationProblem::validate(
    const std::vector<ParameterInfo>& known_parameters,
    const std::vector<ResponseInfo>& known_responses) const {
  std::vector<std::string> e;
  std::set<std::string> seen;
  std::set<std::string> tied;
  for (const auto& t : ties) tied.insert(t.name);
  std::size_t n_free = 0;

  for (const auto& p : parameters) {
    const std::string pk = "parameters." + p.name;
    if (!seen.insert(p.name).second) e.push_back(pk + ": duplicate parameter name");
    const ParameterInfo* info = find_by_name(known_parameters, p.name);
    if (info == nullptr) {
      e.push_back(pk + ": unknown parameter (known: " + join_names(known_parameters) + ")");
      continue;
    }
    bool finite = true;
    for (auto [field, v] :
         {std::pair{"initial", p.initial}, {"lower", p.lower}, {"upper", p.upper}})
      if (!std::isfinite(v)) {
        e.push_back(key("parameters", p.name, field) + " = " + format_number(v) +
                    " must be finite");
        finite = false;
      }
    if (!finite) continue;
    if (p.lower < info->physical_lower)
      e.push_back(key("parameters", p.name, "lower") + " = " + format_number(p.lower) +
                  " violates lower >= " + format_number(info->physical_lower) +
                  " (physically impossible below)");
    if (p.upper > info->physical_upper)
      e.push_back(key("parameters", p.name, "upper") + " = " + format_number(p.upper) +
                  " violates upper <= " + format_number(info->physical_upper) +
                  " (physically impossible above)");
    if (p.lower > p.upper)
      e.push_back(key("parameters", p.name, "lower") + " = " + format_number(p.lower) +
                  " violates lower <= upper = " + format_number(p.upper));
    else if (p.free && p.lower == p.upper)
      e.push_back(key("parameters", p.name, "lower") + " = upper = " + format_number(p.lower) +
                  ": a free parameter needs lower < upper (or set free = false)");
    if (p.initial < p.lower || p.initial > p.upper)
      e.push_back(key("parameters", p.name, "initial") + " = " + format_number(p.initial) +
                  " violates lower <= initial <= upper = [" + format_number(p.lower) + ", " +
                  format_number(p.upper) + "]");
    if (p.log_scale && p.lower <= 0.0)
      e.push_back(key("parameters", p.name, "lower") + " = " + format_number(p.lower) +
                  " violates lower > 0 required by log_scale = true");
    if (p.free && tied.count(p.name))
      e.push_back(pk + ".free = true conflicts with a tie that defines it (set free = false)");
    if (p.free && !tied.count(p.name)) ++n_free;
  }
  if (n_free == 0) e.push_back("parameters: no free parameter to calibrate");

  std::set<std::string> tie_seen;
  for (const auto& t : ties) {
    const std::string tk = "ties." + t.name;
    if (!tie_seen.insert(t.name).second) e.push_back(tk + ": parameter tied twice");
    if (find_by_name(known_parameters, t.name) == nullptr)
      e.push_back(tk + ": unknown parameter (known: " + join_names(known_parameters) + ")");
    const ParameterSpec* ref = find_by_name(parameters, t.reference);
    if (ref == nullptr)
      e.push_back(tk + ".reference = '" + t.reference + "' is not a parameter of the problem");
    else if (tied.count(t.reference))
      e.push_back(tk + ".reference = '" + t.reference + "' is itself tied (no chains)");
    if (!(t.ratio > 0.0) || !std::isfinite(t.ratio))
      e.push_back(tk + ".ratio = " + format_number(t.ratio) + " violates 0 < ratio < inf");
    if (t.name == t.reference) e.push_back(tk + ": a parameter cannot be tied to itself");
  }

  std::set<std::string> tseen;
  for (const auto& t : targets) {
    const std::string tk = "targets." + t.name;
    if (!tseen.insert(t.name).second) e.push_back(tk + ": duplicate target");
    if (find_by_name(known_responses, t.name) == nullptr)
      e.push_back(tk + ": unknown target (model responses: " + join_names(known_responses) + ")");
    if (!std::isfinite(t.value))
      e.push_back(key("targets", t.name, "value") + " = " + format_number(t.value) +
                  " must be finite");
    if (!(t.weight > 0.0) || !std::isfinite(t.weight))
      e.push_back(key("targets", t.name, "weight") + " = " + format_number(t.weight) +
                  " violates 0 < weight < inf");
    if (!(t.tolerance >= 0.0) || !std::isfinite(t.tolerance))
      e.push_back(key("targets", t.name, "tolerance") + " = " + format_number(t.tolerance) +
                  " violates tolerance >= 0");
    if (!(t.scale >= 0.0) || !std::isfinite(t.scale))
      e.push_back(key("targets", t.name, "scale") + " = " + format_number(t.scale) +
                  " violates scale >= 0");
    else if (t.scale == 0.0 && t.value == 0.0)
      e.push_back(key("targets", t.name, "scale") +
                  " = 0 with value = 0: a zero target needs scale > 0 to normalise its residual");
  }
  if (targets.empty()) e.push_back("targets: none given (at least one target is required)");
  for (const auto& r : required_targets)
    if (!tseen.count(r)) e.push_back("targets." + r + ": missing (required by the study)");
  return e;
}

void CalibrationProblem::check(const Model& model) const {
  const auto errors = validate(model.parameters(), model.responses());
  if (errors.empty()) return;
  std::string msg = "invalid calibration problem (" + std::to_string(errors.size()) + " error" +
                    (errors.size() > 1 ? "s" : "") + "):";
  for (const auto& x : errors) msg += "\n  " + x;
  throw InputError(msg);
}

double CalibrationProblem::scale(std::size_t i) const {
  const auto& t = targets.at(i);
  return t.scale > 0.0 ? t.scale : std::abs(t.value);
}

double CalibrationProblem::tolerance(std::size_t i) const {
  const auto& t = targets.at(i);
  return t.tolerance > 0.0 ? t.tolerance : 0.01 * scale(i);
}

std::size_t CalibrationProblem::target_index(const std::string& name) const {
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (targets[i].name == name) return i;
  throw InputError("target '" + name + "' is not part of the problem");
}

ParameterSpace::ParameterSpace(const CalibrationProblem& problem) : ties_(problem.ties) {
  std::set<std::string> tied;
  for (const auto& t : ties_) tied.insert(t.name);
  for (const auto& p : problem.parameters) {
    if (tied.count(p.name)) continue;
    if (p.free) {
      free_.push_back(p);
      names_.push_back(p.name);
    } else {
      fixed_[p.name] = p.initial;
    }
  }
}

std::size_t ParameterSpace::index(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  throw InputError("parameter '" + name + "' is not a free parameter of the problem");
}

std::vector<double> ParameterSpace::initial_unit() const {
  std::vector<double> u(free_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) u[i] = to_unit(i, free_[i].initial);
  return u;
}

double ParameterSpace::to_physical(std::size_t i, double u) const {
  const auto& p = free_.at(i);
  u = std::clamp(u, 0.0, 1.0);
  if (p.log_scale) {
    // Ends mapped exactly so a point on a bound is the bound itself.
    if (u == 0.0) return p.lower;
    if (u == 1.0) return p.upper;
    return std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)));
  }
  if (u == 1.0) return p.upper;
  return p.lower + u * (p.upper - p.lower);
}

double ParameterSpace::to_unit(std::size_t i, double x) const {
  const auto& p = free_.at(i);
  if (p.log_scale)
    return (std::log(x) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower));
  return (x - p.lower) / (p.upper - p.lower);
}

std::map<std::string, double> ParameterSpace::full_parameters(const std::vector<double>& u) const {
  std::map<std::string, double> m = fixed_;
  for (std::size_t i = 0; i < free_.size(); ++i) m[free_[i].name] = to_physical(i, u.at(i));
  for (const auto& t : ties_) m[t.name] = t.ratio * m.at(t.reference);
  return m;
}

bool normalised_residuals(const CalibrationProblem& problem, const Evaluation& e,
                          std::vector<double>& r) {
  r.assign(problem.targets.size(), 0.0);
  if (!e.feasible) return false;
  for (std::size_t i = 0; i < problem.targets.size(); ++i) {
    const auto it = e.responses.find(problem.targets[i].name);
    if (it == e.responses.end() || !std::isfinite(it->second)) return false;
    r[i] = (it->second - problem.targets[i].value) / problem.scale(i);
  }
  return true;
}

double weighted_misfit(const CalibrationProblem& problem, const std::vector<double>& r) {
  double f = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) f += problem.targets[i].weight * r[i] * r[i];
  return f;
}

bool within_tolerance(const CalibrationProblem& problem, const std::vector<double>& r) {
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::abs(r[i]) * problem.scale(i) > problem.tolerance(i)) return false;
  return true;
}

}  // namespace creepdem::calibrate
