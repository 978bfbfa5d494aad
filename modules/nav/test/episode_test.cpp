// End-to-end episodes through the real plugins (loaded from the build's plugin directory) on
// maps built here: no dataset needed.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

const Registry& registry() { return testing::built_plugins(); }

Pipeline pipeline(const std::string& policy, const std::string& fidelity,
                  std::vector<std::string> extra = {}) {
  std::string text = "navigator:\n  fidelity: " + fidelity +
                     "\n  map_source: {plugin: test_room}\n"
                     "  graph_extractor: {plugin: path_extended}\n"
                     "  frontier_policy: {plugin: " + policy + "}\n"
                     "  motion_controller: {plugin: " +
                     (fidelity == "waypoint" ? "waypoint" : "carrot_dwa") + "}\n";
  auto cfg = parse_navigator_config(text, policy + ".yaml", extra);
  REQUIRE(cfg);
  auto p = compose(*cfg, registry());
  if (!p) FAIL(p.error().message);
  return std::move(*p);
}

/// Two rooms joined by a door, with a dead-end corridor off the first room; 0.2 m cells.
///   start (2, 2) in the left room, goal (26, 10) in the right room.
Scenario two_rooms() {
  Scenario s;
  s.map_id = "two_rooms";
  const int w = 150, h = 70;
  s.ground_truth = OccupancyGrid(w, h, 0.2, {}, Cell::occupied);
  auto carve = [&](double x0, double y0, double x1, double y1) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Point2 c = s.ground_truth.center({x, y});
        if (c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1) s.ground_truth.set({x, y}, Cell::free);
      }
  };
  carve(0.6, 0.6, 12.0, 13.4);   // left room
  carve(12.0, 5.0, 16.0, 8.0);   // door corridor
  carve(16.0, 0.6, 29.4, 13.4);  // right room
  carve(4.0, 13.4, 6.0, 13.8);   // a stub that leads nowhere
  s.start = Pose2{2.0, 2.0, 0.0};
  s.goals = {{26.0, 10.0}};
  return s;
}

bool trajectory_free(const Scenario& s, const EpisodeResult& r, double radius) {
  for (const auto& t : r.trajectory)
    if (disc_collides(s.ground_truth, t.pose.position(), radius * 0.9)) return false;
  return true;
}

}  // namespace

TEST_CASE("every policy reaches the goal in both fidelity modes", "[nav][episode]") {
  const Scenario s = two_rooms();
  for (const std::string fidelity : {"waypoint", "kinematic"}) {
    for (const std::string policy :
         {"nearest_to_goal", "random", "utility", "optimistic", "oracle"}) {
      INFO(policy << " / " << fidelity);
      Pipeline p = pipeline(policy, fidelity);
      const EpisodeResult r = run_episode(p, s, 7);
      INFO(r.reason);
      CHECK(r.success);
      CHECK(r.status == EpisodeStatus::reached);
      CHECK(r.collisions == 0);
      CHECK(trajectory_free(s, r, 0.25));
      CHECK(r.decisions > 0);
      CHECK(r.path_length_m >= r.shortest_length_m * 0.95);
      CHECK(r.spl > 0.0);
      CHECK(r.spl <= 1.0);
      CHECK(r.avg_map_nodes > 0.0);
      CHECK(r.explored_area_m2 > 0.0);
    }
  }
}

TEST_CASE("an unreachable goal ends the episode at once as failed", "[nav][episode]") {
  Scenario s = two_rooms();
  s.goals = {{26.0, 10.0}};
  // Wall off the door.
  for (int y = 0; y < s.ground_truth.height(); ++y)
    for (int x = 70; x < 72; ++x) s.ground_truth.set({x, y}, Cell::occupied);
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  const EpisodeResult r = run_episode(p, s, 1);
  CHECK_FALSE(r.success);
  CHECK(r.status == EpisodeStatus::unreachable);
  CHECK_THAT(r.reason, Catch::Contains("not reachable"));
  CHECK(r.steps == 0);
  CHECK(r.spl == 0.0);
}

