#pragma once
/// What a map source delivers and what the navigator reads while it runs: the task (ground
/// truth, start, goals) and the robot's view of the world at a decision.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

/// What the host asks a map source for. Fields left empty fall back to the source's params.
struct EpisodeRequest {
  std::uint64_t seed = 0;
  std::string map_path;               ///< e.g. `--map F`; empty: the source's own choice
  std::optional<Point2> start;        ///< `--start x,y`
  std::vector<Point2> goals;          ///< `--goal x,y` (several for a multi-target task)
};

/// A goal-reaching task on a ground-truth map.
struct Scenario {
  std::string map_id;           ///< the path as given, or e.g. `generated:complex:7`
  OccupancyGrid ground_truth;   ///< free / occupied (unknown cells are not traversable)
  Pose2 start{};
  std::vector<Point2> goals;    ///< visited in order; one for the ordinary task
};

/// A moving disc seen by the sensor (pedestrian).
struct DynamicObstacle {
  Point2 position{};
  Point2 velocity{};
  double radius = 0.3;
};

/// The robot's knowledge at a decision: all a deployable policy may look at. A plugin gets
/// `roadmap` and `belief` only when its capabilities grant them (null otherwise).
struct NavState {
  const Roadmap* roadmap = nullptr;
  const OccupancyGrid* belief = nullptr;
  Pose2 robot{};
  RoadmapVertex robot_vertex = no_vertex;
  Point2 goal{};
  /// Path nodes (the trajectory clustered to roadmap vertices), oldest first.
  std::span<const RoadmapVertex> path_nodes;
  /// Current frontier vertices of the roadmap.
  std::span<const RoadmapVertex> frontier_nodes;
  /// Distance after which the navigator asks the policy again (metres along the path).
  double replan_distance = 0.0;
  /// Radius within which a node observes its surroundings (metres).
  double observation_radius = 0.0;
  /// Number of decisions taken so far in the episode.
  std::uint64_t decision = 0;
  /// Path length the robot has driven so far in the episode (odometry, metres).
  double travelled = 0.0;
  /// The robot's radius (the navigator's `robot_radius`, the one setting for every plugin).
  double robot_radius = 0.25;
};

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
