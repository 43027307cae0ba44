#include "calibrate/dem/lm_ratio_sweep.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "calibrate/csv.hpp"
#include "calibrate/dem/dem_model.hpp"
#include "calibrate/dem/parameters.hpp"
#include "calibrate/errors.hpp"
#include "calibrate/problem.hpp"
#include "creepdem/version.hpp"
#include "io/gnuplot.hpp"
#include "study/genesis.hpp"
#include "study/ucmct.hpp"

namespace fs = std::filesystem;

namespace creepdem::calibrate::dem {

namespace {

constexpr const char* kCurveT = "curve.t_norm.";
constexpr const char* kCurveE = "curve.creep_strain.";

std::string index_key(const char* prefix, std::size_t i) {
  char b[16];
  std::snprintf(b, sizeof b, "%05zu", i);
  return prefix + std::string(b);
}

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_items(const std::string& text) {
  std::vector<std::string> items;
  if (trim(text).empty()) return items;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, ',')) items.push_back(trim(cur));
  if (!text.empty() && text.back() == ',') items.emplace_back();
  return items;
}

std::string json_number(double v) { return std::isfinite(v) ? csv_number(v) : "null"; }

const SweepParameter& parameter_of(const SweepPlan& plan) {
  const SweepParameter* p = find_sweep_parameter(plan.parameter);
  if (p == nullptr) throw InputError("sweep: unknown parameter '" + plan.parameter + "'");
  return *p;
}

// "target_lm_to_fj_ratio = 17.5 %", "cohesion_MPa = 40".
std::string curve_label(const SweepPlan& plan, const SweepRow& row, bool with_seed) {
  const SweepParameter& p = parameter_of(plan);
  std::ostringstream os;
  if (p.key == kRatioKey) {
    os << "LM/FJ " << format_number(100.0 * row.value) << " %";
    const auto it = row.evaluation.responses.find("lm_to_fj_ratio_reached");
    if (it != row.evaluation.responses.end())
      os << " (reached " << format_number(std::round(1e3 * it->second) / 10.0) << " %)";
  } else {
    os << p.key << " = " << format_number(row.value / p.to_si);
  }
  if (with_seed) os << ", seed " << row.specimen_seed;
  return os.str();
}

}  // namespace

const std::vector<SweepParameter>& sweep_parameters() {
  static const std::vector<SweepParameter> k = [] {
    std::vector<SweepParameter> v;
    for (const StudyParameter& p : study_parameters())
      v.push_back({p.key, p.name, p.si_unit, p.to_si, p.range == Range::positive,
                   p.range == Range::non_negative});
    return v;
  }();
  return k;
}

