/* The C API from C99, as a C program or an FFI uses it.
 *   c_api_test episodes <kinematic.yaml> <waypoint.yaml> [level]
 *     whole episodes on generated maps of every level (or one), both fidelities, driven through
 *     the C API with the simulator's scans (sim_shim.h) to the goal; each must end exactly as
 *     pegnav::Navigator driven from C++ on the same episode (steps and distance travelled).
 *   c_api_test bad_input <waypoint.yaml>
 *     every kind of bad input returns a status and a message naming the argument, never crashes.
 * Exit 0 when every check passed. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <pegnav/pegnav.h>

#include "sim_shim.h"

static int failures = 0;
static int checks = 0;

#define CHECK(cond)                                                          \
  do {                                                                       \
    ++checks;                                                                \
    if (!(cond)) {                                                           \
      ++failures;                                                            \
      fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #cond); \
    }                                                                        \
  } while (0)

/* A call that must fail with `want` and a message containing every string in `texts`. */
static void expect_failure(int line, pegnav_status got, pegnav_status want, const char* texts) {
  const char* msg = pegnav_last_error();
  char buffer[512];
  const char* t;
  ++checks;
  if (got != want) {
    ++failures;
    fprintf(stderr, "c_api_test.c:%d: status %s, want %s (last error: %s)\n", line,
            pegnav_status_string(got), pegnav_status_string(want), msg);
    return;
  }
  /* texts: '|'-separated parts that must all appear */
  for (t = texts; *t;) {
    size_t n = strcspn(t, "|");
    if (n >= sizeof buffer) n = sizeof buffer - 1;
    memcpy(buffer, t, n);
    buffer[n] = '\0';
    if (!strstr(msg, buffer)) {
      ++failures;
      fprintf(stderr, "c_api_test.c:%d: message lacks '%s': %s\n", line, buffer, msg);
    }
    t += n;
    if (*t == '|') ++t;
  }
}
#define EXPECT_FAIL(call, want, texts) expect_failure(__LINE__, (call), (want), (texts))

/* ---- Episodes. */

typedef struct {
  pegnav_state state;
  uint64_t steps;
  double travelled;
  char reason[256];
} outcome;

/* The robot's side, in C: scan, step, move (or bump), as a robot's own loop would. */
static int drive(pegnav_navigator* nav, sim_world* w, uint64_t seed, int waypoint_mode,
                 outcome* out) {
  pegnav_pose start, pose;
  pegnav_point goal;
  pegnav_extent extent;
  pegnav_scan scan;
  pegnav_command cmd;
  pegnav_command_ex ex;
  pegnav_step_input input;
  double period = 0.0, t = 0.0;
  size_t beams = sim_world_beams(w);
  float* ranges = malloc(beams * sizeof *ranges);
  int bumped = 0;
  if (!ranges) return 0;
  sim_world_task(w, &start, &goal, &extent);
  if (pegnav_navigator_param(nav, "control_period", &period) != PEGNAV_OK ||
      pegnav_navigator_reset_seeded(nav, &start, &goal, 1, &extent, seed) != PEGNAV_OK) {
    fprintf(stderr, "reset: %s\n", pegnav_last_error());
    free(ranges);
    return 0;
  }
  pose = start;
  out->steps = 0;
  out->travelled = 0.0;
  for (;; ++out->steps) {
    pegnav_pose next;
    pegnav_status st;
    double duration = period;
    sim_world_scan(w, &pose, ranges, beams, &scan);
    if (waypoint_mode || bumped) {  /* the heading of the next pose, the bumper: the _ex call */
      memset(&input, 0, sizeof input);
      input.bumped = bumped;
      st = pegnav_navigator_step_ex(nav, &pose, &scan, t, &input, &cmd, &ex);
      duration = ex.duration;
    } else {  /* the call: (v, w) for one control period */
      st = pegnav_navigator_step(nav, &pose, &scan, t, &cmd);
    }
    bumped = 0;
    if (st != PEGNAV_OK) {
      fprintf(stderr, "step %lu: %s\n", (unsigned long)out->steps, pegnav_last_error());
      free(ranges);
      return 0;
    }
    if (cmd.state != PEGNAV_DRIVING) {
      out->state = cmd.state;
      snprintf(out->reason, sizeof out->reason, "%s", pegnav_navigator_reason(nav));
      break;
    }
    if (waypoint_mode) {
      CHECK(cmd.v == 0.0 && cmd.w == 0.0);
      CHECK(cmd.waypoint.x == ex.next_pose.x && cmd.waypoint.y == ex.next_pose.y);
      next = ex.next_pose;
    } else {
      CHECK(isfinite(cmd.v) && isfinite(cmd.w));
      next = sim_world_integrate(w, pose, cmd.v, cmd.w);
    }
    if (sim_world_collides(w, pose, next)) {
      bumped = 1; /* stays put */
      pose.theta = next.theta;
    } else {
      out->travelled += sim_distance(pose, next);
      pose = next;
    }
    t += duration;
  }
  free(ranges);
  return 1;
}

