#include "discovery/base_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"

namespace creepdem::discovery {

namespace m = creepdem::models;

double EffectFit::value(const std::string& n) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return values[i];
  throw m::InputError("fit of " + model + " has no parameter '" + n + "'");
}

double EffectFit::std_error(const std::string& n) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return std_errors[i];
  throw m::InputError("fit of " + model + " has no parameter '" + n + "'");
}

std::vector<std::string> ContinuumBaseOptions::validate() const {
  std::vector<std::string> e = effects.validate();
  if (base != "burgers" && base != "norton_burgers")
    e.push_back("base = '" + base + "' must be burgers or norton_burgers");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-3))
    e.push_back("relative_tolerance must be in (0, 1e-3)");
  if (max_iterations <= 0) e.push_back("max_iterations must be > 0");
  if (!(min_temperature_range >= 0.0)) e.push_back("min_temperature_range must be >= 0");
  return e;
}

ContinuumBase::ContinuumBase(m::LoadHistory history, std::vector<double> start, double peak_stress,
                             double duration, ContinuumBaseOptions options)
    : history_(std::move(history)),
      start_(std::move(start)),
      peak_stress_(peak_stress),
      duration_(duration),
      options_(std::move(options)) {
  if (const auto e = options_.validate(); !e.empty()) {
    std::string msg = "invalid discovery base options:";
    for (const auto& x : e) msg += "\n  " + x;
    throw m::InputError(msg);
  }
  if (start_.size() != 4) throw m::InputError("ContinuumBase: 4 Burgers start values expected");
  if (!(peak_stress_ > 0.0) || !(duration_ > 0.0))
    throw m::InputError("ContinuumBase: peak stress and duration must be > 0");
  sim_.relative_tolerance = options_.relative_tolerance;
  sim_.strain_absolute_tolerance = 1e-12;
}

std::string ContinuumBase::name() const {
  std::string n = options_.base;
  for (Effect e : options_.included) n += std::string("+") + info(e).key;
  return n;
}

m::EffectSwitches ContinuumBase::switches(std::optional<Effect> effect) const {
  m::EffectSwitches s = switches_for(options_.base, effect);
  for (Effect e : options_.included) {
    const m::EffectSwitches x = switches_for("burgers", e);
    s.seating |= x.seating;
    s.norton |= x.norton;
    s.damage |= x.damage;
    s.arrhenius |= x.arrhenius;
    s.degradation |= x.degradation;
    s.drift |= x.drift;
    s.power_transient |= x.power_transient;
    s.stress_transient |= x.stress_transient;
  }
  return s;
}

std::vector<std::pair<Effect, std::string>> ContinuumBase::effects() const {
  std::vector<std::pair<Effect, std::string>> out;
  for (const auto& i : effect_library()) {
    std::string why;
    if (std::find(options_.included.begin(), options_.included.end(), i.effect) !=
        options_.included.end())
      why = "already named in an earlier step";
    if (i.effect == Effect::norton && options_.base == "norton_burgers")
      why = "already part of the base model";
    if (i.effect == Effect::arrhenius) {
      const auto& v = history_.temperature.values();
      if (v.empty())
        why = "the record has no temperature";
      else if (*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()) <
               options_.min_temperature_range)
        why = "temperature varies by less than the testable range";
    }
    out.emplace_back(i.effect, why);
  }
  return out;
}