TEST_CASE("a start inside an obstacle is an error, not an episode", "[nav][episode]") {
  Scenario s = two_rooms();
  s.start = Pose2{0.1, 0.1, 0.0};
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  const EpisodeResult r = run_episode(p, s, 1);
  CHECK(r.status == EpisodeStatus::error);
  CHECK_THAT(r.reason, Catch::Contains("start"));
}

TEST_CASE("metrics of a hand-made episode: straight run in an open room", "[nav][episode]") {
  Scenario s;
  s.map_id = "open";
  s.ground_truth = OccupancyGrid(100, 40, 0.2, {}, Cell::free);
  for (int x = 0; x < 100; ++x) {
    s.ground_truth.set({x, 0}, Cell::occupied);
    s.ground_truth.set({x, 39}, Cell::occupied);
  }
  s.start = Pose2{2.0, 4.0, 0.0};
  s.goals = {{12.0, 4.0}};
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  const EpisodeResult r = run_episode(p, s, 3);
  REQUIRE(r.success);
  // The goal is in view from the start: the robot heads for it through the roadmap node next
  // to it and stops within the 1 m tolerance, so it travels between 9 m and little more than
  // the 10 m shortest path; SPL caps at 1.
  CHECK(r.shortest_length_m == Approx(10.0).margin(0.3));
  CHECK(r.path_length_m >= 9.0 - 0.05);
  CHECK(r.path_length_m <= 10.6);
  CHECK(r.spl == Approx(1.0));
  CHECK(spl(true, 10.0, 12.5) == Approx(0.8));
  CHECK(spl(false, 10.0, 10.0) == 0.0);
  CHECK(r.trajectory.front().pose == s.start);
  CHECK(r.trajectory.size() == r.steps + 1);
}

TEST_CASE("moving obstacles are avoided in kinematic mode", "[nav][episode]") {
  const Scenario s = two_rooms();
  Pipeline p = pipeline("optimistic", "kinematic", {"crowd_count=4", "crowd_speed=0.4"});
  // Four discs in two small rooms. The crowd does not avoid the robot, so a disc may walk into
  // it (crowd_contacts); the robot itself never moves into one, and every episode arrives.
  std::uint64_t contacts = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const EpisodeResult r = run_episode(p, s, seed);
    INFO("seed " << seed << ": " << r.reason);
    CHECK(r.success);
    CHECK(r.collisions == 0);
    contacts += r.crowd_contacts;
  }
  INFO("discs that walked into the robot: " << contacts);
  SUCCEED();
}

TEST_CASE("the same seed gives the same episode", "[nav][episode]") {
  const Scenario s = two_rooms();
  Pipeline a = pipeline("random", "kinematic");
  Pipeline b = pipeline("random", "kinematic");
  const EpisodeResult ra = run_episode(a, s, 5), rb = run_episode(b, s, 5);
  REQUIRE(ra.trajectory.size() == rb.trajectory.size());
  CHECK(ra.trajectory.back().pose == rb.trajectory.back().pose);
  CHECK(ra.path_length_m == rb.path_length_m);
  const EpisodeResult again = run_episode(a, s, 5);  // plugins are reset between episodes
  CHECK(again.path_length_m == ra.path_length_m);
}

TEST_CASE("episode files have the documented columns", "[nav][episode]") {
  const Scenario s = two_rooms();
  Pipeline p = pipeline("nearest_to_goal", "waypoint");
  EpisodeResult r = run_episode(p, s, 2);
  const fs::path dir =
      fs::temp_directory_path() / ("pegnav_episode_io_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  REQUIRE(write_episode_json(r, dir / "episode.json"));
  REQUIRE(write_trajectory_csv(r, dir / "trajectory.csv"));
  std::ifstream csv(dir / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header == "t,x,y,theta");
  std::ifstream json(dir / "episode.json");
  std::stringstream ss;
  ss << json.rdbuf();
  for (const char* key : {"\"success\"", "\"spl\"", "\"path_length_m\"", "\"shortest_length_m\"",
                          "\"avg_map_nodes\"", "\"collisions\"", "\"status\"", "\"legs\""})
    CHECK_THAT(ss.str(), Catch::Contains(key));
  fs::remove_all(dir);
  CHECK_FALSE(write_episode_json(r, "/proc/no/such/dir/episode.json"));
}
