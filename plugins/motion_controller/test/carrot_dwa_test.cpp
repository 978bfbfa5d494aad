// carrot_dwa: path following, dynamic avoidance, replan clock, stuck detection.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pegnav/core/runtime.hpp"
#include "pegnav/sim/robot.hpp"
#include "carrot_dwa/carrot_dwa.hpp"
#include "test_worlds.hpp"

using namespace pegnav;
using namespace pegnav::control;
using pegnav::control::test::Box;

namespace {

struct Run {
  Pose2 pose{};
  Twist velocity{};  ///< the last applied command
  int steps = 0;
  ControlStatus last = ControlStatus::following;
  bool collided = false;
  double min_disc_gap = 1e9;
  int reverse_commands = 0;
};

/// Closed loop: controller -> integrate_motion -> truth collision check, up to max_steps or
/// until the status is not `following`.
Run drive(CarrotDwa& c, const OccupancyGrid& truth, Pose2 start, int max_steps,
          std::vector<DynamicObstacle> discs = {}, Twist start_velocity = {}) {
  const RobotParams robot{};  // radius 0.25, 1 m/s, 1.5 rad/s, dt 0.1
  Run r;
  r.pose = start;
  Twist vel = start_velocity;
  for (; r.steps < max_steps; ++r.steps) {
    ControlInput in;
    in.pose = r.pose;
    in.velocity = vel;
    in.local_map = &truth;
    in.obstacles = discs;
    in.dt = robot.dt;
    auto out = c.compute(in);
    REQUIRE(out);
    r.last = out->status;
    if (out->status == ControlStatus::arrived || out->status == ControlStatus::stuck) break;
    if (out->status == ControlStatus::replan) break;
    vel = out->command;
    if (vel.v < 0.0) ++r.reverse_commands;
    r.pose = integrate_motion(robot, r.pose, vel);
    for (auto& d : discs) {
      d.position = d.position + robot.dt * d.velocity;
      r.min_disc_gap = std::min(r.min_disc_gap,
                                distance(d.position, r.pose.position()) - d.radius - robot.radius);
    }
    if (disc_collides(truth, r.pose.position(), robot.radius)) r.collided = true;
  }
  r.velocity = vel;
  return r;
}

CarrotDwa::Params no_replan() {
  CarrotDwa::Params p;
  p.replan_steps = 0;
  return p;
}

}  // namespace

TEST_CASE("carrot_dwa models the motion-controller concept", "[control][carrot_dwa]") {
  STATIC_REQUIRE(MotionController<CarrotDwa>);
  STATIC_REQUIRE((CarrotDwa::capabilities & capability::kinematic_mode) != 0);
  STATIC_REQUIRE((CarrotDwa::capabilities & capability::dynamic_obstacles) != 0);
}

TEST_CASE("carrot_dwa follows an L-shaped corridor without touching the walls",
          "[control][carrot_dwa]") {
  const double width = GENERATE(2.0, 1.2);
  INFO("corridor width " << width);
  // Horizontal leg along y = 2, then up along x = 8.
  const double h = width / 2.0;
  const auto truth = control::test::carve(
      12, 12, 0.1, {Box{1, 2 - h, 8 + h, 2 + h}, Box{8 - h, 2 - h, 8 + h, 10}});
  CarrotDwa c(no_replan());
  const std::vector<Point2> path = {{2, 2}, {8, 2}, {8, 9}};
  REQUIRE(c.set_path(path));
  const Run r = drive(c, truth, {2, 2, 0}, 600);
  CHECK_FALSE(r.collided);
  CHECK(r.last == ControlStatus::arrived);
  CHECK(distance(r.pose.position(), {8, 9}) <= 0.3);
  // 13 m of path at up to 1 m/s: a working tracker needs well under twice that.
  CHECK(r.steps < 260);
}

