#pragma once
/// Ground-truth shortest paths: geodesic distance fields, point-to-point paths and the goal
/// sampling rule of the dungeon maps that have no target.
///
/// Method (docs/world.md): Dijkstra over free cell centres with a 16-neighbourhood (the 8
/// king moves plus the 8 knight moves, each only through free cells so no wall corner is cut),
/// run with an exact bucket queue (bucket width = one cell, the smallest edge), O(cells).
/// Point-to-point paths are then shortened by line-of-sight string pulling, so their length is
/// that of a real collision-free polyline and within a fraction of a percent of the exact
/// Euclidean geodesic.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/result.hpp"

namespace pegnav {

/// Geodesic distance (metres) from `source` to every cell over free cells of `grid`
/// (16-connected Dijkstra on cell centres, or better; document the method and measure its
/// error against the exact Euclidean geodesic in docs/world.md). Unreachable / non-free cells:
/// +infinity. `clearance` (m): cells closer than this to a non-free cell count as blocked
/// (pass the robot radius for robot-feasible paths; 0 = plain free space).
struct DistanceField {
  int width = 0, height = 0;
  std::vector<float> metres;                 // row-major like OccupancyGrid (index = y*width+x)
  float at(CellIndex c) const;               // +inf outside
  bool reachable(CellIndex c) const { return at(c) < std::numeric_limits<float>::infinity(); }
};

/// The source's own cell holds the distance from `source` to that cell's centre; a source
/// outside passable space gives an all-infinite field.
DistanceField geodesic_field(const OccupancyGrid& grid, Point2 source, double clearance = 0.0);

/// Shortest free-space path length between two points (nullopt when not connected).
/// The length of `shortest_path(grid, a, b, clearance)`.
std::optional<double> shortest_path_length(const OccupancyGrid& grid, Point2 a, Point2 b,
                                           double clearance = 0.0);

/// The path itself as metre waypoints from a to b (empty when not connected). Consecutive
/// waypoints see each other through passable cells.
std::vector<Point2> shortest_path(const OccupancyGrid& grid, Point2 a, Point2 b,
                                  double clearance = 0.0);

/// Goal for maps without a target: uniform (seeded std::mt19937_64 + `uniform_index` of
/// pegnav/core/random.hpp, identical on every standard library) among free cells reachable from
/// `start` whose geodesic distance is >= fraction * (largest such distance). Error
/// `unreachable` if nothing qualifies. The start's own cell never qualifies; the goal is the
/// chosen cell's centre. `fraction` outside [0, 1] -> invalid_input.
Result<Point2> sample_goal(const OccupancyGrid& grid, Point2 start, std::uint64_t seed,
                           double fraction = 0.6, double clearance = 0.0);

/// Cells a disc of radius `clearance` centred on the cell centre can occupy: free, and no
/// non-free cell (nor the outside of the grid) closer than `clearance` to the centre.
/// Row-major, 1 = passable.
std::vector<std::uint8_t> passable_cells(const OccupancyGrid& grid, double clearance = 0.0);

}  // namespace pegnav
