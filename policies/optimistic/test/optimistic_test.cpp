// optimistic: the free-space assumption beats straight-line greed around a known wall.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "nearest_to_goal/nearest_to_goal.hpp"
#include "optimistic/optimistic.hpp"
#include "wall_world.hpp"

using namespace pegnav;
using namespace pegnav::policies;
using pegnav::policies::test::WallWorld;

TEST_CASE("optimistic prefers the frontier whose optimistic path is shorter",
          "[control][optimistic]") {
  WallWorld w;
  const PolicyContext ctx{&w.state, nullptr};
  // The greedy Euclidean baseline falls for the wall...
  NearestToGoal greedy(NearestToGoal::Params{});
  auto g = greedy.select(w.in, ctx);
  REQUIRE(g);
  CHECK(*g == 0);
  // ...the free-space assumption routes A around the wall's end and picks B.
  Optimistic opt(Optimistic::Params{});
  auto o = opt.select(w.in, ctx);
  REQUIRE(o);
  CHECK(*o == 1);
}

TEST_CASE("optimistic with an unknown_weight prefers routes through known free space",
          "[control][optimistic]") {
  // Known free everywhere but an unknown block x in [10, 20], y in [5, 15]. Robot (5, 10),
  // goal (25, 18.5). Frontier A (9.8, 10) faces the block: its straight line to the goal
  // (17.4 m, about 10 m of it in the block) is the shorter total. Frontier B (9.8, 16), beside
  // the block, has a known straight route (15.4 m) and the longer total (the unknown metres
  // of both routes: modules/geodesic/test).
  test::TwoFrontiers t;
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::free};
  for (int y = 0; y < belief.height(); ++y)
    for (int x = 0; x < belief.width(); ++x) {
      const Point2 c = belief.center({x, y});
      if (c.x > 10.0 && c.x < 20.0 && c.y > 5.0 && c.y < 15.0) belief.set({x, y}, Cell::unknown);
    }
  t.build(&belief, {5, 10}, {9.8, 10}, {9.8, 16}, {25, 18.5});
  const PolicyContext ctx{&t.state, nullptr};

  Optimistic plain(Optimistic::Params{});
  auto o = plain.select(t.in, ctx);
  REQUIRE(o);
  CHECK(*o == 0);  // the free-space assumption takes the straight line
  Optimistic::Params p;
  p.unknown_weight = 1.0;
  Optimistic careful(p);
  auto c = careful.select(t.in, ctx);
  REQUIRE(c);
  CHECK(*c == 1);  // A's 10 m of assumed-free route cost more than B's 1 m longer total
}

TEST_CASE("optimistic uses the roadmap distance, not the straight line, to reach a node",
          "[control][optimistic]") {
  // Open belief: both frontiers are equally far from the goal in free space, but A is
  // reached from the robot only through a long detour on the roadmap.
  OccupancyGrid belief(100, 100, 0.2, {}, Cell::free);
  Roadmap g;
  const auto r = add_node(g, {10, 5}, NodeCategory::robot);
  const auto detour = add_node(g, {10, 18}, NodeCategory::known);
  const auto a = add_node(g, {8, 10}, NodeCategory::frontier);
  const auto b = add_node(g, {12, 10}, NodeCategory::frontier);
  connect(g, r, detour);
  connect(g, detour, a);
  connect(g, r, b);
  NavState s;
  s.roadmap = &g;
  s.belief = &belief;
  s.robot = {10, 5, 0};
  s.robot_vertex = r;
  s.goal = {10, 15};
  PolicyInput in;
  in.positions = {{10, 5}, {8, 10}, {12, 10}};
  in.vertices = {r, a, b};
  in.features = FeatureMatrix::Zero(3, feature::count);
  in.robot_index = 0;
  in.action_indices = {1, 2};
  Optimistic opt(Optimistic::Params{});
  auto pick = opt.select(in, PolicyContext{&s, nullptr});
  REQUIRE(pick);
  CHECK(*pick == 1);
}

TEST_CASE("optimistic refuses a state without a belief", "[control][optimistic]") {
  WallWorld w;
  w.state.belief = nullptr;
  Optimistic opt(Optimistic::Params{});
  auto r = opt.select(w.in, PolicyContext{&w.state, nullptr});
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_input);
  CHECK_THAT(r.error().message, Catch::Contains("belief"));
}

TEST_CASE("optimistic falls back to straight lines when the goal is walled off",
          "[control][optimistic]") {
  WallWorld w;
  // Enclose the goal in known walls: no optimistic route exists at all.
  for (int y = 0; y < w.belief.height(); ++y)
    for (int x = 0; x < w.belief.width(); ++x) {
      const Point2 c = w.belief.center({x, y});
      const double d = distance(c, {25, 10});
      if (d > 1.0 && d < 1.6) w.belief.set({x, y}, Cell::occupied);
    }
  Optimistic opt(Optimistic::Params{});
  auto r = opt.select(w.in, PolicyContext{&w.state, nullptr});
  REQUIRE(r);
  CHECK(*r == 0);  // the Euclidean-best node, like nearest_to_goal
}
