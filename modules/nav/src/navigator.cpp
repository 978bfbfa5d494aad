#include "pegnav/nav/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/core.h>

#include "pegnav/core/random.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

namespace pegnav {

namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

bool finite(Pose2 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }
bool finite(Point2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

bool finite(const ControlOutput& o) {
  return std::isfinite(o.command.v) && std::isfinite(o.command.omega) &&
         (!o.next_pose || finite(*o.next_pose));
}

Error invalid(std::string message) { return Error{Errc::invalid_input, std::move(message)}; }


/// The largest scan a step accepts (a 0.01 degree scanner has 36 000 beams).
constexpr std::size_t max_beams = 1'000'000;

}  // namespace

struct Navigator::Impl final : RoadmapEditor {
  Impl(Pipeline& p, NavigatorOptions o)
      : pipe(&p),
        params(p.params),
        options(o),
        robot_params{params.robot_radius, params.max_speed, params.max_turn_rate,
                     params.control_period},
        builder(p.roadmap_params, 0),
        waypoint_mode(params.fidelity == "waypoint") {}

  bool remove_edge(RoadmapVertex a, RoadmapVertex b) noexcept override {
    return builder.remove_edge(a, b);
  }

  Result<void> reset(Pose2 start, std::vector<Point2> goal_list, const GridExtent& e,
                     std::uint64_t seed);
  Result<Command> step(const Observation& obs);

  Result<void> check(const Observation& obs) const;
  void sense(const Observation& obs);
  void announce_changes(const Observation& obs);
  PlanningContext planning_context();
  /// Chooses a waypoint and hands its path to the controller; false when none could be had.
  /// Throws on a plugin error.
  bool decide();
  Command end(NavigationState s, FailReason why, std::string text);

  Pipeline* pipe;
  std::unique_ptr<Pipeline> owned;
  const NavigatorParams& params;  ///< the pipeline's
  NavigatorOptions options;
  RobotParams robot_params;
  RoadmapBuilder builder;
  bool waypoint_mode;

  // The navigation.
  bool started = false;
  NavigationState state = NavigationState::driving;
  std::string reason;
  std::vector<Point2> goals;
  std::size_t leg = 0;
  OccupancyGrid belief;
  Pose2 pose{};
  Twist velocity{};
  std::vector<Pose2> trajectory;
  std::optional<Point2> waypoint;
  std::vector<Point2> path;
  PolicyInput last_input;
  bool heading_for_goal = false;
  bool need_decision = true;
  bool recovering = false;  // following the path the global planner's recover() returned
  int failed = 0;
  // Waypoints the controller counted as reached on the step they were chosen, with the robot
  // still where they were chosen: not offered again until the robot has moved (else a policy
  // that prefers such a node, e.g. a roadmap node within the controller's tolerance, would
  // choose it on every step and the robot would stand still).
  std::vector<Point2> reached_here;
  Point2 reached_at{};
  NavigatorStats stats;
  StepTiming timing;

