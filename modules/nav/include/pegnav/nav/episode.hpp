#pragma once
/// One goal-reaching episode (Algorithm 1 of the paper): sense, update the roadmap, extract the
/// policy graph, pick a waypoint, plan on the roadmap, follow with the motion controller, and
/// ask again when the controller says so, until the goal is within tolerance or the step limit.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pegnav/core/scenario.hpp"
#include "pegnav/nav/compose.hpp"

namespace pegnav {

struct TrajectorySample {
  double t = 0.0;  ///< seconds since the start (kinematic) or step index * step period
  Pose2 pose{};
};

/// Per-goal figures of a multi-target task.
struct LegResult {
  Point2 goal{};
  bool reached = false;
  double path_length_m = 0.0;
  double shortest_length_m = 0.0;
  double time_s = 0.0;
  double explored_area_m2 = 0.0;  ///< area known at the end of the leg
  std::uint64_t steps = 0;
};

struct EpisodeResult {
  std::size_t episode = 0;  ///< index in the evaluation's task list
  std::string map;  ///< map id as given (path or generated:<difficulty>:<seed>)
  std::uint64_t seed = 0;
  std::string policy;  ///< the config's stem
  double resolution_m = 0.0;
  Pose2 start{};
  std::vector<Point2> goals;
  EpisodeStatus status = EpisodeStatus::running;
  std::string reason;  ///< why it ended, in words
  bool success = false;
  std::uint64_t steps = 0;
  std::uint64_t decisions = 0;
  double path_length_m = 0.0;
  double shortest_length_m = 0.0;  ///< sum over legs, on the ground truth
  double spl = 0.0;
  double avg_map_nodes = 0.0;  ///< mean policy-input size over decisions
  double explored_area_m2 = 0.0;
  double wall_ms = 0.0;
  double decision_ms_mean = 0.0;
  /// Moves the simulator refused: through a wall, into a moving disc, or deeper into one.
  std::uint64_t collisions = 0;
  /// Times a moving disc walked into the robot (the crowd ignores it): not the robot's doing.
  std::uint64_t crowd_contacts = 0;
  std::vector<LegResult> legs;
  std::vector<TrajectorySample> trajectory;
};

/// The episode as it stands right after a decision (for frame sequences).
struct DecisionView {
  std::uint64_t decision = 0;
  const OccupancyGrid* belief = nullptr;
  const Roadmap* roadmap = nullptr;
  const PolicyInput* input = nullptr;  ///< null when the goal itself was chosen
  Pose2 robot{};
  std::optional<Point2> waypoint;
  std::span<const TrajectorySample> trajectory;
  std::span<const DynamicObstacle> obstacles;
};

/// What an episode may additionally record (for pictures).
struct EpisodeRecording {
  OccupancyGrid belief;
  Roadmap roadmap;
  PolicyInput last_input;
  std::optional<Point2> last_waypoint;
  /// Called after every decision when set (e.g. to write a frame).
  std::function<void(const DecisionView&)> on_decision;
};

/// Runs one episode of `scenario` with the pipeline's plugins (they are reset first).
/// `recording` (optional) receives the final belief, roadmap and policy graph.
EpisodeResult run_episode(Pipeline& pipeline, const Scenario& scenario, std::uint64_t seed,
                          EpisodeRecording* recording = nullptr);

/// The positions of a trajectory's samples, in order (what a picture draws).
std::vector<Point2> trajectory_positions(std::span<const TrajectorySample> samples);

/// SPL of one episode (Anderson et al. 2018): S * l / max(p, l).
double spl(bool success, double shortest, double travelled);

/// episode.json (every metric, legs, status and reason).
Result<void> write_episode_json(const EpisodeResult& r, const std::filesystem::path& file);
/// trajectory.csv: `t,x,y,theta`.
Result<void> write_trajectory_csv(const EpisodeResult& r, const std::filesystem::path& file);
/// The text of that file.
std::string trajectory_csv(const EpisodeResult& r);

}  // namespace pegnav
