#include "pegnav/nav/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <utility>

#include <fmt/core.h>

#include "pegnav/core/random.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/nav/simulated_scan.hpp"
#include "pegnav/sim/crowd.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"
#include "pegnav/world/geodesic.hpp"

namespace pegnav {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double known_area(const OccupancyGrid& belief) {
  const auto known = static_cast<double>(
      std::count_if(belief.cells().begin(), belief.cells().end(),
                    [](Cell c) { return c != Cell::unknown; }));
  return known * belief.resolution() * belief.resolution();
}

EpisodeStatus status_of(const Command& c) {
  if (c.state == NavigationState::reached) return EpisodeStatus::reached;
  switch (c.fail_reason) {
    case FailReason::step_limit:
    case FailReason::time_limit: return EpisodeStatus::timeout;
    case FailReason::stuck: return EpisodeStatus::stuck;
    default: return EpisodeStatus::error;
  }
}

/// The simulated world around a Navigator: ground truth, LiDAR, robot and crowd. It senses,
/// hands the Navigator an observation, applies its command and checks for collisions.
class SimulatedEpisode {
 public:
  SimulatedEpisode(Pipeline& p, const Scenario& s, std::uint64_t seed)
      : params_(p.params),
        scenario_(s),
        seed_(seed),
        nav_(p, NavigatorOptions{&s}),
        lidar_(LidarParams{params_.lidar_range, params_.lidar_resolution_deg, params_.lidar_noise}),
        robot_params_{params_.robot_radius, params_.max_speed, params_.max_turn_rate,
                      params_.control_period},
        rng_(derive_seed(seed, 2)),
        crowd_(CrowdParams{params_.crowd_count, params_.crowd_speed, 0.3}, s.ground_truth,
               derive_seed(seed, 3), s.start.position()) {}

  EpisodeResult run(EpisodeRecording* rec);

 private:
  /// The scan at the current pose, as a LaserScan (no return: +inf).
  LaserScan sense();

