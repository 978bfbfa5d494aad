// The ROS node's rules without ROS: the bridge fed with message-shaped scans and odometry from
// the simulator (generated map, LiDAR, differential drive), with its clock in the test's hands,
// so that staleness, goals, refused input and markers can be checked exactly.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <cmath>
#include <random>
#include <set>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/ros_bridge/bridge_navigator.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;
using namespace pegnav::ros_bridge;

namespace {

Vec2 v2(Point2 p) { return {p.x, p.y}; }
Pose pose_of(Pose2 p) { return {p.x, p.y, p.theta}; }

Navigator navigator() {
  auto nav = Navigator::create(PEGNAV_ROS_TEST_CONFIG, {}, testing::built_plugins());
  if (!nav) FAIL(nav.error().message);
  return std::move(*nav);
}

Scenario small_map(std::uint64_t seed = 1) {
  GeneratorParams gp;
  gp.width = 160;
  gp.height = 128;
  gp.tile = 8;  // a small map with rooms of 8 to 13 m (the default 16-cell tiles need 192 cells)
  auto s = generate_dungeon(Difficulty::easy, seed, gp);
  REQUIRE(s);
  return std::move(*s);
}

/// The robot of the test: what the sim robot node does, without ROS.
struct Robot {
  explicit Robot(const Scenario& t) : task(t), pose(t.start) {}
  const Scenario& task;
  Pose2 pose;
  Lidar lidar{LidarParams{16.0, 1.0, 0.0}};
  RobotParams rp{};
  std::mt19937_64 rng{1};
  Scan scan;
  int collisions = 0;
  double stamp = 0.0;

  void act(Velocity u) {
    const Pose2 next = integrate_motion(rp, pose, Twist{u.v, u.omega});
    if (sweep_collides(task.ground_truth, pose.position(), next.position(), rp.radius)) ++collisions;
    else pose = next;
  }
  /// Publishes odometry and a scan at time `now` (both received at once).
  void publish(Bridge& b, double now) {
    stamp += 0.1;
    b.on_odom(OdomIn{stamp, pose_of(pose), Velocity{}}, now);
    lidar.scan_into(task.ground_truth, pose, {}, rng, scan);
    ScanIn s;
    s.stamp = stamp;
    // float32 as in sensor_msgs/LaserScan (with double angles the /map test below passed while
    // the node failed).
    s.angle_min = static_cast<float>(scan.angles.front());
    s.angle_increment = static_cast<float>(2 * M_PI / static_cast<double>(scan.angles.size()));
    s.range_min = 0.0;
    s.range_max = 16.0;
    s.ranges = laser_ranges(scan);
    b.on_scan(std::move(s), now);
  }
};

bool zero(Velocity t) { return t.v == 0.0 && t.omega == 0.0; }

}  // namespace

TEST_CASE("bridge: idle until a goal, then drives a simulated robot to it without a collision") {
  const Scenario task = small_map();
  auto owned = make_bridge(navigator(), BridgeParams{});
  Bridge& b = *owned;
  Robot robot{task};
  double now = 100.0;
  robot.publish(b, now);
  Output out = b.update(now);
  CHECK(out.status.state == State::idle);
  CHECK(zero(out.cmd));
  CHECK_FALSE(out.stepped);

  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, now);
  CHECK(b.status().state == State::driving);
  int steps = 0;
  for (; steps < 4000 && b.status().state == State::driving; ++steps) {
    now += 0.1;
    robot.publish(b, now);
    out = b.update(now);
    REQUIRE(out.stepped);
    robot.act(out.cmd);
  }
  INFO(out.status.text());
  CHECK(out.status.state == State::reached);
  CHECK(out.status.text().rfind("reached: goal reached", 0) == 0);
  CHECK(zero(out.cmd));
  CHECK(robot.collisions == 0);
  CHECK(distance(robot.pose.position(), task.goals.front()) <= 1.0);
  // After the end: no more steps, the status stays.
  robot.publish(b, now + 0.1);
  out = b.update(now + 0.1);
  CHECK_FALSE(out.stepped);
  CHECK(out.status.state == State::reached);
}