static int episodes(const char* kinematic, const char* waypoint, int only_level) {
  const char* configs[2];
  int f, level;
  uint64_t seed;
  configs[0] = waypoint;
  configs[1] = kinematic;
  for (f = 0; f < 2; ++f) {
    for (level = 0; level < 3; ++level) {
      if (only_level >= 0 && level != only_level) continue;
      for (seed = 1; seed <= 2; ++seed) {
        pegnav_navigator* nav = NULL;
        sim_world* w = sim_world_create(configs[f], NULL, 0, level, seed);
        outcome mine, ref;
        memset(&mine, 0, sizeof mine);
        memset(&ref, 0, sizeof ref);
        CHECK(w != NULL);
        if (!w) continue;
        if (pegnav_navigator_create(configs[f], NULL, 0, &nav) != PEGNAV_OK) {
          fprintf(stderr, "create: %s\n", pegnav_last_error());
          ++failures;
          sim_world_destroy(w);
          continue;
        }
        CHECK(drive(nav, w, seed, f == 0, &mine));
        ref.state = sim_world_reference(w, seed, &ref.steps, &ref.travelled);
        printf("%s level %d seed %lu: C API %s after %lu steps, %.3f m (%s); C++ %s after %lu "
               "steps, %.3f m\n",
               f == 0 ? "waypoint " : "kinematic", level, (unsigned long)seed,
               pegnav_state_string(mine.state), (unsigned long)mine.steps, mine.travelled,
               mine.reason, pegnav_state_string(ref.state), (unsigned long)ref.steps,
               ref.travelled);
        CHECK(mine.state == PEGNAV_REACHED);
        CHECK(strcmp(mine.reason, "goal reached") == 0);
        CHECK(ref.state == PEGNAV_REACHED);
        CHECK(mine.steps == ref.steps);
        CHECK(fabs(mine.travelled - ref.travelled) <= 1e-12 * (1.0 + ref.travelled));
        /* The navigation ended: another step is an error naming it. */
        {
          float r = 1.0f;
          pegnav_scan one = {NULL, 1, 0.0, 0.1, 0.0, 10.0};
          pegnav_pose p = {0.0, 0.0, 0.0};
          pegnav_command c;
          one.ranges = &r;
          EXPECT_FAIL(pegnav_navigator_step(nav, &p, &one, 0.0, &c), PEGNAV_ERROR,
                      "pegnav_navigator_step: nav: the navigation has ended (goal reached)");
        }
        pegnav_navigator_destroy(nav);
        sim_world_destroy(w);
      }
    }
  }
  return failures;
}

/* ---- Bad input. */

static void* other_thread(void* arg) {
  const char** seen = arg;
  pegnav_navigator* nav = NULL;
  seen[0] = pegnav_last_error()[0] == '\0' ? "empty" : "not empty";
  pegnav_navigator_create(NULL, NULL, 0, &nav);
  seen[1] = strstr(pegnav_last_error(), "config_path") ? "own" : "other";
  return NULL;
}

