#include "pegnav/ros_bridge/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include <boost/graph/adjacency_list.hpp>

#include "pegnav/core/log.hpp"
#include "pegnav/ros_bridge/bridge_navigator.hpp"

namespace pegnav::ros_bridge {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }
Pose2 to_pose2(Pose p) { return {p.x, p.y, p.theta}; }
Point2 to_point2(Vec2 p) { return {p.x, p.y}; }
Vec2 to_vec2(Point2 p) { return {p.x, p.y}; }

}  // namespace

std::string validate(const BridgeParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(p.scan_timeout)) return "scan_timeout: must be finite and > 0";
  if (!positive(p.odom_timeout)) return "odom_timeout: must be finite and > 0";
  if (!positive(p.resolution)) return "resolution: must be finite and > 0";
  if (!positive(p.extent_size)) return "extent_size: must be finite and > 0";
  if (!(std::isfinite(p.extent_margin) && p.extent_margin >= 0.0))
    return "extent_margin: must be finite and >= 0";
  if (const auto& e = p.extent) {
    if (!(std::isfinite(e->min_x) && std::isfinite(e->min_y) && std::isfinite(e->max_x) &&
          std::isfinite(e->max_y)))
      return "extent: must be four finite numbers (min_x, min_y, max_x, max_y)";
    if (!(e->max_x > e->min_x && e->max_y > e->min_y))
      return "extent: max_x must exceed min_x and max_y must exceed min_y";
  }
  return {};
}

std::string_view to_string(State s) {
  switch (s) {
    case State::idle: return "idle";
    case State::driving: return "driving";
    case State::stale: return "stale";
    case State::reached: return "reached";
    case State::failed: return "failed";
  }
  return "?";
}

std::string Status::text() const { return std::string(to_string(state)) + ": " + reason; }

struct Bridge::Impl {
  Impl(Navigator n, BridgeParams p) : nav(std::move(n)), params(std::move(p)) {}

  Navigator nav;
  BridgeParams params;
  std::optional<ScanIn> scan;
  double scan_received = 0.0;
  bool scan_new = false;
  std::optional<OdomIn> odom;
  double odom_received = 0.0;
  std::optional<GoalIn> pending_goal;
  std::optional<MapIn> map;
  bool map_new = false;
  bool active = false;
  bool ended = false;
  double last_stamp = -1e300;
  Velocity last_cmd{};
  Status status{State::idle, "waiting for a goal"};

  std::vector<std::int8_t> resampled;

  GridExtent extent_for(Point2 s, Point2 g) const;
  GridPatch prior_patch();
  void start();
  Output hold(State state, std::string reason);
  Output update(double now);
};

GridExtent Bridge::Impl::extent_for(Point2 s, Point2 g) const {
  if (const auto& e = params.extent) return {e->min_x, e->min_y, e->max_x, e->max_y, params.resolution};
  if (map && map->width > 0 && map->height > 0 && map->resolution > 0.0) {
    // The map's bounding box in the map frame (its origin may be rotated), at `resolution`: at
    // the map's own (float) cell size the roadmap sampled from the whole prior at once could
    // leave the goal unreachable with no frontier left (the ROS test's map with float32 scan
    // angles did), so the prior is resampled to the belief like with an explicit extent.
    const double c = std::cos(map->origin.theta), sn = std::sin(map->origin.theta);
    const double w = map->width * map->resolution, h = map->height * map->resolution;
    GridExtent e{1e300, 1e300, -1e300, -1e300, params.resolution};
    for (auto [lx, ly] : {std::pair{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}}) {
      const double x = map->origin.x + c * lx - sn * ly, y = map->origin.y + sn * lx + c * ly;
      e.min_x = std::min(e.min_x, x), e.max_x = std::max(e.max_x, x);
      e.min_y = std::min(e.min_y, y), e.max_y = std::max(e.max_y, y);
    }
    return e;
  }
  const double half = params.extent_size / 2.0, m = params.extent_margin;
  return GridExtent{std::min(s.x - half, g.x - m), std::min(s.y - half, g.y - m),
                    std::max(s.x + half, g.x + m), std::max(s.y + half, g.y + m),
                    params.resolution};
}

