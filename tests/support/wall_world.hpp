#pragma once
// A belief with a known wall between robot and goal, shared by the tests of the optimistic and
// oracle policies and of the learned policy's planner inputs.
#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/roadmap.hpp"

namespace pegnav::policies::test {

/// Robot, two frontiers A and B each one roadmap edge away, a goal: the policy input and the
/// navigation state over `belief`. A is action 0, B action 1.
struct TwoFrontiers {
  Roadmap roadmap;
  NavState state;
  PolicyInput in;
  void build(const OccupancyGrid* belief, Point2 robot, Point2 a, Point2 b, Point2 goal) {
    const auto r = add_node(roadmap, robot, NodeCategory::robot);
    const auto va = add_node(roadmap, a, NodeCategory::frontier);
    const auto vb = add_node(roadmap, b, NodeCategory::frontier);
    connect(roadmap, r, va);
    connect(roadmap, r, vb);
    state.roadmap = &roadmap;
    state.belief = belief;
    state.robot = {robot.x, robot.y, 0};
    state.robot_vertex = r;
    state.goal = goal;
    in.positions = {robot, a, b};
    in.vertices = {r, va, vb};
    in.features = FeatureMatrix::Zero(3, feature::count);
    in.edges = {{0, 1}, {0, 2}};
    in.robot_index = 0;
    in.action_indices = {1, 2};
  }
};

/// Belief 30 x 20 m at 0.2 m: known free left of a known wall at x in [15, 15.4] that spans
/// y in [0, 17]; everything right of it unknown. Robot (5, 10), goal (25, 10).
/// Frontier A (13, 10) faces the wall (Euclidean-best); frontier B (13, 18.5) faces the gap.
struct WallWorld : TwoFrontiers {
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::unknown};
  WallWorld() {
    for (int y = 0; y < belief.height(); ++y)
      for (int x = 0; x < belief.width(); ++x) {
        const Point2 c = belief.center({x, y});
        if (c.x < 15.0) belief.set({x, y}, Cell::free);
        if (c.x > 15.0 && c.x < 15.4 && c.y < 17.0) belief.set({x, y}, Cell::occupied);
      }
    build(&belief, {5, 10}, {13, 10}, {13, 18.5}, {25, 10});
  }
};

}  // namespace pegnav::policies::test
