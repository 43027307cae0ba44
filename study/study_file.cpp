// TOML adapter for study files (toml++ is called only here). Every key is read through
// Reader, which converts the unit suffix, checks the constraint and remembers that the key was
// used, so that unknown keys can be reported; all violations are collected and thrown at once.
#include "study/study_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <unistd.h>

#include <toml++/toml.h>

namespace creepdem::study {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string where(const std::string& file, const toml::source_region& s) {
  return file + ":" + std::to_string(s.begin.line) + ":" + std::to_string(s.begin.column);
}

// An interval constraint with its wording.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  [[nodiscard]] bool ok(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  [[nodiscard]] std::string text() const {
    std::string s = "must be finite";
    if (lo > -kInf) s += std::string(lo_open ? " and > " : " and >= ") + fmt_num(lo);
    if (hi < kInf) s += std::string(hi_open ? " and < " : " and <= ") + fmt_num(hi);
    return s;
  }
};
const Range kPositive{0.0, kInf, true, false};
const Range kNonNegative{0.0, kInf, false, false};
const Range kAny{};

// Input files are read whole; a device, a FIFO or a huge file is refused before reading, so
// that "/dev/zero" or a mistyped path cannot make the reader run without bound.
constexpr std::uintmax_t kMaxInputBytes = 16u << 20;

std::string input_file_problem(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return "";  // the open reports it
  if (!std::filesystem::is_regular_file(st)) return "is not a regular file";
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxInputBytes)
    return "is " + std::to_string(size) + " bytes, more than the " +
           std::to_string(kMaxInputBytes) + " a study or schedule file may have";
  return "";
}

Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }

class Reader {
 public:
  Reader(const toml::table& t, std::string prefix, const std::string& file,
         std::vector<std::string>& errors)
      : t_(t), prefix_(std::move(prefix)), file_(file), errors_(errors) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[nodiscard]] std::string full(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  [[nodiscard]] bool has(std::string_view key) const { return t_.contains(key); }

  // A number (integer or float) scaled by `factor` to SI; missing -> error if required.
  std::optional<double> number(std::string_view key, double factor, const Range& r, bool required) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (required) missing(key);
      return std::nullopt;
    }
    if (!n->is_number()) {
      error(*n, key, "'" + node_text(*n) + "'", "must be a number");
      return std::nullopt;
    }
    const double v = n->value<double>().value_or(NAN);
    if (!r.ok(v)) {
      error(*n, key, fmt_num(v), r.text());
      return std::nullopt;
    }
    return v * factor;
  }
  double number_or(std::string_view key, double factor, const Range& r, double dflt) {
    return number(key, factor, r, false).value_or(dflt);
  }
  double required(std::string_view key, double factor, const Range& r) {
    return number(key, factor, r, true).value_or(0.0);
  }
  std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo, std::int64_t hi,
                                      bool req) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (req) missing(key);
      return std::nullopt;
    }
    if (!n->is_integer()) {
      error(*n, key, "'" + node_text(*n) + "'", "must be an integer");
      return std::nullopt;
    }
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi) {
      error(*n, key, std::to_string(v),
            "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return std::nullopt;
    }
    return v;
  }
  std::optional<std::string> string(std::string_view key, bool req,
                                    const std::vector<std::string>& choices = {}) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (req) missing(key);
      return std::nullopt;
    }
    if (!n->is_string()) {
      error(*n, key, node_text(*n), "must be a string");
      return std::nullopt;
    }
    std::string v = *n->value<std::string>();
    if (!choices.empty()) {
      bool found = false;
      std::string list;
      for (const auto& c : choices) {
        found = found || c == v;
        list += (list.empty() ? "" : ", ") + c;
      }
      if (!found) {
        error(*n, key, "'" + v + "'", "must be one of " + list);
        return std::nullopt;
      }
    }
    return v;
  }
  std::optional<bool> boolean(std::string_view key, bool req) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (req) missing(key);
      return std::nullopt;
    }
    if (!n->is_boolean()) {
      error(*n, key, node_text(*n), "must be true or false");
      return std::nullopt;
    }
    return *n->value<bool>();
  }
  const toml::table* table(std::string_view key, bool req) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (req) missing(key, "table [" + full(key) + "] is required");
      return nullptr;
    }
    if (!n->is_table()) {
      error(*n, key, node_text(*n), "must be a table");
      return nullptr;
    }
    return n->as_table();
  }
  const toml::array* array(std::string_view key, bool req) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (n == nullptr) {
      if (req) missing(key);
      return nullptr;
    }
    if (!n->is_array()) {
      error(*n, key, node_text(*n), "must be an array of tables");
      return nullptr;
    }
    return n->as_array();
  }
  // Unknown keys: everything present but never asked for.
  void finish() {
    for (auto&& [k, v] : t_) {
      if (used_.count(std::string(k.str())) == 0)
        errors_.push_back(where(file_, k.source()) + ": key '" + full(k.str()) +
                          "' is not part of the schema (studies/README.md)");
    }
  }
  void error(const toml::node& n, std::string_view key, const std::string& value,
             const std::string& constraint) {
    errors_.push_back(where(file_, n.source()) + ": key '" + full(key) + "' = " + value + ": " +
                      constraint);
  }
  void error_here(std::string_view key, const std::string& msg) {
    const toml::node* n = t_.get(key);
    const auto& src = n ? n->source() : t_.source();
    errors_.push_back(where(file_, src) + ": key '" + full(key) + "': " + msg);
  }
  const std::string& file() const { return file_; }
  std::vector<std::string>& errors() { return errors_; }

 private:
  void missing(std::string_view key, const std::string& msg = "") {
    errors_.push_back(where(file_, t_.source()) + ": key '" + full(key) + "' is missing" +
                      (msg.empty() ? " (required, no default)" : ": " + msg));
  }
  static std::string node_text(const toml::node& n) {
    std::ostringstream os;
    n.visit([&](const auto& x) { os << x; });
    return os.str();
  }
  const toml::table& t_;
  std::string prefix_;
  const std::string& file_;
  std::vector<std::string>& errors_;
  std::set<std::string> used_;
};

