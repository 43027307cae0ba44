#pragma once
// Calibration problem: parameters, ties, targets, and its validation before any evaluation.
// ParameterSpace maps the free parameters to the unit cube the optimisers work in.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "calibrate/objective.hpp"

namespace creepdem::calibrate {

// name = ratio * reference, e.g. tensile_strength = 0.3 * cohesion: resolves the c / sigma_t
// trade-off of sigma_peak by reparametrising (one free strength instead of two).
struct ParameterTie {
  std::string name;
  std::string reference;
  double ratio = 1.0;
};

struct CalibrationProblem {
  std::vector<ParameterSpec> parameters;
  std::vector<TargetSpec> targets;
  std::vector<ParameterTie> ties;
  std::vector<std::string>
      required_targets;  // e.g. {"peak_stress","youngs_modulus"}; the study sets it

  // Every violation, each naming key, value and constraint; empty = valid.
  [[nodiscard]] std::vector<std::string> validate(
      const std::vector<ParameterInfo>& known_parameters,
      const std::vector<ResponseInfo>& known_responses) const;
  // Throws InputError listing all violations.
  void check(const Model& model) const;

  [[nodiscard]] double scale(std::size_t target) const;      // residual normaliser
  [[nodiscard]] double tolerance(std::size_t target) const;  // absolute, response units
  [[nodiscard]] std::size_t target_index(const std::string& name) const;  // throws if absent
};

// Free parameters <-> u in [0,1]^n (log-scaled ones in ln x), plus fixed and tied values.
class ParameterSpace {
 public:
  explicit ParameterSpace(const CalibrationProblem& problem);

  [[nodiscard]] std::size_t size() const { return free_.size(); }
  [[nodiscard]] const std::vector<std::string>& free_names() const { return names_; }
  [[nodiscard]] std::size_t index(const std::string& free_name) const;  // throws if not free
  [[nodiscard]] std::vector<double> initial_unit() const;
  [[nodiscard]] double to_physical(std::size_t i, double u) const;
  [[nodiscard]] double to_unit(std::size_t i, double x) const;
  // All problem parameters (free, fixed and tied) for the model.
  [[nodiscard]] std::map<std::string, double> full_parameters(const std::vector<double>& u) const;

 private:
  std::vector<ParameterSpec> free_;
  std::vector<std::string> names_;
  std::map<std::string, double> fixed_;
  std::vector<ParameterTie> ties_;
};

// Normalised residuals (response - value)/scale in target order; false if the evaluation is
// infeasible or lacks a target response or gives a non-finite one.
bool normalised_residuals(const CalibrationProblem& problem, const Evaluation& e,
                          std::vector<double>& r);
double weighted_misfit(const CalibrationProblem& problem, const std::vector<double>& r);
bool within_tolerance(const CalibrationProblem& problem, const std::vector<double>& r);

// "1.5e+07" style number for messages.
std::string format_number(double v);

}  // namespace creepdem::calibrate