TEST_CASE("carrot_dwa starts facing away from the path and still arrives",
          "[control][carrot_dwa]") {
  const auto truth = control::test::carve(10, 6, 0.2, {Box{0.5, 0.5, 9.5, 5.5}});
  CarrotDwa c(no_replan());
  const std::vector<Point2> path = {{2, 3}, {8, 3}};
  REQUIRE(c.set_path(path));
  const Run r = drive(c, truth, {2, 3, 3.0}, 400);
  CHECK_FALSE(r.collided);
  CHECK(r.last == ControlStatus::arrived);
}

TEST_CASE("carrot_dwa avoids a disc crossing its path", "[control][carrot_dwa]") {
  const double dir = GENERATE(1.0, -1.0);  // the disc comes from below / from above
  INFO("disc direction " << dir);
  const auto truth = control::test::carve(16, 10, 0.2, {Box{0.4, 0.4, 15.6, 9.6}});
  const std::vector<Point2> path = {{2, 5}, {14, 5}};
  // Timed so that a robot driving straight at 1 m/s meets the disc near x = 7.
  DynamicObstacle disc;
  disc.radius = 0.3;
  disc.position = {7.0, 5.0 - dir * 3.0};
  disc.velocity = {0.0, dir * 0.6};

  // The scenario is a real threat: driving straight at full speed collides.
  {
    const RobotParams robot{};
    Pose2 pose{2, 5, 0};
    DynamicObstacle d = disc;
    double gap = 1e9;
    for (int k = 0; k < 120; ++k) {
      pose = integrate_motion(robot, pose, {1.0, 0.0});
      d.position = d.position + robot.dt * d.velocity;
      gap = std::min(gap, distance(pose.position(), d.position) - d.radius - robot.radius);
    }
    REQUIRE(gap < 0.0);
  }

  CarrotDwa c(no_replan());
  REQUIRE(c.set_path(path));
  const Run r = drive(c, truth, {2, 5, 0}, 500, {disc});
  CHECK_FALSE(r.collided);
  CHECK(r.min_disc_gap >= 0.0);
  CHECK(r.last == ControlStatus::arrived);
}

TEST_CASE("carrot_dwa reports replan after replan_steps, never with 0",
          "[control][carrot_dwa]") {
  const auto truth = control::test::carve(30, 6, 0.2, {Box{0.4, 0.4, 29.6, 5.6}});
  const std::vector<Point2> path = {{2, 3}, {28, 3}};
  SECTION("replan_steps = 10") {
    CarrotDwa::Params p;
    p.replan_steps = 10;
    CarrotDwa c(p);
    REQUIRE(c.set_path(path));
    const Run r = drive(c, truth, {2, 3, 0}, 100);
    CHECK(r.last == ControlStatus::replan);
    CHECK(r.steps == 9);  // the 10th compute() says replan
    // A new path restarts the clock.
    REQUIRE(c.set_path(path));
    const Run r2 = drive(c, truth, r.pose, 100);
    CHECK(r2.last == ControlStatus::replan);
    CHECK(r2.steps == 9);
  }
  SECTION("replan_steps = 0") {
    CarrotDwa c(no_replan());
    REQUIRE(c.set_path(path));
    const Run r = drive(c, truth, {2, 3, 0}, 200);
    CHECK(r.last != ControlStatus::replan);
    CHECK(r.steps == 200);  // still following the 26 m path after 20 s
  }
}

