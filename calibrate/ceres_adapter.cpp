// The only file that talks to Ceres 2.1.
#include "calibrate/ceres_adapter.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <exception>

#include "calibrate/errors.hpp"
#include "calibrate/finite_difference.hpp"
#include "calibrate/problem.hpp"

namespace creepdem::calibrate {

namespace {

// Returns false at an infeasible point, which Ceres treats as a rejected step (cost_function.h).
class BatchDiffCost final : public ceres::CostFunction {
 public:
  BatchDiffCost(const BatchResiduals& f, int m, int n, double h, std::exception_ptr& error)
      : f_(f), m_(m), n_(n), h_(h), error_(error) {
    set_num_residuals(m);
    mutable_parameter_block_sizes()->push_back(n);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<double> u(parameters[0], parameters[0] + n_);
    std::vector<std::vector<double>> pts{u};
    const bool want_j = jacobians != nullptr && jacobians[0] != nullptr;
    if (want_j) {
      auto st = central_stencil(u, h_);
      pts.insert(pts.end(), st.begin(), st.end());
    }
    std::vector<std::optional<std::vector<double>>> r;
    try {
      r = f_(pts);
    } catch (...) {
      // Ceres is not exception-safe: record, reject, and rethrow after Solve.
      error_ = std::current_exception();
      return false;
    }
    if (!r[0]) return false;
    for (int i = 0; i < m_; ++i) residuals[i] = (*r[0])[static_cast<std::size_t>(i)];
    if (!want_j) return true;
    for (int j = 0; j < n_; ++j) {
      const auto [a, b] = stencil_ends(u[static_cast<std::size_t>(j)], h_);
      const auto& ra = r[1 + 2 * static_cast<std::size_t>(j)];
      const auto& rb = r[2 + 2 * static_cast<std::size_t>(j)];
      // One infeasible side: fall back to the one-sided difference with the centre.
      const std::vector<double>* lo = ra ? &*ra : &*r[0];
      const std::vector<double>* hi = rb ? &*rb : &*r[0];
      const double da = ra ? a : u[static_cast<std::size_t>(j)];
      const double db = rb ? b : u[static_cast<std::size_t>(j)];
      if (db <= da) return false;
      for (int i = 0; i < m_; ++i)
        jacobians[0][i * n_ + j] =
            ((*hi)[static_cast<std::size_t>(i)] - (*lo)[static_cast<std::size_t>(i)]) / (db - da);
    }
    return true;
  }

 private:
  const BatchResiduals& f_;
  int m_, n_;
  double h_;
  std::exception_ptr& error_;
};

class StopCallback final : public ceres::IterationCallback {
 public:
  StopCallback(const CeresOptions& o, const CeresHooks& h) : o_(o), h_(h) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (h_.stop && h_.stop()) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    if (h_.remaining && h_.remaining() < o_.evaluation_reserve)
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    // Improvements below the seed-to-seed noise are not improvements (see docs/calibrate.md).
    if (s.iteration > 0 && s.step_is_successful && s.cost_change < o_.cost_resolution)
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const CeresOptions& o_;
  const CeresHooks& h_;
};

}  // namespace

std::vector<std::string> CeresOptions::validate() const {
  std::vector<std::string> e;
  if (!(relative_step > 0.0 && relative_step <= 0.25))
    e.push_back("ceres.relative_step = " + format_number(relative_step) +
                " violates 0 < step <= 0.25 (fraction of the parameter range)");
  if (max_iterations <= 0)
    e.push_back("ceres.max_iterations = " + std::to_string(max_iterations) + " violates > 0");
  if (!(cost_resolution >= 0.0))
    e.push_back("ceres.cost_resolution = " + format_number(cost_resolution) + " violates >= 0");
  return e;
}

CeresOutcome minimize_ceres(const BatchResiduals& f, std::size_t num_residuals,
                            const std::vector<double>& u0, const CeresOptions& o,
                            const CeresHooks& hooks) {
  const auto errors = o.validate();
  if (!errors.empty()) throw InputError(errors.front());
  const int n = static_cast<int>(u0.size());
  std::vector<double> u = u0;
  std::exception_ptr error;

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;  // the Problem owns the cost it creates
  ceres::Problem problem(po);
  problem.AddResidualBlock(
      new BatchDiffCost(f, static_cast<int>(num_residuals), n, o.relative_step, error), nullptr,
      u.data());
  for (int j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(u.data(), j, 0.0);
    problem.SetParameterUpperBound(u.data(), j, 1.0);
  }

  StopCallback cb(o, hooks);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;  // the noise-based stop lives in the callback
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-8;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;  // parallelism is in the batch evaluation, not in Ceres
  so.callbacks.push_back(&cb);

  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (error) std::rethrow_exception(error);

  CeresOutcome out;
  out.u = u;
  out.cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.termination = summary.message;
  out.usable =
      summary.termination_type != ceres::FAILURE && summary.termination_type != ceres::USER_FAILURE;
  return out;
}

}  // namespace creepdem::calibrate