static void bad_create(const char* config) {
  pegnav_navigator* nav = (pegnav_navigator*)&nav; /* must be set to NULL on failure */
  const char* unknown[] = {"frontier_policy.plugin=no_such_policy"};
  const char* with_null[] = {"max_steps=10", NULL};
  const char* malformed[] = {"max_steps"};
  const char* bad_key[] = {"no_such_key=1"};
  const char* bad_value[] = {"robot_radius=-1"};
  const char* privileged[] = {"frontier_policy.plugin=oracle"};
  pegnav_point goal = {5.0, 5.0};
  pegnav_pose start = {1.0, 1.0, 0.0};
  pegnav_extent extent = {0.0, 0.0, 10.0, 10.0, 0.1};

  EXPECT_FAIL(pegnav_navigator_create(config, NULL, 0, NULL), PEGNAV_INVALID_ARGUMENT, "out: NULL");
  EXPECT_FAIL(pegnav_navigator_create(NULL, NULL, 0, &nav), PEGNAV_INVALID_ARGUMENT,
              "pegnav_navigator_create: config_path: NULL");
  CHECK(nav == NULL);
  EXPECT_FAIL(pegnav_navigator_create("", NULL, 0, &nav), PEGNAV_INVALID_ARGUMENT, "config_path: empty");
  EXPECT_FAIL(pegnav_navigator_create("/nonexistent/nav.yaml", NULL, 0, &nav), PEGNAV_ERROR,
              "/nonexistent/nav.yaml");
  EXPECT_FAIL(pegnav_navigator_create("/", NULL, 0, &nav), PEGNAV_ERROR, "/");
  EXPECT_FAIL(pegnav_navigator_create(config, NULL, 1, &nav), PEGNAV_INVALID_ARGUMENT,
              "overrides: NULL with n_overrides 1");
  EXPECT_FAIL(pegnav_navigator_create(config, with_null, 2, &nav), PEGNAV_INVALID_ARGUMENT,
              "overrides[1]: NULL");
  EXPECT_FAIL(pegnav_navigator_create(config, with_null, SIZE_MAX, &nav), PEGNAV_INVALID_ARGUMENT,
              "n_overrides: ");
  EXPECT_FAIL(pegnav_navigator_create(config, malformed, 1, &nav), PEGNAV_ERROR, "max_steps");
  EXPECT_FAIL(pegnav_navigator_create(config, bad_key, 1, &nav), PEGNAV_ERROR, "no_such_key");
  EXPECT_FAIL(pegnav_navigator_create(config, bad_value, 1, &nav), PEGNAV_ERROR, "robot_radius");
  EXPECT_FAIL(pegnav_navigator_create(config, unknown, 1, &nav), PEGNAV_ERROR,
              "unknown frontier_policy plugin 'no_such_policy'|available: |searched: |/plugins");
  CHECK(nav == NULL);
  /* A privileged policy composes, but a navigator without the simulator refuses it at reset. */
  CHECK(pegnav_navigator_create(config, privileged, 1, &nav) == PEGNAV_OK);
  EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 1, &extent), PEGNAV_INVALID_ARGUMENT,
              "oracle|privileged");
  pegnav_navigator_destroy(nav);
}

