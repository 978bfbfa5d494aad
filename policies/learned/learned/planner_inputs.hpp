#pragma once
/// Optional extra input columns of the learned policy, computed from what a deployed robot
/// has — the policy graph, the roadmap and the belief grid, never the ground truth — with the
/// optimistic planner's geodesic (policies/optimistic): unknown cells read as free, known
/// obstacles inflated by the robot radius. Appended after the paper's (d, theta, c):
///
///   column 3: d_roadmap(robot, node), the roadmap distance from the robot
///   column 4: d_optimistic(node, goal), the free-space-assumption geodesic to the goal
///   column 5: excess of the node's total (3 + 4) over the best action node's
///   column 6: metres of that optimistic path through cells the belief does not know yet
///             (how much of column 4 is an assumption rather than known free space)
///
/// Level 2 (`planner_inputs: 2`) appends the layout of the belief around each node, counted
/// over the square of cells within `near` (2 m) and `far` (6 m) of it, cells outside the grid
/// counting as occupied:
///
///   column 7: fraction of unknown cells within `near`
///   column 8: fraction of occupied cells within `near`
///   column 9: fraction of unknown cells within `far`
///   column 10: fraction of occupied cells within `far`
///
/// (a frontier at a room's open side, at a corridor's end and in a sensor shadow differ here,
/// and the optimistic geodesic does not tell them apart).
///
/// Distances map to [-1, 1] like the goal distance (2 min(d / scale, 1) - 1; +inf -> 1), the
/// excess with its own, smaller scale; fractions f to 2 f - 1. With these the network can express the optimistic
/// planner's choice (argmin of column 5) and learn where to deviate from it, e.g. by how much
/// of a route is still unknown.
/// docs/learned.md, "Inputs".

#include <cstddef>
#include <vector>

#include "learned/config.hpp"
#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"

namespace pegnav::learned {

struct PlannerInputParams {
  double distance_scale = 160.0;  ///< metres mapped to 1 (the extractors' goal_distance_scale)
  double excess_scale = 20.0;     ///< metres of excess mapped to 1
  double near = 2.0;              ///< layout window half-size (m), level 2
  double far = 6.0;               ///< layout window half-size (m), level 2
};

class PlannerInputs {
 public:
  /// `level` 1 or 2 (the network config's `planner_inputs`).
  explicit PlannerInputs(std::int64_t level = 1, PlannerInputParams p = {})
      : level_(level), p_(p) {}

  /// `in` with `planner_columns(level)` columns appended after its first `feature::count`
  /// ones. Needs `state.belief`; fails (invalid_input) without it.
  Result<PolicyInput> augment(const PolicyInput& in, const NavState& state);
  /// The costs of every node of the graph `augment` read last (index = node): d_roadmap from the
  /// robot and the optimistic geodesic to the goal, as in columns 3 and 4 before scaling.
  const std::vector<NodeCost>& last_costs() const noexcept { return costs_; }
  /// Geodesic fields computed so far (one per belief content).
  std::size_t field_computations() const noexcept { return cache_.computations(); }
  void reset() noexcept { cache_.clear(); }

 private:
  std::int64_t level_;
  PlannerInputParams p_;
  GoalFieldCache cache_;
  std::vector<NodeCost> costs_;
};

}  // namespace pegnav::learned
