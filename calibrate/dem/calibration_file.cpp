// toml++ adapter for the [calibration] table.
#include "calibrate/dem/calibration_file.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "calibrate/dem/parameters.hpp"

namespace creepdem::calibrate::dem {

namespace {
std::string num(double v) { return format_number(v); }

std::string joined(const std::vector<std::string>& e) {
  std::string s;
  for (const auto& m : e) s += "\n  - " + m;
  return s;
}

std::string percent_key(const StudyResponse& u) { return std::string(u.name) + "_percent"; }

// "a, b, c": the target keys of the file, or their percent-band keys.
std::string target_key_list(bool percent_bands) {
  std::string s;
  for (const auto& u : study_responses()) {
    if (percent_bands && !u.percent_band) continue;
    s += (s.empty() ? "" : ", ") + (percent_bands ? percent_key(u) : std::string(u.key));
  }
  return s;
}

std::string at(const std::string& src, const toml::node& n) {
  return src + ":" + std::to_string(n.source().begin.line);
}
}  // namespace

CalibrationFileError::CalibrationFileError(const std::string& source,
                                           std::vector<std::string> errors)
    : std::runtime_error(source + ": " + std::to_string(errors.size()) +
                         " problem(s) in [calibration]" + joined(errors)),
      errors_(std::move(errors)) {}

CalibrationFile read_calibration(const std::string& text, const std::string& src) {
  toml::table doc;
  try {
    doc = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw CalibrationFileError(src, {src + ":" + std::to_string(e.source().begin.line) + ": " +
                                     std::string(e.description())});
  }
  std::vector<std::string> err;
  CalibrationFile out;
  const toml::table* cal = doc["calibration"].as_table();
  if (!cal)
    throw CalibrationFileError(
        src, {src +
              ": no [calibration] table: the calibrate command needs one (see studies/README.md)"});
  auto real = [&](const toml::table& t, const std::string& path, const char* key, double& dst) {
    const toml::node* n = t.get(key);
    if (!n) return false;
    if (auto v = n->value<double>()) {
      // TOML spells nan and inf; no bound, target or tolerance may be either.
      if (!std::isfinite(*v)) {
        err.push_back(at(src, *n) + ": key '" + path + key + "' = " + num(*v) +
                      ": must be a finite number");
        return false;
      }
      dst = *v;
      return true;
    }
    err.push_back(at(src, *n) + ": key '" + path + key + "' must be a number");
    return false;
  };
  auto integer = [&](const toml::table& t, const std::string& path, const char* key,
                     std::size_t& dst, std::int64_t lo) {
    const toml::node* n = t.get(key);
    if (!n) return;
    auto v = n->value<std::int64_t>();
    if (!v || *v < lo)
      err.push_back(at(src, *n) + ": key '" + path + key +
                    "' must be an integer >= " + std::to_string(lo));
    else
      dst = static_cast<std::size_t>(*v);
  };
  const std::set<std::string> top_keys{"strategy",
                                       "nlopt_algorithm",
                                       "max_evaluations",
                                       "noise_seeds",
                                       "workers",
                                       "specimen_seed",
                                       "run_ucmct",
                                       "targets",
                                       "tolerances",
                                       "parameters",
                                       "ties",
                                       "noise_tolerance_factor",
                                       "roughness_probes",
                                       "roughness_step",
                                       "roughness_tolerance_factor"};
  for (const auto& [k, v] : *cal)
    if (!top_keys.count(std::string(k.str())))
      err.push_back(at(src, v) + ": unknown key 'calibration." + std::string(k.str()) + "'");

  auto& o = out.options;
  if (const toml::node* n = cal->get("strategy")) {
    const auto v = n->value<std::string>();
    if (!v || (*v != "staged" && *v != "newton" && *v != "joint" && *v != "nlopt"))
      err.push_back(at(src, *n) +
                    ": key 'calibration.strategy' must be one of staged, newton, joint, nlopt");
    else
      o.strategy = *v;
  }
  if (const toml::node* n = cal->get("nlopt_algorithm")) {
    const auto v = n->value<std::string>();
    if (!v)
      err.push_back(at(src, *n) + ": key 'calibration.nlopt_algorithm' must be a string");
    else {
      o.nlopt.algorithm = *v;
      out.nlopt_algorithm = *v;
    }
  }
  integer(*cal, "calibration.", "max_evaluations", o.max_evaluations, 1);
  integer(*cal, "calibration.", "noise_seeds", o.noise_seeds, 0);
  integer(*cal, "calibration.", "workers", o.workers, 1);
  {
    std::size_t seed = o.specimen_seed;
    integer(*cal, "calibration.", "specimen_seed", seed, 0);
    o.specimen_seed = seed;
  }
  // A real key of [calibration] that must satisfy `ok`, named by `constraint` in the error.
  auto checked_real = [&](const char* key, double& dst, auto ok, const char* constraint) {
    const toml::node* n = cal->get(key);
    if (!n) return;
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v) || !ok(*v))
      err.push_back(at(src, *n) + ": key 'calibration." + key + "'" +
                    (v ? " = " + num(*v) : std::string()) + " must be a number " + constraint);
    else
      dst = *v;
  };
  checked_real(
      "noise_tolerance_factor", o.noise_tolerance_factor, [](double x) { return x >= 0.0; },
      ">= 0");
  if (const toml::node* n = cal->get("roughness_probes")) {
    const auto v = n->value<std::int64_t>();
    if (!v || *v < 0 || *v == 1)
      err.push_back(at(src, *n) +
                    ": key 'calibration.roughness_probes' must be 0 (no probe) or an integer >= 2");
    else
      o.roughness_probes = static_cast<std::size_t>(*v);
  }
  checked_real(
      "roughness_step", o.roughness_step, [](double x) { return x > 0.0 && x <= 0.01; },
      "in (0, 0.01] (unit-cube step; larger steps measure the smooth trend)");
  checked_real(
      "roughness_tolerance_factor", o.roughness_tolerance_factor, [](double x) { return x >= 0.0; },
      ">= 0");
  if (const toml::node* n = cal->get("run_ucmct")) {
    const auto v = n->value<bool>();
    if (!v)
      err.push_back(at(src, *n) + ": key 'calibration.run_ucmct' must be true or false");
    else
      out.run_ucmct = *v;
  }

  // Targets.
  const toml::table* tg = cal->get_as<toml::table>("targets");
  if (!tg)
    err.push_back(src + ": [calibration.targets] is required (" + target_key_list(false) + ")");
  else {
    for (const auto& [k, v] : *tg) {
      const auto key = std::string(k.str());
      const StudyResponse* u = find_response_by_key(key);
      if (!u) {
        err.push_back(at(src, v) + ": unknown target 'calibration.targets." + key +
                      "' (allowed: " + target_key_list(false) + ")");
        continue;
      }
      double x = 0;
      if (!real(*tg, "calibration.targets.", u->key, x)) continue;
      if (!(x > 0.0) || !std::isfinite(x)) {
        err.push_back(at(src, v) + ": target 'calibration.targets." + key + "' = " + num(x) +
                      ": must be > 0");
        continue;
      }
      TargetSpec t;
      t.name = u->name;
      t.value = x * u->to_si;
      out.problem.targets.push_back(t);
    }
  }
  // Tolerances: percent of a target's value, replacing the default 1 %. Meant for a response
  // that is rough on one packing at the scale of 1 % (docs/calibrate.md, "Roughness probe").
  if (const toml::node* tn = cal->get("tolerances")) {
    const toml::table* tt = tn->as_table();
    if (!tt)
      err.push_back(at(src, *tn) + ": 'calibration.tolerances' must be a table");
    else {
      for (const auto& [k, v] : *tt) {
        const auto key = std::string(k.str());
        const char* name = nullptr;
        for (const auto& c : study_responses())
          if (c.percent_band && key == percent_key(c)) name = c.name;
        if (!name) {
          err.push_back(at(src, v) + ": unknown key 'calibration.tolerances." + key +
                        "' (allowed: " + target_key_list(true) + ")");
          continue;
        }
        double pct = 0;
        if (!real(*tt, "calibration.tolerances.", key.c_str(), pct)) continue;
        if (!(pct > 0.0 && pct <= 50.0)) {
          err.push_back(at(src, v) + ": key 'calibration.tolerances." + key + "' = " + num(pct) +
                        ": must be in (0, 50]");
          continue;
        }
        TargetSpec* t = nullptr;
        for (auto& c : out.problem.targets)
          if (c.name == name) t = &c;
        if (!t) {
          err.push_back(at(src, v) + ": key 'calibration.tolerances." + key + "': its target '" +
                        name + "' is not in [calibration.targets]");
          continue;
        }
        t->tolerance = pct / 100.0 * t->value;
      }
    }
  }
  // Parameters.
  const toml::table* pt = cal->get_as<toml::table>("parameters");
  if (!pt)
    err.push_back(src + ": [calibration.parameters.*] is required");
  else {
    for (const auto& [k, v] : *pt) {
      const auto key = std::string(k.str());
      const StudyParameter* u = find_parameter_by_key(key);
      const std::string path = "calibration.parameters." + key + ".";
      if (!u || !u->ucs) {
        err.push_back(at(src, v) + ": unknown parameter 'calibration.parameters." + key +
                      "' (allowed: " + parameter_keys(/*ucs_only=*/true) + ")");
        continue;
      }
      const toml::table* p = v.as_table();
      if (!p) {
        err.push_back(at(src, v) + ": 'calibration.parameters." + key +
                      "' must be a table {initial, lower, upper, free}");
        continue;
      }
      for (const auto& [pk, pv] : *p) {
        const auto s = std::string(pk.str());
        if (s != "initial" && s != "lower" && s != "upper" && s != "free")
          err.push_back(at(src, pv) + ": unknown key '" + path + s + "'");
      }
      ParameterSpec ps;
      ps.name = u->name;
      double a = 0, lo = 0, hi = 0;
      const bool has_a = real(*p, path, "initial", a), has_lo = real(*p, path, "lower", lo),
                 has_hi = real(*p, path, "upper", hi);
      if (!has_a) err.push_back(at(src, v) + ": key '" + path + "initial' is required");
      if (const toml::node* f = p->get("free")) {
        if (auto b = f->value<bool>())
          ps.free = *b;
        else
          err.push_back(at(src, *f) + ": key '" + path + "free' must be true or false");
      }
      if (ps.free && (!has_lo || !has_hi))
        err.push_back(at(src, v) + ": a free parameter needs '" + path + "lower' and '" + path +
                      "upper'");
      if (!has_lo) lo = a;
      if (!has_hi) hi = a;
      const bool signed_param = u->range == Range::any;
      if (!signed_param && lo < 0.0)
        err.push_back(at(src, v) + ": key '" + path + "lower' = " + num(lo) +
                      ": must be >= 0 (a modulus or strength)");
      if (lo > hi)
        err.push_back(at(src, v) + ": '" + path + "lower' = " + num(lo) +
                      " > 'upper' = " + num(hi));
      else if (has_a && (a < lo || a > hi))
        err.push_back(at(src, v) + ": '" + path + "initial' = " + num(a) + " is outside [" +
                      num(lo) + ", " + num(hi) + "]");
      ps.initial = a * u->to_si;
      ps.lower = lo * u->to_si;
      ps.upper = hi * u->to_si;
      ps.log_scale = !signed_param && lo > 0.0;  // moduli and strengths: optimise the logarithm
      out.problem.parameters.push_back(ps);
    }
  }
  // Ties.
  if (const toml::table* ti = cal->get_as<toml::table>("ties")) {
    for (const auto& [k, v] : *ti) {
      const auto key = std::string(k.str());
      if (key != "tensile_strength_per_cohesion") {
        err.push_back(at(src, v) + ": unknown tie 'calibration.ties." + key +
                      "' (allowed: tensile_strength_per_cohesion)");
        continue;
      }
      double r = 0;
      if (!real(*ti, "calibration.ties.", key.c_str(), r)) continue;
      if (!(r > 0.0)) {
        err.push_back(at(src, v) + ": 'calibration.ties." + key + "' = " + num(r) +
                      ": must be > 0");
        continue;
      }
      out.problem.ties.push_back({"tensile_strength", "cohesion", r});
    }
  }
  if (!err.empty()) throw CalibrationFileError(src, std::move(err));
  return out;
}

}  // namespace creepdem::calibrate::dem
