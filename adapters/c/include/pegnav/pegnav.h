/* pegnav's C API: the Navigator (pegnav::Navigator) for C programs and every FFI (ctypes, cffi,
 * Rust, Julia). C99; link libpegnav_c (CMake: pegnav::c, pkg-config: pegnav_c).
 *
 * Every call returns a status; on anything but PEGNAV_OK, pegnav_last_error() holds the message,
 * which names the argument and the reason. No C++ exception crosses this boundary, and no input
 * crashes it: NULL pointers, absurd counts, NaN, a start or goal outside the extent, a step
 * before reset or after the navigation ended are refused with a status.
 *
 * Frames and units follow REP-103: the map frame, metres, radians, x forward, counter-clockwise
 * angles. A navigator is not thread-safe; distinct navigators may be used from distinct threads.
 * docs/embedding.md has a complete loop. */
#ifndef PEGNAV_PEGNAV_H
#define PEGNAV_PEGNAV_H

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__) && defined(PEGNAV_C_BUILDING)
#define PEGNAV_C_API __attribute__((visibility("default")))
#else
#define PEGNAV_C_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pegnav_navigator pegnav_navigator;            /* opaque */
/* The *_RANGE_ enumerators are not values: they make the enums int-sized and let C++ read
 * any int a C caller passes (pegnav_status_string, pegnav_set_log_callback refuse it). */
typedef enum {
  PEGNAV_OK = 0,
  PEGNAV_ERROR = 1,
  PEGNAV_INVALID_ARGUMENT = 2,
  PEGNAV_STATUS_RANGE_ = 0x7fffffff
} pegnav_status;
typedef enum {
  PEGNAV_DRIVING = 0,
  PEGNAV_REACHED = 1,
  PEGNAV_FAILED = 2,
  PEGNAV_STATE_RANGE_ = 0x7fffffff
} pegnav_state;
typedef struct { double x, y, theta; } pegnav_pose;           /* map frame, m, rad */
typedef struct { double x, y; } pegnav_point;
typedef struct { double min_x, min_y, max_x, max_y, resolution; } pegnav_extent;
/* A laser scan in the shape of sensor_msgs/LaserScan: beam i points at
 * angle_min + i * angle_increment from the robot's heading. +inf (or a range above range_max)
 * means no return: free space up to range_max. A range below range_min carries no information.
 * NaN and negative ranges are refused (REP 117: NaN is an erroneous measurement). */
typedef struct { const float* ranges; size_t count;
                 double angle_min, angle_increment, range_min, range_max; } pegnav_scan;
/* Kinematic fidelity: (v, w) in m/s and rad/s for the next control period (the config's
 * control_period), waypoint the waypoint being driven to (NaN, NaN when there is none).
 * Waypoint fidelity: waypoint is where to go next (one controller step), v = w = 0
 * (pegnav_command_ex.next_pose adds the heading). */
typedef struct { double v, w; pegnav_state state; pegnav_point waypoint; } pegnav_command;

/* At most this many beams per scan (a 0.01 degree scanner has 36 000). */
#define PEGNAV_MAX_BEAMS 1000000u
/* At most this many goals per reset, and overrides per create. */
#define PEGNAV_MAX_GOALS 1000000u
#define PEGNAV_MAX_OVERRIDES 100000u

/* Loads the navigator config at config_path (YAML, the files `pegnav run` reads) with
 * n_overrides `key=value` strings as for `--set` (overrides may be NULL when n_overrides is 0),
 * and composes its plugins from the installed plugin folder and PEGNAV_PLUGIN_PATH. An unknown
 * plugin's message lists the folders searched. On success *out owns a navigator (destroy it with
 * pegnav_navigator_destroy); on failure *out is NULL. */
PEGNAV_C_API pegnav_status pegnav_navigator_create(const char* config_path,
                                                   const char* const* overrides,
                                                   size_t n_overrides, pegnav_navigator** out);
/* Starts a navigation from start to the n_goals goals (visited in order) in a belief grid of
 * extent. Plugins are reset; the seed of the roadmap sampling and the policy is 0. */
PEGNAV_C_API pegnav_status pegnav_navigator_reset(pegnav_navigator* nav, const pegnav_pose* start,
                                                  const pegnav_point* goals, size_t n_goals,
                                                  const pegnav_extent* extent);
/* One control period: the robot's pose, its scan and a time stamp (s, monotone). A navigation
 * that cannot go on returns PEGNAV_OK with out->state PEGNAV_FAILED (the reason: pegnav_command_ex
 * or pegnav_navigator_reason); a step after the navigation ended is PEGNAV_ERROR. */
PEGNAV_C_API pegnav_status pegnav_navigator_step(pegnav_navigator* nav, const pegnav_pose* pose,
                                                 const pegnav_scan* scan, double stamp_s,
                                                 pegnav_command* out);
/* The path the controller follows (map frame). *count receives the number of points; they are
 * copied into points when capacity is enough. capacity 0 (points may be NULL) only asks for the
 * count; a capacity that is too small is PEGNAV_INVALID_ARGUMENT (nothing copied). */
PEGNAV_C_API pegnav_status pegnav_navigator_path(const pegnav_navigator* nav, pegnav_point* points,
                                                 size_t capacity, size_t* count);
