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
#include <memory>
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

struct SearchBuffers;

/// A geodesic field kept up to date as its grid changes: `compute` is `geodesic_field`, and
/// `update` brings the field to a new version of the grid (same geometry, source and
/// clearance) by relabelling only the cells the changed cells affect — the labels that rested
/// on a cell or move that became blocked, and the ones a newly passable cell can lower. The
/// result is the field `geodesic_field` computes on the new grid, float for float (the labels
/// are the unique fixed point of the same sums; modules/world/test/geodesic_test.cpp compares
/// them over random edits). Cost: a comparison of the cells, then in proportion to the cells
/// relabelled, which is most of the field when a change reroutes most of it.
class GeodesicField {
 public:
  GeodesicField();
  ~GeodesicField();
  GeodesicField(GeodesicField&&) noexcept;
  GeodesicField& operator=(GeodesicField&&) noexcept;

  void compute(const OccupancyGrid& grid, Point2 source, double clearance = 0.0);
  /// False when the field cannot be updated (nothing computed, another geometry, or the
  /// source's own cell changed); the field is then unchanged and `compute` is the way on.
  bool update(const OccupancyGrid& grid);
  const DistanceField& field() const noexcept { return field_; }
  /// Cells relabelled by the last update (for tests and benchmarks).
  std::size_t relabelled() const noexcept { return relabelled_; }

 private:
  std::unique_ptr<SearchBuffers> buffers_;
  std::vector<std::uint8_t> free_;  ///< the grid's free cells at the last compute / update
  int width_ = 0, height_ = 0;
  double resolution_ = 0.0, clearance_ = 0.0;
  Point2 origin_{}, source_{};
  std::size_t source_cell_ = 0;  ///< padded index
  bool valid_ = false;
  DistanceField field_;
  std::size_t relabelled_ = 0;
};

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