// Duration keys come as `<base>_s` or `<base>_h`; exactly one of them.
std::optional<double> duration(Reader& r, const std::string& base, bool req) {
  const bool hs = r.has(base + "_s"), hh = r.has(base + "_h");
  if (hs && hh) {
    r.error_here(base + "_h", "give " + base + "_s or " + base + "_h, not both");
    r.number(base + "_s", 1.0, kNonNegative, false);
    r.number(base + "_h", 3600.0, kNonNegative, false);
    return std::nullopt;
  }
  if (hh) return r.number(base + "_h", 3600.0, kNonNegative, true);
  if (hs || req) return r.number(base + "_s", 1.0, kNonNegative, req);
  return std::nullopt;
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw StudyError(
        source, {where(source, e.source()) + ": TOML syntax: " + std::string(e.description())});
  }
}

void read_engine(Reader& top, EngineSpec& e) {
  const toml::table* t = top.table("engine", false);
  if (!t) return;
  Reader r(*t, "engine", top.file(), top.errors());
  e.local_damping = r.number_or("local_damping", 1.0, closed(0.0, 0.99), e.local_damping);
  e.timestep_safety = r.number_or("timestep_safety", 1.0, open_closed(0.0, 1.0), e.timestep_safety);
  e.skin = r.number_or("skin_mm", 1e-3, kNonNegative, e.skin);
  e.threads = static_cast<int>(r.integer("threads", 0, 256, false).value_or(e.threads));
  r.finish();
}

void read_sample(Reader& top, SampleSpec& s) {
  const toml::table* t = top.table("sample", true);
  if (!t) return;
  Reader r(*t, "sample", top.file(), top.errors());
  s.width = r.required("width_mm", 1e-3, kPositive);
  s.height = r.required("height_mm", 1e-3, kPositive);
  s.radius_min = r.required("radius_min_mm", 1e-3, kPositive);
  s.radius_ratio = r.required("radius_ratio", 1.0, closed(1.0, 10.0));
  s.density = r.required("density_kg_per_m3", 1.0, kPositive);
  const bool hc = r.has("particle_count"), hp = r.has("porosity");
  if (hc == hp) {
    r.error_here(hc ? "porosity" : "particle_count",
                 "give exactly one of particle_count and porosity");
  }
  s.particle_count =
      static_cast<int>(r.integer("particle_count", 2, 10'000'000, false).value_or(0));
  s.porosity = r.number("porosity", 1.0, open(0.0, 0.9), false).value_or(0.0);
  r.finish();
}

void read_linear(Reader& r, dem::LinearParams& p) {
  p.effective_modulus = r.required("effective_modulus_GPa", 1e9, kPositive);
  p.stiffness_ratio = r.required("stiffness_ratio", 1.0, kPositive);
  p.normal_damping_ratio = r.number_or("normal_damping_ratio", 1.0, closed(0.0, 1.0), 0.0);
  p.shear_damping_ratio = r.number_or("shear_damping_ratio", 1.0, closed(0.0, 1.0), 0.0);
}

// The keys of [contacts.parallel_bond], shared by [contacts.viscous_bond].
void read_parallel_bond(Reader& pr, dem::ParallelBondParams& p) {
  p.effective_modulus = pr.required("effective_modulus_GPa", 1e9, kPositive);
  p.stiffness_ratio = pr.required("stiffness_ratio", 1.0, kPositive);
  p.bond_effective_modulus = pr.required("bond_effective_modulus_GPa", 1e9, kPositive);
  p.bond_stiffness_ratio = pr.required("bond_stiffness_ratio", 1.0, kPositive);
  p.tensile_strength = pr.required("tensile_strength_MPa", 1e6, kNonNegative);
  p.cohesion = pr.required("cohesion_MPa", 1e6, kNonNegative);
  p.friction_angle = pr.number_or("friction_angle_deg", kDeg, closed(0.0, 89.0), 0.0);
  p.radius_multiplier = pr.required("radius_multiplier", 1.0, open_closed(0.0, 1.0));
}

