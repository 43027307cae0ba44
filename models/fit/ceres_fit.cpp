// The only file that talks to Ceres 2.1: parameter fits and their covariance.
#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "models/burgers.hpp"
#include "models/burgers_closed_form.hpp"
#include "models/errors.hpp"
#include "models/fit/fit.hpp"
#include "models/fit/goodness.hpp"

namespace creepdem::models {

const char* to_string(RobustLoss l) {
  switch (l) {
    case RobustLoss::none:
      return "none";
    case RobustLoss::huber:
      return "huber";
    case RobustLoss::cauchy:
      return "cauchy";
  }
  return "?";
}

RobustLoss parse_robust_loss(const std::string& s) {
  if (s == "none") return RobustLoss::none;
  if (s == "huber") return RobustLoss::huber;
  if (s == "cauchy") return RobustLoss::cauchy;
  throw InputError("unknown robust loss '" + s + "' (known: none, huber, cauchy)");
}

std::vector<std::string> FitOptions::validate() const {
  std::vector<std::string> e;
  if (!(loss_scale >= 0.0) || !std::isfinite(loss_scale))
    e.push_back("fit.loss_scale = " + std::to_string(loss_scale) + " must be >= 0 (0 = auto)");
  if (max_iterations <= 0) e.push_back("fit.max_iterations must be > 0");
  if (!(function_tolerance > 0.0)) e.push_back("fit.function_tolerance must be > 0");
  if (!(parameter_tolerance > 0.0)) e.push_back("fit.parameter_tolerance must be > 0");
  if (!(gradient_tolerance > 0.0)) e.push_back("fit.gradient_tolerance must be > 0");
  if (!(post_failure_rate >= 0.0) || !std::isfinite(post_failure_rate))
    e.push_back("fit.post_failure_rate must be finite and >= 0");
  return e;
}

double robust_noise(std::span<const double> y) {
  if (y.size() < 3) return 0.0;
  std::vector<double> d(y.size() - 1);
  for (std::size_t i = 0; i + 1 < y.size(); ++i) d[i] = y[i + 1] - y[i];
  auto med = [](std::vector<double> v) {
    const auto m = v.begin() + static_cast<long>(v.size() / 2);
    std::nth_element(v.begin(), m, v.end());
    return *m;
  };
  const double md = med(d);
  for (auto& x : d) x = std::abs(x - md);
  return 1.4826 * med(d) / std::sqrt(2.0);
}

namespace {

void require(const std::vector<std::string>& errors, const char* what) {
  if (errors.empty()) return;
  std::string m = std::string("invalid ") + what + ":";
  for (const auto& e : errors) m += "\n  " + e;
  throw InputError(m);
}

double data_scale(std::span<const double> strain) {
  double s = 0.0;
  for (double v : strain) s = std::max(s, std::abs(v));
  return s > 0.0 ? s : 1.0;
}

// Scaled residual scale at which the robust loss bends.
double loss_scale(const FitOptions& o, std::span<const double> strain, double scale) {
  const double a = o.loss_scale > 0.0 ? o.loss_scale : 1.345 * robust_noise(strain);
  return std::max(a, 1e-12 * scale) / scale;
}

std::unique_ptr<ceres::LossFunction> make_loss(const FitOptions& o, double a) {
  switch (o.loss) {
    case RobustLoss::none:
      return nullptr;
    case RobustLoss::huber:
      return std::make_unique<ceres::HuberLoss>(a);
    case RobustLoss::cauchy:
      return std::make_unique<ceres::CauchyLoss>(a);
  }
  return nullptr;
}

struct Space {
  std::vector<ParameterSpec> specs;
  std::vector<int> fixed_idx;
  [[nodiscard]] double to_u(std::size_t i, double p) const {
    return specs[i].log_scale ? std::log(p) : p;
  }
  [[nodiscard]] double to_p(std::size_t i, double u) const {
    // exp(log(b)) can land one ulp outside a bound that the fit reached: keep it inside.
    return specs[i].log_scale ? std::clamp(std::exp(u), specs[i].lower, specs[i].upper) : u;
  }
};

Space make_space(std::vector<ParameterSpec> specs, const std::vector<double>& start,
                 const FitOptions& o, const std::string& model) {
  Space s{std::move(specs), {}};
  if (start.size() != s.specs.size())
    throw InputError(model + ": start vector has " + std::to_string(start.size()) +
                     " values, expected " + std::to_string(s.specs.size()));
  std::vector<std::string> errors;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const auto& sp = s.specs[i];
    if (!std::isfinite(start[i]) || start[i] < sp.lower || start[i] > sp.upper) {
      std::ostringstream m;
      m << model << "." << sp.name << " start = " << start[i] << " outside [" << sp.lower << ", "
        << sp.upper << "]";
      errors.push_back(m.str());
    }
  }
  require(errors, "fit start values");
  for (const auto& f : o.fixed) {
    const auto it = std::find_if(s.specs.begin(), s.specs.end(),
                                 [&f](const ParameterSpec& p) { return p.name == f; });
    if (it == s.specs.end()) throw InputError(model + ": cannot fix unknown parameter '" + f + "'");
    s.fixed_idx.push_back(static_cast<int>(it - s.specs.begin()));
  }
  std::sort(s.fixed_idx.begin(), s.fixed_idx.end());
  s.fixed_idx.erase(std::unique(s.fixed_idx.begin(), s.fixed_idx.end()), s.fixed_idx.end());
  return s;
}

// Ceres' dense-SVD covariance refuses a Jacobian whose (sigma_min / sigma_max)^2 is below
// Covariance::Options::min_reciprocal_condition_number, and says so through glog on the
// user's terminal. The same test is made here first (on the Jacobian Covariance evaluates:
// with the loss function, in the tangent space), so an unidentifiable fit simply has no
// standard errors.
bool covariance_conditioned(ceres::Problem& problem, double min_reciprocal_condition) {
  double cost = 0.0;
  ceres::CRSMatrix jac;
  ceres::Problem::EvaluateOptions eo;  // apply_loss_function = true, as Covariance does
  if (!problem.Evaluate(eo, &cost, nullptr, nullptr, &jac) || jac.num_cols == 0) return false;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int row = 0; row < jac.num_rows; ++row)
    for (int k = jac.rows[row]; k < jac.rows[row + 1]; ++k) j(row, jac.cols[k]) = jac.values[k];
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
  if (!(sv[0] > 0.0) || !std::isfinite(sv[0])) return false;
  const double ratio = sv[sv.size() - 1] / sv[0];
  return ratio * ratio >= min_reciprocal_condition;
}

