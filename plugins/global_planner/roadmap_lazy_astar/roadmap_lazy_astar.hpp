#pragma once
/// Global planner on the roadmap (paper, section V-B, and the navigator's recoveries):
///  - plan_to: the shortest path from the robot's node to the chosen node with lazy edge checks
///    (Lazy PRM): an edge laid while the cells beside it were unknown may now pass closer than
///    the robot radius to a wall; such edges of the found path are removed and the search
///    repeated. The search is D* Lite (pegnav/roadmap/planning.hpp): while the policy keeps its
///    choice, the next decision repairs the last search for the robot's move and the roadmap's
///    growth instead of searching the roadmap again (the paths have A*'s lengths);
///  - plan_to_goal: once the goal is observed and reachable, it is the waypoint. The robot only
///    has to come within the goal tolerance, so a goal next to a wall is approached at the
///    nearest observed point where the robot's disc fits: the goal itself, else points on rings
///    of 1/4 and 1/2 of the tolerance around it, from one of the 12 nearest roadmap nodes that
///    sees it;
///  - filter: action nodes within `blacklist_radius` of a waypoint the robot got stuck on (or
///    could not plan to) and nodes outside the robot's part of the roadmap are not offered;
///  - recover: the edge of the current route nearest to the robot goes (the controller could
///    not drive it, typically a corner cut close), the waypoint is blacklisted, and the robot
///    retraces `retreat_length` metres of its own collision-free trajectory; stuck while heading
///    for the goal, the policy leads for `goal_rule_delay` decisions.
/// The blacklist empties when the task moves on to its next goal.

#include <cstdint>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "common/recovery.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/planning.hpp"

namespace pegnav::planning {

class RoadmapLazyAstar {
 public:
  using concept_tag = global_planner_tag;
  static constexpr std::uint64_t capabilities = capability::deterministic |
                                                capability::needs_full_roadmap |
                                                capability::needs_belief_map |
                                                capability::roadmap_actions;

  struct Params {
    double blacklist_radius = 1.0;
    int goal_rule_delay = 3;
    double retreat_length = 2.0;
    int lazy_attempts = 8;

    static auto fields() {
      return std::tuple{
          blacklist_radius_param(&Params::blacklist_radius),
          param("goal_rule_delay", &Params::goal_rule_delay,
                "decisions the policy leads after the robot got stuck heading for the goal")
              .in(0, 1000),
          retreat_length_param(&Params::retreat_length),
          param("lazy_attempts", &Params::lazy_attempts,
                "A* searches per plan while found paths lose blocked edges")
              .in(1, 1000)};
    }
  };

  explicit RoadmapLazyAstar(const Params& p) : p_(p) {}

  Result<std::optional<GlobalPlan>> plan_to_goal(const PlanningContext& ctx);
  Result<void> filter(const PlanningContext& ctx, PolicyInput& input);
  Result<std::optional<GlobalPlan>> plan_to(const PlanningContext& ctx, const PolicyInput& input,
                                            std::size_t action);
  Result<std::optional<GlobalPlan>> recover(const PlanningContext& ctx);
  void reset();

  std::span<const Point2> blacklist() const noexcept { return blacklist_; }

 private:
  void begin(const PlanningContext& ctx);
  std::optional<std::vector<RoadmapVertex>> lazy_astar(const PlanningContext& ctx,
                                                       RoadmapVertex target);
  GlobalPlan keep(const PlanningContext& ctx, std::vector<RoadmapVertex> route, Point2 waypoint,
                  bool to_goal);

  Params p_;
  std::vector<Point2> blacklist_;
  std::size_t leg_ = 0;
  std::uint64_t goal_rule_after_ = 0;
  std::vector<RoadmapVertex> route_;  ///< roadmap vertices of the path being followed
  std::optional<Point2> waypoint_;
  bool to_goal_ = false;
  // Scratch buffers (reused between calls).
  std::vector<Point2> approach_;
  std::vector<std::pair<double, RoadmapVertex>> near_;
  RoadmapComponents components_;  ///< which nodes the robot's part of the roadmap holds
  DStarLite search_;  ///< the last target's shortest paths, repaired between decisions
};
static_assert(GlobalPlanner<RoadmapLazyAstar>);

}  // namespace pegnav::planning