void read_contacts(Reader& top, ContactsSpec& c) {
  const toml::table* t = top.table("contacts", true);
  if (!t) return;
  Reader r(*t, "contacts", top.file(), top.errors());
  if (const toml::table* lt = r.table("linear", true)) {
    Reader lr(*lt, "contacts.linear", top.file(), top.errors());
    read_linear(lr, c.linear);
    lr.finish();
  }
  if (const toml::table* wt = r.table("wall", true)) {
    Reader wr(*wt, "contacts.wall", top.file(), top.errors());
    read_linear(wr, c.wall);
    c.wall_friction = wr.required("friction", 1.0, kNonNegative);
    wr.finish();
  }
  // One bond model for the bonded pairs: [contacts.flat_joint], [contacts.parallel_bond] or
  // [contacts.viscous_bond].
  const int bond_sections =
      int(r.has("flat_joint")) + int(r.has("parallel_bond")) + int(r.has("viscous_bond"));
  if (bond_sections > 1)
    r.error_here(
        r.has("viscous_bond") ? "viscous_bond" : "parallel_bond",
        "give one of contacts.flat_joint, contacts.parallel_bond and contacts.viscous_bond");
  if (const toml::table* pt = r.table("parallel_bond", false)) {
    Reader pr(*pt, "contacts.parallel_bond", top.file(), top.errors());
    dem::ParallelBondParams p;
    read_parallel_bond(pr, p);
    pr.finish();
    c.parallel_bond = p;
  }
  if (const toml::table* vt = r.table("viscous_bond", false)) {
    Reader vr(*vt, "contacts.viscous_bond", top.file(), top.errors());
    dem::ViscousBondParams p;
    read_parallel_bond(vr, p);
    // Norton creep of the bond (dem/contact_models/viscous_bond.hpp); rates per DEM second.
    p.normal_creep_rate = vr.required("normal_creep_rate_m_per_s", 1.0, kNonNegative);
    p.normal_reference_stress = vr.required("normal_reference_stress_MPa", 1e6, kPositive);
    p.normal_creep_exponent = vr.required("normal_creep_exponent", 1.0, closed(1.0, 20.0));
    p.shear_creep_rate = vr.required("shear_creep_rate_m_per_s", 1.0, kNonNegative);
    p.shear_reference_stress = vr.required("shear_reference_stress_MPa", 1e6, kPositive);
    p.shear_creep_exponent = vr.required("shear_creep_exponent", 1.0, closed(1.0, 20.0));
    vr.finish();
    c.viscous_bond = p;
  }
  const bool other_bond = c.parallel_bond.has_value() || c.viscous_bond.has_value();
  if (const toml::table* ft = r.table("flat_joint", !other_bond)) {
    Reader fr(*ft, "contacts.flat_joint", top.file(), top.errors());
    auto& f = c.flat_joint;
    f.effective_modulus = fr.required("effective_modulus_GPa", 1e9, kPositive);
    f.stiffness_ratio = fr.required("stiffness_ratio", 1.0, kPositive);
    f.tensile_strength = fr.required("tensile_strength_MPa", 1e6, kNonNegative);
    f.cohesion = fr.required("cohesion_MPa", 1e6, kNonNegative);
    f.friction_angle = fr.required("friction_angle_deg", kDeg, closed(0.0, 89.0));
    f.radius_multiplier = fr.required("radius_multiplier", 1.0, open_closed(0.0, 1.0));
    f.num_elements =
        static_cast<int>(fr.integer("elements", 1, dem::kMaxFlatJointElements, true).value_or(1));
    f.bonded_fraction = fr.required("bonded_fraction", 1.0, closed(0.0, 1.0));
    f.gapped_fraction = fr.required("gapped_fraction", 1.0, closed(0.0, 1.0));
    f.initial_gap = fr.required("initial_gap_mm", 1e-3, kNonNegative);
    c.tensile_strength_sd = fr.number_or("tensile_strength_sd_MPa", 1e6, kNonNegative, 0.0);
    c.cohesion_sd = fr.number_or("cohesion_sd_MPa", 1e6, kNonNegative, 0.0);
    if (f.bonded_fraction + f.gapped_fraction > 1.0 + 1e-12)
      fr.error_here("gapped_fraction", "bonded_fraction + gapped_fraction = " +
                                           fmt_num(f.bonded_fraction + f.gapped_fraction) +
                                           ": must be <= 1");
    fr.finish();
  }
  if (const toml::table* ft = r.table("friction", true)) {
    Reader fr(*ft, "contacts.friction", top.file(), top.errors());
    auto& f = c.friction;
    f.law = fr.string("law", true, rpt::friction_law_names()).value_or("");
    if (f.law == "constant") {
      f.mu = fr.required("mu", 1.0, kNonNegative);
    } else if (!f.law.empty()) {
      f.eyring.temperature = fr.required("temperature_K", 1.0, kPositive);
      f.eyring.jump_distance = fr.required("jump_distance_nm", 1e-9, kPositive);
      f.eyring.activation_energy = fr.required("activation_energy_kJ_per_mol", 1e3, kPositive);
      f.eyring.bonds_per_newton = fr.required("bonds_per_N", 1.0, kPositive);
      f.eyring.rate_scale = fr.required("rate_scale", 1.0, kPositive);
      const auto form = fr.string("form", true, {"sinh", "exp"});
      if (form) f.form = rpt::parse_eyring_form(*form);
      f.mu_max = fr.required("mu_max", 1.0, kPositive);
      if (f.law == "rpt_velocity") f.mu_min = fr.required("mu_min", 1.0, kNonNegative);
    }
    fr.finish();
    if (!f.law.empty()) {
      for (const auto& m : rpt::validate(f.make_law())) fr.error_here("law", m);
    }
  }
  // Optional: absent = no stress corrosion. When present every key is physics (no defaults).
  if (const toml::table* st = r.table("stress_corrosion", false)) {
    Reader sr(*st, "contacts.stress_corrosion", top.file(), top.errors());
    auto& p = c.stress_corrosion;
    p.enabled = true;
    p.rate = sr.required("rate_MPa_per_s", 1e6, kNonNegative);
    p.exponent = sr.required("exponent", 1.0, kNonNegative);
    p.activation_ratio = sr.required("activation_ratio", 1.0, Range{0.0, 1.0, false, true});
    sr.finish();
  }
  r.finish();
}

