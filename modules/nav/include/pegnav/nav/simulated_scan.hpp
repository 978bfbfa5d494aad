#pragma once
/// The simulator's LiDAR scan in the shape `Navigator::step` takes (sensor_msgs/LaserScan), for
/// every loop that drives a Navigator from the simulator: episodes, tests, benchmarks, adapters.

#include <vector>

#include "pegnav/nav/navigator.hpp"
#include "pegnav/sim/lidar.hpp"

namespace pegnav {

/// Beams from -π counter-clockwise at 2π / n, +inf where nothing was hit, range_min 0, the
/// moving-obstacle flags of `scan`. The ranges are written into `ranges`, which the returned
/// view points into.
LaserScan simulated_laser_scan(const Scan& scan, double range_max, std::vector<float>& ranges);

}  // namespace pegnav
