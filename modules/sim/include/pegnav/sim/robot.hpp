#pragma once
/// Differential-drive robot model and disc collision checks against an occupancy grid.

#include <span>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

struct RobotParams {
  double radius = 0.25;        ///< metres (disc footprint)
  double max_speed = 1.0;      ///< m/s, |v| limit (reverse allowed)
  double max_turn_rate = 1.5;  ///< rad/s, |omega| limit
  double dt = 0.1;             ///< s, control period
};

/// Checks that every field is finite, radius and dt are > 0 and the limits are >= 0; the
/// message names the field (`robot.dt: ...`).
Result<void> validate(const RobotParams& p);

/// Differential drive: clamps (v, omega) to the limits and integrates exactly over one period
/// (arc, not Euler).
///
/// A non-finite command component counts as 0 (the robot never moves to a NaN pose); negative
/// limits count as 0. The heading is wrapped to (-pi, pi].
Pose2 integrate_motion(const RobotParams& p, Pose2 pose, Twist cmd);

/// True when a disc of `radius` at `p` overlaps an occupied (or unknown, when
/// `unknown_blocks`) cell of `grid`, or the map border.
///
/// Overlap means the distance from `p` to the cell's square is < radius: a disc that exactly
/// touches a wall does not collide. With radius <= 0 the test is for the point itself (on a
/// blocking cell's edge counts). A non-finite `p` collides.
bool disc_collides(const OccupancyGrid& grid, Point2 p, double radius, bool unknown_blocks = false);

/// True when the disc sweeps through an obstacle moving straight from a to b.
///
/// Exact: the capsule (the segment a-b grown by radius) is tested against every blocking cell
/// it may reach, with the same strict "< radius" overlap as `disc_collides`.
bool sweep_collides(const OccupancyGrid& grid, Point2 a, Point2 b, double radius,
                    bool unknown_blocks = false);

/// The way back along the robot's own poses (oldest first, the current one last) from `robot`
/// for about `length` metres: `robot`, then the earlier positions, skipping those less than
/// 0.2 m from the last kept one. Collision-free where the robot has driven; what the global
/// planners retreat along when the controller is stuck. One point when there is no way back.
std::vector<Point2> retrace(std::span<const Pose2> trajectory, Point2 robot, double length);

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