TEST_CASE("bridge: stale or missing data stops the robot, fresh data resumes the navigation") {
  const Scenario task = small_map();
  BridgeParams p;
  p.scan_timeout = 0.5;
  p.odom_timeout = 0.3;
  auto owned = make_bridge(navigator(), p);
  Bridge& b = *owned;
  Robot robot{task};
  double now = 0.0;
  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, now);
  CHECK(b.status().state == State::stale);
  CHECK(b.status().reason == "goal received, waiting for odometry to start from");
  Output out = b.update(now);
  CHECK(zero(out.cmd));

  b.on_odom(OdomIn{0.0, pose_of(robot.pose), Velocity{}}, now);
  out = b.update(now);  // odometry but never a scan
  CHECK(out.status.state == State::stale);
  CHECK(out.status.reason == "no scan received");
  CHECK(zero(out.cmd));

  bool moved = false;
  for (int i = 0; i < 40; ++i) {
    now += 0.1;
    robot.publish(b, now);
    out = b.update(now);
    REQUIRE(out.status.state == State::driving);
    moved = moved || !zero(out.cmd);
    robot.act(out.cmd);
  }
  CHECK(moved);
  const auto steps = navigator_of(b).stats().steps;

  // The robot stops publishing: within the timeout nothing changes, after it the robot stops.
  out = b.update(now + 0.2);
  CHECK(out.status.state == State::driving);
  CHECK_FALSE(out.stepped);
  out = b.update(now + 0.4);
  CHECK(out.status.state == State::stale);
  CHECK(out.status.reason == "no odometry for 0.30 s (odom_timeout), robot stopped");
  CHECK(zero(out.cmd));
  // Only the scan stops.
  b.on_odom(OdomIn{robot.stamp + 0.05, pose_of(robot.pose), Velocity{}}, now + 0.6);
  out = b.update(now + 0.6);
  CHECK(out.status.state == State::stale);
  CHECK(out.status.reason == "no scan for 0.50 s (scan_timeout), robot stopped");
  CHECK(b.update(now + 1.0).status.reason ==
        "no scan for 0.50 s (scan_timeout) and no odometry for 0.30 s (odom_timeout), robot "
        "stopped");
  CHECK(zero(out.cmd));
  CHECK(navigator_of(b).stats().steps == steps);  // no step on stale data

  // Data again: the same navigation goes on (no reset) and reaches the goal.
  now += 5.0;
  for (int i = 0; i < 4000 && b.status().state != State::reached; ++i) {
    now += 0.1;
    robot.publish(b, now);
    out = b.update(now);
    REQUIRE(out.status.state != State::stale);
    robot.act(out.cmd);
  }
  CHECK(b.status().state == State::reached);
  CHECK(navigator_of(b).stats().steps > steps);
  CHECK(robot.collisions == 0);
}

TEST_CASE("bridge: a new goal resets the navigator") {
  const Scenario task = small_map();
  auto owned = make_bridge(navigator(), BridgeParams{});
  Bridge& b = *owned;
  Robot robot{task};
  double now = 0.0;
  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, now);
  for (int i = 0; i < 20; ++i) {
    robot.publish(b, now += 0.1);
    robot.act(b.update(now).cmd);
  }
  CHECK(navigator_of(b).stats().steps == 20);
  const Point2 other = task.start.position();
  b.on_goal(GoalIn{0.0, v2(other)}, now);
  CHECK(b.active());
  CHECK(navigator_of(b).stats().steps == 0);
  REQUIRE(navigator_of(b).goals().size() == 1);
  CHECK(navigator_of(b).goals()[0].x == other.x);
  CHECK(b.plan().empty());
}

