#include "pegnav/subgoal/labels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pegnav/geodesic/geodesic_cost.hpp"
#include "pegnav/world/geodesic.hpp"

namespace pegnav::subgoal {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// Calls f(cell) for the cells of `g` whose centre lies within `radius` of `p`.
template <class F>
void for_cells_near(const OccupancyGrid& g, Point2 p, double radius, F&& f) {
  const CellIndex c = g.to_cell(p);
  const int n = static_cast<int>(std::ceil(radius / g.resolution()));
  for (int dy = -n; dy <= n; ++dy)
    for (int dx = -n; dx <= n; ++dx) {
      const CellIndex q{c.x + dx, c.y + dy};
      if (g.contains(q) && distance(g.center(q), p) <= radius) f(q);
    }
}

}  // namespace

Result<std::vector<FrontierLabel>> label_frontiers(const std::vector<Point2>& frontiers,
                                                   const OccupancyGrid& truth,
                                                   const OccupancyGrid& belief, Point2 goal,
                                                   const LabelParams& params) {
  if (truth.width() != belief.width() || truth.height() != belief.height() ||
      truth.resolution() != belief.resolution() || !(truth.origin() == belief.origin()))
    return make_error(Errc::invalid_input,
                      "subgoal labels: the ground truth and the belief have different geometry");
  if (!(params.clearance >= 0.0) || !(params.entry_radius > 0.0))
    return make_error(Errc::invalid_input,
                      "subgoal labels: clearance must be >= 0 and entry_radius > 0");
  // The space beyond the frontiers: true free cells with room for the disc that the belief
  // does not know, plus the known cells around each frontier node and the goal that join it.
  const std::vector<std::uint8_t> pass = passable_cells(truth, params.clearance);
  OccupancyGrid space(truth.width(), truth.height(), truth.resolution(), truth.origin(),
                      Cell::occupied);
  for (std::size_t i = 0; i < space.cells().size(); ++i)
    if (pass[i] && belief.cells()[i] == Cell::unknown) space.cells()[i] = Cell::free;
  for (const Point2 f : frontiers)
    for_cells_near(space, f, params.entry_radius, [&](CellIndex q) {
      if (pass[space.index(q)]) space.set(q, Cell::free);
    });
  // The goal's own surroundings without the clearance: a goal next to a wall still counts.
  for_cells_near(space, goal, params.entry_radius, [&](CellIndex q) {
    if (truth.at(q) == Cell::free) space.set(q, Cell::free);
  });

  std::vector<FrontierLabel> out(frontiers.size());
  const DistanceField from_goal = geodesic_field(space, goal, 0.0);
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    FrontierLabel& l = out[i];
    l.success_cost = field_distance(from_goal, space, frontiers[i], params.entry_radius);
    l.reaches_goal = std::isfinite(l.success_cost);
    if (l.reaches_goal) continue;
    // Explore and come back: twice the farthest reach of the frontier's part of the space,
    // from the free cell of its surroundings nearest to it.
    Point2 source = frontiers[i];
    double nearest = inf;
    for_cells_near(space, frontiers[i], params.entry_radius, [&](CellIndex q) {
      const double d = distance(space.center(q), frontiers[i]);
      if (space.at(q) == Cell::free && d < nearest) {
        nearest = d;
        source = space.center(q);
      }
    });
    if (!std::isfinite(nearest)) continue;  // opens on nothing the robot fits into
    const DistanceField from_frontier = geodesic_field(space, source, 0.0);
    float deepest = 0.0f;
    for (const float d : from_frontier.metres)
      if (d < std::numeric_limits<float>::infinity()) deepest = std::max(deepest, d);
    l.explore_cost = 2.0 * (static_cast<double>(deepest) + nearest);
  }
  return out;
}

}  // namespace pegnav::subgoal
