// The Navigator driven step by step from the test's own loop, as a robot would drive it: its own
// LiDAR scans (the simulator's sensor on a generated map), its own pose integration, no
// run_episode. It must reach the goal exactly as `pegnav eval` does, and refuse bad input.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/nav/simulated_scan.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;

namespace {

const Registry& registry() { return testing::built_plugins(); }

Pipeline pipeline(const std::string& policy, const std::string& fidelity,
                  const std::vector<std::string>& extra = {}) {
  const std::string text = "navigator:\n  fidelity: " + fidelity +
                           "\n  graph_extractor: {plugin: path_extended}\n"
                           "  frontier_policy: {plugin: " + policy + "}\n"
                           "  motion_controller: {plugin: " +
                           (fidelity == "waypoint" ? "waypoint" : "carrot_dwa") + "}\n";
  auto cfg = parse_navigator_config(text, policy + ".yaml", extra);
  REQUIRE(cfg);
  ComposeOptions o;
  o.require_map_source = false;
  auto p = compose(*cfg, registry(), o);
  if (!p) FAIL(p.error().message);
  return std::move(*p);
}

struct Outcome {
  NavigationState state = NavigationState::driving;
  std::string reason;
  double travelled = 0.0;
  std::uint64_t steps = 0;
};

/// The robot's side: a LiDAR on the ground truth, a differential drive, a bumper.
Outcome drive(Navigator& nav, const Scenario& s, std::uint64_t seed) {
  const NavigatorParams& n = nav.params();
  Lidar lidar(LidarParams{n.lidar_range, n.lidar_resolution_deg, n.lidar_noise});
  const RobotParams robot{n.robot_radius, n.max_speed, n.max_turn_rate, n.control_period};
  std::mt19937_64 noise(seed);
  REQUIRE(nav.reset(s.start, s.goals, extent_of(s.ground_truth), seed));
  Pose2 pose = s.start;
  std::vector<float> ranges;
  bool bumped = false;
  Outcome out;
  for (double t = 0.0;; ++out.steps) {
    const Scan scan = lidar.scan(s.ground_truth, pose, {}, noise);
    Observation obs;
    obs.pose = pose;
    obs.stamp = t;
    obs.scan = simulated_laser_scan(scan, n.lidar_range, ranges);  // ROS: +inf for "no return"
    obs.bumped = std::exchange(bumped, false);
    auto cmd = nav.step(obs);
    REQUIRE(cmd);
    if (cmd->state != NavigationState::driving) {
      out.state = cmd->state;
      out.reason = cmd->reason;
      return out;
    }
    const Pose2 next = cmd->next_pose ? *cmd->next_pose : integrate_motion(robot, pose, cmd->twist);
    if (sweep_collides(s.ground_truth, pose.position(), next.position(), n.robot_radius)) {
      bumped = true;  // stays put
      pose.theta = next.theta;
    } else {
      out.travelled += distance(pose.position(), next.position());
      pose = next;
    }
    t += cmd->duration;
  }
}

}  // namespace