TEST_CASE("bridge: refused goals and refused scans are reported, never thrown") {
  const Scenario task = small_map();
  BridgeParams p;
  p.extent = Extent{0, 0, 32, 25.6};
  auto owned = make_bridge(navigator(), p);
  Bridge& b = *owned;
  Robot robot{task};
  robot.publish(b, 0.0);
  b.on_goal(GoalIn{0.0, {500.0, 3.0}}, 0.0);
  CHECK(b.status().state == State::failed);
  CHECK(b.status().reason.rfind("goal refused: ", 0) == 0);
  CHECK(b.status().reason.find("goal") != std::string::npos);
  Output out = b.update(0.05);
  CHECK(out.status.state == State::failed);
  CHECK(zero(out.cmd));

  b.on_goal(GoalIn{0.0, {std::nan(""), 3.0}}, 0.1);
  CHECK(b.status().text() == "failed: goal refused: position not finite");

  b.reject_goal("goal in frame 'odom', expected ~map_frame 'map'");
  CHECK(b.status().text() == "failed: goal refused: goal in frame 'odom', expected ~map_frame 'map'");

  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.2);
  REQUIRE(b.status().state == State::driving);
  robot.publish(b, 0.3);
  ScanIn bad;
  bad.stamp = 10.0;
  bad.ranges = {1.0f, -2.0f, 1.0f};
  bad.angle_min = -1.0;
  bad.angle_increment = 0.5;
  bad.range_max = 16.0;
  b.on_scan(bad, 0.3);
  out = b.update(0.3);
  CHECK(out.status.state == State::stale);
  CHECK(out.status.reason == "scan refused: step: scan.ranges[1]: negative range -2.000000");
  CHECK(zero(out.cmd));
  // A scan whose stamp does not advance is refused too.
  robot.publish(b, 0.4);
  REQUIRE(b.update(0.4).stepped);
  ScanIn again;
  again.stamp = robot.stamp;
  again.ranges = {1.0f};
  again.range_max = 16.0;
  b.on_scan(again, 0.45);
  out = b.update(0.45);
  CHECK(out.status.state == State::stale);
  CHECK(out.status.reason.rfind("scan refused: stamp ", 0) == 0);
  // And the navigation goes on with the next good scan.
  robot.publish(b, 0.5);
  CHECK(b.update(0.5).status.state == State::driving);
}

TEST_CASE("bridge: the belief extent comes from the parameter, the map, or the start and goal") {
  const Scenario task = small_map();
  {
    BridgeParams p;
    p.extent = Extent{-1, -2, 40, 30};
    p.resolution = 0.2;
    auto owned = make_bridge(navigator(), p);
    Bridge& b = *owned;
    b.on_odom(OdomIn{0.0, pose_of(task.start), std::nullopt}, 0.0);
    b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.0);
    const OccupancyGrid& g = navigator_of(b).belief();
    CHECK(g.origin().x == Approx(-1));
    CHECK(g.extent_x() == Approx(41).margin(0.2));
    CHECK(g.resolution() == Approx(0.2));
  }
  {
    auto owned = make_bridge(navigator(), BridgeParams{});
    Bridge& b = *owned;
    MapIn m;
    m.resolution = 0.2;
    m.origin = {-3.0, -4.0, 0.0};
    m.width = 200;
    m.height = 150;
    m.data.assign(200 * 150, -1);
    b.on_map(m);
    b.on_odom(OdomIn{0.0, pose_of(task.start), std::nullopt}, 0.0);
    b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.0);
    const OccupancyGrid& g = navigator_of(b).belief();
    CHECK(g.origin().x == Approx(-3));
    CHECK(g.origin().y == Approx(-4));
    CHECK(g.extent_x() == Approx(40).margin(0.2));
    CHECK(g.extent_y() == Approx(30).margin(0.2));
    CHECK(g.resolution() == Approx(0.1));  // ~resolution, not the map's
  }
  {
    BridgeParams p;
    p.extent_size = 20.0;
    p.extent_margin = 5.0;
    auto owned = make_bridge(navigator(), p);
    Bridge& b = *owned;
    b.on_odom(OdomIn{0.0, Pose{0, 0, 0}, std::nullopt}, 0.0);
    b.on_goal(GoalIn{0.0, {30.0, 2.0}}, 0.0);
    REQUIRE(b.active());
    const OccupancyGrid& g = navigator_of(b).belief();
    CHECK(g.origin().x == Approx(-10));
    CHECK(g.origin().x + g.extent_x() == Approx(35).margin(0.1));
    CHECK(g.resolution() == Approx(0.1));
  }
}

