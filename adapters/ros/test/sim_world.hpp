#pragma once
/// pegnav's simulator behind a C++17 interface, for the ROS test robot (sim_robot_node.cpp is
/// C++17 because ROS 1's message headers are): a generated dungeon map, the simulator's LiDAR
/// and differential drive with collision checks.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pegnav/ros_bridge/bridge.hpp"

namespace pegnav::ros_test {

using ros_bridge::Extent;
using ros_bridge::Pose;
using ros_bridge::Vec2;
using ros_bridge::Velocity;

struct Task {
  Extent extent;
  Pose start;
  Vec2 goal;
};

class SimWorld {
 public:
  /// A dungeon of `difficulty` (easy, medium, complex) from `seed`, `width` x `height` cells of
  /// 0.2 m on 8-cell tiles. Null with `error` set when the generator refuses.
  static std::unique_ptr<SimWorld> create(const std::string& difficulty, std::uint64_t seed,
                                          int width, int height, double lidar_range,
                                          double lidar_resolution_deg, std::string& error);
  ~SimWorld();

  const Task& task() const;
  /// Drives `u` for `dt` seconds from `pose` (robot radius 0.25 m, speed limits 1 m/s and
  /// 1.5 rad/s). Returns false, leaving `pose` as it was, when the swept disc would hit a wall.
  bool move(Pose& pose, Velocity u, double dt) const;
  /// Casts the LiDAR from `pose`: beam i at angle_min + i * angle_increment from the heading;
  /// infinity where nothing is hit within range.
  void scan(const Pose& pose, std::vector<float>& ranges, double& angle_min,
            double& angle_increment);
  double distance_to_goal(const Pose& pose) const;
  /// The ground truth as nav_msgs/OccupancyGrid data: row-major from `origin`, 100 occupied,
  /// 0 free, -1 unknown.
  void occupancy(std::vector<std::int8_t>& data, int& width, int& height, double& resolution,
                 Vec2& origin) const;

 private:
  struct Impl;
  explicit SimWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pegnav::ros_test
