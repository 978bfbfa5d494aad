// The C API over pegnav::Navigator. Every entry point checks its arguments itself (the message
// names the C argument: `scan->ranges[3]`), hands the rest to the Navigator, and turns a
// Result error or any exception into a status and this thread's last error.
#include "pegnav/pegnav.h"

#include <cmath>
#include <limits>
#include <mutex>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "pegnav/core/log.hpp"
#include "pegnav/core/version.hpp"
#include "pegnav/nav/navigator.hpp"

struct pegnav_navigator {
  explicit pegnav_navigator(pegnav::Navigator&& n) : nav(std::move(n)) {}
  pegnav::Navigator nav;
  bool ready = false;  // the last reset succeeded
  std::string reason;  // the last command's reason (pegnav_command_ex::reason points here)
};

namespace {

thread_local std::string last_error;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

pegnav_status fail(pegnav_status s, std::string message) noexcept {
  try {
    last_error = std::move(message);
  } catch (...) {  // no memory for the message: keep the status
  }
  return s;
}

pegnav_status invalid(const char* fn, const std::string& what) {
  return fail(PEGNAV_INVALID_ARGUMENT, std::string(fn) + ": " + what);
}

/// Runs `body` with every exception turned into PEGNAV_ERROR naming `fn`.
template <class F>
pegnav_status guarded(const char* fn, F&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(PEGNAV_ERROR, std::string(fn) + ": out of memory");
  } catch (const std::exception& e) {
    return fail(PEGNAV_ERROR, std::string(fn) + ": internal error: " + e.what());
  } catch (...) {
    return fail(PEGNAV_ERROR, std::string(fn) + ": internal error: unknown exception");
  }
}