TEST_CASE("bridge: a /map is the navigator's prior knowledge") {
  const Scenario task = small_map();
  const OccupancyGrid& truth = task.ground_truth;
  MapIn m;
  m.resolution = truth.resolution();
  m.origin = {truth.origin().x, truth.origin().y, 0.0};
  m.width = truth.width();
  m.height = truth.height();
  for (Cell c : truth.cells()) m.data.push_back(c == Cell::occupied ? 100 : c == Cell::free ? 0 : -1);
  auto owned = make_bridge(navigator(), BridgeParams{});
  Bridge& b = *owned;
  b.on_map(m);
  Robot robot{task};
  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.0);
  robot.publish(b, 0.1);
  REQUIRE(b.update(0.1).stepped);
  // The whole map is known after one step (a scan alone sees 16 m at most).
  std::size_t free_cells = 0;
  for (Cell c : navigator_of(b).belief().cells()) free_cells += c == Cell::free;
  std::size_t truth_free = 0;
  for (Cell c : truth.cells()) truth_free += c == Cell::free;
  CHECK(free_cells == 4 * truth_free);  // the 0.2 m map in the 0.1 m belief (~resolution)
}

TEST_CASE("bridge: markers are the roadmap, the policy graph, the waypoint and the goal") {
  const Scenario task = small_map();
  auto owned = make_bridge(navigator(), BridgeParams{});
  Bridge& b = *owned;
  auto ids = [](const std::vector<Marker>& ms) {
    std::set<std::pair<std::string, int>> s;
    for (const auto& m : ms) s.insert({m.ns, m.id});
    return s;
  };
  const auto before = build_markers(navigator_of(b));
  for (const auto& m : before) CHECK(m.points.empty());
  Robot robot{task};
  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.0);
  for (int i = 0; i < 30; ++i) {
    robot.publish(b, 0.1 * (i + 1));
    robot.act(b.update(0.1 * (i + 1)).cmd);
  }
  const auto ms = build_markers(navigator_of(b));
  CHECK(ids(ms) == ids(before));
  CHECK(ids(ms).size() == ms.size());
  const Navigator& nav = navigator_of(b);
  for (const auto& m : ms) {
    INFO(m.ns << " " << m.id);
    if (m.type == Marker::Type::line_list) CHECK(m.points.size() % 2 == 0);
    if (m.type == Marker::Type::sphere) CHECK(m.points.size() <= 1);
    if (m.ns == "roadmap" && m.id == 0) CHECK(m.points.size() == 2 * boost::num_edges(nav.roadmap()));
    if (m.ns == "roadmap" && m.id != 0) {
      std::size_t frontiers = 0;
      for (auto [v, end] = boost::vertices(nav.roadmap()); v != end; ++v)
        frontiers += nav.roadmap()[*v].category == NodeCategory::frontier;
      CHECK(m.points.size() == (m.id == 2 ? frontiers : boost::num_vertices(nav.roadmap()) - frontiers));
    }
    if (m.ns == "roadmap" && m.id == 1) CHECK_FALSE(m.points.empty());
    if (m.ns == "policy_graph" && m.id == 1) CHECK(m.points.size() == nav.policy_graph().node_count());
    if (m.ns == "waypoint") {
      REQUIRE(m.points.size() == 1);
      CHECK(m.points[0].x == nav.waypoint()->x);
    }
    if (m.ns == "goal") {
      REQUIRE(m.points.size() == 1);
      CHECK(m.points[0].x == task.goals.front().x);
    }
  }
}

TEST_CASE("bridge: parameters are checked and the message names the field") {
  auto message = [](const BridgeParams& p) { return validate(p); };
  CHECK(message(BridgeParams{}).empty());
  BridgeParams p;
  p.scan_timeout = 0.0;
  CHECK(message(p) == "scan_timeout: must be finite and > 0");
  p = {};
  p.odom_timeout = std::nan("");
  CHECK(message(p) == "odom_timeout: must be finite and > 0");
  p = {};
  p.extent = Extent{0, 0, 0, 5};
  CHECK(message(p) == "extent: max_x must exceed min_x and max_y must exceed min_y");
  p = {};
  p.resolution = -1;
  CHECK(message(p) == "resolution: must be finite and > 0");
}

