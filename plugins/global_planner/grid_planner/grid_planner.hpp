#pragma once
/// Global planner on the dense belief map, the "Mapping+Utility" baseline of the paper's
/// Table V (dense mapping for memory, grid search to the frontier the policy chose):
///  - plan_to: the shortest path through the cells the belief knows free, at the robot's
///    clearance (16-connected Dijkstra stopped at the target, then line-of-sight string
///    pulling: pegnav/world/geodesic.hpp `shortest_path`) from the robot (or, when it drove
///    closer to a wall than its radius, from the nearest point where its disc fits) to the
///    chosen node (its cell's centre, then the node itself) or, when the node
///    itself is too close to a wall or to the unknown for the robot's disc, to the nearest
///    point around it where the disc fits; the roadmap is not used for the path;
///  - plan_to_goal: once the goal (or a point around it within the goal tolerance where the
///    disc fits) is known free and reachable that way, it is the waypoint;
///  - filter: nodes within `blacklist_radius` of a waypoint it could not reach or got stuck on
///    are not offered;
///  - recover: the waypoint is blacklisted and the robot retraces `retreat_length` metres of its
///    own trajectory.
/// The blacklist empties when the task moves on to its next goal.

#include <cstdint>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "common/recovery.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav::planning {

class GridPlanner {
 public:
  using concept_tag = global_planner_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::needs_belief_map | capability::roadmap_actions;

  struct Params {
    double blacklist_radius = 1.0;
    double retreat_length = 2.0;

    static auto fields() {
      return std::tuple{blacklist_radius_param(&Params::blacklist_radius),
                        retreat_length_param(&Params::retreat_length)};
    }
  };

  explicit GridPlanner(const Params& p) : p_(p) {}

  Result<std::optional<GlobalPlan>> plan_to_goal(const PlanningContext& ctx);
  Result<void> filter(const PlanningContext& ctx, PolicyInput& input);
  Result<std::optional<GlobalPlan>> plan_to(const PlanningContext& ctx, const PolicyInput& input,
                                            std::size_t action);
  Result<std::optional<GlobalPlan>> recover(const PlanningContext& ctx);
  void reset();

  std::span<const Point2> blacklist() const noexcept { return blacklist_; }

 private:
  void begin(const PlanningContext& ctx);
  /// The path to the first of `targets` the robot's disc fits at and can reach.
  std::optional<GlobalPlan> path_to(const PlanningContext& ctx, std::span<const Point2> targets);

  Params p_;
  std::vector<Point2> blacklist_;
  std::size_t leg_ = 0;
  std::optional<Point2> waypoint_;
  std::vector<Point2> targets_, starts_;  ///< scratch
};
static_assert(GlobalPlanner<GridPlanner>);

}  // namespace pegnav::planning
