// grid_planner: paths through the known free cells at the robot's clearance (around walls,
// never through the unknown), the goal once it is known, the blacklist and the retreat.
#include <catch2/catch.hpp>

#include <vector>

#include "grid_planner/grid_planner.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;
using pegnav::planning::GridPlanner;

namespace {

/// A 20 x 10 m belief, known free but for a wall at x = 10 m from y = 0 to 8 m and an unknown
/// block x in [16, 20], y in [0, 4]; the robot at (2, 2).
struct World {
  OccupancyGrid belief{100, 50, 0.2, {}, Cell::free};
  std::vector<Pose2> trajectory = {{0.5, 2, 0}, {1.0, 2, 0}, {1.5, 2, 0}, {2, 2, 0}};
  World() {
    for (int y = 0; y < 40; ++y) belief.set({50, y}, Cell::occupied);
    for (int y = 0; y < 20; ++y)
      for (int x = 80; x < 100; ++x) belief.set({x, y}, Cell::unknown);
  }
  PlanningContext ctx(Point2 goal = {19, 2}, std::size_t leg = 0) {
    PlanningContext c;
    c.belief = &belief;
    c.robot = {2, 2, 0};
    c.goal = goal;
    c.leg = leg;
    c.goal_tolerance = 1.0;
    c.robot_radius = 0.25;
    c.trajectory = trajectory;
    return c;
  }
  /// Robot node 0 and action nodes at `targets`.
  static PolicyInput input(const std::vector<Point2>& targets) {
    PolicyInput in;
    in.positions = {{2, 2}};
    in.vertices = {no_vertex};
    for (std::size_t i = 0; i < targets.size(); ++i) {
      in.positions.push_back(targets[i]);
      in.vertices.push_back(no_vertex);
      in.action_indices.push_back(static_cast<std::int32_t>(i + 1));
    }
    in.features =
        FeatureMatrix::Zero(static_cast<Eigen::Index>(in.positions.size()), feature::count);
    in.robot_index = 0;
    return in;
  }
};

double length(const std::vector<Point2>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += distance(p[i - 1], p[i]);
  return l;
}

}  // namespace

TEST_CASE("grid_planner plans around walls through known free cells only", "[global_planner]") {
  World w;
  GridPlanner planner({});
  auto ctx = w.ctx();
  auto in = World::input({{14, 2}});
  auto plan = planner.plan_to(ctx, in, 0);
  REQUIRE(plan.ok());
  REQUIRE(*plan);
  const auto& pts = (*plan)->points;
  CHECK(distance(pts.front(), Point2{2, 2}) < 1e-9);
  CHECK(distance(pts.back(), Point2{14, 2}) < 1e-9);
  CHECK(length(pts) > 2 * 6.0);  // over the wall's end at y = 8 m, not straight through
  for (std::size_t i = 1; i < pts.size(); ++i)
    CHECK_FALSE(sweep_collides(w.belief, pts[i - 1], pts[i], 0.25, true));

  SECTION("a node next to a wall is reached where the robot's disc fits") {
    auto near_wall = World::input({{10.3, 1.0}});
    auto p = planner.plan_to(ctx, near_wall, 0);
    REQUIRE(p.ok());
    REQUIRE(*p);
    CHECK(distance((*p)->points.back(), Point2{10.3, 1.0}) <= 1.0 + 0.15);
    CHECK_FALSE(disc_collides(w.belief, (*p)->points.back(), 0.25, true));
  }
  SECTION("a robot closer to a wall than its radius starts where its disc fits") {
    auto close = w.ctx();
    close.robot = {9.9, 2, 0};
    REQUIRE(disc_collides(w.belief, close.robot.position(), 0.25, true));
    auto back = World::input({{4, 2}});
    auto p = planner.plan_to(close, back, 0);
    REQUIRE(p.ok());
    REQUIRE(*p);
    CHECK(distance((*p)->points.front(), Point2{9.9, 2}) < 1e-9);
    CHECK(distance((*p)->points[1], Point2{9.9, 2}) <= 0.5 + 0.15);
  }
  SECTION("a node deep in the unknown: no plan, blacklisted, then not offered") {
    auto deep = World::input({{18, 1}, {14, 2}});
    auto p = planner.plan_to(ctx, deep, 0);
    REQUIRE(p.ok());
    CHECK_FALSE(*p);
    REQUIRE(planner.blacklist().size() == 1);
    REQUIRE(planner.filter(ctx, deep).ok());
    CHECK(deep.action_indices == std::vector<std::int32_t>{2});
    // The next leg forgets it.
    auto next = World::input({{18, 1}});
    REQUIRE(planner.filter(w.ctx({19, 2}, 1), next).ok());
    CHECK(next.action_indices.size() == 1);
  }
}

TEST_CASE("grid_planner takes the goal once it is known and reachable", "[global_planner]") {
  World w;
  GridPlanner planner({});
  auto unknown_goal = planner.plan_to_goal(w.ctx({19, 2}));
  REQUIRE(unknown_goal.ok());
  CHECK_FALSE(*unknown_goal);
  auto known = planner.plan_to_goal(w.ctx({18, 7}));
  REQUIRE(known.ok());
  REQUIRE(*known);
  CHECK(distance((*known)->points.back(), Point2{18, 7}) < 1e-9);
  // Walled in: the goal is known free but cannot be reached.
  for (int y = 0; y < 50; ++y) w.belief.set({50, y}, Cell::occupied);
  auto walled = planner.plan_to_goal(w.ctx({18, 7}));
  REQUIRE(walled.ok());
  CHECK_FALSE(*walled);
}

TEST_CASE("grid_planner recovers by blacklisting the waypoint and retracing the trajectory",
          "[global_planner]") {
  World w;
  GridPlanner planner({});
  auto ctx = w.ctx();
  auto in = World::input({{6, 2}});
  REQUIRE(planner.plan_to(ctx, in, 0).ok());
  auto back = planner.recover(ctx);
  REQUIRE(back.ok());
  REQUIRE(*back);
  CHECK((*back)->points.front().x == 2.0);
  CHECK((*back)->points.back().x < 2.0);
  CHECK(length((*back)->points) <= 2.0 + 0.5);
  REQUIRE(planner.blacklist().size() == 1);
  CHECK(distance(planner.blacklist()[0], Point2{6, 2}) < 1e-9);
  ctx.recovering = true;
  auto again = planner.recover(ctx);
  REQUIRE(again.ok());
  CHECK_FALSE(*again);  // already retreating: decide again
  planner.reset();
  CHECK(planner.blacklist().empty());
}