TEST_CASE("a user's own loop drives the Navigator to the goal on every level, as eval does",
          "[nav][navigator]") {
  for (const std::string fidelity : {"waypoint", "kinematic"}) {
    for (const auto level : {Difficulty::easy, Difficulty::medium,
                             Difficulty::complex}) {
      for (std::uint64_t seed : {1, 2}) {
        auto s = generate_dungeon(level, seed);
        REQUIRE(s);
        INFO(fidelity << " " << s->map_id);
        Pipeline p = pipeline("utility", fidelity);
        Navigator nav(p, NavigatorOptions{&*s});
        const Outcome mine = drive(nav, *s, seed);
        INFO(mine.reason);
        CHECK(mine.state == NavigationState::reached);
        // The simulator's episode drives the same Navigator: the same path to the last bit
        // (no crowd, no noise: both loops see the same scans).
        const EpisodeResult eval = run_episode(p, *s, seed);
        CHECK(eval.success);
        CHECK(eval.steps == mine.steps);
        CHECK(eval.path_length_m == Approx(mine.travelled).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("the Navigator visits several goals in order", "[nav][navigator]") {
  auto s = generate_dungeon(Difficulty::easy, 4);
  REQUIRE(s);
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  Navigator nav(p);
  Scenario two = *s;
  two.goals = {s->goals[0], s->start.position()};  // there and back
  const Outcome out = drive(nav, two, 4);
  CHECK(out.state == NavigationState::reached);
  CHECK(nav.stats().decisions > 0);
}

TEST_CASE("the Navigator refuses bad input with a message naming it", "[nav][navigator]") {
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  Navigator nav(p);
  const GridExtent e{0, 0, 20, 10, 0.1};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Observation obs;
  obs.pose = {2, 2, 0};

  auto early = nav.step(obs);  // before reset
  REQUIRE_FALSE(early);
  CHECK_THAT(early.error().message, Catch::Contains("reset"));

  CHECK_THAT(nav.reset({2, 2, 0}, {}, e).error().message, Catch::Contains("goals"));
  CHECK_THAT(nav.reset({nan, 2, 0}, {{5, 5}}, e).error().message, Catch::Contains("start"));
  CHECK_THAT(nav.reset({25, 2, 0}, {{5, 5}}, e).error().message,
             Catch::Contains("start") && Catch::Contains("outside"));
  CHECK_THAT(nav.reset({2, 2, 0}, {{5, 50}}, e).error().message, Catch::Contains("goals[0]"));
  CHECK_THAT(nav.reset({2, 2, 0}, {{5, 5}}, GridExtent{0, 0, 20, 10, 0}).error().message,
             Catch::Contains("resolution"));
  REQUIRE(nav.reset({2, 2, 0}, {{15, 5}}, e));

  const std::vector<float> negative = {1.0f, -1.0f, 2.0f};
  obs.scan.ranges = negative;
  obs.scan.angle_increment = 0.1;
  obs.scan.range_max = 10.0;
  auto r = nav.step(obs);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("ranges[1]"));

  const std::vector<float> fine = {1.0f, nan, std::numeric_limits<float>::infinity()};
  obs.scan.ranges = fine;  // NaN and inf: no return, as in ROS
  obs.scan.range_max = std::numeric_limits<double>::infinity();
  CHECK_THAT(nav.step(obs).error().message, Catch::Contains("range_max"));
  obs.scan.range_max = 10.0;
  obs.pose.x = nan;
  CHECK_THAT(nav.step(obs).error().message, Catch::Contains("pose"));
  obs.pose.x = 2.0;
  const std::vector<std::uint8_t> flags = {0, 1};
  obs.scan.dynamic = flags;
  CHECK_THAT(nav.step(obs).error().message, Catch::Contains("dynamic"));
  obs.scan.dynamic = {};
  auto ok = nav.step(obs);
  REQUIRE(ok);
  CHECK(ok->state == NavigationState::driving);
}

TEST_CASE("a prior occupancy patch enters the belief", "[nav][navigator]") {
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  Navigator nav(p);
  REQUIRE(nav.reset({1, 1, 0}, {{9, 9}}, GridExtent{0, 0, 10, 10, 0.5}));
  // nav_msgs/OccupancyGrid: 4 x 2 cells of 0.5 m from (2, 2): free, occupied, unknown, 50 %.
  const std::vector<std::int8_t> cells = {0, 100, -1, 50, 0, 100, -1, 50};
  GridPatch patch{0.5, {2, 2, 0}, 4, 2, cells};
  Observation obs;
  obs.pose = {1, 1, 0};
  obs.prior = &patch;
  REQUIRE(nav.step(obs));
  const OccupancyGrid& b = nav.belief();
  CHECK(b.at(Point2{2.25, 2.25}) == Cell::free);
  CHECK(b.at(Point2{2.75, 2.75}) == Cell::occupied);
  CHECK(b.at(Point2{3.25, 2.25}) == Cell::unknown);
  CHECK(b.at(Point2{3.75, 2.25}) == Cell::unknown);
  GridPatch bad = patch;
  bad.width = 5;  // 10 cells claimed, 8 given
  obs.prior = &bad;
  CHECK_THAT(nav.step(obs).error().message, Catch::Contains("prior"));
}

TEST_CASE("a privileged policy needs the simulator's ground truth", "[nav][navigator]") {
  Pipeline p = pipeline("oracle", "waypoint");
  Navigator robot(p);  // a real robot: no ground truth
  auto r = robot.reset({1, 1, 0}, {{9, 9}}, GridExtent{0, 0, 10, 10, 0.5});
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("oracle") && Catch::Contains("privileged"));
}

namespace {

/// Chooses the action node nearest to the robot: with the `adjacent` extractor that is a
/// roadmap node the controller counts as reached where the robot stands.
struct NearestToRobot {
  using concept_tag = frontier_policy_tag;
  static constexpr std::uint64_t capabilities = capability::deterministic;
  struct Params {
    static auto fields() { return std::tuple{}; }
  };
  explicit NearestToRobot(const Params& = {}) {}
  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
    const Point2 r = ctx.state->robot.position();
    std::size_t best = 0;
    for (std::size_t a = 1; a < in.action_count(); ++a)
      if (distance(in.positions[static_cast<std::size_t>(in.action_indices[a])], r) <
          distance(in.positions[static_cast<std::size_t>(in.action_indices[best])], r))
        best = a;
    return best;
  }
  void reset(std::uint64_t) {}
};

}  // namespace

TEST_CASE("a waypoint reached the moment it is chosen is not offered again where the robot stands",
          "[nav][navigator]") {
  Pipeline p = pipeline("nearest_to_goal", "kinematic", {"graph_extractor.plugin=adjacent"});
  p.frontier_policy = PluginHandle<FrontierPolicyInterface>(
      new FrontierPolicyAdapter<NearestToRobot>(NearestToRobot{}),
      [](void* q) { delete static_cast<FrontierPolicyInterface*>(q); }, nullptr);
  const Scenario s = generate_dungeon(Difficulty::easy, 0).value();
  Navigator nav(p);
  const NavigatorParams& n = nav.params();
  Lidar lidar(LidarParams{n.lidar_range, n.lidar_resolution_deg, n.lidar_noise});
  const RobotParams robot{n.robot_radius, n.max_speed, n.max_turn_rate, n.control_period};
  std::mt19937_64 noise(3);
  REQUIRE(nav.reset(s.start, s.goals, extent_of(s.ground_truth), 3));
  Pose2 pose = s.start;
  std::vector<float> ranges;
  // Before, the robot stood at its first node and chose it again on every step. Now each
  // decision at a standing robot offers one node fewer, so the robot moves on within a few.
  int standing = 0, longest = 0;
  double travelled = 0.0;
  for (int step = 0; step < 600; ++step) {
    const Scan scan = lidar.scan(s.ground_truth, pose, {}, noise);
    Observation obs;
    obs.pose = pose;
    obs.stamp = step * n.control_period;
    obs.scan = simulated_laser_scan(scan, n.lidar_range, ranges);
    auto cmd = nav.step(obs);
    REQUIRE(cmd);
    if (cmd->state != NavigationState::driving) break;
    const Pose2 next = integrate_motion(robot, pose, cmd->twist);
    const bool moved = !sweep_collides(s.ground_truth, pose.position(), next.position(),
                                       n.robot_radius) &&
                       distance(pose.position(), next.position()) > 1e-9;
    standing = moved || !cmd->decided ? 0 : standing + 1;
    longest = std::max(longest, standing);
    if (moved) travelled += distance(pose.position(), next.position());
    if (moved) pose = next;
  }
  CHECK(longest < 20);
  CHECK(travelled > 5.0);
}