  const NavigatorParams& params_;
  const Scenario& scenario_;
  std::uint64_t seed_;
  Navigator nav_;
  Lidar lidar_;
  RobotParams robot_params_;
  std::mt19937_64 rng_;
  Crowd crowd_;
  Pose2 pose_{};
  std::vector<char> touching_;  ///< per disc: in contact with the robot after the last step
  Scan scan_;
  std::vector<float> ranges_;
};

LaserScan SimulatedEpisode::sense() {
  lidar_.scan_into(scenario_.ground_truth, pose_, crowd_.obstacles(), rng_, scan_);
  return simulated_laser_scan(scan_, params_.lidar_range, ranges_);
}

EpisodeResult SimulatedEpisode::run(EpisodeRecording* rec) {
  const auto wall0 = Clock::now();
  EpisodeResult r;
  r.map = scenario_.map_id;
  r.seed = seed_;
  r.resolution_m = scenario_.ground_truth.resolution();
  r.start = scenario_.start;
  r.goals = scenario_.goals;

  auto finish = [&](EpisodeStatus status, std::string reason) {
    r.status = status;
    r.reason = std::move(reason);
    r.success = status == EpisodeStatus::reached;
    const NavigatorStats& st = nav_.stats();
    r.decisions = st.decisions;
    r.decision_ms_mean = st.decisions ? st.decision_ms / static_cast<double>(st.decisions) : 0.0;
    r.avg_map_nodes = st.extractions ? st.map_nodes / static_cast<double>(st.extractions) : 0.0;
    r.explored_area_m2 = known_area(nav_.belief());
    r.spl = spl(r.success, r.shortest_length_m, r.path_length_m);
    r.wall_ms = ms_since(wall0);
    if (rec) {
      rec->belief = nav_.belief();
      rec->roadmap = nav_.roadmap();
      rec->last_input = nav_.policy_graph();
      rec->last_waypoint = nav_.waypoint();
    }
    return std::move(r);  // every caller returns it at once
  };

  pose_ = scenario_.start;
  if (scenario_.goals.empty()) return finish(EpisodeStatus::error, "the scenario has no goal");
  if (disc_collides(scenario_.ground_truth, pose_.position(), params_.robot_radius))
    return finish(EpisodeStatus::error, "the start lies inside an obstacle");

  // Shortest paths on the ground truth, leg by leg; an unreachable goal ends the episode at once.
  {
    Point2 from = pose_.position();
    for (const auto& g : scenario_.goals) {
      auto len = shortest_path_length(scenario_.ground_truth, from, g, params_.robot_radius);
      if (!len) len = shortest_path_length(scenario_.ground_truth, from, g, 0.0);
      if (!len)
        return finish(EpisodeStatus::unreachable,
                      "goal (" + std::to_string(g.x) + ", " + std::to_string(g.y) +
                          ") is not reachable from the start on the ground truth");
      LegResult leg;
      leg.goal = g;
      leg.shortest_length_m = *len;
      r.legs.push_back(leg);
      r.shortest_length_m += *len;
      from = g;
    }
  }

  if (auto e = nav_.reset(pose_, scenario_.goals, extent_of(scenario_.ground_truth), seed_); !e)
    return finish(EpisodeStatus::error, e.error().message);

  const bool waypoint_mode = params_.fidelity == "waypoint";
  double t = 0.0;
  double leg_length0 = 0.0, leg_time0 = 0.0;
  std::uint64_t leg_steps0 = 0;
  std::size_t leg = 0;
  bool bumped = false;
  r.trajectory.push_back({0.0, pose_});

  for (;;) {
    Observation obs;
    obs.pose = pose_;
    obs.stamp = t;
    obs.scan = sense();
    obs.obstacles = crowd_.obstacles();  // the Navigator keeps those within its LiDAR range
    obs.bumped = std::exchange(bumped, false);
    auto cmd = nav_.step(obs);
    if (!cmd) return finish(EpisodeStatus::error, cmd.error().message);
    for (; leg < std::min(cmd->leg, r.legs.size()); ++leg) {  // legs reached in this step
      auto& L = r.legs[leg];
      L.reached = true;
      L.path_length_m = r.path_length_m - leg_length0;
      L.time_s = t - leg_time0;
      L.steps = r.steps - leg_steps0;
      L.explored_area_m2 = known_area(nav_.belief());
      leg_length0 = r.path_length_m;
      leg_time0 = t;
      leg_steps0 = r.steps;
    }
    if (cmd->state != NavigationState::driving) return finish(status_of(*cmd), cmd->reason);
    if (params_.episode_time_limit > 0.0 && ms_since(wall0) > 1e3 * params_.episode_time_limit)
      return finish(EpisodeStatus::timeout, fmt::format("episode over episode_time_limit {:g} s",
                                                        params_.episode_time_limit));

    if (cmd->decided && rec && rec->on_decision) {
      DecisionView view;
      view.decision = nav_.stats().decisions;
      view.belief = &nav_.belief();
      view.roadmap = &nav_.roadmap();
      view.input = nav_.heading_for_goal() ? nullptr : &nav_.policy_graph();
      view.robot = pose_;
      view.waypoint = nav_.waypoint();
      view.trajectory = r.trajectory;
      view.obstacles = crowd_.obstacles();
      rec->on_decision(view);
    }

    const Pose2 next = waypoint_mode && cmd->next_pose
                           ? *cmd->next_pose
                           : integrate_motion(robot_params_, pose_, cmd->twist);
    Pose2 moved_to = next;
    const double moved = distance(pose_.position(), next.position());
    // The robot and the crowd move over the same step; the robot is checked against where the
    // discs are at its end (as a controller that predicts them plans it). The crowd ignores the
    // robot (Crowd), so a contact the robot would have had standing still is the crowd's.
    const auto discs = crowd_.obstacles();
    const double r_robot = params_.robot_radius;
    crowd_.step(cmd->duration);
    if (moved > 0.0) {
      // The robot's own collision: a move through a wall, or one that ends in a disc where
      // standing still would not. A disc that reaches the robot's place anyway is walking into
      // it: the robot may move (evade) and the contact is the crowd's.
      const auto into_disc = [&](const DynamicObstacle& o) {
        const double touch = o.radius + r_robot;
        return distance(o.position, next.position()) < touch &&
               distance(o.position, pose_.position()) >= touch;
      };
      if (sweep_collides(scenario_.ground_truth, pose_.position(), next.position(), r_robot) ||
          std::any_of(discs.begin(), discs.end(), into_disc)) {
        // A collision is counted and the robot does not pass through: it stays put.
        ++r.collisions;
        moved_to = Pose2{pose_.x, pose_.y, next.theta};
        bumped = true;
      } else {
        r.path_length_m += moved;
      }
    }
    pose_ = moved_to;
    ++r.steps;
    t += cmd->duration;
    r.trajectory.push_back({t, pose_});
    // A contact that begins now is a disc walking into the robot: a move of the robot's own
    // into one was refused above. Counted apart from the robot's collisions.
    touching_.resize(discs.size(), 0);
    for (std::size_t i = 0; i < discs.size(); ++i) {
      const bool touch = distance(discs[i].position, pose_.position()) < discs[i].radius + r_robot;
      r.crowd_contacts += touch && !touching_[i];
      touching_[i] = touch;
    }
  }
}

}  // namespace

LaserScan simulated_laser_scan(const Scan& scan, double range_max, std::vector<float>& ranges) {
  laser_ranges(scan, ranges);
  LaserScan s;
  s.ranges = ranges;
  s.angle_min = -M_PI;
  s.angle_increment = ranges.empty() ? 0.0 : 2.0 * M_PI / static_cast<double>(ranges.size());
  s.range_min = 0.0;
  s.range_max = range_max;
  s.dynamic = scan.dynamic;
  return s;
}

std::vector<Point2> trajectory_positions(std::span<const TrajectorySample> samples) {
  std::vector<Point2> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s.pose.position());
  return out;
}

double spl(bool success, double shortest, double travelled) {
  if (!success || shortest <= 0.0) return success ? 1.0 : 0.0;
  return shortest / std::max(travelled, shortest);
}

EpisodeResult run_episode(Pipeline& pipeline, const Scenario& scenario, std::uint64_t seed,
                          EpisodeRecording* recording) {
  SimulatedEpisode e(pipeline, scenario, seed);
  return e.run(recording);
}

}  // namespace pegnav
