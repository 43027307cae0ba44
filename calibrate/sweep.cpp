#include "calibrate/sweep.hpp"

#include <chrono>
#include <cmath>
#include <set>

#include "calibrate/csv.hpp"
#include "calibrate/errors.hpp"
#include "calibrate/problem.hpp"

namespace creepdem::calibrate {

std::vector<std::string> SweepSpec::validate(const Model& model) const {
  std::vector<std::string> e;
  const auto infos = model.parameters();
  const ParameterInfo* info = nullptr;
  for (const auto& i : infos)
    if (i.name == parameter) info = &i;
  if (info == nullptr)
    e.push_back("sweep.parameter = '" + parameter + "' is not a model parameter");
  if (values.empty()) e.push_back("sweep.values: empty (at least one value is required)");
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::string key = "sweep.values[" + std::to_string(k) + "] = " + format_number(values[k]);
    if (!std::isfinite(values[k]))
      e.push_back(key + " must be finite");
    else if (info && (values[k] < info->physical_lower || values[k] > info->physical_upper))
      e.push_back(key + " violates " + format_number(info->physical_lower) +
                  " <= value <= " + format_number(info->physical_upper));
  }
  for (const auto& [k, v] : base_parameters) {
    bool known = false;
    for (const auto& i : infos) known = known || i.name == k;
    if (!known) e.push_back("sweep.base_parameters." + k + ": unknown parameter");
    if (!std::isfinite(v))
      e.push_back("sweep.base_parameters." + k + " = " + format_number(v) + " must be finite");
  }
  if (specimen_seeds.empty())
    e.push_back("sweep.specimen_seeds: empty (at least one seed is required)");
  return e;
}

SweepResult run_sweep(const SweepSpec& spec, Model& model, BatchExecutor& executor,
                      EvaluationCache* cache, const ProgressCallback& progress) {
  const auto errors = spec.validate(model);
  if (!errors.empty()) {
    std::string msg = "invalid sweep:";
    for (const auto& x : errors) msg += "\n  " + x;
    throw InputError(msg);
  }
  SweepResult res;
  res.spec = spec;
  for (const auto& p : model.parameters()) res.parameter_units[p.name] = p.unit;
  for (const auto& r : model.responses()) res.response_units[r.name] = r.unit;
  const std::string identity = model.cache_identity();
  const auto t0 = std::chrono::steady_clock::now();

  std::vector<EvaluationRequest> all;
  for (double v : spec.values)
    for (std::uint64_t s : spec.specimen_seeds) {
      EvaluationRequest r{spec.base_parameters, s};
      r.parameters[spec.parameter] = v;
      all.push_back(std::move(r));
    }
  res.rows.resize(all.size());
  std::vector<EvaluationRequest> to_run;
  std::vector<std::size_t> where;
  for (std::size_t i = 0; i < all.size(); ++i) {
    res.rows[i].value = all[i].parameters.at(spec.parameter);
    res.rows[i].specimen_seed = all[i].specimen_seed;
    if (cache != nullptr) {
      if (auto hit = cache->find(identity, all[i])) {
        res.rows[i].evaluation = std::move(*hit);
        res.rows[i].from_cache = true;
        continue;
      }
    }
    to_run.push_back(all[i]);
    where.push_back(i);
  }
  // One batch: the executor spreads it over threads or MPI ranks.
  auto out = executor.evaluate(model, to_run);
  for (std::size_t j = 0; j < out.size(); ++j) {
    if (cache != nullptr) cache->store(identity, to_run[j], out[j]);
    res.rows[where[j]].evaluation = std::move(out[j]);
  }
  res.model_runs = to_run.size();
  if (progress) {
    ProgressReport p;
    p.evaluations = all.size();
    p.model_runs = to_run.size();
    p.budget = all.size();
    p.best_misfit = 0.0;
    p.elapsed_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.stage = "sweep:" + spec.parameter;
    progress(p);
  }
  return res;
}

void write_sweep_csv(const std::string& path, const SweepResult& r) {
  std::set<std::string> rnames;
  for (const auto& row : r.rows)
    for (const auto& [k, v] : row.evaluation.responses) rnames.insert(k);
  auto unit = [](const std::map<std::string, std::string>& u, const std::string& n) {
    const auto it = u.find(n);
    return it == u.end() ? std::string() : it->second;
  };
  std::string s =
      csv_field(header_with_unit(r.spec.parameter, unit(r.parameter_units, r.spec.parameter))) +
      ",specimen_seed,feasible";
  for (const auto& x : rnames) s += "," + csv_field(header_with_unit(x, unit(r.response_units, x)));
  s += ",note\n";
  for (const auto& row : r.rows) {
    s += csv_number(row.value) + "," + std::to_string(row.specimen_seed) + "," +
         (row.evaluation.feasible ? "1" : "0");
    for (const auto& x : rnames) {
      const auto it = row.evaluation.responses.find(x);
      s += "," + (it == row.evaluation.responses.end() ? std::string() : csv_number(it->second));
    }
    s += "," + csv_field(row.evaluation.note) + "\n";
  }
  write_text_atomically(path, s);
}

}  // namespace creepdem::calibrate