  // Scratch (reused between steps).
  Scan scan;
  std::vector<CellIndex> newly_free;
  std::vector<DynamicObstacle> seen;
};

Result<void> Navigator::Impl::reset(Pose2 start, std::vector<Point2> goal_list,
                                    const GridExtent& e, std::uint64_t seed) {
  started = false;
  if (!finite(start)) return invalid("reset: start: not a finite pose");
  if (goal_list.empty()) return invalid("reset: goals: at least one goal is needed");
  if (!(std::isfinite(e.min_x) && std::isfinite(e.min_y) && std::isfinite(e.max_x) &&
        std::isfinite(e.max_y) && std::isfinite(e.resolution) && e.resolution > 0.0))
    return invalid("reset: extent: needs finite bounds and a resolution > 0");
  const double wx = (e.max_x - e.min_x) / e.resolution, wy = (e.max_y - e.min_y) / e.resolution;
  if (!(wx >= 1.0 && wy >= 1.0) || wx * wy > 4.0e8)
    return invalid("reset: extent: " + std::to_string(wx) + " x " + std::to_string(wy) +
                   " cells (needs min < max, at least one cell and at most 4e8 cells)");
  auto inside = [&](Point2 p) {
    return p.x >= e.min_x && p.x <= e.max_x && p.y >= e.min_y && p.y <= e.max_y;
  };
  if (!inside(start.position())) return invalid("reset: start: outside the extent");
  for (std::size_t i = 0; i < goal_list.size(); ++i)
    if (!finite(goal_list[i]) || !inside(goal_list[i]))
      return invalid("reset: goals[" + std::to_string(i) + "]: not finite or outside the extent");
  if ((pipe->frontier_policy_info.capabilities & capability::privileged) && !options.ground_truth)
    return invalid("frontier_policy '" + pipe->frontier_policy_info.name +
                   "' is privileged (it reads the ground truth), and this navigator has none: "
                   "only the simulator can run it");
  if (!pipe->graph_extractor || !pipe->frontier_policy || !pipe->global_planner ||
      !pipe->motion_controller)
    return invalid("reset: the pipeline lacks a plugin");

  if (auto r = pipe->graph_extractor->reset(); !r) return r;
  if (auto r = pipe->frontier_policy->reset(seed); !r) return r;
  if (auto r = pipe->global_planner->reset(); !r) return r;
  if (auto r = pipe->motion_controller->reset(); !r) return r;

  belief = OccupancyGrid(static_cast<int>(std::lround(wx)), static_cast<int>(std::lround(wy)),
                         e.resolution, Point2{e.min_x, e.min_y}, Cell::unknown);
  builder.reset(derive_seed(seed, 1));
  goals = std::move(goal_list);
  leg = 0;
  pose = start;
  velocity = Twist{};
  trajectory.clear();
  waypoint.reset();
  path.clear();
  last_input = PolicyInput{};
  heading_for_goal = false;
  need_decision = true;
  recovering = false;
  failed = 0;
  reached_here.clear();
  stats = NavigatorStats{};
  timing = StepTiming{};
  state = NavigationState::driving;
  reason.clear();
  started = true;
  return ok();
}

Result<void> Navigator::Impl::check(const Observation& obs) const {
  if (!started) return invalid("step: reset() first");
  if (state != NavigationState::driving)
    return invalid("step: the navigation has ended (" + reason + "); reset() to start another");
  if (!finite(obs.pose)) return invalid("step: pose: not finite");
  if (!std::isfinite(obs.stamp)) return invalid("step: stamp: not finite");
  const LaserScan& s = obs.scan;
  if (s.ranges.size() > max_beams)
    return invalid("step: scan.ranges: " + std::to_string(s.ranges.size()) +
                   " beams (at most " + std::to_string(max_beams) + ")");
  if (!s.ranges.empty()) {
    if (!(std::isfinite(s.angle_min) && std::isfinite(s.angle_increment)))
      return invalid("step: scan: angle_min and angle_increment must be finite");
    if (!(std::isfinite(s.range_max) && s.range_max > 0.0))
      return invalid("step: scan.range_max: must be finite and > 0");
    if (!(std::isfinite(s.range_min) && s.range_min >= 0.0 && s.range_min <= s.range_max))
      return invalid("step: scan.range_min: must be in [0, range_max]");
    for (std::size_t i = 0; i < s.ranges.size(); ++i)
      if (s.ranges[i] < 0.0f)
        return invalid("step: scan.ranges[" + std::to_string(i) + "]: negative range " +
                       std::to_string(s.ranges[i]));
    if (!s.dynamic.empty() && s.dynamic.size() != s.ranges.size())
      return invalid("step: scan.dynamic: " + std::to_string(s.dynamic.size()) +
                     " flags for " + std::to_string(s.ranges.size()) + " beams");
  }
  if (const GridPatch* g = obs.prior) {
    if (!(std::isfinite(g->resolution) && g->resolution > 0.0) || !finite(g->origin) ||
        g->width < 0 || g->height < 0 ||
        g->data.size() != static_cast<std::size_t>(g->width) * static_cast<std::size_t>(g->height))
      return invalid("step: prior: needs a resolution > 0, a finite origin and width * height "
                     "cells");
  }
  for (const auto& o : obs.obstacles)
    if (!finite(o.position) || !finite(o.velocity) || !std::isfinite(o.radius) || o.radius < 0.0)
      return invalid("step: obstacles: not finite");
  if (obs.velocity && !(std::isfinite(obs.velocity->v) && std::isfinite(obs.velocity->omega)))
    return invalid("step: velocity: not finite");
  return ok();
}

void Navigator::Impl::sense(const Observation& obs) {
  const auto t0 = Clock::now();
  const LaserScan& s = obs.scan;
  const std::size_t n = s.ranges.size();
  scan.pose = obs.pose;
  scan.angles.resize(n);
  scan.ranges.resize(n);
  scan.hit.resize(n);
  scan.dynamic.assign(s.dynamic.begin(), s.dynamic.end());
  const auto range_max = static_cast<float>(s.range_max);
  const auto range_min = static_cast<float>(s.range_min);
  for (std::size_t i = 0; i < n; ++i) {
    scan.angles[i] = static_cast<float>(s.angle_min + static_cast<double>(i) * s.angle_increment);
    const float r = s.ranges[i];
    if (!std::isfinite(r) || r > range_max) {  // no return: free up to the range
      scan.ranges[i] = range_max;
      scan.hit[i] = 0;
    } else if (r < range_min) {  // no information
      scan.ranges[i] = 0.0f;
      scan.hit[i] = 0;
    } else {
      scan.ranges[i] = r;
      scan.hit[i] = 1;
    }
  }
  newly_free.clear();
  if (n > 0) integrate(belief, scan, &newly_free);
  if (const GridPatch* g = obs.prior) {
    const double c = std::cos(g->origin.theta), sn = std::sin(g->origin.theta);
    for (int y = 0; y < g->height; ++y)
      for (int x = 0; x < g->width; ++x) {
        const std::int8_t v = g->data[static_cast<std::size_t>(y) * g->width + x];
        if (v < 0 || (v > 25 && v < 65)) continue;
        const double lx = (x + 0.5) * g->resolution, ly = (y + 0.5) * g->resolution;
        const Point2 p{g->origin.x + c * lx - sn * ly, g->origin.y + sn * lx + c * ly};
        const CellIndex cell = belief.to_cell(p);
        if (!belief.contains(cell)) continue;
        const Cell now = belief.at(cell);
        if (v >= 65) {
          belief.set(cell, Cell::occupied);
        } else if (now == Cell::unknown) {
          belief.set(cell, Cell::free);
          newly_free.push_back(cell);
        }
      }
  }
  seen.clear();
  for (const auto& o : obs.obstacles)
    if (distance(o.position, obs.pose.position()) <= params.lidar_range) seen.push_back(o);
  const auto t1 = Clock::now();
  timing.sensing = std::chrono::duration<double, std::micro>(t1 - t0).count();
  builder.update(belief, newly_free, obs.pose);
  timing.roadmap = us_since(t1);
}

/// Where `sense` can change the belief (the scan's range around the robot, the prior patch's
/// extent), so that the roadmap update re-tests only the frontier nodes near there.
void Navigator::Impl::announce_changes(const Observation& obs) {
  const double cell = 2.0 * belief.resolution();
  const double reach = (obs.scan.ranges.empty() ? 0.0 : obs.scan.range_max) + cell;
  const Point2 r = obs.pose.position();
  builder.expect_changes_within(r - Point2{reach, reach}, r + Point2{reach, reach});
  if (const GridPatch* g = obs.prior) {
    const double c = std::cos(g->origin.theta), s = std::sin(g->origin.theta);
    const double w = g->width * g->resolution, h = g->height * g->resolution;
    Point2 lo{g->origin.x, g->origin.y}, hi = lo;
    for (const Point2 q : {Point2{w, 0.0}, Point2{0.0, h}, Point2{w, h}}) {
      const Point2 p{g->origin.x + c * q.x - s * q.y, g->origin.y + s * q.x + c * q.y};
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    builder.expect_changes_within(lo - Point2{cell, cell}, hi + Point2{cell, cell});
  }
}

PlanningContext Navigator::Impl::planning_context() {
  PlanningContext c;
  c.roadmap = &builder.graph();
  c.editor = this;
  c.belief = &belief;
  c.robot = pose;
  c.robot_vertex = builder.robot_vertex();
  c.goal = goals[leg];
  c.leg = leg;
  c.goal_tolerance = params.goal_tolerance;
  c.robot_radius = params.robot_radius;
  c.sensor_range = params.lidar_range;
  c.decision = stats.decisions;
  c.recovering = recovering;
  c.trajectory = trajectory;
  return c;
}

bool Navigator::Impl::decide() {
  const auto t0 = Clock::now();
  auto fail = [&](const char* who, const Error& e) {
    throw std::runtime_error(std::string(who) + ": " + e.message);
  };
  auto finish = [&](bool decided) {
    stats.decision_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    ++stats.decisions;
    return decided;
  };
  GlobalPlannerInterface& planner = *pipe->global_planner;
  PlanningContext ctx = planning_context();
  auto t = Clock::now();
  auto direct = planner.plan_to_goal(ctx);
  if (!direct) fail("global planner", direct.error());
  timing.planning += us_since(t);
  heading_for_goal = direct->has_value();
  GlobalPlan plan;
  if (*direct) {
    plan = std::move(**direct);
    waypoint = goals[leg];
  } else if (builder.robot_vertex() == no_vertex) {
    // The robot's own cell is not known free yet (no scan has seen it): nothing to plan on.
    return finish(false);
  } else {
    NavState full = builder.nav_state(belief, pose, goals[leg]);
    full.travelled = stats.travelled;
    full.decision = stats.decisions;
    full.robot_radius = params.robot_radius;
    // A plugin sees what its capabilities grant: extractors read the roadmap (their input),
    // the belief only when they declare it; policies neither unless they declare it.
    auto granted = [&](std::uint64_t caps, bool roadmap) {
      NavState s = full;
      if (!roadmap && !(caps & capability::needs_full_roadmap)) s.roadmap = nullptr;
      if (!(caps & capability::needs_belief_map)) s.belief = nullptr;
      return s;
    };
    t = Clock::now();
    const NavState for_extractor = granted(pipe->graph_extractor_info.capabilities, true);
    auto input = pipe->graph_extractor->extract(for_extractor);
    if (!input) fail("graph extractor", input.error());
    if (auto v = validate(*input); !v) fail("graph extractor", v.error());
    timing.extraction += us_since(t);
    t = Clock::now();
    if (auto r = planner.filter(ctx, *input); !r) fail("global planner", r.error());
    if (!reached_here.empty() && !(pose.position() == reached_at)) reached_here.clear();
    erase_actions_near(*input, reached_here, 1e-9);  // the very nodes
    timing.planning += us_since(t);
    stats.map_nodes += static_cast<double>(input->node_count());
    ++stats.extractions;
    if (input->action_indices.empty()) {
      last_input = std::move(*input);
      return finish(false);
    }
    const std::uint64_t caps = pipe->frontier_policy_info.capabilities;
    const NavState for_policy = granted(caps, false);
    const PolicyContext pctx{&for_policy,
                             (caps & capability::privileged) ? options.ground_truth : nullptr};
    t = Clock::now();
    auto choice = pipe->frontier_policy->select(*input, pctx);
    if (!choice) fail("frontier policy", choice.error());
    timing.policy += us_since(t);
    const auto node = static_cast<std::size_t>(input->action_indices[*choice]);
    waypoint = input->positions[node];
    t = Clock::now();
    auto to = planner.plan_to(ctx, *input, *choice);
    if (!to) fail("global planner", to.error());
    timing.planning += us_since(t);
    last_input = std::move(*input);
    if (!*to) return finish(false);
    plan = std::move(**to);
  }
  finish(true);
  path = std::move(plan.points);
  if (auto r = pipe->motion_controller->set_path(path); !r) fail("motion controller", r.error());
  return true;
}

Command Navigator::Impl::end(NavigationState s, FailReason why, std::string text) {
  state = s;
  reason = std::move(text);
  Command c;
  c.state = s;
  c.fail_reason = why;
  c.reason = reason;
  c.waypoint = waypoint;
  c.leg = leg;
  c.duration = params.control_period;
  if (waypoint_mode) c.next_pose = pose;
  return c;
}

Result<Command> Navigator::Impl::step(const Observation& obs) {
  if (auto r = check(obs); !r) return std::move(r).error();
  timing = StepTiming{};
  if (!trajectory.empty()) stats.travelled += distance(trajectory.back().position(),
                                                       obs.pose.position());
  pose = obs.pose;
  trajectory.push_back(pose);
  if (obs.bumped) {  // the robot stopped against something: decide again
    velocity = Twist{};
    need_decision = true;
  }
  if (obs.velocity) velocity = *obs.velocity;
  const std::uint64_t step_index = stats.steps++;

  try {
    announce_changes(obs);
    sense(obs);
    if (distance(pose.position(), goals[leg]) <= params.goal_tolerance) {
      if (++leg == goals.size()) {
        --leg;
        Command c = end(NavigationState::reached, FailReason::none, "goal reached");
        c.leg = goals.size();
        return c;
      }
      need_decision = true;
    }
    const std::int64_t limit = params.step_limit();
    if (static_cast<std::int64_t>(step_index) >= limit)
      return end(NavigationState::failed, FailReason::step_limit,
                 "step limit " + std::to_string(limit) + " reached before the goal");

    Command c;
    c.leg = leg;
    c.duration = params.control_period;
    if (need_decision) {
      const auto decision0 = Clock::now();
      const bool decided = decide();
      if (params.decision_time_limit > 0.0 &&
          std::chrono::duration<double>(Clock::now() - decision0).count() >
              params.decision_time_limit)
        return end(NavigationState::failed, FailReason::time_limit,
                   fmt::format("decision over decision_time_limit {:g} s",
                               params.decision_time_limit));
      if (!decided) {
        if (++failed >= params.max_failed_decisions)
          return end(NavigationState::failed, FailReason::stuck,
                     "no reachable waypoint after " + std::to_string(failed) +
                         " consecutive decisions");
        // Nothing to follow: let the sensor see a little more by turning in place.
        velocity = Twist{0.0, params.max_turn_rate};
        c.twist = velocity;
        if (waypoint_mode) c.next_pose = integrate_motion(robot_params, pose, velocity);
        c.waypoint = waypoint;
        return c;
      }
      need_decision = false;
      c.decided = true;
    }

    const auto t0 = Clock::now();
    ControlInput in;
    in.pose = pose;
    in.velocity = velocity;
    const OccupancyGrid local = local_window(belief, pose.position(), params.local_window);
    in.local_map = &local;
    in.obstacles = seen;
    in.dt = params.control_period;
    in.robot_radius = params.robot_radius;
    auto out = pipe->motion_controller->compute(in);
    if (!out) throw std::runtime_error("motion controller: " + out.error().message);
    if (!finite(*out)) throw std::runtime_error("motion controller: non-finite output");
    timing.control = us_since(t0);

    switch (out->status) {
      case ControlStatus::following:
        if (!recovering) failed = 0;
        break;
      case ControlStatus::arrived:
        if (c.decided && !recovering && waypoint && !heading_for_goal) {
          if (!(pose.position() == reached_at)) reached_here.clear();
          reached_at = pose.position();
          reached_here.push_back(*waypoint);
        }
        [[fallthrough]];
      case ControlStatus::replan:
        if (!recovering) failed = 0;
        recovering = false;
        need_decision = true;
        break;
      case ControlStatus::stuck: {
        const auto t1 = Clock::now();
        auto back = pipe->global_planner->recover(planning_context());
        if (!back) throw std::runtime_error("global planner: " + back.error().message);
        timing.planning += us_since(t1);
        if (++failed >= params.max_failed_decisions)
          return end(NavigationState::failed, FailReason::stuck, "the motion controller is stuck");
        if (!recovering && *back && pipe->motion_controller->set_path((*back)->points)) {
          path = std::move((*back)->points);
          recovering = true;
          break;
        }
        recovering = false;
        need_decision = true;
        break;
      }
    }

    if (waypoint_mode) {
      c.next_pose = out->next_pose ? *out->next_pose : pose;
      c.duration = std::max(distance(pose.position(), c.next_pose->position()), 1e-9) /
                   params.max_speed;
    } else {
      velocity = out->command;
      c.twist = velocity;
    }
    c.waypoint = waypoint;
    return c;
  } catch (const std::exception& e) {
    return end(NavigationState::failed, FailReason::plugin_error, e.what());
  }
}

Result<Navigator> Navigator::create(const std::filesystem::path& config,
                                    const std::vector<std::string>& overrides,
                                    const Registry& registry, NavigatorOptions options) {
  auto cfg = load_navigator_config(config, overrides);
  if (!cfg) return std::move(cfg).error();
  ComposeOptions co;
  co.require_map_source = false;
  co.create_map_source = false;
  auto p = compose(*cfg, registry, co);
  if (!p) return std::move(p).error();
  log_pipeline(*p);
  return Navigator(std::move(*p), options);
}

Navigator::Navigator(Pipeline& pipeline, NavigatorOptions options)
    : impl_(std::make_unique<Impl>(pipeline, options)) {}

Navigator::Navigator(Pipeline&& pipeline, NavigatorOptions options) {
  auto owned = std::make_unique<Pipeline>(std::move(pipeline));
  impl_ = std::make_unique<Impl>(*owned, options);
  impl_->owned = std::move(owned);
}

Navigator::Navigator(Navigator&&) noexcept = default;
Navigator& Navigator::operator=(Navigator&&) noexcept = default;
Navigator::~Navigator() = default;

Result<void> Navigator::reset(Pose2 start, std::vector<Point2> goals, const GridExtent& extent,
                              std::uint64_t seed) {
  return impl_->reset(start, std::move(goals), extent, seed);
}
Result<Command> Navigator::step(const Observation& observation) { return impl_->step(observation); }

const NavigatorParams& Navigator::params() const noexcept { return impl_->params; }
NavigationState Navigator::state() const noexcept { return impl_->state; }
const std::string& Navigator::reason() const noexcept { return impl_->reason; }
std::span<const Point2> Navigator::goals() const noexcept { return impl_->goals; }
const OccupancyGrid& Navigator::belief() const noexcept { return impl_->belief; }
const Roadmap& Navigator::roadmap() const noexcept { return impl_->builder.graph(); }
const PolicyInput& Navigator::policy_graph() const noexcept { return impl_->last_input; }
bool Navigator::heading_for_goal() const noexcept { return impl_->heading_for_goal; }
std::optional<Point2> Navigator::waypoint() const noexcept { return impl_->waypoint; }
std::span<const Point2> Navigator::path() const noexcept { return impl_->path; }
std::span<const Pose2> Navigator::trajectory() const noexcept { return impl_->trajectory; }
const NavigatorStats& Navigator::stats() const noexcept { return impl_->stats; }
const StepTiming& Navigator::last_timing() const noexcept { return impl_->timing; }

GridExtent extent_of(const OccupancyGrid& g) {
  return GridExtent{g.origin().x, g.origin().y, g.origin().x + g.extent_x(),
                    g.origin().y + g.extent_y(), g.resolution()};
}

}  // namespace pegnav
