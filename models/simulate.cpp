#include "models/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

std::vector<std::string> SimulationSettings::validate() const {
  std::vector<std::string> e;
  const auto positive = [&e](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream m;
      m << "simulation." << key << " = " << v << " must be finite and > 0";
      e.push_back(m.str());
    }
  };
  positive("relative_tolerance", relative_tolerance);
  positive("strain_absolute_tolerance", strain_absolute_tolerance);
  positive("damage_absolute_tolerance", damage_absolute_tolerance);
  if (!(damage_margin > 0.0 && damage_margin < 1.0))
    e.push_back("simulation.damage_margin = " + std::to_string(damage_margin) +
                " must be in (0, 1)");
  if (!(max_strain_rate >= 0.0)) e.push_back("simulation.max_strain_rate must be >= 0");
  if (max_steps <= 0) e.push_back("simulation.max_steps must be > 0");
  if (arrhenius) {
    auto a = arrhenius->validate();
    e.insert(e.end(), a.begin(), a.end());
  }
  return e;
}

namespace {

// One stage [t_a, t_b]: stress and temperature are linear in it.
struct Segment {
  double t0 = 0.0, stress0 = 0.0, stress_slope = 0.0, temp0 = 0.0, temp_slope = 0.0;
};

class ModelOde final : public OdeSystem {
 public:
  ModelOde(const CreepModel& m, std::span<const double> p, const SimulationSettings& s,
           bool thermal)
      : model_(m), p_(p), s_(s), thermal_(thermal), ydot_(m.state_size()) {}
  void set_segment(const Segment& seg) { seg_ = seg; }

  [[nodiscard]] ModelInput input(double t) const {
    ModelInput in;
    in.time = t;
    in.stress = seg_.stress0 + seg_.stress_slope * (t - seg_.t0);
    in.stress_rate = seg_.stress_slope;
    if (thermal_) {
      in.temperature = seg_.temp0 + seg_.temp_slope * (t - seg_.t0);
      if (s_.arrhenius) in.viscosity_factor = s_.arrhenius->viscosity_factor(in.temperature);
    }
    return in;
  }
  [[nodiscard]] std::size_t size() const override { return model_.state_size(); }
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override {
    model_.rhs(input(t), p_, y, ydot);
  }
  [[nodiscard]] std::size_t num_roots() const override { return 2; }
  void roots(double t, std::span<const double> y, std::span<double> g) override {
    const auto di = model_.damage_index();
    // Inactive events are a constant -1 so they never change sign.
    g[0] = di ? y[*di] - (1.0 - s_.damage_margin) : -1.0;
    if (s_.max_strain_rate > 0.0) {
      const ModelInput in = input(t);
      model_.rhs(in, p_, y, ydot_);
      g[1] = std::abs(model_.strain_rate(in, p_, y, ydot_)) - s_.max_strain_rate;
    } else {
      g[1] = -1.0;
    }
  }
  [[nodiscard]] double strain_rate(double t, std::span<const double> y) {
    const ModelInput in = input(t);
    model_.rhs(in, p_, y, ydot_);
    return model_.strain_rate(in, p_, y, ydot_);
  }

 private:
  const CreepModel& model_;
  std::span<const double> p_;
  const SimulationSettings& s_;
  bool thermal_;
  Segment seg_;
  std::vector<double> ydot_;
};

}  // namespace

SimulationResult simulate(const CreepModel& model, std::span<const double> params,
                          const LoadHistory& history, std::span<const double> output_times,
                          const SimulationSettings& settings) {
  model.require_valid(params);
  {
    const auto e = settings.validate();
    if (!e.empty()) {
      std::string msg = "invalid simulation settings:";
      for (const auto& x : e) msg += "\n  " + x;
      throw InputError(msg);
    }
  }
  if (history.stress.empty()) throw InputError("simulate: empty stress history");
  const double t_start = history.stress.start_time();
  for (std::size_t i = 0; i < output_times.size(); ++i) {
    if (!std::isfinite(output_times[i]) || output_times[i] < t_start ||
        (i > 0 && output_times[i] < output_times[i - 1]))
      throw InputError("simulate: output time " + std::to_string(i) +
                       " is not finite, before the history start, or decreasing");
  }
  const bool thermal = !history.temperature.empty();

  // Stage boundaries: union of all breakpoints, plus the last output time.
  std::vector<double> bounds = history.stress.times();
  if (thermal)
    bounds.insert(bounds.end(), history.temperature.times().begin(),
                  history.temperature.times().end());
  if (!output_times.empty()) bounds.push_back(output_times.back());
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());
  bounds.erase(
      std::remove_if(bounds.begin(), bounds.end(), [t_start](double b) { return b < t_start; }),
      bounds.end());

  const std::size_t n = model.state_size();
  ModelOde ode(model, params, settings, thermal);
  CvodeSettings cs;
  cs.relative_tolerance = settings.relative_tolerance;
  cs.max_steps = settings.max_steps;
  cs.absolute_tolerance.assign(n, settings.strain_absolute_tolerance);
  if (const auto di = model.damage_index())
    cs.absolute_tolerance[*di] = settings.damage_absolute_tolerance;
  CvodeIntegrator integrator(ode, cs);

  SimulationResult res;
  std::vector<double> y(n, 0.0);
  std::size_t next_out = 0;

  const auto segment_at = [&](double a, double b) {
    // Evaluate the histories inside (a, b) so a jump at a is already applied (right limit).
    const double mid = b > a ? 0.5 * (a + b) : a;
    Segment seg;
    seg.t0 = a;
    seg.stress_slope = history.stress.slope(mid);
    seg.stress0 = history.stress.value(mid) - seg.stress_slope * (mid - a);
    if (thermal) {
      seg.temp_slope = history.temperature.slope(mid);
      seg.temp0 = history.temperature.value(mid) - seg.temp_slope * (mid - a);
    }
    return seg;
  };
  const auto record = [&](double t, std::span<const double> state) {
    const ModelInput in = ode.input(t);
    res.times.push_back(t);
    res.stress.push_back(in.stress);
    res.strain.push_back(model.strain(in, params, state));
    res.strain_rate.push_back(ode.strain_rate(t, state));
    res.states.emplace_back(state.begin(), state.end());
  };

  for (std::size_t k = 0; k < bounds.size() && next_out < output_times.size(); ++k) {
    const double a = bounds[k];
    const double b = (k + 1 < bounds.size()) ? bounds[k + 1] : a;
    ode.set_segment(segment_at(a, b));
    // Outputs exactly at the stage start (e.g. after a jump) come from the current state.
    while (next_out < output_times.size() && output_times[next_out] <= a) {
      record(output_times[next_out], y);
      ++next_out;
    }
    if (b <= a) continue;
    integrator.reinit(a, y);
    // Outputs at b itself belong to the next stage (after any jump at b).
    while (next_out < output_times.size()) {
      const bool inside = output_times[next_out] < b;
      const AdvanceResult r = integrator.advance(inside ? output_times[next_out] : b, b);
      std::copy(integrator.state().begin(), integrator.state().end(), y.begin());
      if (r.status == AdvanceStatus::root) {
        res.failed = true;
        res.failure_time = r.time;
        res.failure_reason =
            (!r.roots_found.empty() && r.roots_found[0] != 0) ? "damage" : "strain_rate";
        res.failure_strain = model.strain(ode.input(r.time), params, y);
        return res;
      }
      if (!inside) break;
      record(output_times[next_out], y);
      ++next_out;
    }
  }
  return res;
}

}  // namespace creepdem::models