void read_genesis(Reader& top, GenesisSpec& g) {
  const toml::table* t = top.table("genesis", true);
  if (!t) return;
  Reader r(*t, "genesis", top.file(), top.errors());
  g.isotropic_stress = r.required("isotropic_stress_MPa", 1e6, kPositive);
  g.stress_tolerance = r.required("isotropic_stress_tolerance", 1.0, open(0.0, 1.0));
  g.floater_min_contacts =
      static_cast<int>(r.integer("floater_min_contacts", 0, 6, true).value_or(3));
  const bool hg = r.has("control_gap_mm"), hr = r.has("target_lm_to_fj_ratio");
  if (hg == hr)
    r.error_here(hg ? "target_lm_to_fj_ratio" : "control_gap_mm",
                 "give exactly one of control_gap_mm and target_lm_to_fj_ratio");
  g.control_gap = r.number("control_gap_mm", 1e-3, kAny, false);
  g.target_lm_to_fj = r.number("target_lm_to_fj_ratio", 1.0, kNonNegative, false);
  g.installation_gap = r.required("installation_gap_mm", 1e-3, kNonNegative);
  g.packing_modulus = r.number("packing_modulus_GPa", 1e9, kPositive, false);
  g.stress_free_linear_contacts = r.boolean("stress_free_linear_contacts", false).value_or(false);
  if (g.control_gap && *g.control_gap > g.installation_gap)
    r.error_here("control_gap_mm", "control gap " + fmt_num(*g.control_gap * 1e3) +
                                       " mm must not exceed installation_gap_mm = " +
                                       fmt_num(g.installation_gap * 1e3));
  g.fill_fraction = r.number_or("fill_fraction", 1.0, open(0.0, 0.6), g.fill_fraction);
  g.growth_increments = static_cast<int>(
      r.integer("growth_increments", 1, 100000, false).value_or(g.growth_increments));
  g.cycles_per_increment = static_cast<int>(
      r.integer("cycles_per_increment", 1, 1000000, false).value_or(g.cycles_per_increment));
  g.floater_growth = r.number_or("floater_growth", 1.0, open(0.0, 0.5), g.floater_growth);
  g.max_floater_iterations = static_cast<int>(
      r.integer("max_floater_iterations", 0, 10000, false).value_or(g.max_floater_iterations));
  g.equilibrium_ratio = r.number_or("equilibrium_ratio", 1.0, open(0.0, 1.0), g.equilibrium_ratio);
  g.max_equilibrium_cycles = static_cast<int>(
      r.integer("max_equilibrium_cycles", 0, 100000000, false).value_or(g.max_equilibrium_cycles));
  r.finish();
}