static void bad_reset_step_path(const char* config) {
  pegnav_navigator* nav = NULL;
  const char* one_step[] = {"max_steps=1"};
  pegnav_pose start = {2.0, 2.0, 0.0}, pose = {2.0, 2.0, 0.0};
  pegnav_point goal = {15.0, 5.0};
  pegnav_point goals2[2] = {{15.0, 5.0}, {5.0, 50.0}};
  pegnav_extent extent = {0.0, 0.0, 20.0, 10.0, 0.1};
  float ranges[8] = {1.0f, 2.0f, 3.0f, 4.0f, 1.0f, 2.0f, 3.0f, 4.0f};
  pegnav_scan scan = {NULL, 8, -3.14159, 0.785398, 0.05, 10.0};
  pegnav_command cmd;
  pegnav_command_ex ex;
  pegnav_step_input input = {0, 1, 0.0, 0.0};
  pegnav_point path[4];
  size_t count = 99;
  double value = 0.0;
  scan.ranges = ranges;

  if (pegnav_navigator_create(config, NULL, 0, &nav) != PEGNAV_OK) {
    fprintf(stderr, "create: %s\n", pegnav_last_error());
    ++failures;
    return;
  }
  /* step before reset */
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_ERROR,
              "pegnav_navigator_step: nav: no navigation started|pegnav_navigator_reset");
  CHECK(pegnav_navigator_state(nav) == PEGNAV_DRIVING);
  CHECK(strcmp(pegnav_navigator_reason(nav), "") == 0);

  /* reset */
  EXPECT_FAIL(pegnav_navigator_reset(NULL, &start, &goal, 1, &extent), PEGNAV_INVALID_ARGUMENT,
              "pegnav_navigator_reset: nav: NULL");
  EXPECT_FAIL(pegnav_navigator_reset(nav, NULL, &goal, 1, &extent), PEGNAV_INVALID_ARGUMENT, "start: NULL");
  EXPECT_FAIL(pegnav_navigator_reset(nav, &start, NULL, 1, &extent), PEGNAV_INVALID_ARGUMENT, "goals: NULL");
  EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 0, &extent), PEGNAV_INVALID_ARGUMENT, "n_goals: 0");
  EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, SIZE_MAX, &extent), PEGNAV_INVALID_ARGUMENT,
              "n_goals: ");
  EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 1, NULL), PEGNAV_INVALID_ARGUMENT, "extent: NULL");
  {
    pegnav_pose outside = {25.0, 2.0, 0.0}, nan_start = {NAN, 2.0, 0.0};
    pegnav_point nan_goal = {NAN, 1.0};
    pegnav_extent no_cells = {0.0, 0.0, 20.0, 10.0, 0.0}, inverted = {20.0, 0.0, 0.0, 10.0, 0.1};
    pegnav_extent nan_extent = {0.0, NAN, 20.0, 10.0, 0.1};
    EXPECT_FAIL(pegnav_navigator_reset(nav, &outside, &goal, 1, &extent), PEGNAV_INVALID_ARGUMENT,
                "start: outside the extent");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &nan_start, &goal, 1, &extent), PEGNAV_INVALID_ARGUMENT,
                "start: not a finite pose");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &start, goals2, 2, &extent), PEGNAV_INVALID_ARGUMENT,
                "goals[1]: not finite or outside the extent");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &nan_goal, 1, &extent), PEGNAV_INVALID_ARGUMENT,
                "goals[0]");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 1, &no_cells), PEGNAV_INVALID_ARGUMENT,
                "extent|resolution");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 1, &inverted), PEGNAV_INVALID_ARGUMENT,
                "extent");
    EXPECT_FAIL(pegnav_navigator_reset(nav, &start, &goal, 1, &nan_extent), PEGNAV_INVALID_ARGUMENT,
                "extent: needs finite bounds");
  }
  /* a failed reset leaves no navigation to step */
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_ERROR,
              "no navigation started");
  CHECK(pegnav_navigator_reset(nav, &start, &goal, 1, &extent) == PEGNAV_OK);

  /* step */
  EXPECT_FAIL(pegnav_navigator_step(NULL, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT, "nav: NULL");
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, NULL), PEGNAV_INVALID_ARGUMENT, "out: NULL");
  EXPECT_FAIL(pegnav_navigator_step(nav, NULL, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT, "pose: NULL");
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, NULL, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT, "scan: NULL");
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, NAN, &cmd), PEGNAV_INVALID_ARGUMENT,
              "stamp_s: not finite");
  pose.theta = INFINITY;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "pose: not finite");
  pose.theta = 0.0;
  scan.count = 0;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->count: 0");
  scan.count = SIZE_MAX; /* absurd: refused before a single range is read */
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->count: |at most 1000000");
  scan.count = (size_t)PEGNAV_MAX_BEAMS + 1u;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->count: 1000001 beams");
  scan.count = 8;
  scan.ranges = NULL;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->ranges: NULL");
  scan.ranges = ranges;
  ranges[3] = NAN;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->ranges[3]: NaN");
  ranges[3] = -1.0f;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->ranges[3]: negative");
  ranges[3] = -INFINITY;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->ranges[3]: negative");
  ranges[3] = 4.0f;
  scan.range_max = NAN;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_max");
  scan.range_max = -1.0;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_max");
  scan.range_max = INFINITY;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_max");
  scan.range_max = 10.0;
  scan.range_min = -0.5;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_min");
  scan.range_min = NAN;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_min");
  scan.range_min = 11.0;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->range_min");
  scan.range_min = 0.05;
  scan.angle_increment = NAN;
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd), PEGNAV_INVALID_ARGUMENT,
              "scan->angle_min, scan->angle_increment: not finite");
  scan.angle_increment = 0.785398;
  input.v = NAN;
  EXPECT_FAIL(pegnav_navigator_step_ex(nav, &pose, &scan, 0.0, &input, &cmd, &ex),
              PEGNAV_INVALID_ARGUMENT, "pegnav_navigator_step_ex: input->v, input->w: not finite");
  input.v = 0.0;
  /* refused input leaves the navigation as it was; +inf is "no return" */
  ranges[5] = INFINITY;
  CHECK(pegnav_navigator_step_ex(nav, &pose, &scan, 0.0, &input, &cmd, &ex) == PEGNAV_OK);
  CHECK(cmd.state == PEGNAV_DRIVING);
  CHECK(ex.leg == 0 && ex.duration > 0.0 && ex.fail_reason == PEGNAV_FAIL_NONE);
  CHECK(pegnav_navigator_step(nav, &pose, &scan, 0.1, &cmd) == PEGNAV_OK);
  /* a finite pose 1e233 m away (tests/fuzz/fuzz_c_api_step's input): converting it to a roadmap
   * bucket was undefined behaviour (UBSan, roadmap/spatial_hash.hpp); now a status and, when
   * accepted, a finite command */
  {
    pegnav_pose far_away = {1.36e233, -1.36e233, 0.0};
    pegnav_status s = pegnav_navigator_step(nav, &far_away, &scan, 0.2, &cmd);
    CHECK(s == PEGNAV_OK || s == PEGNAV_INVALID_ARGUMENT);
    CHECK(s != PEGNAV_OK || (isfinite(cmd.v) && isfinite(cmd.w)));
    CHECK(pegnav_navigator_reset(nav, &start, &goal, 1, &extent) == PEGNAV_OK);
    CHECK(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd) == PEGNAV_OK);
  }

  /* path */
  EXPECT_FAIL(pegnav_navigator_path(NULL, path, 4, &count), PEGNAV_INVALID_ARGUMENT,
              "pegnav_navigator_path: nav: NULL");
  EXPECT_FAIL(pegnav_navigator_path(nav, path, 4, NULL), PEGNAV_INVALID_ARGUMENT, "count: NULL");
  CHECK(pegnav_navigator_path(nav, NULL, 0, &count) == PEGNAV_OK);
  CHECK(count != 99);
  if (count > 0) {
    EXPECT_FAIL(pegnav_navigator_path(nav, NULL, 4, &count), PEGNAV_INVALID_ARGUMENT,
                "points: NULL with capacity 4");
    if (count > 1) {
      size_t need = count;
      EXPECT_FAIL(pegnav_navigator_path(nav, path, 1, &count), PEGNAV_INVALID_ARGUMENT,
                  "capacity: 1 points for a path of");
      CHECK(count == need);
    }
  }

  /* param */
  CHECK(pegnav_navigator_param(nav, "control_period", &value) == PEGNAV_OK && value == 0.1);
  EXPECT_FAIL(pegnav_navigator_param(nav, "no_such_key", &value), PEGNAV_INVALID_ARGUMENT,
              "key: 'no_such_key' is not one of control_period");
  EXPECT_FAIL(pegnav_navigator_param(nav, NULL, &value), PEGNAV_INVALID_ARGUMENT, "key: NULL");
  EXPECT_FAIL(pegnav_navigator_param(nav, "max_speed", NULL), PEGNAV_INVALID_ARGUMENT, "value: NULL");
  EXPECT_FAIL(pegnav_navigator_param(NULL, "max_speed", &value), PEGNAV_INVALID_ARGUMENT, "nav: NULL");
  pegnav_navigator_destroy(nav);

  /* step after a failure: a step limit of 1 ends the navigation failed at the second step */
  nav = NULL;
  CHECK(pegnav_navigator_create(config, one_step, 1, &nav) == PEGNAV_OK);
  if (!nav) return;
  CHECK(pegnav_navigator_reset(nav, &start, &goal, 1, &extent) == PEGNAV_OK);
  CHECK(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd) == PEGNAV_OK);
  CHECK(cmd.state == PEGNAV_DRIVING);
  CHECK(pegnav_navigator_step_ex(nav, &pose, &scan, 0.1, NULL, &cmd, &ex) == PEGNAV_OK);
  CHECK(cmd.state == PEGNAV_FAILED);
  CHECK(ex.fail_reason == PEGNAV_FAIL_STEP_LIMIT);
  CHECK(strstr(ex.reason, "step limit 1") != NULL);
  CHECK(pegnav_navigator_state(nav) == PEGNAV_FAILED);
  EXPECT_FAIL(pegnav_navigator_step(nav, &pose, &scan, 0.2, &cmd), PEGNAV_ERROR,
              "pegnav_navigator_step: nav: the navigation has failed (step limit 1 reached "
              "before the goal)|pegnav_navigator_reset");
  /* and a reset starts another */
  CHECK(pegnav_navigator_reset(nav, &start, &goal, 1, &extent) == PEGNAV_OK);
  CHECK(pegnav_navigator_step(nav, &pose, &scan, 0.0, &cmd) == PEGNAV_OK);
  pegnav_navigator_destroy(nav);
}