/// The /map as a patch at the belief's resolution. The navigator sets one belief cell per patch
/// cell, so a map coarser than the belief would leave holes: it is resampled (nearest cell, the
/// map's own frame), a finer one passes as it is.
GridPatch Bridge::Impl::prior_patch() {
  GridPatch p;
  p.resolution = map->resolution;
  p.origin = to_pose2(map->origin);
  p.width = map->width;
  p.height = map->height;
  p.data = map->data;
  const double r = nav.belief().resolution();
  if (!(map->resolution > r * (1.0 + 1e-9)) || map->width <= 0 || map->height <= 0 ||
      map->data.size() != static_cast<std::size_t>(map->width) * static_cast<std::size_t>(map->height))
    return p;  // the navigator checks and refuses a malformed map
  const double k = map->resolution / r;
  const int w = static_cast<int>(std::ceil(map->width * k - 1e-9));
  const int h = static_cast<int>(std::ceil(map->height * k - 1e-9));
  resampled.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  for (int y = 0; y < h; ++y) {
    const int my = std::min(map->height - 1, static_cast<int>((y + 0.5) / k));
    for (int x = 0; x < w; ++x) {
      const int mx = std::min(map->width - 1, static_cast<int>((x + 0.5) / k));
      resampled[static_cast<std::size_t>(y) * w + x] =
          map->data[static_cast<std::size_t>(my) * map->width + mx];
    }
  }
  p.resolution = r;
  p.width = w;
  p.height = h;
  p.data = resampled;
  return p;
}

void Bridge::Impl::start() {
  const GoalIn goal = *pending_goal;
  pending_goal.reset();
  const Pose2 from = to_pose2(odom->pose);
  const Point2 to = to_point2(goal.position);
  if (!std::isfinite(to.x) || !std::isfinite(to.y)) {
    ended = true;
    status = {State::failed, "goal refused: position not finite"};
    return;
  }
  auto r = nav.reset(from, {to}, extent_for(from.position(), to), params.seed);
  if (!r) {
    ended = true;
    status = {State::failed, "goal refused: " + r.error().message};
    return;
  }
  active = true;
  last_stamp = -1e300;
  last_cmd = {};
  map_new = map.has_value();  // the new belief gets the prior again
  char buf[96];
  std::snprintf(buf, sizeof buf, "new goal (%.2f, %.2f), navigation started", to.x, to.y);
  status = {State::driving, buf};
}

Output Bridge::Impl::hold(State state, std::string reason) {
  status = {state, std::move(reason)};
  Output out;
  out.status = status;
  return out;
}

