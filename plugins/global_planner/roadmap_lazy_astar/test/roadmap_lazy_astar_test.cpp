// roadmap_lazy_astar: lazy A*, the goal rule, the blacklist, the stuck-edge removal and the
// retreat, on hand-built roadmaps.
#include <catch2/catch.hpp>

#include <vector>

#include "roadmap_lazy_astar/roadmap_lazy_astar.hpp"

using namespace pegnav;
using pegnav::planning::RoadmapLazyAstar;

namespace {

struct Editor final : RoadmapEditor {
  Roadmap* g = nullptr;
  int removed = 0;
  bool remove_edge(RoadmapVertex a, RoadmapVertex b) noexcept override {
    if (!boost::edge(a, b, *g).second) return false;
    boost::remove_edge(a, b, *g);
    ++removed;
    return true;
  }
};

/// A chain robot(0) - 1 - 2 - 3 along y = 5 in a free 20 x 10 m belief, plus an island node 4.
struct Chain {
  Roadmap g;
  OccupancyGrid belief{100, 50, 0.2, {}, Cell::free};
  Editor editor;
  std::vector<Pose2> trajectory = {{1, 5, 0}, {2, 5, 0}, {3, 5, 0}, {4, 5, 0}};
  Chain() {
    for (double x : {4.0, 7.0, 10.0, 13.0}) add_node(g, {x, 5}, NodeCategory::known);
    add_node(g, {16, 8}, NodeCategory::frontier);
    connect(g, 0, 1);
    connect(g, 1, 2);
    connect(g, 2, 3);
    editor.g = &g;
  }
  PlanningContext ctx(Point2 goal = {19, 9}) {
    PlanningContext c;
    c.roadmap = &g;
    c.editor = &editor;
    c.belief = &belief;
    c.robot = {4, 5, 0};
    c.robot_vertex = 0;
    c.goal = goal;
    c.goal_tolerance = 1.0;
    c.robot_radius = 0.25;
    c.sensor_range = 16.0;
    c.trajectory = trajectory;
    return c;
  }
  PolicyInput input() const {
    PolicyInput in;
    in.positions = {{4, 5}, {13, 5}, {16, 8}};
    in.vertices = {0, 3, 4};
    in.features = FeatureMatrix::Zero(3, feature::count);
    in.edges = {{0, 1}, {0, 2}};
    in.robot_index = 0;
    in.action_indices = {1, 2};
    return in;
  }
};

}  // namespace

TEST_CASE("roadmap_lazy_astar models the global-planner concept", "[planner]") {
  STATIC_REQUIRE(GlobalPlanner<RoadmapLazyAstar>);
  STATIC_REQUIRE((RoadmapLazyAstar::capabilities & capability::roadmap_actions) != 0);
}

TEST_CASE("roadmap_lazy_astar plans along the roadmap and drops an edge a later wall blocks",
          "[planner]") {
  Chain w;
  RoadmapLazyAstar p({});
  auto in = w.input();
  auto ctx = w.ctx();
  auto plan = p.plan_to(ctx, in, 0);
  REQUIRE(plan);
  REQUIRE(plan->has_value());
  CHECK((*plan)->points == std::vector<Point2>{{4, 5}, {7, 5}, {10, 5}, {13, 5}});

  // A wall across the edge 2-3 seen after it was laid: the edge goes, no path remains, the
  // waypoint is blacklisted and not offered again.
  w.belief.set(w.belief.to_cell({11.5, 5}), Cell::occupied);
  ctx = w.ctx();
  plan = p.plan_to(ctx, in, 0);
  REQUIRE(plan);
  CHECK_FALSE(plan->has_value());
  CHECK(w.editor.removed == 1);
  CHECK_FALSE(boost::edge(2, 3, w.g).second);
  REQUIRE(p.blacklist().size() == 1);
  auto again = w.input();
  REQUIRE(p.filter(ctx, again));
  CHECK(again.action_indices.empty());  // node 3 is blacklisted, node 4 is an island
}

