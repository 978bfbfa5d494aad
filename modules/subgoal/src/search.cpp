#include "pegnav/subgoal/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace pegnav::subgoal {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// w * x with 0 * inf = 0 (a frontier that surely succeeds never pays its failure branch).
double weighted(double w, double x) { return w == 0.0 ? 0.0 : w * x; }

/// The cost of trying frontier j next, given the cost to go once it has failed.
double step_cost(double travel, const FrontierEstimate& e, double after_failure) {
  return travel + weighted(e.p_success, e.success_cost) +
         weighted(1.0 - e.p_success, e.explore_cost + after_failure);
}

}  // namespace

double ordering_cost(std::span<const std::size_t> order, std::span<const double> to_frontier,
                     std::span<const double> between,
                     std::span<const FrontierEstimate> estimates) {
  const std::size_t n = to_frontier.size();
  double cost = 0.0, reach = 1.0;  // reach: probability that every earlier frontier failed
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t j = order[k];
    const double travel = k == 0 ? to_frontier[j] : between[order[k - 1] * n + j];
    const FrontierEstimate& e = estimates[j];
    cost += weighted(reach, travel + weighted(e.p_success, e.success_cost) +
                                weighted(1.0 - e.p_success, e.explore_cost));
    reach *= 1.0 - e.p_success;
  }
  return cost;
}

Result<OrderingChoice> best_ordering(std::span<const double> to_frontier,
                                     std::span<const double> between,
                                     std::span<const FrontierEstimate> estimates,
                                     std::size_t max_frontiers) {
  const std::size_t n = to_frontier.size();
  if (n == 0) return make_error(Errc::invalid_input, "subgoal search: no frontier");
  if (estimates.size() != n || between.size() != n * n)
    return make_error(Errc::invalid_input,
                      "subgoal search: " + std::to_string(n) + " frontiers but " +
                          std::to_string(estimates.size()) + " estimates and " +
                          std::to_string(between.size()) + " pairwise distances");
  if (max_frontiers < 1 || max_frontiers > 16)
    return make_error(Errc::invalid_input, "subgoal search: max_frontiers must be in [1, 16], is " +
                                               std::to_string(max_frontiers));
  for (std::size_t i = 0; i < n; ++i) {
    const FrontierEstimate& e = estimates[i];
    if (!(e.p_success >= 0.0 && e.p_success <= 1.0) || !(e.success_cost >= 0.0) ||
        !(e.explore_cost >= 0.0) || !(to_frontier[i] >= 0.0))
      return make_error(Errc::invalid_input,
                        "subgoal search: frontier " + std::to_string(i) +
                            " has an estimate out of range (p in [0, 1], costs >= 0)");
  }
  // The k frontiers of lowest one-step cost take part in the orderings.
  std::vector<double> one_step(n);
  for (std::size_t i = 0; i < n; ++i) one_step[i] = step_cost(to_frontier[i], estimates[i], 0.0);
  std::vector<std::size_t> pick(n);
  std::iota(pick.begin(), pick.end(), std::size_t{0});
  std::stable_sort(pick.begin(), pick.end(),
                   [&](std::size_t a, std::size_t b) { return one_step[a] < one_step[b]; });
  const std::size_t k = std::min(n, max_frontiers);
  pick.resize(k);
  std::sort(pick.begin(), pick.end());  // ties below go to the lower index
  // V[mask][i]: the cost to go standing at failed frontier i (in mask) with mask failed.
  const std::size_t full = (std::size_t{1} << k) - 1;
  std::vector<double> value((full + 1) * k, 0.0);
  for (std::size_t mask = full; mask >= 1; --mask) {
    for (std::size_t i = 0; i < k; ++i) {
      if (!(mask >> i & 1)) continue;
      if (mask == full) continue;  // nothing left: 0
      double best = inf;
      for (std::size_t j = 0; j < k; ++j) {
        if (mask >> j & 1) continue;
        const double c = step_cost(between[pick[i] * n + pick[j]], estimates[pick[j]],
                                   value[(mask | std::size_t{1} << j) * k + j]);
        best = std::min(best, c);
      }
      value[mask * k + i] = best;
    }
  }
  OrderingChoice out{pick[0], inf};
  for (std::size_t j = 0; j < k; ++j) {
    const double c = step_cost(to_frontier[pick[j]], estimates[pick[j]],
                               value[(std::size_t{1} << j) * k + j]);
    if (c < out.cost) out = {pick[j], c};
  }
  return out;
}

}  // namespace pegnav::subgoal
