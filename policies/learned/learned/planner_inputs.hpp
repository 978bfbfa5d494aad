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
/// Distances map to [-1, 1] like the goal distance (2 min(d / scale, 1) - 1; +inf -> 1), the
/// excess with its own, smaller scale. With these the network can express the optimistic
/// planner's choice (argmin of column 5) and learn where to deviate from it, e.g. by how much
/// of a route is still unknown.
/// docs/learned.md, "Inputs".

#include <cstddef>

#include "learned/config.hpp"
#include "optimistic/geodesic_cost.hpp"
#include "pegnav/core/frontier_policy.hpp"

namespace pegnav::learned {

struct PlannerInputParams {
  double clearance = 0.25;        ///< geodesic obstacle inflation (m), the optimistic planner's
  double distance_scale = 160.0;  ///< metres mapped to 1 (the extractors' goal_distance_scale)
  double excess_scale = 20.0;     ///< metres of excess mapped to 1
};

class PlannerInputs {
 public:
  explicit PlannerInputs(PlannerInputParams p = {}) : p_(p) {}

  /// `in` with `planner_feature_count` columns appended after its first `feature::count`
  /// ones. Needs `state.belief`; fails (invalid_input) without it.
  Result<PolicyInput> augment(const PolicyInput& in, const NavState& state);
  /// Geodesic fields computed so far (one per belief content).
  std::size_t field_computations() const noexcept { return cache_.computations(); }
  void reset() noexcept { cache_.clear(); }

 private:
  PlannerInputParams p_;
  policies::GoalFieldCache cache_;
};

}  // namespace pegnav::learned
