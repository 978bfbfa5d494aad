#include "pegnav/nav/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <fmt/core.h>

#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"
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

std::vector<Point2> to_points(const Roadmap& g, const std::vector<RoadmapVertex>& path) {
  std::vector<Point2> out;
  out.reserve(path.size());
  for (auto v : path) out.push_back(g[v].position);
  return out;
}

bool finite(const ControlOutput& o) {
  const Pose2 n = o.next_pose.value_or(Pose2{});
  return std::isfinite(o.command.v) && std::isfinite(o.command.omega) && std::isfinite(n.x) &&
         std::isfinite(n.y) && std::isfinite(n.theta);
}

/// Seeds that differ per purpose but follow from the episode seed alone.
std::uint64_t derive(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (salt + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// The episode's moving parts; one decision or control step at a time.
class Episode {
 public:
  Episode(Pipeline& p, const Scenario& s, std::uint64_t seed)
      : p_(p),
        params_(p.params),
        scenario_(s),
        seed_(seed),
        lidar_(LidarParams{params_.lidar_range, params_.lidar_resolution_deg, params_.lidar_noise}),
        robot_params_{params_.robot_radius, params_.max_speed, params_.max_turn_rate,
                      params_.control_period},
        belief_(s.ground_truth.width(), s.ground_truth.height(), s.ground_truth.resolution(),
                s.ground_truth.origin(), Cell::unknown),
        builder_(p.roadmap_params, derive(seed, 1)),
        rng_(derive(seed, 2)),
        crowd_(CrowdParams{params_.crowd_count, params_.crowd_speed, 0.3}, s.ground_truth,
               derive(seed, 3), s.start.position()),
        waypoint_mode_(params_.fidelity == "waypoint") {}

  EpisodeResult run(EpisodeRecording* rec);

 private:
  void sense();
  /// Chooses a waypoint and hands its path to the controller; false when none could be had.
  bool decide();
  std::optional<std::vector<Point2>> plan_to_goal_if_visible();
  std::optional<std::vector<RoadmapVertex>> plan(RoadmapVertex target);
  bool retreat(const std::vector<TrajectorySample>& trajectory);
  /// Removes the edge of the current route nearest to the robot (the controller got stuck).
  void drop_stuck_edge();

  Pipeline& p_;
  const NavigatorParams& params_;
  const Scenario& scenario_;
  std::uint64_t seed_;
  Lidar lidar_;
  RobotParams robot_params_;
  OccupancyGrid belief_;
  RoadmapBuilder builder_;
  std::mt19937_64 rng_;
  Crowd crowd_;
  bool waypoint_mode_;

  Pose2 pose_{};
  Twist velocity_{};
  Point2 goal_{};
  Scan scan_;
  std::vector<CellIndex> newly_free_;
  std::vector<DynamicObstacle> seen_;
  std::vector<Point2> blacklist_;
  std::optional<Point2> waypoint_;
  std::vector<RoadmapVertex> route_;   // roadmap vertices of the path being followed
  bool heading_for_goal_ = false;      // the current path ends at the goal (direct rule)
  bool retreating_ = false;            // following the trajectory back (stuck recovery)
  std::uint64_t goal_rule_after_ = 0;  // the direct rule waits until this decision
  PolicyInput last_input_;
  std::vector<Point2> approach_;                            // scratch of the goal rule
  std::vector<std::pair<double, RoadmapVertex>> near_;      // scratch of the goal rule
  std::vector<char> reachable_;                             // scratch of decide

  std::uint64_t decisions_ = 0;
  double decision_ms_ = 0.0;
  double travelled_ = 0.0;  // path length so far (NavState::travelled)
  double map_nodes_ = 0.0;
  std::uint64_t extractions_ = 0;  // decisions that asked the policy (not the goal rule)
};

void Episode::sense() {
  lidar_.scan_into(scenario_.ground_truth, pose_, crowd_.obstacles(), rng_, scan_);
  newly_free_.clear();
  integrate(belief_, scan_, &newly_free_);
  builder_.update(belief_, newly_free_, pose_);
  seen_.clear();
  for (const auto& o : crowd_.obstacles())
    if (distance(o.position, pose_.position()) <= params_.lidar_range) seen_.push_back(o);
}

std::optional<std::vector<Point2>> Episode::plan_to_goal_if_visible() {
  // Once the goal is observed and reachable on the roadmap, it becomes the waypoint. The robot
  // only has to come within the goal tolerance, so a goal next to a wall (where the robot's
  // disc does not fit) is approached at the nearest observed point where it does: the goal
  // itself, else points on rings of 1/4 and 1/2 of the tolerance around it.
  if (builder_.robot_vertex() == no_vertex) return std::nullopt;
  const double r = params_.robot_radius;
  approach_.clear();
  approach_.push_back(goal_);
  for (double ring : {0.25, 0.5})
    for (int k = 0; k < 12; ++k) {
      const double a = k * (M_PI / 6.0);
      approach_.push_back(goal_ + ring * params_.goal_tolerance * Point2{std::cos(a), std::sin(a)});
    }
  std::erase_if(approach_, [&](Point2 q) {
    return belief_.at(q) != Cell::free || disc_collides(belief_, q, r, true);
  });
  if (approach_.empty()) return std::nullopt;

  // Roadmap nodes that may see an approach point, nearest first.
  const Roadmap& g = builder_.graph();
  near_.clear();
  for (auto v : boost::make_iterator_range(boost::vertices(g))) {
    const double d = distance(g[v].position, goal_);
    if (d <= params_.lidar_range) near_.emplace_back(d, v);
  }
  std::sort(near_.begin(), near_.end());
  if (near_.size() > 12) near_.resize(12);
  for (const auto& [d, v] : near_) {
    (void)d;
    const Point2 from = g[v].position;
    for (const Point2 q : approach_) {
      if (sweep_collides(belief_, from, q, r, true)) continue;
      auto path = plan(v);
      if (!path) break;  // this node is cut off: try the next one
      route_ = *path;
      auto points = to_points(g, *path);
      points.push_back(q);
      return points;
    }
  }
  return std::nullopt;
}

std::optional<std::vector<RoadmapVertex>> Episode::plan(RoadmapVertex target) {
  // A* with lazy edge checks: edges the robot can no longer drive along (a wall seen after the
  // edge was laid) are dropped and the search is repeated.
  for (int attempt = 0; attempt < 8; ++attempt) {
    auto path = astar(builder_.graph(), builder_.robot_vertex(), target);
    if (!path || builder_.remove_blocked_edges(belief_, *path) == 0) return path;
  }
  return std::nullopt;
}

void Episode::drop_stuck_edge() {
  // The roadmap's clearance test passed this edge but the controller, with its safety
  // margin, could not drive it (typically a corner cut close): the edge the robot is nearest
  // to goes, so the next plan routes around it instead of sending the robot back.
  if (const std::size_t i = nearest_segment(builder_.graph(), route_, pose_.position()))
    builder_.remove_edge(route_[i - 1], route_[i]);
  route_.clear();
}

bool Episode::retreat(const std::vector<TrajectorySample>& trajectory) {
  std::vector<Point2> back{pose_.position()};
  double length = 0.0;
  for (auto it = trajectory.rbegin(); it != trajectory.rend() && length < 2.0; ++it) {
    const Point2 q = it->pose.position();
    if (distance(q, back.back()) < 0.2) continue;
    length += distance(q, back.back());
    back.push_back(q);
  }
  if (back.size() < 2) return false;
  return p_.motion_controller->set_path(back).ok();
}

bool Episode::decide() {
  const auto t0 = Clock::now();
  route_.clear();
  std::vector<Point2> points;
  std::optional<std::vector<Point2>> direct;
  if (decisions_ >= goal_rule_after_) direct = plan_to_goal_if_visible();
  heading_for_goal_ = direct.has_value();
  if (direct) {
    points = std::move(*direct);
    waypoint_ = goal_;
  } else {
    NavState state = builder_.nav_state(belief_, pose_, goal_);
    state.travelled = travelled_;
    auto input = p_.graph_extractor->extract(state);
    if (!input) throw std::runtime_error("graph extractor: " + input.error().message);
    if (auto v = validate(*input); !v) throw std::runtime_error(v.error().message);
    // Blacklisted waypoints (the controller got stuck on them) are not offered again.
    if (!blacklist_.empty()) {
      std::erase_if(input->action_indices, [&](std::int32_t a) {
        const Point2 q = input->positions[static_cast<std::size_t>(a)];
        return std::any_of(blacklist_.begin(), blacklist_.end(), [&](Point2 b) {
          return distance(b, q) < params_.blacklist_radius;
        });
      });
    }
    // Frontier nodes outside the robot's part of the roadmap cannot be planned to (a node
    // whose edges all failed): they are not offered rather than tried and blacklisted, since
    // the blacklist radius would also take reachable frontiers next to them.
    mark_connected(builder_.graph(), builder_.robot_vertex(), reachable_);
    std::erase_if(input->action_indices, [&](std::int32_t a) {
      const RoadmapVertex v = input->vertices[static_cast<std::size_t>(a)];
      return v != no_vertex && (v >= reachable_.size() || !reachable_[v]);
    });
    map_nodes_ += static_cast<double>(input->node_count());
    ++extractions_;
    if (input->action_indices.empty()) {
      last_input_ = std::move(*input);
      decision_ms_ += ms_since(t0);
      ++decisions_;
      return false;
    }
    PolicyContext ctx{&state, (p_.frontier_policy_info.capabilities & capability::privileged)
                                  ? &scenario_
                                  : nullptr};
    auto choice = p_.frontier_policy->select(*input, ctx);
    if (!choice) throw std::runtime_error("frontier policy: " + choice.error().message);
    const auto node = static_cast<std::size_t>(input->action_indices[*choice]);
    const RoadmapVertex target = input->vertices[node];
    waypoint_ = input->positions[node];
    last_input_ = std::move(*input);
    const Roadmap& g = builder_.graph();
    std::optional<std::vector<RoadmapVertex>> path;
    if (target != no_vertex) path = plan(target);
    if (!path) {
      blacklist_.push_back(*waypoint_);
      decision_ms_ += ms_since(t0);
      ++decisions_;
      return false;
    }
    points = to_points(g, *path);
    route_ = std::move(*path);
  }
  decision_ms_ += ms_since(t0);
  ++decisions_;
  if (auto r = p_.motion_controller->set_path(points); !r)
    throw std::runtime_error("motion controller: " + r.error().message);
  return true;
}

EpisodeResult Episode::run(EpisodeRecording* rec) {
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
    r.decisions = decisions_;
    r.decision_ms_mean = decisions_ ? decision_ms_ / static_cast<double>(decisions_) : 0.0;
    r.avg_map_nodes = extractions_ ? map_nodes_ / static_cast<double>(extractions_) : 0.0;
    r.explored_area_m2 = known_area(belief_);
    r.spl = spl(r.success, r.shortest_length_m, r.path_length_m);
    r.wall_ms = ms_since(wall0);
    if (rec) {
      rec->belief = belief_;
      rec->roadmap = builder_.graph();
      rec->last_input = last_input_;
      rec->last_waypoint = waypoint_;
    }
    return r;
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

  if (auto e = p_.graph_extractor->reset(); !e) return finish(EpisodeStatus::error, e.error().message);
  if (auto e = p_.frontier_policy->reset(seed_); !e)
    return finish(EpisodeStatus::error, e.error().message);
  if (auto e = p_.motion_controller->reset(); !e)
    return finish(EpisodeStatus::error, e.error().message);

  const std::int64_t limit = params_.step_limit();
  const double dt = params_.control_period;
  std::size_t leg = 0;
  goal_ = scenario_.goals[0];
  double t = 0.0;
  double leg_length0 = 0.0, leg_time0 = 0.0;
  std::uint64_t leg_steps0 = 0;
  bool need_decision = true;
  int failed = 0;
  r.trajectory.push_back({0.0, pose_});

  try {
    for (std::int64_t step = 0;; ++step) {
      sense();
      if (distance(pose_.position(), goal_) <= params_.goal_tolerance) {
        auto& L = r.legs[leg];
        L.reached = true;
        L.path_length_m = r.path_length_m - leg_length0;
        L.time_s = t - leg_time0;
        L.steps = r.steps - leg_steps0;
        L.explored_area_m2 = known_area(belief_);
        if (++leg == scenario_.goals.size()) return finish(EpisodeStatus::reached, "goal reached");
        goal_ = scenario_.goals[leg];
        leg_length0 = r.path_length_m;
        leg_time0 = t;
        leg_steps0 = r.steps;
        blacklist_.clear();
        need_decision = true;
      }
      if (step >= limit)
        return finish(EpisodeStatus::timeout,
                      "step limit " + std::to_string(limit) + " reached before the goal");
      if (params_.episode_time_limit > 0.0 && ms_since(wall0) > 1e3 * params_.episode_time_limit)
        return finish(EpisodeStatus::timeout, fmt::format("episode over episode_time_limit {:g} s",
                                                          params_.episode_time_limit));

      if (need_decision) {
        const auto decision0 = Clock::now();
        const bool decided = decide();
        if (params_.decision_time_limit > 0.0 &&
            ms_since(decision0) > 1e3 * params_.decision_time_limit)
          return finish(
              EpisodeStatus::timeout,
              fmt::format("decision over decision_time_limit {:g} s", params_.decision_time_limit));
        if (!decided) {
          if (++failed >= params_.max_failed_decisions)
            return finish(EpisodeStatus::stuck,
                          "no reachable waypoint after " + std::to_string(failed) +
                              " consecutive decisions");
          // Nothing to follow: let the sensor see a little more by turning in place.
          velocity_ = Twist{0.0, params_.max_turn_rate};
          pose_ = integrate_motion(robot_params_, pose_, velocity_);
          ++r.steps;
          t += dt;
          r.trajectory.push_back({t, pose_});
          crowd_.step(dt);
          continue;
        }
        need_decision = false;
        if (rec && rec->on_decision) {
          DecisionView view;
          view.decision = decisions_;
          view.belief = &belief_;
          view.roadmap = &builder_.graph();
          view.input = heading_for_goal_ ? nullptr : &last_input_;
          view.robot = pose_;
          view.waypoint = waypoint_;
          view.trajectory = r.trajectory;
          view.obstacles = crowd_.obstacles();
          rec->on_decision(view);
        }
      }

      ControlInput in;
      in.pose = pose_;
      in.velocity = velocity_;
      const OccupancyGrid local = local_window(belief_, pose_.position(), params_.local_window);
      in.local_map = &local;
      in.obstacles = seen_;
      in.dt = dt;
      auto out = p_.motion_controller->compute(in);
      if (!out) throw std::runtime_error("motion controller: " + out.error().message);
      if (!finite(*out)) throw std::runtime_error("motion controller: non-finite output");

      switch (out->status) {
        case ControlStatus::following:
          if (!retreating_) failed = 0;
          break;
        case ControlStatus::replan:
        case ControlStatus::arrived:
          if (!retreating_) failed = 0;
          retreating_ = false;
          need_decision = true;
          break;
        case ControlStatus::stuck:
          if (!retreating_) drop_stuck_edge();
          if (waypoint_) blacklist_.push_back(*waypoint_);
          // Stuck on the way to the goal itself: let the policy lead for a few decisions, so
          // the goal is approached again from elsewhere.
          if (heading_for_goal_) goal_rule_after_ = decisions_ + 3;
          if (++failed >= params_.max_failed_decisions)
            return finish(EpisodeStatus::stuck, "the motion controller is stuck");
          // Recovery: retrace the robot's own (collision-free) trajectory for a couple of
          // metres before the next decision, out of the corner it got wedged in.
          if (!retreating_ && retreat(r.trajectory)) {
            retreating_ = true;
            break;
          }
          retreating_ = false;
          need_decision = true;
          break;
      }

      Pose2 next = pose_;
      if (waypoint_mode_) {
        if (out->next_pose) next = *out->next_pose;
      } else {
        velocity_ = out->command;
        next = integrate_motion(robot_params_, pose_, velocity_);
      }
      const double moved = distance(pose_.position(), next.position());
      if (moved > 0.0) {
        if (sweep_collides(scenario_.ground_truth, pose_.position(), next.position(),
                           params_.robot_radius) ||
            std::any_of(crowd_.obstacles().begin(), crowd_.obstacles().end(),
                        [&](const DynamicObstacle& o) {
                          return distance(o.position, next.position()) <
                                 o.radius + params_.robot_radius;
                        })) {
          // A collision is counted and the robot does not pass through: it stays put.
          ++r.collisions;
          velocity_ = Twist{};
          next = Pose2{pose_.x, pose_.y, next.theta};
          need_decision = true;
        } else {
          r.path_length_m += moved;
          travelled_ += moved;
        }
      }
      pose_ = next;
      ++r.steps;
      t += waypoint_mode_ ? std::max(moved, 1e-9) / params_.max_speed : dt;
      r.trajectory.push_back({t, pose_});
      crowd_.step(waypoint_mode_ ? std::max(moved, 1e-9) / params_.max_speed : dt);
    }
  } catch (const std::exception& e) {
    return finish(EpisodeStatus::error, e.what());
  }
}

}  // namespace

double spl(bool success, double shortest, double travelled) {
  if (!success || shortest <= 0.0) return success ? 1.0 : 0.0;
  return shortest / std::max(travelled, shortest);
}

EpisodeResult run_episode(Pipeline& pipeline, const Scenario& scenario, std::uint64_t seed,
                          EpisodeRecording* recording) {
  Episode e(pipeline, scenario, seed);
  return e.run(recording);
}

}  // namespace pegnav