static int bad_input(const char* config) {
  pthread_t thread;
  const char* seen[2] = {NULL, NULL};
  bad_create(config);
  bad_reset_step_path(config);
  /* pegnav_last_error is the calling thread's */
  EXPECT_FAIL(pegnav_navigator_step(NULL, NULL, NULL, 0.0, NULL), PEGNAV_INVALID_ARGUMENT,
              "pegnav_navigator_step: nav: NULL");
  CHECK(pthread_create(&thread, NULL, other_thread, (void*)seen) == 0);
  CHECK(pthread_join(thread, NULL) == 0);
  CHECK(seen[0] != NULL && strcmp(seen[0], "empty") == 0);
  CHECK(seen[1] != NULL && strcmp(seen[1], "own") == 0);
  CHECK(strcmp(pegnav_last_error(), "pegnav_navigator_step: nav: NULL") == 0);
  pegnav_navigator_destroy(NULL);
  CHECK(strcmp(pegnav_state_string(PEGNAV_REACHED), "reached") == 0);
  CHECK(strcmp(pegnav_status_string(PEGNAV_INVALID_ARGUMENT), "invalid argument") == 0);
  /* Any int a C caller passes is read (the enums are int-sized), and one that is not a value
   * is named as such: no undefined behaviour on the C++ side (the ASan + UBSan suite). */
  CHECK(strcmp(pegnav_state_string((pegnav_state)9), "unknown state") == 0);
  CHECK(strcmp(pegnav_status_string((pegnav_status)-1), "unknown status") == 0);
  CHECK(strcmp(pegnav_version(), "1.0.0") == 0);
  CHECK(pegnav_navigator_state(NULL) == PEGNAV_DRIVING);
  return failures;
}

