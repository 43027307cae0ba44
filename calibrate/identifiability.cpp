#include "calibrate/identifiability.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace creepdem::calibrate {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

IdentifiabilityReport analyse_identifiability(const std::vector<std::string>& parameters,
                                              const std::vector<std::string>& targets,
                                              const std::vector<std::vector<double>>& jac,
                                              double jacobian_noise,
                                              const IdentifiabilityOptions& o) {
  IdentifiabilityReport rep;
  rep.parameters = parameters;
  rep.targets = targets;
  rep.jacobian = jac;
  const auto m = static_cast<Eigen::Index>(targets.size());
  const auto n = static_cast<Eigen::Index>(parameters.size());
  if (n == 0 || m == 0) return rep;
  Eigen::MatrixXd J(m, n);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < n; ++j) J(i, j) = jac[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  rep.computed = true;

  // Full V so that a parameter direction missing from the row space (n > m) shows up too.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const double smax = s.size() > 0 ? s(0) : 0.0;
  rep.resolution = std::max(o.relative_singular_floor * smax, jacobian_noise);
  std::vector<double> sv(static_cast<std::size_t>(n), 0.0);  // padded with zeros when m < n
  for (Eigen::Index k = 0; k < s.size(); ++k) sv[static_cast<std::size_t>(k)] = s(k);
  rep.singular_values = sv;
  for (double x : sv)
    if (x > rep.resolution) ++rep.rank;
  const double smin = sv.back();
  rep.condition_number = smin > 0.0 ? (smax / smin) * (smax / smin) : std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd V = svd.matrixV();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (sv[static_cast<std::size_t>(k)] > rep.resolution) continue;
    std::vector<double> d(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) d[static_cast<std::size_t>(j)] = V(j, k);
    rep.null_directions.push_back(d);
  }

  // Slight ridge so the correlation exists when J^T J is singular; a null direction then
  // dominates the inverse and its parameters show correlation +-1.
  Eigen::MatrixXd A = J.transpose() * J;
  const double lambda = 1e-10 * std::max(A.trace(), 1e-300);
  A += lambda * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd C = A.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  rep.correlation.assign(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n), 0.0));
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b)
      rep.correlation[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = C(a, b) / std::sqrt(C(a, a) * C(b, b));
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const double r = rep.correlation[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
      if (std::abs(r) >= o.correlation_threshold)
        rep.trade_offs.push_back({parameters[static_cast<std::size_t>(a)], parameters[static_cast<std::size_t>(b)], r});
    }

  rep.identifiable = rep.rank == static_cast<std::size_t>(n) && rep.trade_offs.empty();
  if (m < n)
    rep.messages.push_back(std::to_string(n) + " free parameters but only " + std::to_string(m) +
                           " targets: at least " + std::to_string(n - m) +
                           " parameter combination(s) cannot be determined");
  for (const auto& t : rep.trade_offs)
    rep.messages.push_back(t.first + " and " + t.second + " trade off (correlation " +
                           fmt("%+.3f", t.correlation) +
                           "): the targets fix only a combination of them; fix their ratio "
                           "(tie one to the other) or add a target that separates them "
                           "(e.g. tensile_strength_macro or ucs_to_bts_ratio)");
  for (const auto& d : rep.null_directions) {
    std::string s = "unresolved direction:";
    for (std::size_t j = 0; j < d.size(); ++j)
      if (std::abs(d[j]) > 0.1) s += " " + fmt("%+.2f", d[j]) + "*" + parameters[j];
    rep.messages.push_back(s);
  }
  if (rep.identifiable)
    rep.messages.push_back("all " + std::to_string(n) + " free parameters are locally identifiable (cond(J^T J) = " +
                           fmt("%.3g", rep.condition_number) + ")");
  return rep;
}

}  // namespace creepdem::calibrate
