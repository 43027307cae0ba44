#include "dem/hybrid_assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepdem::dem {
namespace {

void check_gaps(std::span<const double> gaps, const char* who) {
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    if (!std::isfinite(gaps[i])) {
      std::ostringstream os;
      os << who << ": gaps[" << i << "] = " << gaps[i] << ": must be finite";
      throw std::invalid_argument(os.str());
    }
  }
}

// A g_c strictly above lo and at most hi (lo < hi): the midpoint, or hi if it rounds to lo.
double split_between(double lo, double hi) {
  const double mid = lo + 0.5 * (hi - lo);
  return mid > lo ? mid : hi;
}

}  // namespace

double HybridCounts::lm_to_fj_ratio() const noexcept {
  if (flat_joint == 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(linear) / static_cast<double>(flat_joint);
}

HybridCounts count_hybrid(std::span<const double> gaps, double control_gap,
                          double installation_gap) {
  if (!std::isfinite(installation_gap) || std::isnan(control_gap) ||
      control_gap > installation_gap) {
    std::ostringstream os;
    os << "count_hybrid: control_gap = " << control_gap
       << " and installation_gap = " << installation_gap
       << ": need installation_gap finite and control_gap <= installation_gap";
    throw std::invalid_argument(os.str());
  }
  check_gaps(gaps, "count_hybrid");
  HybridCounts c;
  for (const double g : gaps) {
    switch (classify_hybrid(g, control_gap, installation_gap)) {
      case HybridModel::flat_joint:
        ++c.flat_joint;
        break;
      case HybridModel::linear:
        ++c.linear;
        break;
      case HybridModel::none:
        ++c.none;
        break;
    }
  }
  return c;
}

ControlGapSolution solve_control_gap_detailed(std::span<const double> gaps, double installation_gap,
                                              double target_lm_to_fj_ratio) {
  const double r = target_lm_to_fj_ratio;
  if (!std::isfinite(installation_gap) || !std::isfinite(r) || r < 0.0) {
    std::ostringstream os;
    os << "solve_control_gap: installation_gap = " << installation_gap
       << ", target_lm_to_fj_ratio = " << r
       << ": need installation_gap finite and the ratio finite and >= 0";
    throw std::invalid_argument(os.str());
  }
  check_gaps(gaps, "solve_control_gap");

  std::vector<double> cand;  // the contacts that get any model, in increasing gap
  cand.reserve(gaps.size());
  for (const double g : gaps)
    if (g <= installation_gap) cand.push_back(g);
  std::sort(cand.begin(), cand.end());
  const std::size_t n = cand.size();
  if (n == 0) {
    std::ostringstream os;
    os << "solve_control_gap: no contact has gap <= installation_gap = " << installation_gap;
    throw std::runtime_error(os.str());
  }

  // N_LM / N_FJ = r with N_LM + N_FJ = N gives N_FJ = N/(1 + r).
  const double target = static_cast<double>(n) / (1.0 + r);
  const double lo_n = std::floor(target), hi_n = std::ceil(target);
  const double first = (target - lo_n <= hi_n - target) ? lo_n : hi_n;  // nearest, ties down
  const double second = first == lo_n ? hi_n : lo_n;

  // N_FJ = m is achievable iff some g_c puts exactly the m smallest gaps below it.
  auto try_split = [&](double m_real, double& gc) {
    if (m_real < 1.0 || m_real > static_cast<double>(n)) return false;
    const auto m = static_cast<std::size_t>(m_real);
    if (m == n) {
      if (!(cand[n - 1] < installation_gap)) return false;
      gc = split_between(cand[n - 1], installation_gap);
      return true;
    }
    if (!(cand[m - 1] < cand[m])) return false;
    gc = split_between(cand[m - 1], cand[m]);
    return true;
  };

  ControlGapSolution s;
  s.target_ratio = r;
  s.target_flat_joint = target;
  if (!try_split(first, s.control_gap) && !try_split(second, s.control_gap)) {
    std::ostringstream os;
    os.precision(10);
    os << "solve_control_gap: target N_LM/N_FJ = " << r << " over " << n
       << " contacts within installation_gap = " << installation_gap << " needs N_FJ = " << target
       << " (to within one contact), but ";
    if (lo_n < 1.0)
      os << "N_FJ = 0 would leave no flat joint and N_FJ = 1 needs a gap below "
            "installation_gap that is not tied with the next one";
    else
      os << "the gaps around that rank are tied (value "
         << cand[std::min(n - 1, static_cast<std::size_t>(lo_n) - 1)]
         << ", or equal to installation_gap), so no control gap separates them";
    throw std::runtime_error(os.str());
  }
  s.counts = count_hybrid(gaps, s.control_gap, installation_gap);
  s.achieved_ratio = s.counts.lm_to_fj_ratio();
  return s;
}

double solve_control_gap(std::span<const double> gaps, double installation_gap,
                         double target_lm_to_fj_ratio) {
  return solve_control_gap_detailed(gaps, installation_gap, target_lm_to_fj_ratio).control_gap;
}

}  // namespace creepdem::dem