Output Bridge::Impl::update(double now) {
  if (!active) {
    if (ended || pending_goal) return hold(status.state, status.reason);
    return hold(State::idle, "waiting for a goal");
  }
  // Missing or old data stops the robot; the navigation resumes when data flows again.
  if (!odom) return hold(State::stale, "no odometry received");
  if (!scan) return hold(State::stale, "no scan received");
  // The reason names what is old but not by how much, so that it stays the same while the data
  // stays away (the node logs and publishes a status when it changes).
  const bool old_odom = now - odom_received > params.odom_timeout;
  const bool old_scan = now - scan_received > params.scan_timeout;
  if (old_odom && old_scan)
    return hold(State::stale, "no scan for " + seconds(params.scan_timeout) +
                                  " (scan_timeout) and no odometry for " +
                                  seconds(params.odom_timeout) + " (odom_timeout), robot stopped");
  if (old_scan)
    return hold(State::stale, "no scan for " + seconds(params.scan_timeout) +
                                  " (scan_timeout), robot stopped");
  if (old_odom)
    return hold(State::stale, "no odometry for " + seconds(params.odom_timeout) +
                                  " (odom_timeout), robot stopped");
  if (!scan_new) {  // between scans: nothing new to say
    Output out;
    out.status = status;
    if (status.state == State::driving) out.cmd = last_cmd;
    return out;
  }
  scan_new = false;
  if (!(scan->stamp > last_stamp))
    return hold(State::stale, "scan refused: stamp " + std::to_string(scan->stamp) +
                                  " does not follow the previous one");

  Observation obs;
  obs.pose = to_pose2(odom->pose);
  obs.stamp = scan->stamp;
  obs.scan.ranges = scan->ranges;
  obs.scan.angle_min = scan->angle_min;
  obs.scan.angle_increment = scan->angle_increment;
  obs.scan.range_min = scan->range_min;
  obs.scan.range_max = scan->range_max;
  if (odom->twist) obs.velocity = Twist{odom->twist->v, odom->twist->omega};
  GridPatch prior;
  if (map_new && params.use_map_prior && map) prior = prior_patch(), obs.prior = &prior;
  auto cmd = nav.step(obs);
  if (!cmd) return hold(State::stale, "scan refused: " + cmd.error().message);
  map_new = false;
  last_stamp = scan->stamp;

  Output out;
  out.stepped = true;
  out.decided = cmd->decided;
  last_cmd = {};
  if (cmd->state == NavigationState::reached) {
    active = false, ended = true;
    status = {State::reached, cmd->reason};
  } else if (cmd->state == NavigationState::failed) {
    active = false, ended = true;
    status = {State::failed, cmd->reason};
  } else {
    last_cmd = {cmd->twist.v, cmd->twist.omega};
    if (cmd->next_pose && cmd->duration > 0.0) {
      // Waypoint fidelity: the velocity that covers the step in its duration (approximate: the
      // robot's odometry closes the loop at the next step).
      const Pose2 p = obs.pose, q = *cmd->next_pose;
      const double d = std::hypot(q.x - p.x, q.y - p.y);
      const double ahead = std::cos(p.theta) * (q.x - p.x) + std::sin(p.theta) * (q.y - p.y);
      last_cmd = {(ahead >= 0.0 ? d : -d) / cmd->duration, wrap(q.theta - p.theta) / cmd->duration};
    }
    char buf[96] = "looking for a waypoint";
    if (cmd->waypoint)
      std::snprintf(buf, sizeof buf, "to waypoint (%.2f, %.2f)%s", cmd->waypoint->x,
                    cmd->waypoint->y, nav.heading_for_goal() ? ", the goal" : "");
    status = {State::driving, buf};
  }
  out.cmd = last_cmd;
  out.status = status;
  return out;
}

void set_log_handler(std::function<void(LogLevel, const std::string&)> handler,
                     LogLevel max_level) {
  if (!handler) {
    log::set_sink({});
    return;
  }
  log::set_sink([handler = std::move(handler)](log::Level level, std::string_view message) {
    static std::mutex one_at_a_time;
    std::lock_guard lock(one_at_a_time);
    handler(static_cast<LogLevel>(static_cast<int>(level)), std::string(message));
  });
  log::set_level(static_cast<log::Level>(static_cast<int>(max_level)));
}

std::unique_ptr<Bridge> Bridge::create(const std::string& config,
                                       const std::vector<std::string>& overrides,
                                       const BridgeParams& params, std::string& error) {
  if (std::string e = validate(params); !e.empty()) {
    error = e;
    return nullptr;
  }
  Registry registry;
  registry.scan(Registry::default_search_path());
  auto nav = Navigator::create(config, overrides, registry);
  if (!nav) {
    error = nav.error().message;
    return nullptr;
  }
  return make_bridge(std::move(*nav), params);
}

std::unique_ptr<Bridge> make_bridge(Navigator navigator, const BridgeParams& params) {
  return std::make_unique<Bridge>(std::make_unique<Bridge::Impl>(std::move(navigator), params));
}

const Navigator& navigator_of(const Bridge& b) { return b.impl().nav; }

