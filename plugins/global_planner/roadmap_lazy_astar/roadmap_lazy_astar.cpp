#include "roadmap_lazy_astar/roadmap_lazy_astar.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pegnav/roadmap/planning.hpp"
#include "pegnav/sim/robot.hpp"

namespace pegnav::planning {

namespace {

std::vector<Point2> to_points(const Roadmap& g, const std::vector<RoadmapVertex>& path) {
  std::vector<Point2> out;
  out.reserve(path.size());
  for (auto v : path) out.push_back(g[v].position);
  return out;
}

/// "No path" (a value, not an error).
Result<std::optional<GlobalPlan>> none() { return std::optional<GlobalPlan>{}; }

Result<void> check(const PlanningContext& ctx) {
  if (!ctx.roadmap || !ctx.editor || !ctx.belief)
    return make_error(Errc::internal, "roadmap_lazy_astar: the context has no roadmap or belief");
  return ok();
}

}  // namespace

void RoadmapLazyAstar::reset() {
  blacklist_.clear();
  leg_ = 0;
  goal_rule_after_ = 0;
  route_.clear();
  waypoint_.reset();
  to_goal_ = false;
  components_ = RoadmapComponents{};
  search_.clear();
}

void RoadmapLazyAstar::begin(const PlanningContext& ctx) {
  if (ctx.leg != leg_) {  // the task moved on to its next goal
    leg_ = ctx.leg;
    blacklist_.clear();
  }
}

std::optional<std::vector<RoadmapVertex>> RoadmapLazyAstar::lazy_astar(
    const PlanningContext& ctx, RoadmapVertex target) {
  const Roadmap& g = *ctx.roadmap;
  for (int attempt = 0; attempt < p_.lazy_attempts; ++attempt) {
    auto path = search_.path(g, ctx.robot_vertex, target);
    if (!path) return path;
    const auto blocked = blocked_edges(g, *ctx.belief, *path, ctx.robot_vertex, ctx.robot_radius);
    if (blocked.empty()) return path;
    for (const auto& [a, b] : blocked) {
      const double length = g[boost::edge(a, b, g).first].length;  // an edge of the path
      if (!ctx.editor->remove_edge(a, b)) continue;
      components_.invalidate();
      search_.edge_removed(g, a, b, length);
    }
  }
  return std::nullopt;
}

GlobalPlan RoadmapLazyAstar::keep(const PlanningContext& ctx, std::vector<RoadmapVertex> route,
                                  Point2 waypoint, bool to_goal) {
  GlobalPlan plan;
  plan.points = to_points(*ctx.roadmap, route);
  route_ = std::move(route);
  waypoint_ = waypoint;
  to_goal_ = to_goal;
  return plan;
}

Result<std::optional<GlobalPlan>> RoadmapLazyAstar::plan_to_goal(const PlanningContext& ctx) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  route_.clear();
  to_goal_ = false;
  if (ctx.decision < goal_rule_after_ || ctx.robot_vertex == no_vertex) return none();
  const OccupancyGrid& belief = *ctx.belief;
  const double r = ctx.robot_radius;
  const Point2 goal = ctx.goal;
  approach_.clear();
  approach_.push_back(goal);
  for (double ring : {0.25, 0.5})
    for (int k = 0; k < 12; ++k) {
      const double a = k * (M_PI / 6.0);
      approach_.push_back(goal + ring * ctx.goal_tolerance * Point2{std::cos(a), std::sin(a)});
    }
  std::erase_if(approach_, [&](Point2 q) {
    return belief.at(q) != Cell::free || disc_collides(belief, q, r, true);
  });
  if (approach_.empty()) return none();

