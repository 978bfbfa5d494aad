#include "carrot_dwa/carrot_dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pegnav/sim/robot.hpp"

namespace pegnav::control {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr const char* who = "carrot_dwa";

/// Exact 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012): d[q] =
/// min_r (q - r)^2 + f[r], as the lower envelope of parabolas rooted at each r.
void dt_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<std::size_t>& v,
           std::vector<double>& z) {
  const std::size_t n = f.size();
  d.assign(n, 0.0);
  v.assign(n, 0);
  z.assign(n + 1, 0.0);
  auto cross = [&](std::size_t q, std::size_t r) {
    const double dq = static_cast<double>(q), dr = static_cast<double>(r);
    return ((f[q] + dq * dq) - (f[r] + dr * dr)) / (2.0 * (dq - dr));
  };
  std::size_t k = 0;
  z[0] = -inf;
  z[1] = inf;
  for (std::size_t q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) {  // z[0] = -inf ends the loop at k = 0
      --k;
      s = cross(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (std::size_t q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<double>(q)) ++k;
    const double dq = static_cast<double>(q) - static_cast<double>(v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

/// Distance (m) from each cell centre of a square around the robot to the nearest blocking
/// (occupied, unknown or outside) cell centre. Only the square the rollouts can reach plus
/// the clearance cap matters, so the cost does not grow with the local window's size.
struct CarrotDwa::LocalField {
  const OccupancyGrid* grid = nullptr;
  CellIndex lo{};
  int w = 0, h = 0;
  std::vector<double> metres;

  LocalField(const OccupancyGrid& g, Point2 centre, double half) : grid(&g) {
    const double res = g.resolution();
    const CellIndex c = g.to_cell(centre);
    const int n = static_cast<int>(std::ceil(half / res)) + 1;
    lo = {c.x - n, c.y - n};
    w = h = 2 * n + 1;
    const double big = 1e12;
    std::vector<double> sq(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        sq[static_cast<std::size_t>(y * w + x)] =
            g.at(CellIndex{lo.x + x, lo.y + y}) == Cell::free ? big : 0.0;
    std::vector<double> f, d, z;
    std::vector<std::size_t> v;
    f.resize(static_cast<std::size_t>(h));
    for (int x = 0; x < w; ++x) {
      for (int y = 0; y < h; ++y)
        f[static_cast<std::size_t>(y)] = sq[static_cast<std::size_t>(y * w + x)];
      dt_1d(f, d, v, z);
      for (int y = 0; y < h; ++y)
        sq[static_cast<std::size_t>(y * w + x)] = d[static_cast<std::size_t>(y)];
    }
    f.resize(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        f[static_cast<std::size_t>(x)] = sq[static_cast<std::size_t>(y * w + x)];
      dt_1d(f, d, v, z);
      for (int x = 0; x < w; ++x)
        sq[static_cast<std::size_t>(y * w + x)] = d[static_cast<std::size_t>(x)];
    }
    metres.resize(sq.size());
    for (std::size_t i = 0; i < sq.size(); ++i) metres[i] = std::sqrt(sq[i]) * res;
  }

  /// A lower bound of the distance from p to every blocking cell's square: p is within
  /// res/sqrt(2) of its cell's centre, a square within res/sqrt(2) of its own. -inf outside.
  double lower_bound(Point2 p) const {
    const CellIndex c = grid->to_cell(p);
    const int x = c.x - lo.x, y = c.y - lo.y;
    if (x < 0 || y < 0 || x >= w || y >= h) return -inf;
    return metres[static_cast<std::size_t>(y * w + x)] - 1.4142135623730951 * grid->resolution();
  }

  /// Gap between a point and the nearest blocking cell's boundary (approximately: centre
  /// distance minus half a cell); 0 outside the square.
  double gap(Point2 p) const {
    const CellIndex c = grid->to_cell(p);
    const int x = c.x - lo.x, y = c.y - lo.y;
    if (x < 0 || y < 0 || x >= w || y >= h) return 0.0;
    return std::max(0.0, metres[static_cast<std::size_t>(y * w + x)] - 0.5 * grid->resolution());
  }
};

Result<void> CarrotDwa::set_path(std::span<const Point2> path) {
  if (auto r = check_path(path, who); !r) return r;
  Polyline next(path);
  // Same waypoint: keep the stuck detector running across the navigator's periodic replans.
  const bool same_goal = has_path_ && distance(next.back(), path_.back()) <= p_.goal_tolerance;
  path_ = std::move(next);
  has_path_ = true;
  s_ = 0.0;
  first_ = true;
  steps_ = 0;
  if (!same_goal) reset_detector();
  return ok();
}

void CarrotDwa::reset() {
  path_ = Polyline();
  has_path_ = false;
  s_ = 0.0;
  first_ = true;
  steps_ = 0;
  carrot_ = {};
  reset_detector();
}

void CarrotDwa::reset_detector() {
  detector_steps_ = 0;
  window_start_ = 0;
  window_remaining_ = inf;
  recoveries_ = 0;
  recovery_left_ = 0;
  stuck_ = false;
}

Point2 CarrotDwa::pick_carrot(const ControlInput& in) const {
  const Point2 p = in.pose.position();
  const double s_max = std::min(s_ + p_.lookahead, path_.length());
  const double ds = std::max(0.5 * in.local_map->resolution(), 0.02);
  for (double s = s_max; s > s_; s -= ds) {
    const Point2 c = path_.at(s);
    if (!sweep_collides(*in.local_map, p, c, in.robot_radius, p_.unknown_blocks)) return c;
  }
  // Nothing ahead is reachable in a straight line (the path runs into an obstacle): keep
  // facing the lookahead point; the trajectory checks stop the robot, the stuck detector
  // takes over.
  return path_.at(s_max);
}

CarrotDwa::Rollout CarrotDwa::rollout(const ControlInput& in, Twist cmd, Point2 carrot,
                                            const LocalField& field, bool escape) const {
  Rollout r;
  r.cmd = cmd;
  r.ttc = inf;
  r.contact = inf;
  const double rdt = std::max(in.dt, p_.horizon / 30.0);
  const int n = std::max(1, static_cast<int>(std::ceil(p_.horizon / rdt - 1e-9)));
  const RobotParams model{in.robot_radius, p_.max_speed, p_.max_turn_rate, rdt};
  const double r_check = in.robot_radius + p_.safety_margin;
  const double start_gap = field.gap(in.pose.position());
  Pose2 pose = in.pose;
  double clearance = inf;
  for (int k = 1; k <= n; ++k) {
    const Pose2 next = integrate_motion(model, pose, cmd);
    const double t = k * rdt;
    const double g = field.gap(next.position());
    if (escape) {
      // Already touching something: accept only motions that do not dig deeper.
      if (g + 1e-9 < start_gap) r.static_ok = false;
    } else if (field.lower_bound(pose.position()) <=
                   r_check + distance(pose.position(), next.position()) &&
               sweep_collides(*in.local_map, pose.position(), next.position(), r_check,
                              p_.unknown_blocks)) {
      // The exact sweep runs only near obstacles: every point of the chord lies within its
      // length of the start, so a larger clearance bound there proves it free.
      r.static_ok = false;
    }
    if (!r.static_ok) break;
    clearance = std::min(clearance, g - in.robot_radius);
    for (const DynamicObstacle& o : in.obstacles) {
      const Point2 q = o.position + t * o.velocity;
      const double gap = distance(next.position(), q) - in.robot_radius - o.radius;
      clearance = std::min(clearance, gap);
      if (gap < p_.disc_margin && r.ttc == inf) r.ttc = t;
      if (gap < 0.0 && r.contact == inf) r.contact = t;
    }
    pose = next;
  }
  // Contact now (k = 0) with a disc also counts: the fallback then maximises the gap.
  for (const DynamicObstacle& o : in.obstacles)
    if (distance(in.pose.position(), o.position) - in.robot_radius - o.radius < 0.0)
      r.ttc = r.contact = 0.0;
  r.clearance = clearance;
  if (!r.static_ok) return r;

  const Point2 end = pose.position();
  const double to_carrot = distance(end, carrot);
  // On the carrot the bearing to it is noise: face along the path there instead (keeps the
  // robot from dithering when the carrot sits just in front of an obstacle).
  const double bearing = to_carrot < 0.5 * p_.goal_tolerance
                             ? carrot_heading_
                             : std::atan2(carrot.y - end.y, carrot.x - end.x);
  const double heading = 1.0 - std::abs(wrap_angle(bearing - pose.theta)) / pi;
  const double reach = p_.max_speed * p_.horizon;
  const double s_end = path_.project(end, s_, s_ + reach + p_.lookahead);
  const double progress = std::clamp((s_end - s_) / reach, -1.0, 1.0);
  const double clear = std::clamp(clearance / p_.clearance_cap, 0.0, 1.0);
  r.score = p_.heading_weight * heading + p_.goal_weight * progress + p_.clearance_weight * clear +
            p_.speed_weight * cmd.v / p_.max_speed;
  return r;
}

Twist CarrotDwa::plan(const ControlInput& in, Point2 carrot, const LocalField& field) {
  const bool escape = disc_collides(*in.local_map, in.pose.position(),
                                    in.robot_radius + p_.safety_margin, p_.unknown_blocks);
  auto linspace = [](double lo, double hi, int n, std::vector<double>& out) {
    out.clear();
    if (n <= 1 || hi - lo < 1e-9) {
      out.push_back(0.5 * (lo + hi));
      return;
    }
    for (int i = 0; i < n; ++i) out.push_back(lo + (hi - lo) * i / (n - 1));
  };
  std::vector<double> vs, ws;
  auto evaluate = [&](double v_lo, double v_hi, double w_lo, double w_hi, Rollout& best,
                      Rollout& fallback, bool& found, bool& any_static) {
    linspace(v_lo, v_hi, p_.v_samples, vs);
    linspace(w_lo, w_hi, p_.w_samples, ws);
    if (w_lo < 0.0 && w_hi > 0.0) ws.push_back(0.0);
    for (double v : vs)
      for (double w : ws) {
        Rollout r = rollout(in, Twist{v, w}, carrot, field, escape);
        if (!r.static_ok) continue;
        if (r.ttc == inf) {
          if (!found || r.score > best.score) best = r;
          found = true;
        }
        // Fallback when every trajectory comes within the margin of a disc: touch one as late
        // as possible (a motion into a disc is worse than any that stays clear of it), then
        // enter the margin as late as possible, then keep the most clearance.
        if (!any_static ||
            std::tie(r.contact, r.ttc, r.clearance, r.score) >
                std::tie(fallback.contact, fallback.ttc, fallback.clearance, fallback.score))
          fallback = r;
        any_static = true;
      }
  };

  const double v0 = finite(in.velocity.v) ? in.velocity.v : 0.0;
  const double w0 = finite(in.velocity.omega) ? in.velocity.omega : 0.0;
  const double dv = p_.max_accel * in.dt, dw = p_.max_turn_accel * in.dt;
  double v_lo = std::clamp(v0 - dv, 0.0, p_.max_speed);
  double v_hi = std::clamp(v0 + dv, 0.0, p_.max_speed);
  const double w_lo = std::clamp(w0 - dw, -p_.max_turn_rate, p_.max_turn_rate);
  const double w_hi = std::clamp(w0 + dw, -p_.max_turn_rate, p_.max_turn_rate);
  Rollout best, fallback;
  bool found = false, any_static = false;
  evaluate(v_lo, v_hi, w_lo, w_hi, best, fallback, found, any_static);
  if (!found) {
    // Emergency: nothing safe inside the window. The simulated robot has no acceleration
    // limit, so braking harder than max_accel is physically possible: widen to everything.
    evaluate(0.0, p_.max_speed, -p_.max_turn_rate, p_.max_turn_rate, best, fallback, found,
             any_static);
  }
  if (found) return best.cmd;
  if (any_static) return fallback.cmd;
  return Twist{};
}

Twist CarrotDwa::recover(const ControlInput& in, Point2 carrot) const {
  const int half = std::max(1, p_.recovery_steps / 2);
  if (recovery_left_ > p_.recovery_steps - half && p_.backoff_speed > 0.0) {
    // Back off only when the reverse motion over the remaining backing phase is safe.
    const Twist back{-p_.backoff_speed, 0.0};
    const RobotParams model{in.robot_radius, p_.max_speed, p_.max_turn_rate, in.dt};
    Pose2 pose = in.pose;
    bool safe = true;
    for (int k = 1; k <= recovery_left_ - (p_.recovery_steps - half) && safe; ++k) {
      const Pose2 next = integrate_motion(model, pose, back);
      if (sweep_collides(*in.local_map, pose.position(), next.position(),
                         in.robot_radius + p_.safety_margin, p_.unknown_blocks))
        safe = false;
      for (const DynamicObstacle& o : in.obstacles)
        if (distance(next.position(), o.position + (k * in.dt) * o.velocity) <
            in.robot_radius + o.radius + p_.disc_margin)
          safe = false;
      pose = next;
    }
    if (safe) return back;
  }
  const Point2 p = in.pose.position();
  const double err = wrap_angle(std::atan2(carrot.y - p.y, carrot.x - p.x) - in.pose.theta);
  return Twist{0.0, std::clamp(err / in.dt, -p_.max_turn_rate, p_.max_turn_rate)};
}

Result<ControlOutput> CarrotDwa::compute(const ControlInput& in) {
  if (!has_path_)
    return make_error(Errc::invalid_input, std::string(who) + ": compute() before set_path()");
  if (!in.local_map || in.local_map->width() <= 0 || in.local_map->height() <= 0)
    return make_error(Errc::invalid_input, std::string(who) + ": compute(): no local map");
  if (!finite_pose(in.pose))
    return make_error(Errc::invalid_input, std::string(who) + ": compute(): pose is not finite");
  if (!(in.dt > 0.0) || !finite(in.dt))
    return make_error(Errc::invalid_input, std::string(who) + ": compute(): dt must be > 0, got " +
                                               std::to_string(in.dt));
  ControlOutput out;
  if (stuck_) {
    out.status = ControlStatus::stuck;
    return out;
  }
  ++steps_;
  ++detector_steps_;
  const Point2 p = in.pose.position();
  const double reach = p_.max_speed * in.dt * 2.0 + p_.lookahead + 1.0;
  // Global first projection (the robot may start anywhere on the path), then a window ahead.
  s_ = std::max(s_, path_.project(p, s_, first_ ? path_.length() : s_ + reach));
  first_ = false;
  const double remaining = path_.length() - s_;
  if (distance(p, path_.back()) <= p_.goal_tolerance &&
      remaining <= std::max(p_.lookahead, p_.goal_tolerance) + 1e-9) {
    out.status = ControlStatus::arrived;
    return out;
  }

  // Progress = shrinking remaining length, comparable across replanned paths to one waypoint.
  if (recovery_left_ == 0) {
    if (window_remaining_ == inf) {
      window_remaining_ = remaining;
      window_start_ = detector_steps_;
    } else if (detector_steps_ - window_start_ >= p_.stuck_window) {
      if (window_remaining_ - remaining < p_.stuck_progress) {
        if (recoveries_ >= p_.max_recoveries) {
          stuck_ = true;
          out.status = ControlStatus::stuck;
          return out;
        }
        ++recoveries_;
        recovery_left_ = p_.recovery_steps;
      }
      window_remaining_ = remaining;
      window_start_ = detector_steps_;
    }
  }

  carrot_ = pick_carrot(in);
  carrot_heading_ = path_.heading_at(std::min(s_ + p_.lookahead, path_.length()));
  if (recovery_left_ > 0) {
    out.command = recover(in, carrot_);
    if (--recovery_left_ == 0) window_remaining_ = inf;  // a fresh window after the recovery
  } else {
    // Large enough that every obstacle that matters is inside: the rollouts stay within
    // max_speed * horizon; beyond that, the clearance term looks clearance_cap further and
    // the sweep-skipping bound r_check + one chord.
    const double chord = p_.max_speed * std::max(in.dt, p_.horizon / 30.0);
    const double half = p_.max_speed * p_.horizon + in.robot_radius + p_.safety_margin +
                        std::max(p_.clearance_cap, chord) + 2.0 * in.local_map->resolution();
    const LocalField field(*in.local_map, p, half);
    out.command = plan(in, carrot_, field);
  }
  out.status = (p_.replan_steps > 0 && steps_ >= p_.replan_steps) ? ControlStatus::replan
                                                                  : ControlStatus::following;
  return out;
}

}  // namespace pegnav::control
