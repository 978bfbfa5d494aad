#pragma once
/// The ROS-free half of the ROS node: message-shaped inputs in, a velocity command, a status
/// line, a plan and rviz markers out, with the rules a robot needs around `pegnav::Navigator`
/// (when to step, when data is stale, what a new goal does). Nothing here includes a ROS
/// header, so the roscpp node (adapters/ros/node/) only converts messages, and a ROS 2 node is
/// the same conversions against rclcpp (docs/ros.md).
///
/// This header is C++17 and includes no other pegnav header: ROS 1's generated message headers
/// do not compile as C++20 (they use std::allocator<void>::rebind, removed in C++20), so the
/// node is a C++17 translation unit. `bridge_navigator.hpp` is the C++20 side (a bridge over a
/// Navigator you built, access to it).
///
/// Times are seconds. `now` arguments are the receiving side's monotonic clock (the node uses
/// the steady wall clock, so a stopped publisher is noticed even when simulated time stops with
/// it); message `stamp`s are the publisher's and only have to increase.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pegnav::ros_bridge {

/// Map frame, REP-103: metres, radians, counter-clockwise.
struct Vec2 {
  double x = 0.0, y = 0.0;
};
struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};
/// geometry_msgs/Twist as a planar robot uses it: linear.x and angular.z.
struct Velocity {
  double v = 0.0, omega = 0.0;
};

/// sensor_msgs/LaserScan, the fields the navigator reads. The scan is taken at the base frame.
struct ScanIn {
  double stamp = 0.0;
  std::vector<float> ranges;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

/// nav_msgs/Odometry (or a TF lookup map -> base): the pose in the map frame and the velocity in
/// the base frame.
struct OdomIn {
  double stamp = 0.0;
  Pose pose{};
  std::optional<Velocity> twist;
};

/// geometry_msgs/PoseStamped on /move_base_simple/goal, already in the map frame.
struct GoalIn {
  double stamp = 0.0;
  Vec2 position{};
};

/// nav_msgs/OccupancyGrid: prior knowledge (and the belief extent when none is configured).
struct MapIn {
  double resolution = 0.0;
  Pose origin{};
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;
};

/// The belief grid's box in the map frame.
struct Extent {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;
};

struct BridgeParams {
  double scan_timeout = 0.5;  ///< s since the last scan after which the robot is stopped
  double odom_timeout = 0.5;  ///< s since the last odometry after which the robot is stopped
  /// The belief grid. When absent: the box of the last /map (at `resolution`), else a square
  /// of `extent_size` around the start, grown to hold the goal with `extent_margin` to spare.
  std::optional<Extent> extent;
  double resolution = 0.1;      ///< m per belief cell (also when the extent comes from /map)
  double extent_size = 100.0;   ///< m
  double extent_margin = 10.0;  ///< m
  bool use_map_prior = true;    ///< hand each /map to the navigator as prior knowledge
  std::uint64_t seed = 0;       ///< roadmap sampling and policy seed at every reset
};

/// Checks every field (finite, positive timeouts and sizes, an extent with max > min). Returns
/// an empty string when all is well, else a message naming the field
/// (`scan_timeout: must be finite and > 0`).
std::string validate(const BridgeParams& params);

/// pegnav's log levels (pegnav/core/log.hpp), without its header.
enum class LogLevel : int { error = 0, warning = 1, note = 2, debug = 3 };
/// Routes pegnav's messages (the notes of composing the config; at `debug` the plugins
/// composed) to `handler`, one at a time; the node forwards them to rosconsole. An empty
/// handler drops them (the default).
void set_log_handler(std::function<void(LogLevel, const std::string&)> handler,
                     LogLevel max_level = LogLevel::debug);

/// What /pegnav/status reports. `stale` covers missing, old and refused sensor data.
enum class State { idle, driving, stale, reached, failed };
std::string_view to_string(State s);

struct Status {
  State state = State::idle;
  std::string reason;
  /// "state: reason", the std_msgs/String the node publishes.
  std::string text() const;
  bool operator==(const Status& o) const { return state == o.state && reason == o.reason; }
  bool operator!=(const Status& o) const { return !(*this == o); }
};

/// The result of one update: what to publish now.
struct Output {
  Velocity cmd{};        ///< /cmd_vel (zero unless driving)
  Status status;         ///< /pegnav/status
  bool stepped = false;  ///< the navigator ran a step on a new scan
  bool decided = false;  ///< ... and chose a new waypoint (the plan changed)
};

/// A marker as plain data: visualization_msgs/Marker's POINTS, LINE_LIST or SPHERE in the map
/// frame, identified by (ns, id). Empty `points` means "delete this marker".
struct Marker {
  enum class Type { points, line_list, sphere };
  std::string ns;
  int id = 0;
  Type type = Type::points;
  std::vector<Vec2> points;  ///< a sphere's centre is points[0]; a line list holds pairs
  double scale = 0.1;        ///< point size, line width or sphere diameter (m)
  float r = 1, g = 1, b = 1, a = 1;
};

class Bridge {
 public:
  struct Impl;

  /// Loads the navigator YAML `config` with `overrides` (`key=value`, as `pegnav run --set`),
  /// composes it from the plugins of the default search path (docs/embedding.md) and checks
  /// `params`. On failure returns null and sets `error` to the reason.
  static std::unique_ptr<Bridge> create(const std::string& config,
                                        const std::vector<std::string>& overrides,
                                        const BridgeParams& params, std::string& error);
  explicit Bridge(std::unique_ptr<Impl> impl);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  void on_scan(ScanIn scan, double now);
  void on_odom(const OdomIn& odom, double now);
  /// A new goal resets the navigator from the current odometry pose (at once, or at the first
  /// odometry when there is none yet). A goal that cannot be started (not finite, outside the
  /// extent) ends in `failed` with the reason.
  void on_goal(const GoalIn& goal, double now);
  /// A goal the node could not use (another frame, no transform): the navigation stops with
  /// `failed` and "goal refused: <why>".
  void reject_goal(const std::string& why);
  void on_map(MapIn map);

  /// Call on every scan and from a watchdog timer. Steps the navigator once per new scan when
  /// the scan and the odometry are fresh; otherwise says why not, with a zero command.
  Output update(double now);

  const Status& status() const noexcept;
  /// True between a goal and the navigation's end (reached, failed).
  bool active() const noexcept;
  /// The path the controller follows (map frame), empty when not driving.
  std::vector<Vec2> plan() const;
  /// The rviz picture: roadmap, policy graph, chosen frontier, goal (`build_markers`).
  std::vector<Marker> markers() const;
  /// The navigator's `fidelity` ("kinematic" or "waypoint").
  std::string fidelity() const;

  Impl& impl() noexcept { return *impl_; }
  const Impl& impl() const noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pegnav::ros_bridge