const SweepParameter* find_sweep_parameter(const std::string& key) {
  for (const auto& p : sweep_parameters())
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<double> default_ratios() { return {0.0, 0.05, 0.10, 0.175, 0.25}; }

std::vector<double> parse_value_list(const std::string& flag, const std::string& text,
                                     std::vector<std::string>& errors) {
  std::vector<double> v;
  const auto items = split_items(text);
  for (std::size_t i = 0; i < items.size(); ++i) {
    std::size_t used = 0;
    double x = NAN;
    try {
      x = std::stod(items[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (items[i].empty() || used != items[i].size()) {
      errors.push_back(flag + "[" + std::to_string(i) + "] = '" + items[i] + "': not a number");
      x = NAN;  // keeps the positions of the later items
    }
    v.push_back(x);
  }
  return v;
}

std::vector<std::uint64_t> parse_seed_list(const std::string& flag, const std::string& text,
                                           std::vector<std::string>& errors) {
  std::vector<std::uint64_t> v;
  const auto items = split_items(text);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& s = items[i];
    const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
    std::uint64_t x = 0;
    bool ok = digits;
    if (ok) {
      try {
        x = std::stoull(s);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      errors.push_back(flag + "[" + std::to_string(i) + "] = '" + s + "': not an integer >= 0");
      continue;
    }
    v.push_back(x);
  }
  return v;
}

std::vector<std::string> SweepPlan::validate(const study::Study& study) const {
  std::vector<std::string> e;
  const SweepParameter* p = find_sweep_parameter(parameter);
  if (p == nullptr)
    e.push_back("--parameter = '" + parameter + "': not a sweepable parameter (one of " +
                parameter_keys() + ")");
  if (values.empty()) e.push_back("--values: empty value list (at least one value is required)");
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::string key = "--values[" + std::to_string(k) + "] = " + format_number(values[k]);
    const std::string name = p ? p->key : parameter;
    if (std::isnan(values[k])) continue;  // not a number: reported by the reader (parse_value_list)
    if (!std::isfinite(values[k]))
      e.push_back(key + ": must be finite");
    else if (p && p->strictly_positive && !(values[k] > 0.0))
      e.push_back(key + ": " + name + " must be > 0");
    else if (p && p->non_negative && values[k] < 0.0)
      e.push_back(key + ": " + name + " must be >= 0");
    for (std::size_t j = 0; j < k; ++j)
      if (values[j] == values[k]) {
        e.push_back(key + ": duplicate of --values[" + std::to_string(j) + "]");
        break;
      }
  }
  for (std::size_t k = 0; k < seeds.size(); ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (seeds[j] == seeds[k]) {
        e.push_back("--seeds[" + std::to_string(k) + "] = " + std::to_string(seeds[k]) +
                    ": duplicate of --seeds[" + std::to_string(j) + "]");
        break;
      }
  if (test == SweepTest::ucs) {
    if (p && !find_parameter_by_key(p->key)->ucs)
      e.push_back("--parameter = " + p->key +
                  ": not available with --test ucs (the UCS model takes " +
                  parameter_keys(/*ucs_only=*/true) + ")");
    if (through_stage) e.push_back("--through-stage: only with --test creep");
  } else {
    const int n = static_cast<int>(study.test.stages.size());
    if (curve_stage < 1 || curve_stage > n)
      e.push_back("--stage = " + std::to_string(curve_stage) + ": the study has " +
                  std::to_string(n) + " stage(s), numbered from 1");
    else if (!(study.test.stages[static_cast<std::size_t>(curve_stage - 1)].lab_duration > 0.0))
      e.push_back("--stage = " + std::to_string(curve_stage) + ": stage " +
                  std::to_string(curve_stage) + " of " + study.path +
                  " has no creep hold (duration 0)");
  }
  return e;
}

SweepSpec SweepPlan::spec(const study::Study& study) const {
  const SweepParameter& p = parameter_of(*this);
  SweepSpec s;
  s.parameter = p.name;
  for (double v : values) s.values.push_back(v * p.to_si);
  s.specimen_seeds = seeds.empty() ? std::vector<std::uint64_t>{study.seed} : seeds;
  return s;
}

// --- the creep-test model ---------------------------------------------------------------------

DemCreepModel::DemCreepModel(study::Study study, CreepModelOptions options)
    : study_(std::move(study)), opt_(std::move(options)) {}

study::Study DemCreepModel::study_for(const std::map<std::string, double>& params,
                                      std::uint64_t seed) const {
  study::Study s = apply_parameters(study_, params);  // unknown name: InputError
  s.seed = seed;
  if (opt_.through_stage && opt_.curve_stage >= 1 &&
      static_cast<std::size_t>(opt_.curve_stage) < s.test.stages.size()) {
    s.test.stages.resize(static_cast<std::size_t>(opt_.curve_stage));
    s.test.continue_to_failure = false;
  }
  s.output.snapshots = false;  // particle states are not used by a sweep
  return s;
}

Evaluation DemCreepModel::evaluate(const std::map<std::string, double>& params,
                                   std::uint64_t seed) {
  omp_set_num_threads(opt_.omp_threads);  // per calling thread: workers do not oversubscribe
  Evaluation e;
  const auto t0 = std::chrono::steady_clock::now();
  std::string what;
  for (const auto& [k, v] : params)
    what += (what.empty() ? "" : ", ") + k + " = " + format_number(v);
  const study::Study s =
      study_for(params, seed);  // outside the try: a bad name is no infeasibility
  try {
    study::RunOptions ro;
    ro.cache_dir = opt_.cache_dir;
    const study::RunRecord r = study::run_study(s, ro);
    auto& out = e.responses;
    out["lm_to_fj_ratio_reached"] = r.genesis.lm_to_fj_ratio;
    out["linear_contacts"] = static_cast<double>(r.genesis.linear_contacts);
    out["flat_joints"] = static_cast<double>(r.genesis.flat_joints);
    out["control_gap"] = r.genesis.control_gap;
    out["youngs_modulus"] = r.youngs_modulus;
    out["peak_stress"] = r.peak_stress;
    out["failed"] = r.failure.failed ? 1.0 : 0.0;
    out["steps"] = static_cast<double>(r.steps);
    const study::StageRecord* hold = nullptr;
    for (const auto& st : r.stages) {
      if (st.kind != study::StageKind::creep) continue;
      out["creep_strain_stage" + std::to_string(st.index)] = st.eps1_end - st.eps1_start;
      if (st.index == opt_.curve_stage) hold = &st;
    }
    if (hold != nullptr) {
      // Normalised by the planned hold, so a hold cut short by creep failure ends before 1.
      double planned = r.hold_dem_duration(hold->lab_duration);
      if (!(planned > 0.0)) planned = hold->t_dem_end - hold->t_dem_start;
      std::size_t n = 0;
      double last = 0.0;
      const double eps_t = 1e-12 * planned;
      for (const auto& row : r.series) {
        if (static_cast<int>(row.stage) != hold->index || row.t_dem < hold->t_dem_start - eps_t ||
            row.t_dem > hold->t_dem_end + eps_t)
          continue;
        const double tn = (row.t_dem - hold->t_dem_start) / planned;
        if (n > 0 && tn <= last) continue;  // the loading end and the hold start share a row time
        last = tn;
        if (n == 0 && tn > 0.0) {  // the hold starts at zero creep strain by definition
          out[index_key(kCurveT, n)] = 0.0;
          out[index_key(kCurveE, n++)] = 0.0;
        }
        out[index_key(kCurveT, n)] = tn;
        out[index_key(kCurveE, n++)] = row.eps1 - hold->eps1_start;
      }
    } else {
      e.note = "stage " + std::to_string(opt_.curve_stage) + " hold not reached" +
               (r.failure.failed ? " (failed: " + r.failure.description + ")" : std::string());
    }
  } catch (...) {
    e.feasible = false;
    e.note = infeasible_point_note();  // rethrows anything that is not an infeasibility
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  e.responses["wall_seconds"] = wall;
  if (opt_.log) {
    std::ostringstream os;
    os << what << ", seed " << seed << ": ";
    if (!e.feasible) {
      os << "infeasible (" << e.note << ")";
    } else {
      os << "LM " << e.responses["linear_contacts"] << ", ratio "
         << format_number(e.responses["lm_to_fj_ratio_reached"]);
      const auto it = e.responses.find("creep_strain_stage" + std::to_string(opt_.curve_stage));
      if (it != e.responses.end())
        os << ", creep strain stage " << opt_.curve_stage << " " << format_number(it->second);
    }
    os << ", " << format_number(std::round(wall * 10) / 10) << " s";
    opt_.log(os.str());
  }
  return e;
}

std::string DemCreepModel::cache_identity() const {
  // Code version, whole study text and everything this model adds that changes a result.
  return std::string("dem-creep/") + creepdem::kGitDescribe + "/" +
         std::to_string(study::fnv1a64(study_.text)) +
         "/curve_stage=" + std::to_string(opt_.curve_stage) +
         (opt_.through_stage ? "/through" : "/all");
}

std::vector<ParameterInfo> DemCreepModel::parameters() const {
  return parameter_infos(/*ucs_only=*/false);
}

std::vector<ResponseInfo> DemCreepModel::responses() const {
  std::vector<ResponseInfo> r{{"lm_to_fj_ratio_reached", ""},
                              {"linear_contacts", ""},
                              {"flat_joints", ""},
                              {"control_gap", "m"},
                              {"youngs_modulus", "Pa"},
                              {"peak_stress", "Pa"},
                              {"failed", ""},
                              {"steps", ""},
                              {"wall_seconds", "s"}};
  for (std::size_t k = 1; k <= study_.test.stages.size(); ++k)
    r.push_back({"creep_strain_stage" + std::to_string(k), ""});
  return r;
}

CreepCurve curve_of(const Evaluation& e) {
  CreepCurve c;
  for (std::size_t i = 0;; ++i) {
    const auto t = e.responses.find(index_key(kCurveT, i));
    const auto s = e.responses.find(index_key(kCurveE, i));
    if (t == e.responses.end() || s == e.responses.end()) break;
    c.t_norm.push_back(t->second);
    c.creep_strain.push_back(s->second);
  }
  return c;
}

SweepResult without_curves(const SweepResult& r) {
  SweepResult o = r;
  for (auto& row : o.rows) {
    auto& m = row.evaluation.responses;
    for (auto it = m.begin(); it != m.end();)
      it = (starts_with(it->first, "curve.") || it->first == "wall_seconds") ? m.erase(it)
                                                                             : std::next(it);
  }
  return o;
}

// --- outputs ----------------------------------------------------------------------------------

void write_curves_csv(const std::string& path, const SweepPlan& plan, const SweepResult& r) {
  const SweepParameter& p = parameter_of(plan);
  std::string s = csv_field(header_with_unit(p.name, p.unit)) +
                  ",specimen_seed,t_over_stage_duration,creep_strain\n";
  for (const auto& row : r.rows) {
    const CreepCurve c = curve_of(row.evaluation);
    for (std::size_t i = 0; i < c.t_norm.size(); ++i)
      s += csv_number(row.value) + "," + std::to_string(row.specimen_seed) + "," +
           csv_number(c.t_norm[i]) + "," + csv_number(c.creep_strain[i]) + "\n";
  }
  write_text_atomically(path, s);
}

void write_provenance(const std::string& path, const study::Study& study, const SweepPlan& plan,
                      const SweepResult& r, const SweepRunInfo& info) {
  const SweepParameter& p = parameter_of(plan);
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(study::fnv1a64(study.text)));
  std::ostringstream js;
  js << "{\n  \"tool\": \"sweep\",\n  \"study\": \"" << json_escape(study.path)
     << "\",\n  \"study_name\": \"" << json_escape(study.name)
     << "\",\n  \"study_text_fnv1a64\": \"" << hash << "\",\n  \"study_seed\": " << study.seed
     << ",\n  \"version\": \"" << json_escape(kVersion) << "\",\n  \"git_describe\": \""
     << json_escape(kGitDescribe) << "\",\n  \"build_type\": \"" << json_escape(kBuildType)
     << "\",\n  \"started_utc\": \"" << json_escape(info.started_utc)
     << "\",\n  \"wall_seconds\": " << json_number(info.wall_seconds) << ",\n  \"test\": \""
     << (plan.test == SweepTest::creep ? "creep" : "ucs") << "\",\n  \"parameter\": \"" << p.key
     << "\",\n  \"model_parameter\": \"" << p.name << "\",\n  \"values\": [";
  for (std::size_t i = 0; i < plan.values.size(); ++i)
    js << (i ? ", " : "") << json_number(plan.values[i]);
  js << "],\n  \"specimen_seeds\": [";
  for (std::size_t i = 0; i < r.spec.specimen_seeds.size(); ++i)
    js << (i ? ", " : "") << r.spec.specimen_seeds[i];
  js << "],\n  \"curve_stage\": " << plan.curve_stage
     << ",\n  \"through_stage\": " << (plan.through_stage ? "true" : "false")
     << ",\n  \"workers\": " << info.workers << ",\n  \"mpi_ranks\": " << info.ranks
     << ",\n  \"omp_threads_per_evaluation\": " << info.omp_threads
     << ",\n  \"model_runs\": " << r.model_runs << ",\n  \"rows\": [";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const auto& row = r.rows[i];
    const auto w = row.evaluation.responses.find("wall_seconds");
    js << (i ? "," : "") << "\n    {\"value_si\": " << json_number(row.value)
       << ", \"specimen_seed\": " << row.specimen_seed
       << ", \"feasible\": " << (row.evaluation.feasible ? "true" : "false")
       << ", \"from_cache\": " << (row.from_cache ? "true" : "false") << ", \"wall_seconds\": "
       << (w == row.evaluation.responses.end() ? "null" : json_number(w->second))
       << ", \"note\": \"" << json_escape(row.evaluation.note) << "\"}";
  }
  js << "\n  ]\n}\n";
  write_text_atomically(path, js.str());
}

void write_curve_figure(const std::string& dir, const SweepPlan& plan, const SweepResult& r,
                        const std::string& gnuplot) {
  const fs::path d(dir);
  fs::create_directories(d);
  const bool with_seed = r.spec.specimen_seeds.size() > 1;
  const std::string term = io::png_terminal(gnuplot);
  std::ostringstream gp;
  gp << io::kGnuplotTmpDefault << "\n";
  gp << "set terminal " << term << " size 900,600"
     << (term == "pngcairo" ? " noenhanced font ',11'" : "") << "\n";
  gp << "set output 'creep_curves.png'." << io::kGnuplotTmpVariable << "\n";
  gp << "set datafile separator comma\nset grid\nset key left top noenhanced\n";
  gp << "set xrange [0:1]\n";  // t is normalised by the planned hold
  gp << "set xlabel 't / stage duration'\nset ylabel 'creep strain (eps1 - eps1 at hold start)'\n";
  gp << "set title "
     << io::gnuplot_quote("creep strain in the stage " + std::to_string(plan.curve_stage) +
                          " hold (seed Fig. 8 analogue)")
     << " noenhanced\n";
  std::string plot;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const CreepCurve c = curve_of(r.rows[i].evaluation);
    if (c.t_norm.empty()) continue;
    const std::string data = "curve_" + std::to_string(i) + ".csv";
    std::string text = "t_over_stage_duration,creep_strain\n";
    for (std::size_t k = 0; k < c.t_norm.size(); ++k)
      text += csv_number(c.t_norm[k]) + "," + csv_number(c.creep_strain[k]) + "\n";
    write_text_atomically((d / data).string(), text);
    plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + io::gnuplot_quote(data) +
            " using 1:2 skip 1 with lines lw 2 title " +
            io::gnuplot_quote(curve_label(plan, r.rows[i], with_seed));
  }
  if (plot.empty())
    throw io::GnuplotError("", "", "sweep: no creep curve to plot (no hold was reached)");
  gp << plot << "\nunset output\n";
  io::run_gnuplot({d.string(), "creep_curves.gp", gp.str(), {"creep_curves.png"}}, gnuplot);
}

}  // namespace creepdem::calibrate::dem