/* What the log callback saw. */
typedef struct {
  int notes, debugs, others;
  char note[512], debug[2048];
} log_seen;

static void on_log(pegnav_log_level level, const char* message, void* user) {
  log_seen* seen = user;
  if (level == PEGNAV_LOG_NOTE) {
    ++seen->notes;
    snprintf(seen->note, sizeof seen->note, "%s", message);
  } else if (level == PEGNAV_LOG_DEBUG) {
    size_t used = strlen(seen->debug);
    ++seen->debugs;
    snprintf(seen->debug + used, sizeof seen->debug - used, "%s\n", message);
  } else {
    ++seen->others;
  }
}

/* Composing the kinematic config in waypoint fidelity makes a note (the controller is swapped
 * for the fidelity's); at DEBUG the plugins composed are named too. */
static int log_messages(const char* kinematic_config) {
  const char* waypoint[] = {"fidelity=waypoint"};
  pegnav_navigator* nav = NULL;
  log_seen seen;
  memset(&seen, 0, sizeof seen);
  EXPECT_FAIL(pegnav_set_log_callback(on_log, &seen, (pegnav_log_level)7), PEGNAV_INVALID_ARGUMENT,
              "pegnav_set_log_callback: max_level: 7");
  CHECK(pegnav_navigator_create(kinematic_config, waypoint, 1, &nav) == PEGNAV_OK);
  pegnav_navigator_destroy(nav);
  CHECK(seen.notes == 0); /* no callback yet: dropped */

  CHECK(pegnav_set_log_callback(on_log, &seen, PEGNAV_LOG_NOTE) == PEGNAV_OK);
  CHECK(pegnav_navigator_create(kinematic_config, waypoint, 1, &nav) == PEGNAV_OK);
  pegnav_navigator_destroy(nav);
  CHECK(seen.notes == 1);
  CHECK(strstr(seen.note, "motion_controller") != NULL && strstr(seen.note, "waypoint") != NULL);
  CHECK(seen.debugs == 0 && seen.others == 0);

  CHECK(pegnav_set_log_callback(on_log, &seen, PEGNAV_LOG_DEBUG) == PEGNAV_OK);
  CHECK(pegnav_navigator_create(kinematic_config, waypoint, 1, &nav) == PEGNAV_OK);
  pegnav_navigator_destroy(nav);
  CHECK(seen.notes == 2);
  CHECK(seen.debugs >= 3);
  CHECK(strstr(seen.debug, "frontier_policy: utility") != NULL);

  CHECK(pegnav_set_log_callback(NULL, NULL, PEGNAV_LOG_DEBUG) == PEGNAV_OK);
  CHECK(pegnav_navigator_create(kinematic_config, waypoint, 1, &nav) == PEGNAV_OK);
  pegnav_navigator_destroy(nav);
  CHECK(seen.notes == 2);
  if (failures) fprintf(stderr, "note: %s\ndebug: %s", seen.note, seen.debug);
  return failures;
}

int main(int argc, char** argv) {
  if (argc >= 4 && strcmp(argv[1], "episodes") == 0)
    episodes(argv[2], argv[3], argc >= 5 ? atoi(argv[4]) : -1);
  else if (argc >= 3 && strcmp(argv[1], "bad_input") == 0)
    bad_input(argv[2]);
  else if (argc >= 3 && strcmp(argv[1], "log") == 0)
    log_messages(argv[2]);
  else {
    fprintf(stderr, "usage: c_api_test episodes <kinematic.yaml> <waypoint.yaml> [level]\n"
                    "       c_api_test bad_input <waypoint.yaml>\n"
                    "       c_api_test log <kinematic.yaml>\n");
    return 2;
  }
  printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
