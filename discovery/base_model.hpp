#pragma once
// The extension point of the discrepancy workflow: a calibrated base model that can be fitted
// with or without one candidate effect and then predict the record. The workflow
// (discover.hpp) talks only to this interface, so a DEM runner (a creep study fitted through
// calibrate/) can take the continuum model's place: see docs/discovery.md "DEM path".
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "discovery/effects.hpp"
#include "models/piecewise_linear.hpp"
#include "models/simulate.hpp"

namespace creepdem::discovery {

struct EffectFit {
  std::optional<Effect> effect;  // nullopt = the base model alone
  std::string model;             // e.g. "burgers+damage"
  std::vector<std::string> names, units;
  std::vector<double> values, std_errors;  // SI; std_errors NaN when unavailable
  double sse = 0.0;                        // sum of squared strain residuals over the fitted points
  std::size_t points = 0;
  std::size_t free_parameters = 0;
  bool converged = false;
  std::string message;

  // Value of a named parameter; throws InputError if absent.
  [[nodiscard]] double value(const std::string& name) const;
  [[nodiscard]] double std_error(const std::string& name) const;
};

class BaseModel {
 public:
  virtual ~BaseModel() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  // Candidate effects this base can switch on, and why the others cannot be (e.g. no
  // temperature signal): pairs of effect and reason, empty reason = applicable.
  [[nodiscard]] virtual std::vector<std::pair<Effect, std::string>> effects() const = 0;
  // How this base realises an effect: title, reported parameter and its neutral value. The
  // continuum base uses the library's (effects.hpp); the DEM base maps e.g. degradation onto
  // flat-joint stress corrosion, whose parameter is the corrosion rate.
  [[nodiscard]] virtual EffectInfo effect_info(Effect e) const { return info(e); }
  // Fit to (t, y). `warm` is a previous fit used as the start: of the same configuration, or
  // of the base model when the effect is new (the effect then starts from its library start).
  [[nodiscard]] virtual EffectFit fit(std::optional<Effect> effect, std::span<const double> t,
                                      std::span<const double> y, const EffectFit* warm) const = 0;
  // Model strain at the times t (non-decreasing).
  [[nodiscard]] virtual std::vector<double> predict(const EffectFit& fit,
                                                    std::span<const double> t) const = 0;
};

struct ContinuumBaseOptions {
  std::string base = "burgers";        // or "norton_burgers"
  models::EffectSettings effects;      // reference stress/temperature, time origin, r
  double relative_tolerance = 1e-8;    // CVODE
  int max_iterations = 300;            // Ceres, per fit
  double min_temperature_range = 0.5;  // [K] below which the Arrhenius effect is not testable
  // Effects named in earlier steps of an iterative discovery: part of the base configuration,
  // switched on in every fit (the candidate is added on top of them).
  std::vector<Effect> included;
  // Start of a fit without a warm fit, by parameter name (the previous step's final fit);
  // names not listed start as usual.
  std::vector<std::pair<std::string, double>> start_by_name;

  [[nodiscard]] std::vector<std::string> validate() const;
};

// models/ continuum Burgers (closed-form fit) plus effect_burgers.hpp extensions (CVODE fits).
class ContinuumBase final : public BaseModel {
 public:
  // start: Burgers start values (models::burgers_start_values); peak_stress and duration set
  // the effects' start values.
  ContinuumBase(models::LoadHistory history, std::vector<double> start, double peak_stress,
                double duration, ContinuumBaseOptions options);
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::vector<std::pair<Effect, std::string>> effects() const override;
  [[nodiscard]] EffectFit fit(std::optional<Effect> effect, std::span<const double> t,
                              std::span<const double> y, const EffectFit* warm) const override;
  [[nodiscard]] std::vector<double> predict(const EffectFit& fit,
                                            std::span<const double> t) const override;

 private:
  [[nodiscard]] std::vector<double> start_values(std::optional<Effect> effect,
                                                 const EffectFit* warm) const;
  // Switches of the base, the included effects and the candidate.
  [[nodiscard]] models::EffectSwitches switches(std::optional<Effect> effect) const;
  models::LoadHistory history_;
  std::vector<double> start_;
  double peak_stress_, duration_;
  ContinuumBaseOptions options_;
  models::SimulationSettings sim_;
};

}  // namespace creepdem::discovery
