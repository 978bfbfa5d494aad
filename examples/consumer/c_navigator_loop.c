/* Drive pegnav's Navigator from C (C99): a robot in a 20 x 10 m room with a 360-beam scanner.
 * c_navigator_loop [config.yaml [key=value ...]] */
#include <math.h>
#include <stdio.h>

#include <pegnav/pegnav.h>

#define PI 3.14159265358979323846
#define BEAMS 360

/* Stand-in for the robot's scanner driver: distance to the room's walls along each beam. */
static void scan_room(pegnav_pose p, float* ranges) {
  int i;
  for (i = 0; i < BEAMS; ++i) {
    const double a = p.theta - PI + 2 * PI * i / BEAMS;
    const double c = cos(a), s = sin(a);
    ranges[i] = (float)fmin(c > 0 ? (20 - p.x) / c : c < 0 ? -p.x / c : 1e9,
                            s > 0 ? (10 - p.y) / s : s < 0 ? -p.y / s : 1e9);
  }
}

int main(int argc, char** argv) {
  pegnav_navigator* nav = NULL;
  pegnav_pose pose = {1, 1, 0};
  const pegnav_point goal = {18, 8};
  const pegnav_extent extent = {0, 0, 20, 10, 0.1};
  float ranges[BEAMS];
  pegnav_scan scan = {NULL, BEAMS, -PI, 2 * PI / BEAMS, 0.05, 16.0};
  double t = 0, period = 0.1, waypoint_fidelity = 0;
  scan.ranges = ranges;
  if (pegnav_navigator_create(argc > 1 ? argv[1] : "navigator.yaml",
                              (const char* const*)argv + (argc > 1 ? 2 : argc),
                              argc > 2 ? (size_t)(argc - 2) : 0, &nav) != PEGNAV_OK ||
      pegnav_navigator_param(nav, "control_period", &period) != PEGNAV_OK ||
      pegnav_navigator_param(nav, "fidelity", &waypoint_fidelity) != PEGNAV_OK ||
      pegnav_navigator_reset(nav, &pose, &goal, 1, &extent) != PEGNAV_OK) {
    fprintf(stderr, "%s\n", pegnav_last_error());
    pegnav_navigator_destroy(nav);
    return 2;
  }
  for (;; t += period) {
    pegnav_command cmd;
    scan_room(pose, ranges);
    if (pegnav_navigator_step(nav, &pose, &scan, t, &cmd) != PEGNAV_OK) {
      fprintf(stderr, "%s\n", pegnav_last_error());
      pegnav_navigator_destroy(nav);
      return 2;
    }
    if (cmd.state != PEGNAV_DRIVING) { /* reached, or failed with the reason */
      const int failed = cmd.state == PEGNAV_FAILED;
      printf("%s after %.1f s\n", pegnav_navigator_reason(nav), t);
      pegnav_navigator_destroy(nav);
      return failed;
    }
    if (waypoint_fidelity) { /* go to cmd.waypoint, facing the way it moved */
      if (cmd.waypoint.x != pose.x || cmd.waypoint.y != pose.y)
        pose.theta = atan2(cmd.waypoint.y - pose.y, cmd.waypoint.x - pose.x);
      pose.x = cmd.waypoint.x;
      pose.y = cmd.waypoint.y;
      continue;
    }
    pose.theta += cmd.w * period; /* your robot executes (v, w) for one period */
    pose.x += cmd.v * period * cos(pose.theta);
    pose.y += cmd.v * period * sin(pose.theta);
  }
}
