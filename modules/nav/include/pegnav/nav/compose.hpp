#pragma once
/// Builds a navigator's plugins from a configuration and the plugin registry, checking each
/// plugin's parameters and the pipeline's capabilities before anything runs.

#include <string>
#include <vector>

#include "pegnav/config/config.hpp"
#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/map_source.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/plugin/registry.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"

namespace pegnav {

/// The navigator's own keys (directly under `navigator:`). The same defaults hold for every
/// method in a comparison.
struct NavigatorParams {
  std::string fidelity = "kinematic";
  /// Episode limit in steps; 0 = the fidelity's default (kinematic: 12000 control periods of
  /// 0.1 s = 20 min; waypoint: 3000 steps).
  std::int64_t max_steps = 0;
  double goal_tolerance = 1.0;
  double lidar_range = 16.0;
  double lidar_resolution_deg = 0.5;
  double lidar_noise = 0.0;
  /// The robot's radius: the one setting for the roadmap's clearance, the planners and the
  /// controllers (they get it from the navigator, not from their own params).
  double robot_radius = 0.25;
  double max_speed = 1.0;
  double max_turn_rate = 1.5;
  double control_period = 0.1;
  /// Half size of the local gridmap window handed to the motion controller (m).
  double local_window = 6.0;
  int crowd_count = 0;
  double crowd_speed = 0.6;
  /// Consecutive failed decisions (no plan / controller stuck) before the episode ends `stuck`.
  int max_failed_decisions = 8;
  /// Wall-clock limits (s; 0 = off): a decision (extractor + policy + planning) or a whole
  /// episode that takes longer ends the episode `timeout` with the limit as its reason. They
  /// are checked when the call returns: a call that never returns is not interrupted.
  double decision_time_limit = 0.0;
  double episode_time_limit = 0.0;

  static auto fields() {
    using P = NavigatorParams;
    return std::tuple{
        param("fidelity", &P::fidelity,
              "kinematic: (v, omega) integration for evaluation; waypoint: fixed-length steps "
              "along the path for fast training")
            .one_of({"kinematic", "waypoint"}),
        param("max_steps", &P::max_steps, "episode limit in steps (0: fidelity default)")
            .in(0, 1e9),
        param("goal_tolerance", &P::goal_tolerance, "success radius around the goal (m)")
            .in(0.05, 10.0),
        param("lidar_range", &P::lidar_range, "LiDAR range (m)").in(0.5, 100.0),
        param("lidar_resolution_deg", &P::lidar_resolution_deg, "angle between beams (deg)")
            .in(0.05, 10.0),
        param("lidar_noise", &P::lidar_noise, "range noise std (m)").in(0.0, 1.0),
        param("robot_radius", &P::robot_radius, "robot radius (m)").in(0.01, 2.0),
        param("max_speed", &P::max_speed, "linear speed limit (m/s)").in(0.01, 10.0),
        param("max_turn_rate", &P::max_turn_rate, "angular speed limit (rad/s)").in(0.01, 20.0),
        param("control_period", &P::control_period, "control period (s)").in(0.001, 1.0),
        param("local_window", &P::local_window, "half size of the local gridmap (m)")
            .in(1.0, 100.0),
        param("crowd_count", &P::crowd_count, "number of moving disc obstacles").in(0, 1000),
        param("crowd_speed", &P::crowd_speed, "speed of the moving obstacles (m/s)")
            .in(0.0, 5.0),
        param("max_failed_decisions", &P::max_failed_decisions,
              "consecutive failed decisions before giving up")
            .in(1, 1000),
        param("decision_time_limit", &P::decision_time_limit,
              "wall-clock limit of one decision (s, 0: none); over it the episode fails")
            .in(0.0, 1e6),
        param("episode_time_limit", &P::episode_time_limit,
              "wall-clock limit of one episode (s, 0: none); over it the episode fails")
            .in(0.0, 1e6)};
  }
  std::int64_t step_limit() const {
    if (max_steps > 0) return max_steps;
    return fidelity == "waypoint" ? 3000 : 12000;
  }
};

struct Pipeline {
  NavigatorParams params;
  RoadmapParams roadmap_params;
  PluginHandle<MapSourceInterface> map_source;  ///< empty when the config names none
  PluginHandle<GraphExtractorInterface> graph_extractor;
  PluginHandle<FrontierPolicyInterface> frontier_policy;
  PluginHandle<GlobalPlannerInterface> global_planner;
  PluginHandle<MotionControllerInterface> motion_controller;
  PluginInfo map_source_info, graph_extractor_info, frontier_policy_info, global_planner_info,
      motion_controller_info;
  /// What compose chose for the config (e.g. the controller of the fidelity when the named one
  /// drives another), one "file:line: path: ..." line each, for the caller to show.
  std::vector<std::string> notes;
};

/// The global planner a config gets when it names none.
inline constexpr const char* default_global_planner = "roadmap_lazy_astar";

struct ComposeOptions {
  /// The map source may come from the command line (`--map F`) instead of the config.
  bool require_map_source = true;
  /// false: do not create the map source even when the config names one (a navigator on a
  /// robot needs none).
  bool create_map_source = true;
  /// false: leave `Pipeline::frontier_policy` empty; the caller installs its own (the trainer
  /// runs the policy being learned in-process).
  bool create_frontier_policy = true;
};

/// Builds the plugins of `config` and checks every pairing from the capabilities before
/// anything runs: controller and fidelity, moving obstacles and controller, extractor actions
/// and global planner. A privileged policy is checked when the navigator starts (only the
/// simulator has the ground truth). Errors name the config file, line and block.
Result<Pipeline> compose(const NavigatorConfig& config, const Registry& registry,
                         const ComposeOptions& options = {});

/// Repeats `pipeline`'s notes in the log (pegnav/core/log.hpp) and, at the debug level, names
/// each plugin composed with its version and file. `Navigator::create` calls it, as do the
/// CLI's commands.
void log_pipeline(const Pipeline& pipeline);

}  // namespace pegnav
