#pragma once
/// The navigator: the paper's hierarchical loop (Algorithm 1) behind one class, driven by what
/// a robot has. Each `step` integrates a laser scan (and optionally a prior occupancy patch)
/// into the belief grid, grows the roadmap, and, when the motion controller asks for it, extracts
/// the policy graph, lets the frontier policy pick a waypoint and the global planner plan to it;
/// then the controller turns the path into a command. The simulator (`pegnav run/eval/train`)
/// drives this same class with its simulated LiDAR and robot.
///
/// Frames and units follow REP-103: the map frame, metres, radians, x forward, angles
/// counter-clockwise. Scan angles are relative to the robot's heading. docs/navigator.md has a
/// complete loop.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pegnav/nav/compose.hpp"

namespace pegnav {

/// A laser scan in the shape of sensor_msgs/LaserScan. Beam i points at
/// `angle_min + i * angle_increment` from the robot's heading. A range that is inf, NaN or
/// above `range_max` means "no return" (free space up to `range_max`, as in ROS); a range below
/// `range_min` carries no information. Negative ranges are refused.
struct LaserScan {
  std::span<const float> ranges;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  /// Optional, one per beam: 1 where a tracker attributes the return to a moving obstacle
  /// (free space up to it, never a wall in the belief). Empty: no such returns.
  std::span<const std::uint8_t> dynamic;
};

/// Prior knowledge in the shape of nav_msgs/OccupancyGrid: `width * height` cells, row-major
/// from the corner at `origin` (x, y, yaw), -1 unknown, 0..100 occupancy probability (>= 65
/// occupied, <= 25 free, as map_server's thresholds; between: ignored).
struct GridPatch {
  double resolution = 0.0;
  Pose2 origin{};
  int width = 0;
  int height = 0;
  std::span<const std::int8_t> data;
};

/// What the robot has at one control period.
struct Observation {
  Pose2 pose{};         ///< map frame
  double stamp = 0.0;   ///< seconds (monotone)
  LaserScan scan;
  const GridPatch* prior = nullptr;            ///< optional occupancy patch
  std::span<const DynamicObstacle> obstacles;  ///< moving obstacles a tracker reports
  /// Measured velocity (odometry); when absent the last command stands for it.
  std::optional<Twist> velocity;
  /// The robot hit something since the last step (a bumper): it stopped, and the navigator
  /// decides again.
  bool bumped = false;
};

enum class NavigationState { driving, reached, failed };

/// Why a navigation ended in `failed`.
enum class FailReason { none, stuck, step_limit, time_limit, plugin_error };

/// The result of one step, in the shape of geometry_msgs/Twist plus the navigation state.
struct Command {
  /// Kinematic fidelity: the velocity for the next control period. Waypoint fidelity: zero,
  /// except a turn in place while no waypoint can be had.
  Twist twist{};
  /// Waypoint fidelity: the pose to move to next (one controller step along the path).
  std::optional<Pose2> next_pose;
  /// How long the command lasts: the control period, or in waypoint fidelity the time the step
  /// takes at `max_speed`.
  double duration = 0.0;
  NavigationState state = NavigationState::driving;
  FailReason fail_reason = FailReason::none;
  std::string reason;              ///< why the state is what it is, in words
  std::optional<Point2> waypoint;  ///< the waypoint being driven to
  std::size_t leg = 0;             ///< index of the goal being driven to (= goals reached)
  bool decided = false;            ///< a new waypoint was chosen in this step
};

/// The belief grid's extent in the map frame.
struct GridExtent {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0, resolution = 0.1;
};

/// Counters of the current navigation.
struct NavigatorStats {
  std::uint64_t steps = 0;
  std::uint64_t decisions = 0;
  std::uint64_t extractions = 0;  ///< decisions that asked the policy (not the goal rule)
  double map_nodes = 0.0;         ///< sum of the policy-graph sizes over the extractions
  double decision_ms = 0.0;       ///< wall time spent deciding
  double travelled = 0.0;         ///< path length from the observed poses (m)
};

/// Where the last step spent its time (microseconds), for profiles and benchmarks.
struct StepTiming {
  double sensing = 0.0;  ///< scan conversion and belief integration
  double roadmap = 0.0;  ///< roadmap update (sampling, edges, frontier maintenance)
  double extraction = 0.0;
  double policy = 0.0;
  double planning = 0.0;  ///< global planner (goal rule, filter, A*, recovery)
  double control = 0.0;   ///< local window and motion controller
};

struct NavigatorOptions {
  /// The simulator's ground truth, for privileged policies (the oracle) only; a navigator on a
  /// real robot has none and refuses such a policy.
  const Scenario* ground_truth = nullptr;
};

class Navigator {
 public:
  /// Loads `config` with `overrides` (`key=value`, as `--set`), composes its plugins from
  /// `registry` (the map source is not needed) and checks the pipeline.
  static Result<Navigator> create(const std::filesystem::path& config,
                                  const std::vector<std::string>& overrides,
                                  const Registry& registry, NavigatorOptions options = {});
  /// Drives `pipeline`'s plugins, which must outlive the navigator.
  explicit Navigator(Pipeline& pipeline, NavigatorOptions options = {});
  /// Drives its own pipeline.
  explicit Navigator(Pipeline&& pipeline, NavigatorOptions options = {});
  Navigator(Navigator&&) noexcept;
  Navigator& operator=(Navigator&&) noexcept;
  ~Navigator();

  /// Starts a navigation from `start` to `goals` (visited in order) in a belief grid of
  /// `extent`; plugins are reset, `seed` seeds the roadmap sampling and the policy.
  /// Refuses non-finite values, an empty goal list, and a start or goal outside the extent.
  Result<void> reset(Pose2 start, std::vector<Point2> goals, const GridExtent& extent,
                     std::uint64_t seed = 0);

  /// One control period. An invalid observation (non-finite pose, malformed scan, `step`
  /// before `reset` or after the navigation ended) is an error; a navigation that cannot go on
  /// returns `failed` with the reason.
  Result<Command> step(const Observation& observation);

  const NavigatorParams& params() const noexcept;
  NavigationState state() const noexcept;
  const std::string& reason() const noexcept;
  std::span<const Point2> goals() const noexcept;
  const OccupancyGrid& belief() const noexcept;
  const Roadmap& roadmap() const noexcept;
  /// The policy graph of the last extraction (empty before the first).
  const PolicyInput& policy_graph() const noexcept;
  /// True when the last decision sent the robot to the goal itself (no policy graph asked).
  bool heading_for_goal() const noexcept;
  std::optional<Point2> waypoint() const noexcept;
  /// The path the controller follows (map frame), empty when none.
  std::span<const Point2> path() const noexcept;
  /// The observed poses since `reset`, oldest first.
  std::span<const Pose2> trajectory() const noexcept;
  const NavigatorStats& stats() const noexcept;
  const StepTiming& last_timing() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The belief extent that covers `grid` cell for cell (the simulator's choice).
GridExtent extent_of(const OccupancyGrid& grid);

}  // namespace pegnav
