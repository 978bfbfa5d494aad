#include "waypoint/waypoint.hpp"

#include <cmath>
#include <string>

#include "pegnav/sim/robot.hpp"

namespace pegnav::control {

namespace {
constexpr const char* who = "waypoint";
}

Result<void> Waypoint::set_path(std::span<const Point2> path) {
  if (auto r = check_path(path, who); !r) return r;
  path_ = Polyline(path);
  has_path_ = true;
  s_ = 0.0;
  first_ = true;
  steps_ = 0;
  stuck_ = false;
  return ok();
}

void Waypoint::reset() {
  path_ = Polyline();
  has_path_ = false;
  s_ = 0.0;
  first_ = true;
  steps_ = 0;
  stuck_ = false;
}

Result<ControlOutput> Waypoint::compute(const ControlInput& in) {
  if (!has_path_)
    return make_error(Errc::invalid_input, std::string(who) + ": compute() before set_path()");
  if (!in.local_map || in.local_map->width() <= 0 || in.local_map->height() <= 0)
    return make_error(Errc::invalid_input, std::string(who) + ": compute(): no local map");
  if (!finite_pose(in.pose))
    return make_error(Errc::invalid_input, std::string(who) + ": compute(): pose is not finite");

  ControlOutput out;
  out.next_pose = in.pose;  // arrived / stuck: stay
  if (stuck_) {
    out.status = ControlStatus::stuck;
    return out;
  }
  const Point2 p = in.pose.position();
  const double L = path_.length();
  // The first projection after set_path searches the whole path (the robot may start
  // anywhere on it); later ones a window ahead, so a hairpin cannot make s jump.
  const double window = first_ ? L : s_ + 2.0 * p_.step + p_.goal_tolerance;
  s_ = std::max(s_, path_.project(p, s_, window));
  first_ = false;
  if (distance(p, path_.back()) <= p_.goal_tolerance && L - s_ <= p_.step + p_.goal_tolerance) {
    out.status = ControlStatus::arrived;
    return out;
  }
  ++steps_;

  const double s_target = std::min(s_ + p_.step, L);
  Point2 next = path_.at(s_target);
  // Off the path (or a one-point path): never move farther than one step.
  if (const double d = distance(p, next); d > p_.step) next = p + (p_.step / d) * (next - p);
  bool blocked = sweep_collides(*in.local_map, p, next, in.robot_radius, false);
  if (blocked && path_.points().size() > 1) {
    // The chord rounds a vertex through an obstacle: stop at the first vertex on the way.
    const std::size_t seg = path_.segment_at(s_);
    for (std::size_t i = seg + 1; i < path_.points().size() && path_.vertex_s(i) < s_target; ++i) {
      if (path_.vertex_s(i) <= s_ + 1e-9) continue;
      const Point2 v = path_.points()[i];
      if (distance(p, v) <= p_.step + 1e-9 &&
          !sweep_collides(*in.local_map, p, v, in.robot_radius, false)) {
        next = v;
        blocked = false;
      }
      break;
    }
  }
  if (blocked) {
    // The path itself grazes an obstacle (a roadmap edge laid before the wall beside it was
    // seen): slide past it with the smallest turn, up to 60 degrees off the path, that keeps
    // the disc clear and still closes in on the target point.
    const Point2 target = path_.at(s_target);
    const Point2 d = next - p;
    const double len = norm(d), base = std::atan2(d.y, d.x);
    for (int k = 1; blocked && len > 1e-9 && k <= 8; ++k) {
      const double turn = ((k + 1) / 2) * (M_PI / 12.0) * (k % 2 ? 1.0 : -1.0);
      const Point2 q = p + len * Point2{std::cos(base + turn), std::sin(base + turn)};
      if (distance(q, target) < distance(p, target) &&
          !sweep_collides(*in.local_map, p, q, in.robot_radius, false)) {
        next = q;
        blocked = false;
      }
    }
  }
  if (blocked) {
    stuck_ = true;
    out.status = ControlStatus::stuck;
    return out;
  }
  const Point2 d = next - p;
  const double heading = norm(d) > 1e-12 ? std::atan2(d.y, d.x) : in.pose.theta;
  out.next_pose = Pose2{next.x, next.y, heading};
  out.status = (p_.replan_steps > 0 && steps_ >= p_.replan_steps) ? ControlStatus::replan
                                                                  : ControlStatus::following;
  return out;
}

}  // namespace pegnav::control
