#pragma once
// The one interface every continuum creep model implements: a 1D (axial) ODE system
//   dy/dt = f(t, y; sigma(t), p),   strain = g(y; sigma, p)
// with stress sigma [Pa] compression positive, strain [-] compression positive, SI units
// throughout. Parameters are a flat vector in the order of parameters(); the typed structs
// (BurgersParams, ...) convert to and from it. Adding a model = one file pair implementing
// this class plus one line in model_registry.cpp.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace creepdem::models {

struct ParameterSpec {
  std::string name;    // key used in tables, TOML and CLI flags
  std::string unit;    // SI unit of the value
  double lower = 0.0;  // bounds used by the fitter
  double upper = 0.0;
  bool log_scale = true;  // fitted as log(value); requires lower > 0
  double typical = 1.0;   // a plausible value for rock salt, used as a default start
  // Only sets how a rate changes with stress (a stress exponent or coefficient): one
  // constant-stress hold cannot determine it, so per-hold fits hold it at its start value.
  bool stress_dependence = false;
};

// What the model sees at one instant. viscosity_factor multiplies every viscosity (and divides
// every viscous rate): 1 at the reference temperature, see arrhenius.hpp.
struct ModelInput {
  double time = 0.0;         // [s]
  double stress = 0.0;       // [Pa]
  double stress_rate = 0.0;  // [Pa/s]
  double viscosity_factor = 1.0;
  double temperature = 0.0;  // [K]; 0 when the history is isothermal (no temperature given)
};

class CreepModel {
 public:
  virtual ~CreepModel() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::vector<ParameterSpec> parameters() const = 0;
  [[nodiscard]] virtual std::size_t state_size() const = 0;
  [[nodiscard]] virtual std::vector<std::string> state_names() const = 0;
  // Right-hand side dy/dt; must be finite for any y the integrator may try.
  virtual void rhs(const ModelInput& in, std::span<const double> p, std::span<const double> y,
                   std::span<double> ydot) const = 0;
  // Total axial strain (elastic + viscous) at this state.
  [[nodiscard]] virtual double strain(const ModelInput& in, std::span<const double> p,
                                      std::span<const double> y) const = 0;
  // d(strain)/dt given ydot = rhs(...): elastic part via stress_rate plus viscous rates.
  [[nodiscard]] virtual double strain_rate(const ModelInput& in, std::span<const double> p,
                                           std::span<const double> y,
                                           std::span<const double> ydot) const = 0;
  // Index of a damage variable D in [0,1) whose approach to 1 means failure, if any.
  [[nodiscard]] virtual std::optional<std::size_t> damage_index() const { return std::nullopt; }

  // Every violation of the parameter bounds/finiteness, each naming key, value and rule.
  [[nodiscard]] std::vector<std::string> validate(std::span<const double> p) const;
  // Throws InputError listing all violations.
  void require_valid(std::span<const double> p) const;
  [[nodiscard]] std::vector<std::string> parameter_names() const;
  [[nodiscard]] std::vector<double> typical_parameters() const;
};

}  // namespace creepdem::models