// A lab schedule file (studies/lab/*_schedule.toml, written by the lab-data side): the stage
// stresses and holds; its initial stress is used when the study does not give one.
void read_schedule(const std::string& path, TestSpec& test, std::vector<std::string>& errors,
                   std::optional<double>& schedule_initial,
                   std::optional<double>& schedule_sigma3) {
  if (const std::string why = input_file_problem(path); !why.empty()) {
    errors.push_back(path + ": the schedule file " + why);
    return;
  }
  std::ifstream in(path);
  if (!in) {
    errors.push_back(path + ": cannot open the schedule file");
    return;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table doc;
  try {
    doc = toml::parse(ss.str(), path);
  } catch (const toml::parse_error& e) {
    errors.push_back(where(path, e.source()) + ": TOML syntax: " + std::string(e.description()));
    return;
  }
  Reader top(doc, "", path, errors);
  top.integer("schema_version", 1, 1, true);
  const toml::table* s = top.table("schedule", true);
  top.finish();
  if (!s) return;
  Reader r(*s, "schedule", path, errors);
  r.string("name", false);
  r.string("description", false);
  r.number("ramp_rate_MPa_per_s", 1e6, kPositive, false);  // lab ramp: DEM uses its own rate
  schedule_initial = r.number("initial_stress_MPa", 1e6, kNonNegative, false);
  schedule_sigma3 = r.number("confining_stress_MPa", 1e6, kNonNegative, false);
  const auto total = r.number("total_duration_h", 3600.0, kPositive, false);
  const toml::array* st = r.array("stage", true);
  r.finish();
  if (!st) return;
  double holds = 0.0;
  for (std::size_t k = 0; k < st->size(); ++k) {
    const toml::table* tt = (*st)[k].as_table();
    if (!tt) {
      errors.push_back(where(path, (*st)[k].source()) + ": schedule.stage[" + std::to_string(k) +
                       "] must be a table");
      continue;
    }
    Reader sr(*tt, "schedule.stage[" + std::to_string(k) + "]", path, errors);
    StageSpec sg;
    sg.stress = sr.required("stress_MPa", 1e6, kPositive);
    sg.lab_duration = duration(sr, "hold", true).value_or(0.0);
    sg.ends_in_failure = sr.boolean("ends_in_failure", false).value_or(false);
    sr.finish();
    holds += sg.lab_duration;
    test.stages.push_back(sg);
  }
  if (total && holds > *total * (1.0 + 1e-9))
    errors.push_back(path + ": the stage holds add up to " + fmt_num(holds / 3600.0) +
                     " h, more than total_duration_h = " + fmt_num(*total / 3600.0));
}

void read_test(Reader& top, TestSpec& test, const std::string& base_dir) {
  const toml::table* t = top.table("test", true);
  if (!t) return;
  Reader r(*t, "test", top.file(), top.errors());
  const auto sigma_i = r.number("initial_stress_MPa", 1e6, kNonNegative, false);
  const auto sigma3 = r.number("confining_stress_MPa", 1e6, kNonNegative, false);
  test.loading_strain_rate = r.required("loading_strain_rate_per_s", 1.0, open(0.0, 10.0));
  test.measurement_radius = r.required("measurement_radius_mm", 1e-3, kPositive);
  test.continue_to_failure = r.boolean("continue_to_failure", true).value_or(false);
  test.servo_gain = r.number_or("servo_gain", 1.0, open(0.0, 1.0), test.servo_gain);
  test.servo_max_speed_factor =
      r.number_or("servo_max_speed_factor", 1.0, closed(1.0, 1000.0), test.servo_max_speed_factor);
  test.chunk_steps =
      static_cast<int>(r.integer("chunk_steps", 1, 100000, false).value_or(test.chunk_steps));
  test.timestep_factor =
      r.number_or("timestep_factor", 1.0, open_closed(0.0, 1.0), test.timestep_factor);
  test.local_damping = r.number_or("local_damping", 1.0, closed(0.0, 0.99), test.local_damping);
  test.hold_acceleration =
      r.number_or("hold_acceleration", 1.0, closed(1.0, 1e6), test.hold_acceleration);
  const bool hf = r.has("schedule_file"), hs = r.has("stage");
  if (hf == hs) r.error_here("stage", "give exactly one of schedule_file and [[test.stage]]");
  std::optional<double> schedule_initial, schedule_sigma3;
  if (const auto f = r.string("schedule_file", false)) {
    std::filesystem::path p(*f);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    test.schedule_file = p.lexically_normal().string();
    read_schedule(test.schedule_file, test, top.errors(), schedule_initial, schedule_sigma3);
  }
  // sigma3 from the study or the schedule (a triaxial lab record's); both must agree.
  if (sigma3 && schedule_sigma3 &&
      std::fabs(*sigma3 - *schedule_sigma3) > 1e-9 * std::max(*sigma3, *schedule_sigma3))
    r.error_here("confining_stress_MPa",
                 "differs from the schedule file's confining_stress_MPa = " +
                     fmt_num(*schedule_sigma3 / 1e6));
  test.confining_stress = sigma3 ? *sigma3 : schedule_sigma3.value_or(0.0);
  if (const toml::array* st = r.array("stage", false)) {
    for (std::size_t k = 0; k < st->size(); ++k) {
      const toml::table* tt = (*st)[k].as_table();
      if (!tt) {
        r.error_here("stage", "entry " + std::to_string(k) + " must be a table");
        continue;
      }
      Reader sr(*tt, "test.stage[" + std::to_string(k) + "]", top.file(), top.errors());
      StageSpec sg;
      sg.stress = sr.required("stress_MPa", 1e6, kPositive);
      sg.lab_duration = duration(sr, "duration", true).value_or(0.0);
      sg.ends_in_failure = sr.boolean("ends_in_failure", false).value_or(false);
      sr.finish();
      test.stages.push_back(sg);
    }
  }
  if (sigma_i)
    test.initial_stress = *sigma_i;
  else if (schedule_initial)
    test.initial_stress = *schedule_initial;
  else
    r.error_here("initial_stress_MPa", "missing (required unless the schedule file gives it)");
  for (std::size_t k = 1; k < test.stages.size(); ++k)
    if (!(test.stages[k].stress > test.stages[k - 1].stress))
      r.error_here("stage", "stage " + std::to_string(k + 1) + " stress " +
                                fmt_num(test.stages[k].stress / 1e6) +
                                " MPa must exceed the previous stage's");
  if (!test.stages.empty() && !(test.stages[0].stress > test.initial_stress))
    r.error_here("initial_stress_MPa", "must be below the first stage stress");
  if (!test.stages.empty() && !(test.stages[0].stress > test.confining_stress))
    r.error_here("confining_stress_MPa",
                 "must be below the first stage stress (stages give sigma1)");
  if (test.stages.empty() && !test.continue_to_failure)
    r.error_here("stage", "no stages and continue_to_failure = false: nothing to run");

  if (const toml::table* ts = r.table("time_scale", true)) {
    Reader tr(*ts, "test.time_scale", top.file(), top.errors());
    const auto mode =
        tr.string("mode", true, {"given", "friction_rate_scale", "lab_stage1_creep_strain"});
    auto& s = test.time_scale;
    if (mode == "given") {
      s.mode = TimeScaleMode::given;
      s.t_dem_per_t_lab = tr.required("t_dem_per_t_lab", 1.0, kPositive);
    } else if (mode == "friction_rate_scale") {
      s.mode = TimeScaleMode::friction_rate_scale;
    } else if (mode == "lab_stage1_creep_strain") {
      s.mode = TimeScaleMode::lab_stage1_creep_strain;
      s.lab_stage1_creep_strain = tr.required("lab_stage1_creep_strain", 1.0, kPositive);
      s.max_stage1_dem_time = tr.required("max_stage1_dem_s", 1.0, kPositive);
      if (!test.stages.empty() && !(test.stages[0].lab_duration > 0.0))
        tr.error_here("mode", "lab_stage1_creep_strain needs a first stage with a hold");
    }
    tr.finish();
  }
  if (const toml::table* ft = r.table("failure", false)) {
    Reader fr(*ft, "test.failure", top.file(), top.errors());
    auto& f = test.failure;
    f.peak_drop = fr.number_or("peak_drop", 1.0, open(0.0, 1.0), f.peak_drop);
    f.post_peak_drop = fr.number_or("post_peak_drop", 1.0, open(0.0, 1.0), f.post_peak_drop);
    f.creep_rate_factor =
        fr.number_or("creep_rate_factor", 1.0, open(1.0, 1e9), f.creep_rate_factor);
    f.creep_min_strain = fr.number_or("creep_min_strain", 1.0, kPositive, f.creep_min_strain);
    f.creep_rate_window =
        fr.number_or("creep_rate_window_dem_s", 1.0, kNonNegative, f.creep_rate_window);
    f.stress_loss = fr.number_or("stress_loss", 1.0, open(0.0, 1.0), f.stress_loss);
    f.stress_loss_delay =
        fr.number_or("stress_loss_delay_dem_s", 1.0, kNonNegative, f.stress_loss_delay);
    f.strain_limit = fr.number_or("strain_limit", 1.0, open(0.0, 1.0), f.strain_limit);
    f.post_failure_strain =
        fr.number_or("post_failure_strain", 1.0, kNonNegative, f.post_failure_strain);
    if (f.post_peak_drop < f.peak_drop)
      fr.error_here("post_peak_drop", "must be >= peak_drop = " + fmt_num(f.peak_drop));
    fr.finish();
  }
  r.finish();
}

void read_output(Reader& top, OutputSpec& o) {
  const toml::table* t = top.table("output", true);
  if (!t) return;
  Reader r(*t, "output", top.file(), top.errors());
  o.sample_interval = r.required("sample_interval_dem_s", 1.0, kPositive);
  o.log_samples_per_decade = static_cast<int>(
      r.integer("log_samples_per_decade", 0, 1000, false).value_or(o.log_samples_per_decade));
  o.checkpoint_interval =
      r.number_or("checkpoint_interval_s", 1.0, kPositive, o.checkpoint_interval);
  o.snapshots = r.boolean("snapshots", false).value_or(o.snapshots);
  r.finish();
}

// Scale of the work a study asks for, estimated from its geometry and schedule before any
// simulation, so that a unit slip (radius 1e-9 mm, width 1e300 mm, t_dem_per_t_lab 1e-300)
// is an error naming the keys and not a crash, an empty specimen or a run without end.
constexpr double kMinBalls = 20;        // two gage balls, a measurement circle and contacts
constexpr double kMaxBalls = 1e7;       // also particle_count's limit
constexpr double kBytesPerBall = 2048;  // particle arrays, ~3 contacts, neighbour lists, snapshots
constexpr double kMaxSteps = 1e10;      // ~4 days at 30,000 steps/s
constexpr double kMinSpanRadii = 3;     // specimen width and height in mean ball radii
constexpr double kMaxSpanRadii = 1e5;

void check_scale(const Study& s, const std::string& source, std::vector<std::string>& errors) {
  const auto& sm = s.sample;
  if (!(sm.width > 0 && sm.height > 0 && sm.radius_min > 0 && sm.radius_ratio >= 1 &&
        sm.density > 0))
    return;
  const double a = sm.radius_min, b = sm.radius_max();
  const double er2 = (a * a + a * b + b * b) / 3.0;  // E[R^2], R uniform in [a, b]
  double n = 0.0, r_mean = std::sqrt(er2);
  const std::string geometry = "width_mm = " + fmt_num(sm.width * 1e3) +
                               ", height_mm = " + fmt_num(sm.height * 1e3) +
                               ", radius_min_mm = " + fmt_num(sm.radius_min * 1e3);
  if (sm.particle_count > 0) {
    n = sm.particle_count;
    r_mean =
        std::sqrt(0.84 * sm.width * sm.height / (dem::kPi * n));  // genesis scales radii to fill
  } else if (sm.porosity > 0.0) {
    n = (1.0 - sm.porosity) * sm.width * sm.height / (dem::kPi * er2);  // genesis_particle_count
  } else {
    return;
  }
  const double span = std::min(sm.width, sm.height) / r_mean,
               span_max = std::max(sm.width, sm.height) / r_mean;
  if (!(n >= kMinBalls && n <= kMaxBalls)) {
    errors.push_back(source + ": key 'sample' (" + geometry + "): gives about " + fmt_num(n) +
                     " balls: must be between " + fmt_num(kMinBalls) + " and " +
                     fmt_num(kMaxBalls));
    return;
  }
  if (!(span >= kMinSpanRadii && span_max <= kMaxSpanRadii)) {
    errors.push_back(source + ": key 'sample' (" + geometry + "): the specimen spans " +
                     fmt_num(span) + " to " + fmt_num(span_max) +
                     " mean ball radii: must be between " + fmt_num(kMinSpanRadii) + " and " +
                     fmt_num(kMaxSpanRadii));
    return;
  }
  const double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES)),
               page = static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (pages > 0 && page > 0 && n * kBytesPerBall > pages * page)
    errors.push_back(source + ": key 'sample' (" + geometry + "): about " + fmt_num(n) +
                     " balls need about " + fmt_num(n * kBytesPerBall / 1e9) +
                     " GB, more than this machine's " + fmt_num(pages * page / 1e9) +
                     " GB of memory");

  // Steps: DEM time of the schedule over a time step estimate sqrt(m / kn) of the smallest ball
  // (2D disk of unit thickness, kn ~ E*), an upper bound of the engine's step (which has a
  // safety factor below 1), so the step count below is a lower bound.
  const auto& t = s.test;
  const double e_star = s.contacts.linear.effective_modulus;
  if (!(e_star > 0.0) || !(t.loading_strain_rate > 0.0)) return;
  const double dt = std::sqrt(sm.density * dem::kPi * a * a / e_star);
  double ts = 0.0;  // t_DEM / t_lab
  switch (t.time_scale.mode) {
    case TimeScaleMode::given:
      ts = t.time_scale.t_dem_per_t_lab;
      break;
    case TimeScaleMode::friction_rate_scale:
      ts = 1.0 / s.contacts.friction.rate_scale();
      break;
    case TimeScaleMode::lab_stage1_creep_strain:
      if (!t.stages.empty() && t.stages[0].lab_duration > 0.0)
        ts = t.time_scale.max_stage1_dem_time / t.stages[0].lab_duration;
      break;
  }
  double t_dem = 0.0, prev = t.initial_stress;
  const double chunk = t.chunk_steps * dt;
  for (std::size_t k = 0; k < t.stages.size(); ++k) {
    const auto& st = t.stages[k];
    t_dem +=
        std::max(0.0, st.stress - prev) / (e_star * t.loading_strain_rate) + st.lab_duration * ts;
    prev = st.stress;
    // A hold shorter than one control chunk is over before the servo acts: its creep is not
    // measured although the stage is reported complete.
    if (st.lab_duration > 0.0 && t.time_scale.mode == TimeScaleMode::given &&
        st.lab_duration * ts < chunk)
      errors.push_back(source + ": key 'test.time_scale.t_dem_per_t_lab' = " + fmt_num(ts) +
                       ": stage " + std::to_string(k + 1) + "'s hold of " +
                       fmt_num(st.lab_duration / 3600.0) + " h lasts " +
                       fmt_num(st.lab_duration * ts) +
                       " s of DEM time, less than one control chunk (chunk_steps = " +
                       std::to_string(t.chunk_steps) + " steps of about " + fmt_num(dt) + " s)");
  }
  if (t.continue_to_failure) t_dem += t.failure.strain_limit / t.loading_strain_rate;
  const double steps = t_dem / dt;
  if (!(steps <= kMaxSteps))
    errors.push_back(
        source +
        ": key 'test' (time_scale, loading_strain_rate_per_s, stage durations): the schedule "
        "needs at least " +
        fmt_num(steps) + " DEM steps (" + fmt_num(t_dem) +
        " s of DEM time at a step of "
        "about " +
        fmt_num(dt) + " s): more than " + fmt_num(kMaxSteps));
}

}  // namespace

