#pragma once
/// The expected-cost planner over frontier orderings (Stein et al., "Learned Subgoal
/// Planning", CoRL 2018). Each frontier f has a probability P(f) that the goal is reached
/// through it, the cost R_S(f) beyond it if so and the cost R_E(f) of exploring it and
/// coming back if not. An ordering f1, f2, ... costs
///   D(robot, f1) + P1 R_S1 + (1 - P1) [R_E1 + D(f1, f2) + P2 R_S2 + (1 - P2) [...]],
/// nothing once every frontier of the ordering has failed. The planner returns the frontier
/// that begins the cheapest ordering of the `max_frontiers` frontiers of lowest one-step cost
/// D(robot, f) + P R_S + (1 - P) R_E (the others are left out of the orderings): an exact
/// dynamic programme over the subsets of those, O(2^k k^2).

#include <cstddef>
#include <span>
#include <vector>

#include "pegnav/core/result.hpp"

namespace pegnav::subgoal {

struct FrontierEstimate {
  double p_success = 0.0;     ///< in [0, 1]
  double success_cost = 0.0;  ///< metres beyond the frontier to the goal, when it leads there
  double explore_cost = 0.0;  ///< metres to explore it and come back, when it does not
};

struct OrderingChoice {
  std::size_t first = 0;  ///< index into the frontiers
  double cost = 0.0;      ///< expected cost of the best ordering (metres)
};

/// `to_frontier[i]` = D(robot, f_i); `between[i * n + j]` = D(f_i, f_j) (n = frontier count);
/// +inf marks an unreachable frontier or pair. Refuses sizes that do not match, estimates out
/// of range (p outside [0, 1], negative or NaN costs), no frontier, or `max_frontiers` outside
/// [1, 16]. With every frontier unreachable, returns the first with cost +inf.
Result<OrderingChoice> best_ordering(std::span<const double> to_frontier,
                                     std::span<const double> between,
                                     std::span<const FrontierEstimate> estimates,
                                     std::size_t max_frontiers = 8);

/// The expected cost of visiting the frontiers in the order `order` (indices), as defined
/// above: the reference the dynamic programme is tested against.
double ordering_cost(std::span<const std::size_t> order, std::span<const double> to_frontier,
                     std::span<const double> between,
                     std::span<const FrontierEstimate> estimates);

}  // namespace pegnav::subgoal
