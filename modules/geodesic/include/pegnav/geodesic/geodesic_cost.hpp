#pragma once
/// What the optimistic, oracle and learned policies and the trainer share: a geodesic field
/// from the goal (cached by the grid's content, so a decision computes it once however often
/// select() is called), Dijkstra distances on the roadmap from the robot vertex, and the choice
///   argmin over action nodes a of  d_roadmap(robot, a) + d_geodesic(a, goal).
/// Method, cost and fallbacks: docs/policies.md.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/grid.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/world/geodesic.hpp"

namespace pegnav {

/// Shortest roadmap distance (metres, Boost.Graph Dijkstra over edge lengths) from `source`
/// to every vertex; +inf where unreachable. An invalid source gives all +inf.
std::vector<double> roadmap_distances(const Roadmap& g, RoadmapVertex source);

/// 64-bit FNV-1a of a grid's geometry and cells: the cache key of a field.
std::uint64_t grid_fingerprint(const OccupancyGrid& g);

/// The geodesic field from the goal over `grid` (optionally with unknown cells read as free),
/// brought up to date only when the grid's content, the goal or the clearance change. When
/// only the content changed (the same goal, clearance and geometry: a belief that grew), the
/// last field is repaired where the changed cells affect it (`GeodesicField::update`) instead
/// of computed again; the result is the same field.
class GoalFieldCache {
 public:
  /// Tries the robot clearance first; when the goal itself is inside the inflated obstacles
  /// (a goal near a wall) it falls back to clearance 0, so a reachable goal never looks cut
  /// off. `used_zero_clearance()` tells which one was used.
  const DistanceField& get(const OccupancyGrid& grid, Point2 goal, double clearance,
                           bool unknown_as_free);
  void clear() noexcept { key_.reset(); }
  /// Fields computed or repaired since construction (for tests of the caching).
  std::size_t computations() const noexcept { return computations_; }
  /// Of those, the repairs of the previous field.
  std::size_t updates() const noexcept { return updates_; }
  /// Cells the last computation or repair labelled (`GeodesicField::relabelled`).
  std::size_t relabelled() const noexcept { return field_.relabelled(); }
  bool used_zero_clearance() const noexcept { return zero_clearance_; }
  const OccupancyGrid& grid() const noexcept { return grid_; }

 private:
  struct Key {
    std::uint64_t fingerprint = 0;
    Point2 goal{};
    double clearance = 0.0;
    bool unknown_as_free = false;
    friend bool operator==(const Key&, const Key&) = default;
  };
  std::optional<Key> key_;
  OccupancyGrid grid_;  ///< the grid the field was computed on (unknown replaced if asked)
  GeodesicField field_;
  bool zero_clearance_ = false;
  std::size_t computations_ = 0, updates_ = 0;
};

/// Geodesic distance from `p` to the field's source: the smallest field value + straight
/// distance over the cells within `search` metres of p (a node just inside the inflated
/// border of a wall still reads the distance of its free neighbours). +inf when none.
double field_distance(const DistanceField& field, const OccupancyGrid& grid, Point2 p,
                      double search);

/// Metres of the path from `p` down the field (steepest descent over the 16 neighbours the
/// field was computed on, from the best cell within `search` of p) that run through cells
/// `belief` does not know: how much of an optimistic route is only assumed free. +inf when p
/// does not reach the field.
double unknown_metres(const DistanceField& field, const OccupancyGrid& belief, Point2 p,
                      double search);

/// The `search` radius the policies pass to `field_distance`: the clearance plus 1.5 cells, so
/// a node inside the inflated border still finds a free cell.
inline double field_search_radius(double clearance, const OccupancyGrid& grid) {
  return clearance + 1.5 * grid.resolution();
}

/// The two parts of a node's cost: d_roadmap(robot, node) (Dijkstra on the roadmap; the straight
/// distance for nodes without a roadmap vertex or without a usable robot vertex) and
/// d_geodesic(node, goal) (`field_distance`). Either may be +inf.
struct NodeCost {
  double to_node = 0.0;
  double to_goal = 0.0;
  double total() const noexcept { return to_node + to_goal; }
};

/// `NodeCost` of every node of `in` (index = node index). One roadmap Dijkstra, then
/// O(nodes * search window).
std::vector<NodeCost> node_costs(const PolicyInput& in, const NavState& state,
                                 const DistanceField& field, const OccupancyGrid& grid,
                                 double search);

/// argmin_a d_roadmap(robot, a) + d_geodesic(a, goal), lowest index on ties. Action nodes
/// without a roadmap vertex use their straight distance to the robot instead. When every cost
/// is infinite (goal cut off in the grid, or no roadmap route) it falls back to the Euclidean
/// sum |a - robot| + |goal - a| so the robot still moves.
/// With `unknown_weight` w > 0 and a `belief`, each action's cost adds
/// w * unknown_metres(field, *belief, a): a route that is only assumed free counts (1 + w)
/// times its length.
std::size_t select_by_geodesic(const PolicyInput& in, const NavState& state,
                               const DistanceField& field, const OccupancyGrid& grid,
                               double search, double unknown_weight = 0.0,
                               const OccupancyGrid* belief = nullptr);

}  // namespace pegnav