std::vector<double> ContinuumBase::start_values(std::optional<Effect> effect,
                                                const EffectFit* warm) const {
  const m::EffectBurgersModel model(switches(effect), options_.effects);
  const auto specs = model.parameters();
  if (warm && warm->effect == effect && warm->values.size() == specs.size()) return warm->values;
  if (!options_.included.empty()) {
    // Iterative step: every parameter the warm fit (or the previous step) has, by name; the
    // candidate's own parameters from the single-effect rules below.
    const std::vector<double> single = ContinuumBase(history_, start_, peak_stress_, duration_,
                                                     [&] {
                                                       ContinuumBaseOptions o = options_;
                                                       o.included.clear();
                                                       o.start_by_name.clear();
                                                       return o;
                                                     }())
                                           .start_values(effect, nullptr);
    const m::EffectBurgersModel alone(switches_for(options_.base, effect), options_.effects);
    const auto alone_specs = alone.parameters();
    std::vector<double> p;
    for (const auto& sp : specs) {
      double v = sp.typical;
      bool found = false;
      if (warm)
        for (std::size_t i = 0; i < warm->names.size() && !found; ++i)
          if (warm->names[i] == sp.name) {
            v = warm->values[i];
            found = true;
          }
      for (std::size_t i = 0; i < options_.start_by_name.size() && !found; ++i)
        if (options_.start_by_name[i].first == sp.name) {
          v = options_.start_by_name[i].second;
          found = true;
        }
      for (std::size_t i = 0; i < alone_specs.size() && !found; ++i)
        if (alone_specs[i].name == sp.name) {
          v = single[i];
          found = true;
        }
      p.push_back(std::clamp(v, sp.lower, sp.upper));
    }
    return p;
  }
  // Base part: the warm base fit, else the graphical Burgers start (n = 1 for Norton).
  std::vector<double> base = warm ? warm->values : start_;
  if (!warm && options_.base == "norton_burgers") base.push_back(1.0);
  std::vector<double> p;
  std::size_t b = 0;
  for (const auto& s : specs) {
    if (s.name == "seating_amplitude")
      p.push_back(0.05);
    else if (s.name == "seating_stress")
      p.push_back(0.25 * peak_stress_);
    else if (s.name == "norton_exponent")
      p.push_back(options_.base == "norton_burgers" && b < base.size() ? base[b++] : 1.0);
    else if (s.name == "damage_rate") {
      // t_f at the peak stress = 5 record durations (damage_burgers.hpp closed form).
      const double r = options_.effects.damage_exponent;
      p.push_back(1.0 /
                  ((r + 1.0) * std::pow(peak_stress_ / m::kReferenceStress, r) * 5.0 * duration_));
    } else if (s.name == "activation_energy")
      p.push_back(20e3);
    else if (s.name == "degradation_time")
      p.push_back(5.0 * duration_);
    else if (s.name == "drift_rate" || s.name == "strain_offset")
      p.push_back(0.0);
    else if (s.name == "transient_amplitude")
      // A tenth of the start's Kelvin strain at the reference stress: off neutral, where the
      // amplitude has a gradient.
      p.push_back(0.1 * options_.effects.norton_reference_stress /
                  (base.size() > 2 ? base[2] : start_[2]));
    else if (s.name == "transient_time_exponent")
      p.push_back(0.3);
    else if (s.name == "kelvin_modulus_exponent" || s.name == "kelvin_viscosity_exponent")
      p.push_back(0.0);
    else
      p.push_back(b < base.size() ? base[b++] : s.typical);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = std::clamp(p[i], specs[i].lower, specs[i].upper);
  return p;
}

namespace {
std::vector<double> burgers_closed_form(const std::vector<double>& v,
                                        const m::PiecewiseLinear& stress,
                                        std::span<const double> t) {
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    out[i] = m::burgers_strain(v[0], v[1], v[2], v[3], stress, t[i]);
  return out;
}
}  // namespace

EffectFit ContinuumBase::fit(std::optional<Effect> effect, std::span<const double> t,
                             std::span<const double> y, const EffectFit* warm) const {
  const m::EffectBurgersModel model(switches(effect), options_.effects);
  const std::vector<double> start = start_values(effect, warm);
  m::FitOptions fo;
  fo.max_iterations = options_.max_iterations;
  // Ceres' parameter tolerance is relative to the whole parameter vector (log viscosities ~ 35):
  // the drift step (~1e-10 /s) would count as converged before it is taken.
  if (model.switches().drift) fo.parameter_tolerance = 1e-22;
  const bool closed = !effect && options_.base == "burgers" && options_.included.empty();
  const m::FitResult r = closed ? m::fit_burgers_closed_form(history_.stress, t, y, start, fo)
                                : m::fit_model(model, history_, t, y, start, fo, sim_);
  EffectFit f;
  f.effect = effect;
  f.model = model.name();
  f.names = r.names;
  f.units = r.units;
  // exp(log(bound)) can land an ulp outside the bound: clamp so the values stay valid.
  const auto specs = model.parameters();
  f.values = r.values;
  for (std::size_t i = 0; i < f.values.size() && i < specs.size(); ++i)
    f.values[i] = std::clamp(f.values[i], specs[i].lower, specs[i].upper);
  f.std_errors = r.std_errors;
  f.points = t.size();
  f.free_parameters = r.values.size();
  f.converged = r.converged;
  f.message = r.message;
  const std::vector<double> p = predict(f, t);
  for (std::size_t i = 0; i < t.size(); ++i) f.sse += (p[i] - y[i]) * (p[i] - y[i]);
  return f;
}

std::vector<double> ContinuumBase::predict(const EffectFit& f, std::span<const double> t) const {
  if (!f.effect && options_.base == "burgers" && options_.included.empty())
    return burgers_closed_form(f.values, history_.stress, t);
  const m::EffectBurgersModel model(switches(f.effect), options_.effects);
  const m::SimulationResult s = m::simulate(model, f.values, history_, t, sim_);
  // After a failure the strain runs on at the fit's post-failure rate (models/fit/fit.hpp).
  const double post = m::FitOptions{}.post_failure_rate;
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    out[i] = i < s.strain.size() ? s.strain[i] : s.failure_strain + post * (t[i] - s.failure_time);
  return out;
}

}  // namespace creepdem::discovery
