// waypoint: fixed-length steps along the polyline, corners, arrival, replan clock, stuck.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "pegnav/sim/robot.hpp"
#include "test_worlds.hpp"
#include "waypoint/waypoint.hpp"

using namespace pegnav;
using namespace pegnav::control;
using pegnav::control::test::Box;

namespace {

struct Steps {
  std::vector<Pose2> poses;  // start first
  ControlStatus last = ControlStatus::following;
};

Steps walk(Waypoint& c, const OccupancyGrid& map, Pose2 start, int max_steps,
           bool stop_on_replan = true, double radius = 0.25) {
  Steps s;
  s.poses.push_back(start);
  for (int k = 0; k < max_steps; ++k) {
    ControlInput in;
    in.pose = s.poses.back();
    in.local_map = &map;
    in.robot_radius = radius;
    auto out = c.compute(in);
    REQUIRE(out);
    REQUIRE(out->next_pose.has_value());
    s.last = out->status;
    if (out->status == ControlStatus::arrived || out->status == ControlStatus::stuck) {
      CHECK(*out->next_pose == in.pose);  // no motion
      break;
    }
    s.poses.push_back(*out->next_pose);
    if (stop_on_replan && out->status == ControlStatus::replan) break;
  }
  return s;
}

Waypoint::Params params(double step, int replan_steps = 0) {
  Waypoint::Params p;
  p.step = step;
  p.replan_steps = replan_steps;
  return p;
}

}  // namespace

TEST_CASE("waypoint models the motion-controller concept", "[control][waypoint]") {
  STATIC_REQUIRE(MotionController<Waypoint>);
  STATIC_REQUIRE((Waypoint::capabilities & capability::waypoint_mode) != 0);
}

TEST_CASE("waypoint takes steps of the fixed length and stops at the end", "[control][waypoint]") {
  const OccupancyGrid map(40, 20, 0.2, {}, Cell::free);
  Waypoint c(params(0.5));
  const std::vector<Point2> path = {{1, 2}, {4.2, 2}};  // 3.2 m: six full steps and 0.2 m
  REQUIRE(c.set_path(path));
  const Steps s = walk(c, map, {1, 2, 1.0}, 50);
  CHECK(s.last == ControlStatus::arrived);
  REQUIRE(s.poses.size() == 8);  // start + 7 steps
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    const double len = distance(s.poses[i - 1].position(), s.poses[i].position());
    CHECK(len == Approx(i + 1 < s.poses.size() ? 0.5 : 0.2).margin(1e-9));
    CHECK(s.poses[i].theta == Approx(0.0).margin(1e-12));  // heading = motion direction
  }
  CHECK(s.poses.back().x == Approx(4.2).margin(1e-12));
  CHECK(s.poses.back().y == Approx(2.0).margin(1e-12));
}

TEST_CASE("waypoint follows an L-shaped path in a corridor with arc-length steps",
          "[control][waypoint]") {
  const auto map = control::test::carve(10, 10, 0.1, {Box{0.5, 1, 6, 3}, Box{4, 1, 6, 9}});
  Waypoint c(params(0.5));
  const std::vector<Point2> path = {{1.2, 2}, {5, 2}, {5, 8}};  // 9.8 m
  REQUIRE(c.set_path(path));
  const Steps s = walk(c, map, {1.2, 2, 0}, 100);
  CHECK(s.last == ControlStatus::arrived);
  REQUIRE(s.poses.size() == 21);  // 19 steps of 0.5 m and one of 0.3 m
  auto arc = [](Point2 p) { return p.y > 2.0 + 1e-9 ? 3.8 + (p.y - 2.0) : p.x - 1.2; };
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    const Point2 a = s.poses[i - 1].position(), b = s.poses[i].position();
    CHECK_FALSE(sweep_collides(map, a, b, 0.25));
    CHECK(arc(b) - arc(a) == Approx(i + 1 < s.poses.size() ? 0.5 : 0.3).margin(1e-9));
    // Every pose lies on the polyline.
    CHECK((std::abs(b.y - 2.0) < 1e-9 || std::abs(b.x - 5.0) < 1e-9));
  }
}