Bridge::Bridge(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Bridge::~Bridge() = default;

void Bridge::on_scan(ScanIn scan, double now) {
  impl_->scan = std::move(scan);
  impl_->scan_received = now;
  impl_->scan_new = true;
}

void Bridge::on_odom(const OdomIn& odom, double now) {
  impl_->odom = odom;
  impl_->odom_received = now;
  if (impl_->pending_goal) impl_->start();
}

void Bridge::on_goal(const GoalIn& goal, double) {
  impl_->pending_goal = goal;
  impl_->active = false;
  impl_->ended = false;
  if (impl_->odom) impl_->start();
  else impl_->status = {State::stale, "goal received, waiting for odometry to start from"};
}

void Bridge::reject_goal(const std::string& why) {
  impl_->pending_goal.reset();
  impl_->active = false;
  impl_->ended = true;
  impl_->status = {State::failed, "goal refused: " + why};
}

void Bridge::on_map(MapIn map) {
  impl_->map = std::move(map);
  impl_->map_new = true;
}

Output Bridge::update(double now) { return impl_->update(now); }
const Status& Bridge::status() const noexcept { return impl_->status; }
bool Bridge::active() const noexcept { return impl_->active; }
std::string Bridge::fidelity() const { return impl_->nav.params().fidelity; }

std::vector<Vec2> Bridge::plan() const {
  std::vector<Vec2> out;
  if (impl_->active)
    for (Point2 p : impl_->nav.path()) out.push_back(to_vec2(p));
  return out;
}

std::vector<Marker> Bridge::markers() const { return build_markers(impl_->nav); }

std::vector<Marker> build_markers(const Navigator& nav) {
  std::vector<Marker> m(8);
  auto set = [&](std::size_t i, std::string ns, int id, Marker::Type t, double scale, float r,
                 float g, float b) {
    m[i].ns = std::move(ns), m[i].id = id, m[i].type = t, m[i].scale = scale;
    m[i].r = r, m[i].g = g, m[i].b = b, m[i].a = 1.0f;
  };
  set(0, "roadmap", 0, Marker::Type::line_list, 0.03, 0.6f, 0.6f, 0.6f);
  set(1, "roadmap", 1, Marker::Type::points, 0.12, 0.4f, 0.4f, 0.9f);  // known and path nodes
  set(2, "roadmap", 2, Marker::Type::points, 0.18, 1.0f, 0.6f, 0.0f);  // frontier nodes
  set(3, "policy_graph", 0, Marker::Type::line_list, 0.05, 0.1f, 0.7f, 0.9f);
  set(4, "policy_graph", 1, Marker::Type::points, 0.2, 0.1f, 0.5f, 0.9f);
  set(5, "policy_graph", 2, Marker::Type::points, 0.3, 1.0f, 0.2f, 0.8f);  // action candidates
  set(6, "waypoint", 0, Marker::Type::sphere, 0.5, 0.1f, 0.9f, 0.1f);      // chosen frontier
  set(7, "goal", 0, Marker::Type::sphere, 0.6, 0.9f, 0.1f, 0.1f);

  const Roadmap& g = nav.roadmap();
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    m[0].points.push_back(to_vec2(g[boost::source(*e, g)].position));
    m[0].points.push_back(to_vec2(g[boost::target(*e, g)].position));
  }
  for (auto [v, end] = boost::vertices(g); v != end; ++v)
    (g[*v].category == NodeCategory::frontier ? m[2] : m[1]).points.push_back(to_vec2(g[*v].position));

  const PolicyInput& p = nav.policy_graph();
  for (const auto& [a, b] : p.edges) {
    m[3].points.push_back(to_vec2(p.positions[static_cast<std::size_t>(a)]));
    m[3].points.push_back(to_vec2(p.positions[static_cast<std::size_t>(b)]));
  }
  for (Point2 q : p.positions) m[4].points.push_back(to_vec2(q));
  for (auto i : p.action_indices)
    m[5].points.push_back(to_vec2(p.positions[static_cast<std::size_t>(i)]));
  if (auto w = nav.waypoint()) m[6].points.push_back(to_vec2(*w));
  if (!nav.goals().empty() && nav.state() == NavigationState::driving)
    m[7].points.push_back(to_vec2(nav.goals().back()));
  return m;
}

}  // namespace pegnav::ros_bridge