TEST_CASE("roadmap_lazy_astar does not offer nodes outside the robot's component", "[planner]") {
  Chain w;
  RoadmapLazyAstar p({});
  auto in = w.input();
  auto ctx = w.ctx();
  REQUIRE(p.filter(ctx, in));
  CHECK(in.action_indices == std::vector<std::int32_t>{1});
}

TEST_CASE("roadmap_lazy_astar takes the goal once it is seen and reachable", "[planner]") {
  Chain w;
  RoadmapLazyAstar p({});
  auto ctx = w.ctx({14, 5});
  auto direct = p.plan_to_goal(ctx);
  REQUIRE(direct);
  REQUIRE(direct->has_value());
  CHECK((*direct)->points.back() == Point2{14, 5});

  // An unknown goal is not taken.
  w.belief.set(w.belief.to_cell({14, 5}), Cell::unknown);
  direct = p.plan_to_goal(w.ctx({14, 5}));
  REQUIRE(direct);
  // The goal cell is unknown, but approach points within the tolerance are free.
  REQUIRE(direct->has_value());
  CHECK(distance((*direct)->points.back(), Point2{14, 5}) <= 0.5 + 1e-9);
  CHECK(distance((*direct)->points.back(), Point2{14, 5}) > 0.0);
}

TEST_CASE("roadmap_lazy_astar recovers: drops the stuck edge, blacklists, retreats",
          "[planner]") {
  Chain w;
  RoadmapLazyAstar p({});
  auto in = w.input();
  auto ctx = w.ctx();
  REQUIRE(p.plan_to(ctx, in, 0));
  ctx.robot = {6.8, 5.1, 0};  // stuck on the edge 0-1, near node 1
  auto back = p.recover(ctx);
  REQUIRE(back);
  REQUIRE(back->has_value());
  // The nearest route edge (0-1) is gone, the waypoint is blacklisted.
  CHECK_FALSE(boost::edge(0, 1, w.g).second);
  CHECK(boost::edge(1, 2, w.g).second);
  REQUIRE(p.blacklist().size() == 1);
  CHECK(p.blacklist()[0] == Point2{13, 5});
  // The retreat starts at the robot and retraces the trajectory for about 2 m.
  const auto& pts = (*back)->points;
  CHECK(pts.front() == Point2{6.8, 5.1});
  CHECK(pts.size() >= 2);
  CHECK(pts[1] == Point2{4, 5});

  // Stuck again while retreating: no second retreat and no further edge removal.
  ctx.recovering = true;
  const auto edges = boost::num_edges(w.g);
  back = p.recover(ctx);
  REQUIRE(back);
  CHECK_FALSE(back->has_value());
  CHECK(boost::num_edges(w.g) == edges);

  // The blacklist empties when the task moves on to its next goal.
  ctx.leg = 1;
  auto fresh = w.input();
  REQUIRE(p.filter(ctx, fresh));
  CHECK(p.blacklist().empty());
}

TEST_CASE("roadmap_lazy_astar lets the policy lead after getting stuck on the way to the goal",
          "[planner]") {
  Chain w;
  RoadmapLazyAstar::Params params;
  params.goal_rule_delay = 3;
  RoadmapLazyAstar p(params);
  auto ctx = w.ctx({10, 6});
  REQUIRE(p.plan_to_goal(ctx)->has_value());
  ctx.decision = 5;
  ctx.recovering = true;  // keeps the route's edges: only the goal rule is under test
  REQUIRE(p.recover(ctx));
  ctx.recovering = false;
  for (std::uint64_t d = 5; d < 8; ++d) {
    ctx.decision = d;
    CHECK_FALSE(p.plan_to_goal(ctx)->has_value());
  }
  ctx.decision = 8;
  CHECK(p.plan_to_goal(ctx)->has_value());
}