bool finite(const pegnav_pose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

pegnav_state to_c(pegnav::NavigationState s) {
  switch (s) {
    case pegnav::NavigationState::driving: return PEGNAV_DRIVING;
    case pegnav::NavigationState::reached: return PEGNAV_REACHED;
    case pegnav::NavigationState::failed: return PEGNAV_FAILED;
  }
  return PEGNAV_FAILED;
}

pegnav_fail_reason to_c(pegnav::FailReason r) {
  switch (r) {
    case pegnav::FailReason::none: return PEGNAV_FAIL_NONE;
    case pegnav::FailReason::stuck: return PEGNAV_FAIL_STUCK;
    case pegnav::FailReason::step_limit: return PEGNAV_FAIL_STEP_LIMIT;
    case pegnav::FailReason::time_limit: return PEGNAV_FAIL_TIME_LIMIT;
    case pegnav::FailReason::plugin_error: return PEGNAV_FAIL_PLUGIN_ERROR;
  }
  return PEGNAV_FAIL_PLUGIN_ERROR;
}

pegnav_status reset(const char* fn, pegnav_navigator* nav, const pegnav_pose* start,
                    const pegnav_point* goals, size_t n_goals, const pegnav_extent* extent,
                    std::uint64_t seed) {
  if (!nav) return invalid(fn, "nav: NULL");
  nav->ready = false;
  if (!start) return invalid(fn, "start: NULL");
  if (!goals) return invalid(fn, "goals: NULL");
  if (n_goals == 0) return invalid(fn, "n_goals: 0 (at least one goal is needed)");
  if (n_goals > PEGNAV_MAX_GOALS)
    return invalid(fn, "n_goals: " + std::to_string(n_goals) + " (at most " +
                           std::to_string(PEGNAV_MAX_GOALS) + ")");
  if (!extent) return invalid(fn, "extent: NULL");
  std::vector<pegnav::Point2> list(n_goals);
  for (size_t i = 0; i < n_goals; ++i) list[i] = {goals[i].x, goals[i].y};
  const pegnav::GridExtent e{extent->min_x, extent->min_y, extent->max_x, extent->max_y,
                             extent->resolution};
  auto r = nav->nav.reset({start->x, start->y, start->theta}, std::move(list), e, seed);
  if (!r)
    return fail(r.error().code == pegnav::Errc::invalid_input ? PEGNAV_INVALID_ARGUMENT
                                                               : PEGNAV_ERROR,
                std::string(fn) + ": " + r.error().message);
  nav->ready = true;
  nav->reason.clear();
  return PEGNAV_OK;
}

pegnav_status step(const char* fn, pegnav_navigator* nav, const pegnav_pose* pose,
                   const pegnav_scan* scan, double stamp_s, const pegnav_step_input* input,
                   pegnav_command* out, pegnav_command_ex* ex) {
  if (!nav) return invalid(fn, "nav: NULL");
  if (!out) return invalid(fn, "out: NULL");
  if (!nav->ready)
    return fail(PEGNAV_ERROR, std::string(fn) +
                                  ": nav: no navigation started (call pegnav_navigator_reset "
                                  "first, and check that it returned PEGNAV_OK)");
  if (nav->nav.state() != pegnav::NavigationState::driving)
    return fail(PEGNAV_ERROR,
                std::string(fn) + ": nav: the navigation has " +
                    (nav->nav.state() == pegnav::NavigationState::failed ? "failed" : "ended") +
                    " (" + nav->nav.reason() + "); call pegnav_navigator_reset to start another");
  if (!pose) return invalid(fn, "pose: NULL");
  if (!finite(*pose)) return invalid(fn, "pose: not finite");
  if (!std::isfinite(stamp_s)) return invalid(fn, "stamp_s: not finite");
  if (!scan) return invalid(fn, "scan: NULL");
  if (scan->count == 0) return invalid(fn, "scan->count: 0 (a scan needs at least one beam)");
  if (scan->count > PEGNAV_MAX_BEAMS)
    return invalid(fn, "scan->count: " + std::to_string(scan->count) + " beams (at most " +
                           std::to_string(PEGNAV_MAX_BEAMS) + ")");
  if (!scan->ranges) return invalid(fn, "scan->ranges: NULL");
  if (!(std::isfinite(scan->angle_min) && std::isfinite(scan->angle_increment)))
    return invalid(fn, "scan->angle_min, scan->angle_increment: not finite");
  if (!(std::isfinite(scan->range_max) && scan->range_max > 0.0))
    return invalid(fn, "scan->range_max: must be finite and > 0");
  if (!(std::isfinite(scan->range_min) && scan->range_min >= 0.0 &&
        scan->range_min <= scan->range_max))
    return invalid(fn, "scan->range_min: must be in [0, range_max]");
  for (size_t i = 0; i < scan->count; ++i) {
    const float r = scan->ranges[i];
    if (!(r >= 0.0f))  // NaN or negative; +inf passes (no return)
      return invalid(fn, "scan->ranges[" + std::to_string(i) + "]: " +
                             (std::isnan(r) ? std::string("NaN")
                                            : "negative (" + std::to_string(r) + ")") +
                             " (+inf means no return)");
  }
  pegnav::Observation obs;
  obs.pose = {pose->x, pose->y, pose->theta};
  obs.stamp = stamp_s;
  obs.scan.ranges = std::span<const float>(scan->ranges, scan->count);
  obs.scan.angle_min = scan->angle_min;
  obs.scan.angle_increment = scan->angle_increment;
  obs.scan.range_min = scan->range_min;
  obs.scan.range_max = scan->range_max;
  if (input) {
    obs.bumped = input->bumped != 0;
    if (input->has_velocity) {
      if (!(std::isfinite(input->v) && std::isfinite(input->w)))
        return invalid(fn, "input->v, input->w: not finite");
      obs.velocity = pegnav::Twist{input->v, input->w};
    }
  }
  auto cmd = nav->nav.step(obs);
  if (!cmd)
    return fail(cmd.error().code == pegnav::Errc::invalid_input ? PEGNAV_INVALID_ARGUMENT
                                                                 : PEGNAV_ERROR,
                std::string(fn) + ": " + cmd.error().message);
  const bool waypoint_mode = static_cast<bool>(cmd->next_pose);
  out->state = to_c(cmd->state);
  if (waypoint_mode) {
    out->v = 0.0;
    out->w = 0.0;
    out->waypoint = {cmd->next_pose->x, cmd->next_pose->y};
  } else {
    out->v = cmd->twist.v;
    out->w = cmd->twist.omega;
    out->waypoint = cmd->waypoint ? pegnav_point{cmd->waypoint->x, cmd->waypoint->y}
                                  : pegnav_point{nan, nan};
  }
  if (ex) {
    nav->reason = cmd->reason;
    ex->next_pose = waypoint_mode
                        ? pegnav_pose{cmd->next_pose->x, cmd->next_pose->y, cmd->next_pose->theta}
                        : pegnav_pose{nan, nan, nan};
    ex->target = cmd->waypoint ? pegnav_point{cmd->waypoint->x, cmd->waypoint->y}
                               : pegnav_point{nan, nan};
    ex->duration = cmd->duration;
    ex->leg = cmd->leg;
    ex->decided = cmd->decided ? 1 : 0;
    ex->fail_reason = to_c(cmd->fail_reason);
    ex->reason = nav->reason.c_str();
  }
  return PEGNAV_OK;
}

}  // namespace

