#include "grid_planner/grid_planner.hpp"

#include <algorithm>
#include <cmath>

#include "pegnav/sim/robot.hpp"
#include "pegnav/world/geodesic.hpp"

namespace pegnav::planning {

namespace {

Result<std::optional<GlobalPlan>> none() {
  return std::optional<GlobalPlan>{};
}

Result<void> check(const PlanningContext& ctx) {
  if (!ctx.belief) return make_error(Errc::internal, "grid_planner: the context has no belief");
  return ok();
}

/// `centre`, then points on rings of `radius` / 2 and `radius` around it (12 each).
void around(Point2 centre, double radius, std::vector<Point2>& out) {
  out.clear();
  out.push_back(centre);
  for (double ring : {0.5, 1.0})
    for (int k = 0; k < 12; ++k) {
      const double a = k * (M_PI / 6.0);
      out.push_back(centre + ring * radius * Point2{std::cos(a), std::sin(a)});
    }
}

}  // namespace

void GridPlanner::reset() {
  blacklist_.clear();
  leg_ = 0;
  waypoint_.reset();
}

void GridPlanner::begin(const PlanningContext& ctx) {
  if (ctx.leg != leg_) {  // the task moved on to its next goal
    leg_ = ctx.leg;
    blacklist_.clear();
  }
}

std::optional<GlobalPlan> GridPlanner::path_to(const PlanningContext& ctx,
                                               std::span<const Point2> targets) {
  const OccupancyGrid& belief = *ctx.belief;
  const double r = ctx.robot_radius;
  // Points are taken at their cell's centre, where the search tests the disc too.
  auto centre = [&](Point2 q) -> std::optional<Point2> {
    if (!belief.contains(belief.to_cell(q))) return std::nullopt;
    const Point2 c = belief.center(belief.to_cell(q));
    if (belief.at(c) != Cell::free || disc_collides(belief, c, r, true)) return std::nullopt;
    return c;
  };
  // The search starts where the disc fits: the robot's position, or (a robot that drove close
  // to a wall) the nearest such point around it, which the path then begins with.
  const Point2 robot = ctx.robot.position();
  around(robot, 2.0 * r, starts_);
  std::optional<Point2> start;
  for (const Point2 q : starts_)
    if ((start = centre(q))) break;
  if (!start) return std::nullopt;
  for (const Point2 q : targets) {
    const auto goal = centre(q);
    if (!goal) continue;
    auto points = shortest_path(belief, *start, *goal, r);
    if (points.empty()) return std::nullopt;  // the disc fits there but the robot cannot reach
    if (!(points.front() == robot)) points.insert(points.begin(), robot);
    // On to the point itself from its cell's centre, where the disc fits there too.
    if (!(q == *goal) && !disc_collides(belief, q, r, true) &&
        !sweep_collides(belief, *goal, q, r, true))
      points.push_back(q);
    return GlobalPlan{std::move(points)};
  }
  return std::nullopt;
}

Result<std::optional<GlobalPlan>> GridPlanner::plan_to_goal(const PlanningContext& ctx) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  around(ctx.goal, 0.5 * ctx.goal_tolerance, targets_);
  auto plan = path_to(ctx, targets_);
  if (plan) waypoint_ = ctx.goal;
  return plan;
}

Result<void> GridPlanner::filter(const PlanningContext& ctx, PolicyInput& input) {
  if (auto c = check(ctx); !c) return c;
  begin(ctx);
  erase_actions_near(input, blacklist_, p_.blacklist_radius);
  return ok();
}

Result<std::optional<GlobalPlan>> GridPlanner::plan_to(const PlanningContext& ctx,
                                                       const PolicyInput& input,
                                                       std::size_t action) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  const Point2 waypoint = input.positions[static_cast<std::size_t>(input.action_indices[action])];
  waypoint_ = waypoint;
  // A frontier node lies next to the unknown: the disc may fit only a little way back.
  around(waypoint, 4.0 * ctx.robot_radius, targets_);
  auto plan = path_to(ctx, targets_);
  if (!plan) blacklist_.push_back(waypoint);
  return plan;
}

Result<std::optional<GlobalPlan>> GridPlanner::recover(const PlanningContext& ctx) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  if (waypoint_) blacklist_.push_back(*waypoint_);
  if (ctx.recovering || p_.retreat_length <= 0.0) return none();
  auto back = retrace(ctx.trajectory, ctx.robot.position(), p_.retreat_length);
  if (back.size() < 2) return none();
  return std::optional<GlobalPlan>(GlobalPlan{std::move(back)});
}

}  // namespace pegnav::planning