StudyError::StudyError(const std::string& file, std::vector<std::string> messages)
    : dem::InputError([&] {
        std::string m = file + ": " + std::to_string(messages.size()) + " problem(s)";
        for (const auto& s : messages) m += "\n  " + s;
        return m;
      }()),
      messages_(std::move(messages)) {}

rpt::FrictionLaw FrictionSpec::make_law() const {
  if (law == "constant") return rpt::ConstantFriction{mu};
  if (law == "rpt_velocity") {
    rpt::RptVelocityParams p;
    p.eyring = eyring;
    p.form = form;
    p.mu_min = mu_min;
    p.mu_max = mu_max;
    return rpt::RptVelocityFriction(p);
  }
  if (law == "rpt_creep") {
    rpt::RptCreepParams p;
    p.eyring = eyring;
    p.form = form;
    p.mu_max = mu_max;
    return rpt::RptCreepSlipFriction(p);
  }
  return rpt::make_friction_law(law);  // throws naming the value and the allowed names
}

dem::EngineSettings Study::engine_settings() const {
  dem::EngineSettings s;
  s.local_damping = engine.local_damping;
  s.timestep_safety = engine.timestep_safety;
  s.skin = engine.skin;
  s.track_energy = true;  // the record carries the energy terms
  return s;
}