extern "C" {

pegnav_status pegnav_navigator_create(const char* config_path, const char* const* overrides,
                                      size_t n_overrides, pegnav_navigator** out) {
  const char* fn = "pegnav_navigator_create";
  return guarded(fn, [&] {
    if (!out) return invalid(fn, "out: NULL");
    *out = nullptr;
    if (!config_path) return invalid(fn, "config_path: NULL");
    if (!*config_path) return invalid(fn, "config_path: empty");
    if (n_overrides > PEGNAV_MAX_OVERRIDES)
      return invalid(fn, "n_overrides: " + std::to_string(n_overrides) + " (at most " +
                             std::to_string(PEGNAV_MAX_OVERRIDES) + ")");
    if (n_overrides > 0 && !overrides)
      return invalid(fn, "overrides: NULL with n_overrides " + std::to_string(n_overrides));
    std::vector<std::string> set;
    set.reserve(n_overrides);
    for (size_t i = 0; i < n_overrides; ++i) {
      if (!overrides[i]) return invalid(fn, "overrides[" + std::to_string(i) + "]: NULL");
      set.emplace_back(overrides[i]);
    }
    pegnav::Registry registry;  // the plugin instances keep their shared objects loaded
    registry.scan(pegnav::Registry::default_search_path());
    auto nav = pegnav::Navigator::create(config_path, set, registry);
    if (!nav) return fail(PEGNAV_ERROR, std::string(fn) + ": " + nav.error().message);
    *out = new pegnav_navigator(std::move(*nav));
    return PEGNAV_OK;
  });
}

pegnav_status pegnav_navigator_reset(pegnav_navigator* nav, const pegnav_pose* start,
                                     const pegnav_point* goals, size_t n_goals,
                                     const pegnav_extent* extent) {
  const char* fn = "pegnav_navigator_reset";
  return guarded(fn, [&] { return reset(fn, nav, start, goals, n_goals, extent, 0); });
}

pegnav_status pegnav_navigator_reset_seeded(pegnav_navigator* nav, const pegnav_pose* start,
                                            const pegnav_point* goals, size_t n_goals,
                                            const pegnav_extent* extent, uint64_t seed) {
  const char* fn = "pegnav_navigator_reset_seeded";
  return guarded(fn, [&] { return reset(fn, nav, start, goals, n_goals, extent, seed); });
}

pegnav_status pegnav_navigator_step(pegnav_navigator* nav, const pegnav_pose* pose,
                                    const pegnav_scan* scan, double stamp_s, pegnav_command* out) {
  const char* fn = "pegnav_navigator_step";
  return guarded(fn, [&] { return step(fn, nav, pose, scan, stamp_s, nullptr, out, nullptr); });
}

pegnav_status pegnav_navigator_step_ex(pegnav_navigator* nav, const pegnav_pose* pose,
                                       const pegnav_scan* scan, double stamp_s,
                                       const pegnav_step_input* input, pegnav_command* out,
                                       pegnav_command_ex* ex) {
  const char* fn = "pegnav_navigator_step_ex";
  return guarded(fn, [&] { return step(fn, nav, pose, scan, stamp_s, input, out, ex); });
}

pegnav_status pegnav_navigator_path(const pegnav_navigator* nav, pegnav_point* points,
                                    size_t capacity, size_t* count) {
  const char* fn = "pegnav_navigator_path";
  return guarded(fn, [&] {
    if (!nav) return invalid(fn, "nav: NULL");
    if (!count) return invalid(fn, "count: NULL");
    const auto path = nav->nav.path();
    *count = path.size();
    if (capacity == 0) return PEGNAV_OK;
    if (!points)
      return invalid(fn, "points: NULL with capacity " + std::to_string(capacity));
    if (capacity < path.size())
      return invalid(fn, "capacity: " + std::to_string(capacity) + " points for a path of " +
                             std::to_string(path.size()) + " (capacity 0 asks for the count)");
    for (size_t i = 0; i < path.size(); ++i) points[i] = {path[i].x, path[i].y};
    return PEGNAV_OK;
  });
}

const char* pegnav_last_error(void) { return last_error.c_str(); }

void pegnav_navigator_destroy(pegnav_navigator* nav) {
  try {
    delete nav;
  } catch (...) {  // a plugin's destructor threw: nothing to report it to
  }
}

pegnav_state pegnav_navigator_state(const pegnav_navigator* nav) {
  return nav && nav->ready ? to_c(nav->nav.state()) : PEGNAV_DRIVING;
}

const char* pegnav_navigator_reason(const pegnav_navigator* nav) {
  return nav && nav->ready ? nav->nav.reason().c_str() : "";
}

pegnav_status pegnav_navigator_param(const pegnav_navigator* nav, const char* key,
                                     double* value) {
  const char* fn = "pegnav_navigator_param";
  return guarded(fn, [&] {
    if (!nav) return invalid(fn, "nav: NULL");
    if (!key) return invalid(fn, "key: NULL");
    if (!value) return invalid(fn, "value: NULL");
    const pegnav::NavigatorParams& p = nav->nav.params();
    const std::string k = key;
    if (k == "control_period") *value = p.control_period;
    else if (k == "robot_radius") *value = p.robot_radius;
    else if (k == "max_speed") *value = p.max_speed;
    else if (k == "max_turn_rate") *value = p.max_turn_rate;
    else if (k == "goal_tolerance") *value = p.goal_tolerance;
    else if (k == "lidar_range") *value = p.lidar_range;
    else if (k == "lidar_resolution_deg") *value = p.lidar_resolution_deg;
    else if (k == "max_steps") *value = static_cast<double>(p.step_limit());
    else if (k == "fidelity") *value = p.fidelity == "waypoint" ? 1.0 : 0.0;
    else
      return invalid(fn, "key: '" + k +
                             "' is not one of control_period, robot_radius, max_speed, "
                             "max_turn_rate, goal_tolerance, lidar_range, lidar_resolution_deg, "
                             "max_steps, fidelity");
    return PEGNAV_OK;
  });
}

const char* pegnav_state_string(pegnav_state state) {
  switch (state) {
    case PEGNAV_DRIVING: return "driving";
    case PEGNAV_REACHED: return "reached";
    case PEGNAV_FAILED: return "failed";
    case PEGNAV_STATE_RANGE_: break;
  }
  return "unknown state";
}

const char* pegnav_status_string(pegnav_status status) {
  switch (status) {
    case PEGNAV_OK: return "ok";
    case PEGNAV_ERROR: return "error";
    case PEGNAV_INVALID_ARGUMENT: return "invalid argument";
    case PEGNAV_STATUS_RANGE_: break;
  }
  return "unknown status";
}

const char* pegnav_version(void) { return pegnav::library_version; }

pegnav_status pegnav_set_log_callback(pegnav_log_callback callback, void* user,
                                      pegnav_log_level max_level) {
  if (max_level < PEGNAV_LOG_ERROR || max_level > PEGNAV_LOG_DEBUG)
    return invalid("pegnav_set_log_callback",
                   "max_level: " + std::to_string(static_cast<int>(max_level)) +
                       " is not a pegnav_log_level (0 error .. 3 debug)");
  return guarded("pegnav_set_log_callback", [&] {
    namespace log = pegnav::log;
    if (callback == nullptr) {
      log::set_sink({});
    } else {
      log::set_sink([callback, user](log::Level level, std::string_view message) {
        static std::mutex one_at_a_time;
        const std::string text(message);
        std::lock_guard lock(one_at_a_time);
        callback(static_cast<pegnav_log_level>(static_cast<int>(level)), text.c_str(), user);
      });
    }
    log::set_level(static_cast<log::Level>(static_cast<int>(max_level)));
    return PEGNAV_OK;
  });
}

}  // extern "C"