TEST_CASE("bridge: a /map coarser than the belief is resampled, and the robot heads for the goal") {
  // The goal of this map is 17 m from the start, beyond the 16 m LiDAR: only the prior shows it.
  GeneratorParams gp;
  gp.width = 160;
  gp.height = 128;
  gp.tile = 8;
  auto generated = generate_dungeon(Difficulty::medium, 6, gp);
  REQUIRE(generated);
  const Scenario& task = *generated;
  const OccupancyGrid& truth = task.ground_truth;
  MapIn m;
  m.resolution = truth.resolution();  // 0.2 m; the belief below has 0.1 m cells
  m.origin = {truth.origin().x, truth.origin().y, 0.0};
  m.width = truth.width();
  m.height = truth.height();
  for (Cell c : truth.cells()) m.data.push_back(c == Cell::occupied ? 100 : c == Cell::free ? 0 : -1);
  const bool with_prior = GENERATE(true, false);
  // The extent from the parameter (0.1 m cells) or from the map itself (as the node gets it: a
  // float resolution).
  const bool extent_from_map = with_prior && GENERATE(false, true);
  BridgeParams p;
  if (extent_from_map) {
    m.resolution = static_cast<float>(m.resolution);
  } else {
    p.extent = Extent{0, 0, 32, 25.6};
    p.resolution = 0.1;
  }
  auto owned = make_bridge(navigator(), p);
  Bridge& b = *owned;
  if (with_prior) b.on_map(m);
  Robot robot{task};
  b.on_goal(GoalIn{0.0, v2(task.goals.front())}, 0.0);
  robot.publish(b, 0.0);
  double now = 0.0;
  std::string first;
  for (int i = 0; i < 4000 && b.active(); ++i) {
    robot.publish(b, now += 0.1);
    const Output out = b.update(now);
    if (first.empty() && out.status.reason.rfind("to waypoint", 0) == 0) first = out.status.reason;
    robot.act(out.cmd);
  }
  INFO("prior " << with_prior << ", extent from the map " << extent_from_map
                 << ", first waypoint: " << first);
  CHECK(b.status().text() == "reached: goal reached");
  CHECK(robot.collisions == 0);
  CHECK((first.find(", the goal") != std::string::npos) == with_prior);
  if (with_prior) {  // every free cell of the map is known in the belief: no holes
    std::size_t holes = 0;
    const OccupancyGrid& belief = navigator_of(b).belief();
    for (int y = 0; y < belief.height(); ++y)
      for (int x = 0; x < belief.width(); ++x)
        holes += truth.at(belief.center({x, y})) == Cell::free && belief.at(CellIndex{x, y}) == Cell::unknown;
    CHECK(holes == 0);
  }
}

TEST_CASE("bridge: pegnav's messages reach the log handler, by level") {
  std::vector<std::pair<LogLevel, std::string>> seen;
  set_log_handler([&](LogLevel l, const std::string& m) { seen.emplace_back(l, m); },
                  LogLevel::note);
  // The kinematic config in waypoint fidelity: compose swaps the controller and says so.
  auto nav = Navigator::create(PEGNAV_ROS_TEST_CONFIG, {"fidelity=waypoint"},
                               testing::built_plugins());
  REQUIRE(nav);
  REQUIRE(seen.size() == 1);
  CHECK(seen[0].first == LogLevel::note);
  CHECK_THAT(seen[0].second, Catch::Contains("motion_controller") && Catch::Contains("waypoint"));
  seen.clear();
  set_log_handler([&](LogLevel l, const std::string& m) { seen.emplace_back(l, m); });
  REQUIRE(Navigator::create(PEGNAV_ROS_TEST_CONFIG, {}, testing::built_plugins()));
  REQUIRE(seen.size() >= 3);  // no note, the plugins at debug
  CHECK(seen.front().first == LogLevel::debug);
  set_log_handler({});
  seen.clear();
  REQUIRE(Navigator::create(PEGNAV_ROS_TEST_CONFIG, {"fidelity=waypoint"},
                            testing::built_plugins()));
  CHECK(seen.empty());
}