/* The message of this thread's last call that did not return PEGNAV_OK ("" if none). Valid until
 * this thread's next failing call. */
PEGNAV_C_API const char* pegnav_last_error(void);
/* Frees the navigator; NULL is ignored. */
PEGNAV_C_API void pegnav_navigator_destroy(pegnav_navigator* nav);

/* ---- Additions beyond the listing. */

/* Why a navigation ended in PEGNAV_FAILED. */
typedef enum {
  PEGNAV_FAIL_NONE = 0,
  PEGNAV_FAIL_STUCK = 1,        /* no reachable waypoint, or the controller stuck, too often */
  PEGNAV_FAIL_STEP_LIMIT = 2,   /* max_steps */
  PEGNAV_FAIL_TIME_LIMIT = 3,   /* decision_time_limit / episode_time_limit */
  PEGNAV_FAIL_PLUGIN_ERROR = 4, /* a plugin failed: the reason names it */
  PEGNAV_FAIL_REASON_RANGE_ = 0x7fffffff
} pegnav_fail_reason;

/* What a step may add to the pose and scan. */
typedef struct {
  int bumped;        /* nonzero: the robot hit something since the last step (it stopped) */
  int has_velocity;  /* nonzero: (v, w) is the measured velocity (odometry) */
  double v, w;
} pegnav_step_input;

/* The rest of a step's command. */
typedef struct {
  pegnav_pose next_pose;     /* waypoint fidelity: the pose to move to, heading included;
                                kinematic fidelity: NaN */
  pegnav_point target;       /* the waypoint being driven to (NaN, NaN when there is none) */
  double duration;           /* s: how long the command lasts (kinematic: control_period) */
  size_t leg;                /* index of the goal being driven to (= goals reached) */
  int decided;               /* nonzero: a new waypoint was chosen in this step */
  pegnav_fail_reason fail_reason;
  const char* reason;        /* the state in words; valid until the next call on nav */
} pegnav_command_ex;

/* pegnav_navigator_reset with a seed for the roadmap sampling and the policy. */
PEGNAV_C_API pegnav_status pegnav_navigator_reset_seeded(pegnav_navigator* nav,
                                                         const pegnav_pose* start,
                                                         const pegnav_point* goals, size_t n_goals,
                                                         const pegnav_extent* extent,
                                                         uint64_t seed);
/* pegnav_navigator_step with the optional input (NULL: none) and the optional rest of the
 * command (ex may be NULL). */
PEGNAV_C_API pegnav_status pegnav_navigator_step_ex(pegnav_navigator* nav, const pegnav_pose* pose,
                                                    const pegnav_scan* scan, double stamp_s,
                                                    const pegnav_step_input* input,
                                                    pegnav_command* out, pegnav_command_ex* ex);
/* The navigation's state and, once it ended, why, in words ("" while driving). The string is
 * valid until the next call on nav. Before the first reset: PEGNAV_DRIVING and "". */
PEGNAV_C_API pegnav_state pegnav_navigator_state(const pegnav_navigator* nav);
PEGNAV_C_API const char* pegnav_navigator_reason(const pegnav_navigator* nav);
/* A navigator key of the resolved config, as a number: `control_period`, `robot_radius`,
 * `max_speed`, `max_turn_rate`, `goal_tolerance`, `lidar_range`, `lidar_resolution_deg`,
 * `max_steps` (the effective step limit), `fidelity` (0 kinematic, 1 waypoint). */
PEGNAV_C_API pegnav_status pegnav_navigator_param(const pegnav_navigator* nav, const char* key,
                                                  double* value);
/* "driving", "reached", "failed"; "ok", "error", "invalid argument". */
PEGNAV_C_API const char* pegnav_state_string(pegnav_state state);
PEGNAV_C_API const char* pegnav_status_string(pegnav_status status);
/* The library version, "1.0.0". */
PEGNAV_C_API const char* pegnav_version(void);

/* pegnav's messages (what the CLI prints as "pegnav: note: ..."): the notes of composing a
 * config (e.g. which controller a fidelity got) and, at DEBUG, the plugins composed. */
typedef enum {
  PEGNAV_LOG_ERROR = 0,
  PEGNAV_LOG_WARNING = 1,
  PEGNAV_LOG_NOTE = 2,
  PEGNAV_LOG_DEBUG = 3,
  PEGNAV_LOG_LEVEL_RANGE_ = 0x7fffffff
} pegnav_log_level;
typedef void (*pegnav_log_callback)(pegnav_log_level level, const char* message, void* user);
/* Hands every message at max_level or below to callback(level, message, user); the message is
 * valid during the call only. The callback is process-wide, called on the thread that runs the
 * pegnav code, one message at a time; it must not call pegnav. NULL (the default) drops every
 * message. A max_level outside ERROR..DEBUG is refused (PEGNAV_INVALID_ARGUMENT). */
PEGNAV_C_API pegnav_status pegnav_set_log_callback(pegnav_log_callback callback, void* user,
                                                   pegnav_log_level max_level);

#ifdef __cplusplus
}
#endif

#endif /* PEGNAV_PEGNAV_H */
