/* Test-only C shim over pegnav's C++ simulator, so that a C program gets what a robot would:
 * a generated dungeon, LiDAR scans of its ground truth, differential-drive motion and collision
 * checks. It also drives the same episode through pegnav::Navigator from C++ (the reference the
 * C API must match). Not installed: a real robot brings its own scanner and odometry. */
#ifndef PEGNAV_TEST_SIM_SHIM_H
#define PEGNAV_TEST_SIM_SHIM_H

#include <pegnav/pegnav.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sim_world sim_world;

/* A generated dungeon (level 0 easy, 1 medium, 2 complex) with the robot and sensor of the
 * navigator config at config_path (with overrides). NULL on failure (message on stderr). */
sim_world* sim_world_create(const char* config_path, const char* const* overrides,
                            size_t n_overrides, int level, uint64_t seed);
void sim_world_destroy(sim_world* w);
/* The task: start, goal and the belief extent that covers the map. */
void sim_world_task(const sim_world* w, pegnav_pose* start, pegnav_point* goal,
                    pegnav_extent* extent);
/* The LiDAR scan at pose into ranges (+inf: no return), described by *scan. */
void sim_world_scan(sim_world* w, const pegnav_pose* pose, float* ranges, size_t capacity,
                    pegnav_scan* scan);
/* The number of beams of a scan. */
size_t sim_world_beams(const sim_world* w);
/* The pose after driving (v, w) for one control period. */
pegnav_pose sim_world_integrate(const sim_world* w, pegnav_pose pose, double v, double omega);
/* Nonzero when the robot's disc hits a wall moving from a to b. */
int sim_world_collides(const sim_world* w, pegnav_pose a, pegnav_pose b);
/* Distance between the positions of a and b (as the C++ test loop measures it). */
double sim_distance(pegnav_pose a, pegnav_pose b);

/* The same episode through pegnav::Navigator from C++ (the config of sim_world_create, reset
 * with seed): the final state, the steps taken and the distance travelled. */
pegnav_state sim_world_reference(sim_world* w, uint64_t seed, uint64_t* steps,
                                 double* travelled);

#ifdef __cplusplus
}
#endif

#endif
