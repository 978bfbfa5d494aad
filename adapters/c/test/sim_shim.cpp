// The C shim over the simulator (sim_shim.h), and the C++ reference loop: the same robot side
// as modules/nav/test/navigator_test.cpp's `drive`, on pegnav::Navigator directly.
#include "sim_shim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/nav/simulated_scan.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;

struct sim_world {
  std::string config;
  std::vector<std::string> overrides;
  Scenario scenario;
  NavigatorParams params;
  Lidar lidar;
  RobotParams robot;
  std::mt19937_64 noise;
  Scan scan;
  std::vector<float> ranges;  // the scan's ranges in LaserScan shape
};

namespace {

Result<Navigator> make_navigator(const sim_world& w) {
  Registry registry;
  registry.scan(Registry::default_search_path());
  return Navigator::create(w.config, w.overrides, registry);
}

Pose2 cpp(pegnav_pose p) { return {p.x, p.y, p.theta}; }
pegnav_pose c(Pose2 p) { return {p.x, p.y, p.theta}; }

}  // namespace

extern "C" {

sim_world* sim_world_create(const char* config_path, const char* const* overrides,
                            size_t n_overrides, int level, uint64_t seed) {
  if (level < 0 || level > 2) return nullptr;
  auto s = generate_dungeon(static_cast<Difficulty>(level), seed);
  if (!s) {
    std::fprintf(stderr, "sim_world_create: %s\n", s.error().message.c_str());
    return nullptr;
  }
  auto w = std::make_unique<sim_world>();
  w->config = config_path;
  w->overrides.assign(overrides, overrides + n_overrides);
  w->scenario = std::move(*s);
  auto nav = make_navigator(*w);
  if (!nav) {
    std::fprintf(stderr, "sim_world_create: %s\n", nav.error().message.c_str());
    return nullptr;
  }
  const NavigatorParams& n = nav->params();
  w->params = n;
  w->lidar = Lidar(LidarParams{n.lidar_range, n.lidar_resolution_deg, n.lidar_noise});
  w->robot = RobotParams{n.robot_radius, n.max_speed, n.max_turn_rate, n.control_period};
  w->noise.seed(seed);
  return w.release();
}

void sim_world_destroy(sim_world* w) { delete w; }

void sim_world_task(const sim_world* w, pegnav_pose* start, pegnav_point* goal,
                    pegnav_extent* extent) {
  *start = c(w->scenario.start);
  *goal = {w->scenario.goals[0].x, w->scenario.goals[0].y};
  const GridExtent e = extent_of(w->scenario.ground_truth);
  *extent = {e.min_x, e.min_y, e.max_x, e.max_y, e.resolution};
}

size_t sim_world_beams(const sim_world* w) {
  return static_cast<size_t>(std::lround(360.0 / w->params.lidar_resolution_deg));
}

void sim_world_scan(sim_world* w, const pegnav_pose* pose, float* ranges, size_t capacity,
                    pegnav_scan* scan) {
  w->lidar.scan_into(w->scenario.ground_truth, cpp(*pose), {}, w->noise, w->scan);
  laser_ranges(w->scan, w->ranges);  // ROS: +inf for "no return"
  const size_t n = std::min(capacity, w->ranges.size());
  std::copy_n(w->ranges.begin(), n, ranges);
  scan->ranges = ranges;
  scan->count = n;
  scan->angle_min = -M_PI;
  scan->angle_increment = 2.0 * M_PI / static_cast<double>(w->scan.ranges.size());
  scan->range_min = 0.0;
  scan->range_max = w->params.lidar_range;
}

pegnav_pose sim_world_integrate(const sim_world* w, pegnav_pose pose, double v, double omega) {
  return c(integrate_motion(w->robot, cpp(pose), Twist{v, omega}));
}

int sim_world_collides(const sim_world* w, pegnav_pose a, pegnav_pose b) {
  return sweep_collides(w->scenario.ground_truth, cpp(a).position(), cpp(b).position(),
                        w->params.robot_radius)
             ? 1
             : 0;
}

double sim_distance(pegnav_pose a, pegnav_pose b) {
  return distance(cpp(a).position(), cpp(b).position());
}

pegnav_state sim_world_reference(sim_world* w, uint64_t seed, uint64_t* steps,
                                 double* travelled) {
  auto nav = make_navigator(*w);
  if (!nav) return PEGNAV_FAILED;
  const Scenario& s = w->scenario;
  Lidar lidar(LidarParams{w->params.lidar_range, w->params.lidar_resolution_deg,
                          w->params.lidar_noise});
  std::mt19937_64 noise(seed);
  if (!nav->reset(s.start, s.goals, extent_of(s.ground_truth), seed)) return PEGNAV_FAILED;
  Pose2 pose = s.start;
  std::vector<float> ranges;
  bool bumped = false;
  *steps = 0;
  *travelled = 0.0;
  for (double t = 0.0;; ++*steps) {
    const Scan scan = lidar.scan(s.ground_truth, pose, {}, noise);
    Observation obs;
    obs.pose = pose;
    obs.stamp = t;
    obs.scan = simulated_laser_scan(scan, w->params.lidar_range, ranges);
    obs.bumped = std::exchange(bumped, false);
    auto cmd = nav->step(obs);
    if (!cmd) return PEGNAV_FAILED;
    if (cmd->state == NavigationState::reached) return PEGNAV_REACHED;
    if (cmd->state == NavigationState::failed) return PEGNAV_FAILED;
    const Pose2 next =
        cmd->next_pose ? *cmd->next_pose : integrate_motion(w->robot, pose, cmd->twist);
    if (sweep_collides(s.ground_truth, pose.position(), next.position(), w->params.robot_radius)) {
      bumped = true;  // stays put
      pose.theta = next.theta;
    } else {
      *travelled += distance(pose.position(), next.position());
      pose = next;
    }
    t += cmd->duration;
  }
}

}  // extern "C"