TEST_CASE("carrot_dwa detects a dead end, recovers a bounded number of times, then stuck",
          "[control][carrot_dwa]") {
  // The path runs straight through a wall that closes the corridor.
  auto truth = control::test::carve(14, 5, 0.2, {Box{0.4, 0.4, 13.6, 4.6}});
  control::test::paint(truth, Box{6.0, 0.0, 6.6, 5.0}, Cell::occupied);
  const std::vector<Point2> path = {{2, 2.5}, {12, 2.5}};
  CarrotDwa::Params p = no_replan();
  // Driving the 3.5 m to the wall (<= 100 steps, it slows down near it), then at most one
  // window that still saw progress, max_recoveries failed windows each followed by a
  // recovery, and the final failed window.
  const int bound =
      100 + p.stuck_window * (p.max_recoveries + 2) + p.max_recoveries * (p.recovery_steps + 1);

  SECTION("one path") {
    CarrotDwa c(p);
    REQUIRE(c.set_path(path));
    const Run r = drive(c, truth, {2, 2.5, 0}, 2000);
    CHECK(r.last == ControlStatus::stuck);
    CHECK(r.steps <= bound);
    CHECK_FALSE(r.collided);
    CHECK(c.recoveries() == p.max_recoveries);
    CHECK(r.reverse_commands > 0);  // the recovery backed off
    // Stuck is sticky until a path to another waypoint is set.
    ControlInput in;
    in.pose = r.pose;
    in.local_map = &truth;
    auto again = c.compute(in);
    REQUIRE(again);
    CHECK(again->status == ControlStatus::stuck);
    CHECK(again->command.v == 0.0);
    const std::vector<Point2> other = {{r.pose.x, r.pose.y}, {3, 2.5}};
    REQUIRE(c.set_path(other));
    auto fresh = c.compute(in);
    REQUIRE(fresh);
    CHECK(fresh->status != ControlStatus::stuck);
  }

  SECTION("replanned every 10 steps towards the same waypoint") {
    p.replan_steps = 10;
    CarrotDwa c(p);
    REQUIRE(c.set_path(path));
    Pose2 pose{2, 2.5, 0};
    Twist velocity{};
    int total = 0;
    ControlStatus last = ControlStatus::following;
    while (total < 2000) {
      const Run r = drive(c, truth, pose, 2000, {}, velocity);
      total += r.steps + 1;
      pose = r.pose;
      velocity = r.velocity;
      last = r.last;
      CHECK_FALSE(r.collided);
      if (last != ControlStatus::replan) break;
      const std::vector<Point2> again = {{pose.x, pose.y}, {12, 2.5}};
      REQUIRE(c.set_path(again));
    }
    CHECK(last == ControlStatus::stuck);
    CHECK(total <= bound + 10);
  }
}

TEST_CASE("carrot_dwa refuses bad input with a message", "[control][carrot_dwa]") {
  CarrotDwa c(CarrotDwa::Params{});
  const OccupancyGrid map(10, 10, 0.2, {}, Cell::free);
  ControlInput in;
  in.local_map = &map;
  auto before = c.compute(in);
  REQUIRE_FALSE(before);
  CHECK_THAT(before.error().message, Catch::Contains("before set_path"));
  CHECK_FALSE(c.set_path(std::vector<Point2>{}));
  CHECK_FALSE(c.set_path(std::vector<Point2>{{0, 0}, {std::nan(""), 1}}));
  REQUIRE(c.set_path(std::vector<Point2>{{1, 1}, {1.5, 1}}));
  in.local_map = nullptr;
  CHECK_FALSE(c.compute(in));
  in.local_map = &map;
  in.dt = 0.0;
  CHECK_FALSE(c.compute(in));
  in.dt = 0.1;
  in.pose.x = std::nan("");
  CHECK_FALSE(c.compute(in));
}

TEST_CASE("carrot_dwa params are range-checked by name", "[control][carrot_dwa]") {
  ParamBlock b;
  b.path = "navigator.motion_controller";
  b.values["lookahead"] = ParamValue{"-1", "nav.yaml", 7};
  auto r = parse_params<CarrotDwa::Params>(b);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("nav.yaml:7") && Catch::Contains("lookahead"));
  b.values.clear();
  b.values["replan_steps"] = ParamValue{"0", "nav.yaml", 8};
  auto ok_r = parse_params<CarrotDwa::Params>(b);
  REQUIRE(ok_r);
  CHECK(ok_r->replan_steps == 0);
}