  // Roadmap nodes that may see an approach point, nearest first.
  const Roadmap& g = *ctx.roadmap;
  near_.clear();
  for (auto v : boost::make_iterator_range(boost::vertices(g))) {
    const double d = distance(g[v].position, goal);
    if (d <= ctx.sensor_range) near_.emplace_back(d, v);
  }
  std::sort(near_.begin(), near_.end());
  if (near_.size() > 12) near_.resize(12);
  // A node outside the robot's part of the roadmap has no path, and an A* to it would search
  // all of that part: one traversal tells them apart. (Edges removed below only shrink the
  // part, so a node outside it stays outside.)
  bool marked = false;
  for (const auto& [d, v] : near_) {
    (void)d;
    const Point2 from = g[v].position;
    const auto q = std::find_if(approach_.begin(), approach_.end(),
                                [&](Point2 a) { return !sweep_collides(belief, from, a, r, true); });
    if (q == approach_.end()) continue;  // this node sees no approach point
    if (!std::exchange(marked, true)) components_.update(g);
    if (!components_.connected(ctx.robot_vertex, v)) continue;
    auto path = lazy_astar(ctx, v);
    if (!path) continue;  // cut off by the lazy checks: try the next node
    GlobalPlan plan = keep(ctx, std::move(*path), goal, true);
    plan.points.push_back(*q);
    return std::optional<GlobalPlan>(std::move(plan));
  }
  return none();
}

Result<void> RoadmapLazyAstar::filter(const PlanningContext& ctx, PolicyInput& input) {
  if (auto c = check(ctx); !c) return c;
  begin(ctx);
  // Waypoints the controller got stuck on (or that could not be planned to) are not offered
  // again.
  erase_actions_near(input, blacklist_, p_.blacklist_radius);
  // Nodes outside the robot's part of the roadmap cannot be planned to (a node whose edges all
  // failed): they are not offered rather than tried and blacklisted, since the blacklist radius
  // would also take reachable nodes next to them.
  components_.update(*ctx.roadmap);
  std::erase_if(input.action_indices, [&](std::int32_t a) {
    const RoadmapVertex v = input.vertices[static_cast<std::size_t>(a)];
    return v != no_vertex && !components_.connected(ctx.robot_vertex, v);
  });
  return ok();
}

Result<std::optional<GlobalPlan>> RoadmapLazyAstar::plan_to(const PlanningContext& ctx,
                                                            const PolicyInput& input,
                                                            std::size_t action) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  const auto node = static_cast<std::size_t>(input.action_indices[action]);
  const RoadmapVertex target = input.vertices[node];
  const Point2 waypoint = input.positions[node];
  std::optional<std::vector<RoadmapVertex>> path;
  if (target != no_vertex) path = lazy_astar(ctx, target);
  if (!path) {
    blacklist_.push_back(waypoint);
    waypoint_ = waypoint;
    return none();
  }
  return std::optional<GlobalPlan>(keep(ctx, std::move(*path), waypoint, false));
}

Result<std::optional<GlobalPlan>> RoadmapLazyAstar::recover(const PlanningContext& ctx) {
  if (auto c = check(ctx); !c) return std::move(c).error();
  begin(ctx);
  if (!ctx.recovering) {
    // The roadmap's clearance test passed this edge but the controller, with its safety
    // margin, could not drive it (typically a corner cut close): the edge the robot is nearest
    // to goes, so the next plan routes around it instead of sending the robot back.
    // The roadmap may have grown since the last search, so the search is not told of this
    // removal but starts afresh.
    if (const std::size_t i = nearest_segment(*ctx.roadmap, route_, ctx.robot.position()))
      if (ctx.editor->remove_edge(route_[i - 1], route_[i])) {
        components_.invalidate();
        search_.clear();
      }
    route_.clear();
  }
  if (waypoint_) blacklist_.push_back(*waypoint_);
  // Stuck on the way to the goal itself: the policy leads for a few decisions, so the goal is
  // approached again from elsewhere.
  if (to_goal_) goal_rule_after_ = ctx.decision + static_cast<std::uint64_t>(p_.goal_rule_delay);
  if (ctx.recovering || p_.retreat_length <= 0.0) return none();

  // Retrace the robot's own (collision-free) trajectory out of the corner it got wedged in.
  GlobalPlan back{retrace(ctx.trajectory, ctx.robot.position(), p_.retreat_length)};
  if (back.points.size() < 2) return none();
  return std::optional<GlobalPlan>(std::move(back));
}

}  // namespace pegnav::planning
