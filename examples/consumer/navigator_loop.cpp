// Drive pegnav::Navigator from your own loop: a robot in a 20 x 10 m room with a 360-beam scanner.
// navigator_loop [config.yaml [key=value ...]]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pegnav/nav/navigator.hpp"

// Stand-in for the robot's scanner driver: distance to the room's walls along each beam.
void scan_room(pegnav::Pose2 p, std::vector<float>& ranges) {
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double a = p.theta - M_PI + 2 * M_PI * i / ranges.size();
    const double c = std::cos(a), s = std::sin(a);
    ranges[i] = std::fmin(c > 0 ? (20 - p.x) / c : c < 0 ? -p.x / c : 1e9,
                          s > 0 ? (10 - p.y) / s : s < 0 ? -p.y / s : 1e9);
  }
}

int main(int argc, char** argv) {
  pegnav::Registry plugins;
  plugins.scan(pegnav::Registry::default_search_path());
  const std::vector<std::string> overrides(argv + std::min(argc, 2), argv + argc);  // as --set
  auto nav = pegnav::Navigator::create(argc > 1 ? argv[1] : "navigator.yaml", overrides, plugins);
  if (!nav) return std::fprintf(stderr, "%s\n", nav.error().message.c_str()), 2;
  pegnav::Pose2 pose{1, 1, 0};
  if (auto r = nav->reset(pose, {{18, 8}}, {0, 0, 20, 10, 0.1}); !r)
    return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 2;
  std::vector<float> ranges(360);
  for (double t = 0;; t += 0.1) {
    scan_room(pose, ranges);
    pegnav::Observation obs;  // pose, time, and the scan in the shape of sensor_msgs/LaserScan
    obs.pose = pose;
    obs.stamp = t;
    obs.scan.ranges = ranges;
    obs.scan.angle_min = -M_PI;
    obs.scan.angle_increment = 2 * M_PI / 360;
    obs.scan.range_min = 0.05;
    obs.scan.range_max = 16.0;
    auto cmd = nav->step(obs);
    if (!cmd) return std::fprintf(stderr, "%s\n", cmd.error().message.c_str()), 2;
    if (cmd->state != pegnav::NavigationState::driving)  // reached, or failed with the reason
      return std::printf("%s after %.1f s\n", cmd->reason.c_str(), t),
             cmd->state == pegnav::NavigationState::failed;
    if (cmd->next_pose) { pose = *cmd->next_pose; continue; }  // waypoint fidelity
    pose.theta += cmd->twist.omega * cmd->duration;  // your robot executes (v, w) for one period
    pose.x += cmd->twist.v * cmd->duration * std::cos(pose.theta);
    pose.y += cmd->twist.v * cmd->duration * std::sin(pose.theta);
  }
}