TEST_CASE("waypoint stops at a vertex rather than cutting a corner through an obstacle",
          "[control][waypoint]") {
  OccupancyGrid map(60, 60, 0.1, {}, Cell::free);
  map.set({28, 11}, Cell::occupied);  // [2.8, 2.9] x [1.1, 1.2]: inside the corner's chord
  // A thin robot (2 cm): the legs clear the cell by 10 cm, the corner's chord crosses it.
  Waypoint c(params(0.5, 0));
  const std::vector<Point2> path = {{1, 1}, {3, 1}, {3, 3}};
  REQUIRE(c.set_path(path));
  const Steps s = walk(c, map, {2.75, 1, 0}, 3, false, 0.02);
  REQUIRE(s.poses.size() == 4);
  CHECK(s.poses[1].x == Approx(3.0));  // stopped on the vertex (0.25 m)
  CHECK(s.poses[1].y == Approx(1.0));
  CHECK(s.poses[2].x == Approx(3.0));  // then a full step up the second leg
  CHECK(s.poses[2].y == Approx(1.5));
  CHECK(s.poses[2].theta == Approx(std::atan2(1.0, 0.0)));

  // Without the obstacle the same step rounds the corner (0.5 m of arc).
  OccupancyGrid open(60, 60, 0.1, {}, Cell::free);
  Waypoint c2(params(0.5, 0));
  REQUIRE(c2.set_path(path));
  const Steps s2 = walk(c2, open, {2.75, 1, 0}, 1, false, 0.02);
  REQUIRE(s2.poses.size() == 2);
  CHECK(s2.poses[1].x == Approx(3.0));
  CHECK(s2.poses[1].y == Approx(1.25));
}

TEST_CASE("waypoint is stuck when the next step would collide", "[control][waypoint]") {
  OccupancyGrid map(50, 20, 0.2, {}, Cell::free);
  for (int y = 0; y < 20; ++y) map.set({20, y}, Cell::occupied);  // wall at x in [4, 4.2]
  Waypoint c(params(0.5));
  const std::vector<Point2> path = {{1, 2}, {8, 2}};
  REQUIRE(c.set_path(path));
  const Steps s = walk(c, map, {1, 2, 0}, 50);
  CHECK(s.last == ControlStatus::stuck);
  // Stopped with the disc clear of the wall: x + 0.25 <= 4.
  CHECK(s.poses.back().x + 0.25 <= 4.0 + 1e-9);
  CHECK(s.poses.back().x >= 3.0);
  // Unknown cells do not block.
  OccupancyGrid fog(50, 20, 0.2, {}, Cell::unknown);
  Waypoint c2(params(0.5));
  REQUIRE(c2.set_path(path));
  CHECK(walk(c2, fog, {1, 2, 0}, 50).last == ControlStatus::arrived);
}

TEST_CASE("waypoint reports replan after replan_steps, never with 0", "[control][waypoint]") {
  const OccupancyGrid map(200, 20, 0.2, {}, Cell::free);
  const std::vector<Point2> path = {{1, 2}, {39, 2}};
  Waypoint c(params(0.5, 10));
  REQUIRE(c.set_path(path));
  const Steps s = walk(c, map, {1, 2, 0}, 100);
  CHECK(s.last == ControlStatus::replan);
  CHECK(s.poses.size() == 11);  // the 10th step carries the replan status
  REQUIRE(c.set_path(path));    // restarts the clock
  CHECK(walk(c, map, s.poses.back(), 100).poses.size() == 11);

  Waypoint never(params(0.5, 0));
  REQUIRE(never.set_path(path));
  const Steps all = walk(never, map, {1, 2, 0}, 200);
  CHECK(all.last == ControlStatus::arrived);
  CHECK(all.poses.size() == 77);  // 76 steps of 0.5 m, no replan on the way
}

TEST_CASE("waypoint handles a robot off the path and a one-point path", "[control][waypoint]") {
  const OccupancyGrid map(50, 50, 0.2, {}, Cell::free);
  Waypoint c(params(0.5));
  const std::vector<Point2> single = {{5, 5}};
  REQUIRE(c.set_path(single));
  const Steps s = walk(c, map, {2, 5, 0}, 20);
  CHECK(s.last == ControlStatus::arrived);
  CHECK(s.poses.size() == 7);  // 3 m in steps of at most 0.5 m
  for (std::size_t i = 1; i < s.poses.size(); ++i)
    CHECK(distance(s.poses[i - 1].position(), s.poses[i].position()) <= 0.5 + 1e-9);
  CHECK_FALSE(c.set_path(std::vector<Point2>{}));
  ControlInput in;
  Waypoint fresh(params(0.5));
  in.local_map = &map;
  CHECK_FALSE(fresh.compute(in));  // before set_path
}