// Bounds, fixed subset, solve, covariance; fills everything but the model-specific fields.
FitResult solve(ceres::Problem& problem, std::vector<double>& u, const Space& space,
                const FitOptions& o, double scale, std::size_t n_points, const std::string& what) {
  const auto t0 = std::chrono::steady_clock::now();
  double* block = u.data();
  for (std::size_t i = 0; i < u.size(); ++i) {
    const int k = static_cast<int>(i);
    problem.SetParameterLowerBound(block, k, space.to_u(i, space.specs[i].lower));
    problem.SetParameterUpperBound(block, k, space.to_u(i, space.specs[i].upper));
  }
  const std::size_t n_free = u.size() - space.fixed_idx.size();
  if (!space.fixed_idx.empty()) {
    if (n_free == 0)
      problem.SetParameterBlockConstant(block);
    else
      problem.SetManifold(block,
                          new ceres::SubsetManifold(static_cast<int>(u.size()), space.fixed_idx));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  // Without a usable solution (e.g. the model cannot be evaluated at the start values) there
  // is no fit to report, and Ceres' covariance must not be asked for one.
  if (!summary.IsSolutionUsable())
    throw SolverError(what + " fit failed: " + summary.message +
                      " (the model could not be evaluated at the start values or during the "
                      "solve; see the model's parameter bounds and the load history)");
  FitResult r;
  r.num_residuals = n_points;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.message = summary.BriefReport();
  for (std::size_t i = 0; i < u.size(); ++i) {
    r.names.push_back(space.specs[i].name);
    r.units.push_back(space.specs[i].unit);
    r.values.push_back(space.to_p(i, u[i]));
    r.fixed.push_back(std::find(space.fixed_idx.begin(), space.fixed_idx.end(),
                                static_cast<int>(i)) != space.fixed_idx.end());
  }
  // Residual variance from the plain (non-robust) residuals of the final evaluation.
  double ss = 0.0;
  bool evaluated = false;
  {
    double cost = 0.0;
    std::vector<double> res;
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    evaluated = problem.Evaluate(eo, &cost, &res, nullptr, nullptr) && res.size() == n_points;
    for (double v : res) ss += v * v;
  }
  if (!evaluated || !std::isfinite(ss))
    throw SolverError(what +
                      " fit failed: the residuals at the solution are not finite or "
                      "cannot be evaluated (" +
                      summary.BriefReport() + ")");
  r.rmse = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(n_points, 1))) * scale;
  r.std_errors.assign(u.size(), std::numeric_limits<double>::quiet_NaN());
  // The covariance needs a finite Jacobian at the solution; check it first (Ceres' dense SVD
  // is not guarded against NaN or inf entries).
  bool jacobian_finite = false;
  if (n_free > 0 && n_points > n_free) {
    double cost = 0.0;
    ceres::CRSMatrix jac;
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    jacobian_finite = problem.Evaluate(eo, &cost, nullptr, nullptr, &jac) &&
                      std::all_of(jac.values.begin(), jac.values.end(),
                                  [](double v) { return std::isfinite(v); });
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  if (jacobian_finite && covariance_conditioned(problem, co.min_reciprocal_condition_number)) {
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{block, block}};
    if (cov.Compute(blocks, &problem)) {
      std::vector<double> c(u.size() * u.size());
      if (cov.GetCovarianceBlock(block, block, c.data())) {
        r.covariance_ok = true;
        const double s2 = ss / static_cast<double>(n_points - n_free);
        for (std::size_t i = 0; i < u.size(); ++i) {
          if (r.fixed[i]) {
            r.std_errors[i] = 0.0;
            continue;
          }
          const double su = std::sqrt(std::max(0.0, c[i * u.size() + i] * s2));
          r.std_errors[i] = space.specs[i].log_scale ? r.values[i] * su : su;
        }
      }
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

struct BurgersPointResidual {
  const PiecewiseLinear* stress;
  double t, y, inv_scale;
  template <class T>
  bool operator()(const T* const u, T* r) const {
    using std::exp;
    const T eps = burgers_strain(exp(u[0]), exp(u[1]), exp(u[2]), exp(u[3]), *stress, t);
    r[0] = (eps - y) * inv_scale;
    return true;
  }
};

// One block for the whole record: one CVODE run gives all residuals.
class CvodeRecordCost final : public ceres::CostFunction {
 public:
  CvodeRecordCost(const CreepModel& m, const LoadHistory& h, std::span<const double> t,
                  std::span<const double> y, const Space& space, const SimulationSettings& s,
                  double scale, const ceres::LossFunction* loss, double post_failure_rate)
      : m_(m),
        h_(h),
        t_(t),
        y_(y),
        space_(space),
        s_(s),
        inv_scale_(1.0 / scale),
        loss_(loss),
        post_failure_rate_(post_failure_rate) {
    set_num_residuals(static_cast<int>(t.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(space.specs.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::size_t np = space_.specs.size(), n = t_.size();
    std::vector<double> u(parameters[0], parameters[0] + np);
    std::vector<double> raw(n);
    if (!raw_residuals(u, raw)) return false;
    for (std::size_t i = 0; i < n; ++i) residuals[i] = transform(raw[i]);
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    std::vector<double> plus(n), minus(n);
    for (std::size_t k = 0; k < np; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(u[k]));
      std::vector<double> up = u, um = u;
      up[k] += h;
      um[k] -= h;
      if (!raw_residuals(up, plus) || !raw_residuals(um, minus)) return false;
      for (std::size_t i = 0; i < n; ++i) {
        const double dr = (plus[i] - minus[i]) / (2.0 * h);
        jacobians[0][i * np + k] = dtransform(raw[i]) * dr;
      }
    }
    return true;
  }

 private:
  bool raw_residuals(const std::vector<double>& u, std::vector<double>& out) const {
    std::vector<double> p(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) p[i] = space_.to_p(i, u[i]);
    // Finite differences may step just outside a bound; clamp there instead of failing.
    for (std::size_t i = 0; i < u.size(); ++i)
      p[i] = std::clamp(p[i], space_.specs[i].lower, space_.specs[i].upper);
    try {
      const SimulationResult r = simulate(m_, p, h_, t_, s_);
      // After a failure the strain runs away at post_failure_rate from its (finite) failure
      // value: continuous in the parameters, so candidates failing near the record end stay
      // comparable, while failing long before it costs dearly.
      for (std::size_t i = 0; i < t_.size(); ++i) {
        const double model = i < r.strain.size()
                                 ? r.strain[i]
                                 : r.failure_strain + post_failure_rate_ * (t_[i] - r.failure_time);
        out[i] = (model - y_[i]) * inv_scale_;
      }
      return true;
    } catch (const SolverError&) {
      return false;  // an infeasible point for the optimiser, not an error of the fit
    }
  }
  [[nodiscard]] double transform(double r) const {
    if (!loss_) return r;
    double rho[3];
    loss_->Evaluate(r * r, rho);
    return std::copysign(std::sqrt(rho[0]), r);
  }
  [[nodiscard]] double dtransform(double r) const {
    if (!loss_) return 1.0;
    double rho[3];
    loss_->Evaluate(r * r, rho);
    if (rho[0] <= 0.0) return rho[1];
    return rho[1] * std::abs(r) / std::sqrt(rho[0]);
  }

  const CreepModel& m_;
  const LoadHistory& h_;
  std::span<const double> t_, y_;
  const Space& space_;
  const SimulationSettings& s_;
  double inv_scale_;
  const ceres::LossFunction* loss_;
  double post_failure_rate_;
};

// The hold forms of fit.hpp, shared by the fit (Jet) and the reports (double).
// v = {eta, A, tau_K[, t_r, r]} without eps_0.
template <HoldForm F, class T>
T hold_creep(double sigma, const T* v, double tau) {
  using std::expm1;
  using std::pow;
  const T e = -v[1] * expm1(-tau / v[2]);
  if constexpr (F == HoldForm::burgers) {
    return e + sigma * tau / v[0];
  } else {
    const T q = v[4] / (v[4] + 1.0);
    return e + sigma * v[3] / (v[0] * q) * (1.0 - pow(1.0 - tau / v[3], q));
  }
}

template <HoldForm F>
struct HoldResidual {
  static constexpr int kSize = F == HoldForm::burgers ? 4 : 6;
  double sigma, tau, y_scaled, scale;
  template <class T>
  bool operator()(const T* const u, T* r) const {
    using std::exp;
    T v[kSize - 1];
    for (int i = 0; i < 3; ++i) v[i] = exp(u[i + 1]);
    if constexpr (F == HoldForm::damage_burgers) {
      v[3] = exp(u[4]);
      v[4] = u[5];
    }
    r[0] = u[0] + hold_creep<F>(sigma, v, tau) / scale - y_scaled;
    return true;
  }
};

std::vector<ParameterSpec> hold_specs(HoldForm f, double duration, double scale) {
  // eps_0 is fitted as the offset from the hold's first sample in units of the creep-strain
  // scale, so all free parameters are O(1); fit_hold maps it back.
  std::vector<ParameterSpec> s{
      {"eps_0", "-", -10.0, 10.0, false, 0.0},
      {f == HoldForm::burgers ? "eta_M" : "eta_eff", "Pa s", 1e6, 1e30, true, 1e18},
      {"kelvin_amplitude", "-", 1e-6 * scale, 100.0 * scale, true, scale},
      {"tau_K", "s", 1e-4 * duration, 100.0 * duration, true, 0.1 * duration}};
  if (f == HoldForm::damage_burgers) {
    s.push_back({"remaining_life", "s", 1.001 * duration, 1e6 * duration, true, 10 * duration});
    s.push_back({"damage_exponent", "-", 0.2, 30.0, false, 3.0});
  }
  return s;
}

std::vector<double> hold_values_without_offset(std::span<const double> values) {
  return {values.begin() + 1, values.end()};
}

void check_data(std::span<const double> t, std::span<const double> y) {
  if (t.size() != y.size()) throw InputError("fit: times and strains differ in length");
  if (t.size() < 5) throw InputError("fit: need at least 5 data points");
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(y[i]) || (i > 0 && t[i] < t[i - 1]))
      throw InputError("fit: data point " + std::to_string(i) + " is not finite or time decreases");
}

}  // namespace

FitResult fit_burgers_closed_form(const PiecewiseLinear& stress, std::span<const double> times,
                                  std::span<const double> strain, const std::vector<double>& start,
                                  const FitOptions& o) {
  require(o.validate(), "fit options");
  check_data(times, strain);
  const BurgersModel model;
  const Space space = make_space(model.parameters(), start, o, "burgers");
  std::vector<double> u(start.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = space.to_u(i, start[i]);
  const double scale = data_scale(strain);
  const double a = loss_scale(o, strain, scale);
  ceres::Problem problem;
  for (std::size_t i = 0; i < times.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<BurgersPointResidual, 1, 4>(
        new BurgersPointResidual{&stress, times[i], strain[i], 1.0 / scale});
    problem.AddResidualBlock(cost, make_loss(o, a).release(), u.data());
  }
  FitResult r = solve(problem, u, space, o, scale, times.size(), model.name());
  r.model = model.name();
  r.method = "closed_form_autodiff";
  return r;
}

FitResult fit_model(const CreepModel& model, const LoadHistory& history,
                    std::span<const double> times, std::span<const double> strain,
                    const std::vector<double>& start, const FitOptions& o,
                    const SimulationSettings& simulation) {
  require(o.validate(), "fit options");
  check_data(times, strain);
  const Space space = make_space(model.parameters(), start, o, model.name());
  std::vector<double> u(start.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = space.to_u(i, start[i]);
  const double scale = data_scale(strain);
  const auto loss = make_loss(o, loss_scale(o, strain, scale));
  // Invalid settings or start values are input errors, raised before the optimiser runs.
  (void)simulate(model, start, history, times.subspan(0, 1), simulation);
  ceres::Problem problem;
  problem.AddResidualBlock(new CvodeRecordCost(model, history, times, strain, space, simulation,
                                               scale, loss.get(), o.post_failure_rate),
                           nullptr, u.data());
  FitResult r = solve(problem, u, space, o, scale, times.size(), model.name());
  if (o.loss != RobustLoss::none) {
    // solve() measured the transformed residuals; report the plain RMSE instead.
    std::vector<double> p = r.values;
    const SimulationResult s = simulate(model, p, history, times, simulation);
    double ss = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double m = i < s.strain.size()
                           ? s.strain[i]
                           : s.failure_strain + o.post_failure_rate * (times[i] - s.failure_time);
      ss += (m - strain[i]) * (m - strain[i]);
    }
    r.rmse = std::sqrt(ss / static_cast<double>(times.size()));
  }
  r.model = model.name();
  r.method = "cvode_numeric";
  return r;
}

const char* to_string(HoldForm f) { return f == HoldForm::burgers ? "burgers" : "damage_burgers"; }

double hold_strain(HoldForm form, double sigma, std::span<const double> values, double tau) {
  const auto v = hold_values_without_offset(values);
  return values[0] + (form == HoldForm::burgers
                          ? hold_creep<HoldForm::burgers>(sigma, v.data(), tau)
                          : hold_creep<HoldForm::damage_burgers>(sigma, v.data(), tau));
}

double hold_strain_rate(HoldForm form, double sigma, std::span<const double> values, double tau) {
  const double eta = values[1], a = values[2], tk = values[3];
  const double kelvin = a / tk * std::exp(-tau / tk);
  if (form == HoldForm::burgers) return kelvin + sigma / eta;
  const double tr = values[4], r = values[5];
  return kelvin + sigma / eta * std::pow(1.0 - tau / tr, -1.0 / (r + 1.0));
}

namespace {

HoldFit fit_hold_from(HoldForm form, double sigma, std::span<const double> tau,
                      std::span<const double> strain, const FitOptions& o,
                      const std::vector<double>& start) {
  const double duration = tau.back();
  const double y0 = strain.front();
  double scale = 0.0;
  for (double y : strain) scale = std::max(scale, std::abs(y - y0));
  if (!(scale > 0.0)) scale = std::max(1e-12, std::abs(y0) * 1e-9);
  const auto specs = hold_specs(form, duration, scale);
  std::vector<double> p0 = start;
  p0[0] = (p0[0] - y0) / scale;
  for (std::size_t i = 0; i < p0.size(); ++i)
    p0[i] = std::clamp(p0[i], specs[i].lower, specs[i].upper);
  FitOptions oo = o;
  oo.fixed.clear();
  const Space space = make_space(specs, p0, oo, std::string("hold_") + to_string(form));
  std::vector<double> u(p0.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = space.to_u(i, p0[i]);
  std::vector<double> rel(strain.size());
  for (std::size_t i = 0; i < strain.size(); ++i) rel[i] = strain[i] - y0;
  const double a = loss_scale(o, rel, scale);
  ceres::Problem problem;
  const auto add = [&]<HoldForm F>() {
    using R = HoldResidual<F>;
    for (std::size_t i = 0; i < tau.size(); ++i)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<R, 1, R::kSize>(
                                   new R{sigma, tau[i], rel[i] / scale, scale}),
                               make_loss(o, a).release(), u.data());
  };
  if (form == HoldForm::burgers)
    add.template operator()<HoldForm::burgers>();
  else
    add.template operator()<HoldForm::damage_burgers>();
  const FitResult r =
      solve(problem, u, space, oo, scale, tau.size(), std::string("hold_") + to_string(form));
  HoldFit h;
  h.model = to_string(form);
  h.method = "closed_form";
  h.form = form;
  h.names = r.names;
  h.units = r.units;
  h.values = r.values;
  h.std_errors = r.std_errors;
  h.values[0] = y0 + r.values[0] * scale;
  h.std_errors[0] *= scale;
  h.units[0] = "-";
  h.points = tau.size();
  h.converged = r.converged;
  h.covariance_ok = r.covariance_ok;
  std::vector<double> pred(tau.size());
  h.rate_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < tau.size(); ++i) {
    pred[i] = hold_strain(form, sigma, h.values, tau[i]);
    h.rate_min = std::min(h.rate_min, hold_strain_rate(form, sigma, h.values, tau[i]));
  }
  const StageFitError e = overall_error(strain, pred);  // RMSE, R^2 about the hold's mean
  h.rmse = e.rmse;
  h.r2 = e.r2;
  h.rate_end = hold_strain_rate(form, sigma, h.values, tau.back());
  return h;
}

}  // namespace

HoldFit fit_hold(HoldForm form, double sigma, std::span<const double> tau,
                 std::span<const double> strain, const FitOptions& o) {
  require(o.validate(), "fit options");
  check_data(tau, strain);
  if (tau.size() < 6) throw InputError("fit_hold: need at least 6 points in the hold");
  if (!(tau.front() == 0.0) || !(tau.back() > 0.0))
    throw InputError("fit_hold: time must start at 0 (the hold's first sample) and increase");
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw InputError("fit_hold: hold stress " + std::to_string(sigma) + " Pa must be > 0");
  const double duration = tau.back();
  // Steady rate of the last quarter by least squares; creep strain of the whole hold.
  const std::size_t k0 = tau.size() - std::max<std::size_t>(3, tau.size() / 4);
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(tau.size() - k0);
  for (std::size_t i = k0; i < tau.size(); ++i) {
    st += tau[i];
    sy += strain[i];
    stt += tau[i] * tau[i];
    sty += tau[i] * strain[i];
  }
  const double den = n * stt - st * st;
  const double rate = den > 0.0 ? (n * sty - st * sy) / den : 0.0;
  const double creep = strain.back() - strain.front();
  const double steady = rate > 0.0 ? rate : std::max(std::abs(creep), 1e-12) / (100.0 * duration);
  const double amp = std::max(creep - steady * duration, 0.2 * std::abs(creep));
  std::vector<double> b{strain.front(), sigma / steady, std::max(amp, 1e-12), 0.1 * duration};
  const HoldFit burgers = fit_hold_from(HoldForm::burgers, sigma, tau, strain, o, b);
  if (form == HoldForm::burgers) return burgers;
  HoldFit best;
  bool have = false;
  for (const double life : {1.5, 100.0}) {
    std::vector<double> d = burgers.values;
    d.push_back(life * duration);
    d.push_back(3.0);
    HoldFit h = fit_hold_from(HoldForm::damage_burgers, sigma, tau, strain, o, d);
    if (!have || h.rmse < best.rmse) {
      best = std::move(h);
      have = true;
    }
  }
  return best;
}

}  // namespace creepdem::models