std::string to_string(TimeScaleMode m) {
  switch (m) {
    case TimeScaleMode::given:
      return "given";
    case TimeScaleMode::friction_rate_scale:
      return "friction_rate_scale";
    case TimeScaleMode::lab_stage1_creep_strain:
      return "lab_stage1_creep_strain";
  }
  return "?";
}

Study parse_study(const std::string& text, const std::string& source, const std::string& base_dir) {
  const toml::table doc = parse_toml(text, source);
  std::vector<std::string> errors;
  Study s;
  s.path = source;
  s.text = text;
  Reader top(doc, "", source, errors);
  top.integer("schema_version", 1, 1, true);
  s.name = top.string("name", true).value_or("");
  s.seed = static_cast<std::uint64_t>(
      top.integer("seed", 0, std::numeric_limits<std::int64_t>::max(), true).value_or(0));
  read_engine(top, s.engine);
  read_sample(top, s.sample);
  read_contacts(top, s.contacts);
  read_genesis(top, s.genesis);
  read_test(top, s.test, base_dir);
  read_output(top, s.output);
  // [calibration] belongs to the calibrate CLI, which reads and validates it itself
  // (calibrate/dem/calibration_file.cpp); a creep run ignores it.
  (void)top.table("calibration", false);
  top.finish();
  // Cross-section checks that the engine would only find later.
  if (s.genesis.installation_gap > 0.0) {
    const double skin = s.engine.skin > 0.0 ? s.engine.skin : 0.2 * s.sample.radius_min;
    if (s.genesis.installation_gap > skin)
      errors.push_back(source + ": key 'genesis.installation_gap_mm' = " +
                       fmt_num(s.genesis.installation_gap * 1e3) +
                       ": must not exceed the neighbour skin " + fmt_num(skin * 1e3) +
                       " mm (set engine.skin_mm)");
  }
  if (s.test.measurement_radius > 0.0 && s.sample.width > 0.0 &&
      2.0 * s.test.measurement_radius > s.sample.width)
    errors.push_back(source + ": key 'test.measurement_radius_mm' = " +
                     fmt_num(s.test.measurement_radius * 1e3) +
                     ": the circle must fit inside the sample width");
  if (errors.empty()) check_scale(s, source, errors);
  if (s.test.time_scale.mode == TimeScaleMode::friction_rate_scale &&
      s.contacts.friction.law == "constant")
    errors.push_back(source +
                     ": key 'test.time_scale.mode' = 'friction_rate_scale': needs an RPT "
                     "friction law (contacts.friction.law = rpt_creep or rpt_velocity)");
  // An accelerated hold scales the RPT rate and the corrosion rate by K, not the bond creep
  // rates of contacts.viscous_bond: the bond would creep K times too little.
  if (s.test.hold_acceleration != 1.0 && s.contacts.viscous_bond)
    errors.push_back(
        source + ": key 'test.hold_acceleration' = " + fmt_num(s.test.hold_acceleration) +
        ": must be 1 with contacts.viscous_bond (its creep rates are not accelerated)");
  // The stage-1 search measures the time scale in the first hold: an accelerated hold would
  // measure K times the ramps' scale.
  if (s.test.hold_acceleration != 1.0 &&
      s.test.time_scale.mode == TimeScaleMode::lab_stage1_creep_strain)
    errors.push_back(source +
                     ": key 'test.hold_acceleration' = " + fmt_num(s.test.hold_acceleration) +
                     ": needs test.time_scale.mode = 'friction_rate_scale' or 'given' (the stage-1 "
                     "search of 'lab_stage1_creep_strain' would measure the accelerated scale)");
  if (!errors.empty()) throw StudyError(source, std::move(errors));
  return s;
}

Study load_study(const std::string& path) {
  if (const std::string why = input_file_problem(path); !why.empty())
    throw StudyError(path, {path + ": the study file " + why});
  std::ifstream in(path);
  if (!in) throw StudyError(path, {path + ": cannot open the study file"});
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_study(ss.str(), path, base.empty() ? "." : base);
}

}  // namespace creepdem::study
