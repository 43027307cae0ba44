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
    for (Eigen::Index j = 0; j < n; ++j)
      J(i, j) = jac[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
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
  rep.condition_number =
      smin > 0.0 ? (smax / smin) * (smax / smin) : std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd V = svd.matrixV();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (sv[static_cast<std::size_t>(k)] > rep.resolution) continue;
    std::vector<double> d(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) d[static_cast<std::size_t>(j)] = V(j, k);
    rep.null_directions.push_back(d);
  }

  // Correlation from the pseudo-inverse over the resolved directions (Bates & Watts sec. 2.3);
  // along an unresolved direction the variance is unbounded, so its participants trade off
  // with correlation sign(v_a v_b) (covariance ~ v v^T / s^2 as s -> 0).
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double sk = sv[static_cast<std::size_t>(k)];
    if (sk > rep.resolution) C += V.col(k) * V.col(k).transpose() / (sk * sk);
  }
  rep.correlation.assign(static_cast<std::size_t>(n),
                         std::vector<double>(static_cast<std::size_t>(n), 0.0));
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) {
      const double d = std::sqrt(C(a, a) * C(b, b));
      rep.correlation[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] =
          d > 0.0 ? C(a, b) / d : (a == b ? 1.0 : 0.0);
    }
  std::vector<std::vector<bool>> flagged(static_cast<std::size_t>(n),
                                         std::vector<bool>(static_cast<std::size_t>(n), false));
  for (const auto& d : rep.null_directions) {
    double dmax = 0.0;
    for (double x : d) dmax = std::max(dmax, std::abs(x));
    for (std::size_t a = 0; a < d.size(); ++a)
      for (std::size_t b = a + 1; b < d.size(); ++b)
        if (std::abs(d[a]) >= 0.2 * dmax && std::abs(d[b]) >= 0.2 * dmax && !flagged[a][b]) {
          flagged[a][b] = true;
          const double r = d[a] * d[b] > 0.0 ? 1.0 : -1.0;
          rep.correlation[a][b] = rep.correlation[b][a] = r;
          rep.trade_offs.push_back({parameters[a], parameters[b], r});
        }
  }
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      if (flagged[ua][ub]) continue;
      const double r = rep.correlation[ua][ub];
      if (std::abs(r) >= o.correlation_threshold)
        rep.trade_offs.push_back({parameters[ua], parameters[ub], r});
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
    rep.messages.push_back("all " + std::to_string(n) +
                           " free parameters are locally identifiable (cond(J^T J) = " +
                           fmt("%.3g", rep.condition_number) + ")");
  return rep;
}

}  // namespace creepdem::calibrate
