#pragma once
/// Hand-drawn and procedurally drawn worlds for the roadmap tests and benchmarks, with a
/// minimal ray-casting "sensor" so that beliefs look like the LiDAR module's (free along the
/// beams, occupied at the hit, unknown behind walls) without depending on it.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/random.hpp"

namespace pegnav::testing {

/// Walls around, plus `obstacles` random rectangles (seeded), on a free floor.
inline OccupancyGrid random_rooms(std::uint64_t seed, int width, int height, int obstacles,
                                  double res = 0.2) {
  OccupancyGrid g(width, height, res, {}, Cell::free);
  for (int x = 0; x < width; ++x) {
    g.set({x, 0}, Cell::occupied);
    g.set({x, height - 1}, Cell::occupied);
  }
  for (int y = 0; y < height; ++y) {
    g.set({0, y}, Cell::occupied);
    g.set({width - 1, y}, Cell::occupied);
  }
  std::mt19937_64 rng(seed);
  for (int i = 0; i < obstacles; ++i) {
    const int x0 = uniform_int(rng, 1, width - 2), y0 = uniform_int(rng, 1, height - 2);
    const int w = uniform_int(rng, 2, 14), h = uniform_int(rng, 2, 14);
    for (int y = y0; y < std::min(height - 1, y0 + h); ++y)
      for (int x = x0; x < std::min(width - 1, x0 + w); ++x) g.set({x, y}, Cell::occupied);
  }
  return g;
}

/// Clears a disc of `radius` (m) around `p` (so a start position is free).
inline void clear_disc(OccupancyGrid& g, Point2 p, double radius) {
  const CellIndex c = g.to_cell(p);
  const int r = static_cast<int>(std::ceil(radius / g.resolution()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const CellIndex q{c.x + dx, c.y + dy};
      if (q.x <= 0 || q.y <= 0 || q.x >= g.width() - 1 || q.y >= g.height() - 1) continue;
      if (distance(g.center(q), p) <= radius) g.set(q, Cell::free);
    }
}

/// Casts `beams` rays (720: the LiDAR default of 0.5 degrees, which leaves no unknown gaps
/// between beams within 22 m at 0.2 m cells) of `range` metres from `p` on `truth` (half-cell
/// steps), marking the belief free along each ray and occupied at the first occupied cell. Appends
/// the cells that went from unknown to free to `newly_free`.
inline void reveal(const OccupancyGrid& truth, OccupancyGrid& belief, Point2 p, double range,
                   std::vector<CellIndex>& newly_free, int beams = 720) {
  const double step = 0.5 * truth.resolution();
  const int n = static_cast<int>(range / step);
  for (int b = 0; b < beams; ++b) {
    const double a = 2.0 * 3.14159265358979323846 * b / beams;
    const double cx = std::cos(a), sy = std::sin(a);
    for (int i = 0; i <= n; ++i) {
      const Point2 q{p.x + cx * step * i, p.y + sy * step * i};
      const CellIndex c = truth.to_cell(q);
      if (!truth.contains(c)) break;
      if (truth.at(c) == Cell::occupied) {
        belief.set(c, Cell::occupied);
        break;
      }
      if (belief.at(c) == Cell::unknown) {
        belief.set(c, Cell::free);
        newly_free.push_back(c);
      }
    }
  }
}

/// Straight-line waypoints, split into steps of at most `step` metres.
inline std::vector<Point2> densify(const std::vector<Point2>& waypoints, double step) {
  std::vector<Point2> out;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Point2 a = waypoints[i], b = waypoints[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / step)));
    for (int k = 0; k < n; ++k) out.push_back(a + (static_cast<double>(k) / n) * (b - a));
  }
  if (!waypoints.empty()) out.push_back(waypoints.back());
  return out;
}

}  // namespace pegnav::testing

#include <functional>

#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"

namespace pegnav::testing {

/// A miniature navigator: scan, update the roadmap, go to the frontier with the shortest
/// roadmap path in steps of `step` metres; `after_update` runs after every update.
/// Returns the number of updates made.
inline int explore(RoadmapBuilder& builder, const OccupancyGrid& truth, OccupancyGrid& belief,
                   Point2 start, int max_updates, double range = 8.0, double step = 0.4,
                   const std::function<void(int)>& after_update = {}) {
  Point2 robot = start;
  std::vector<CellIndex> fresh;
  int updates = 0;
  auto scan_and_update = [&] {
    fresh.clear();
    reveal(truth, belief, robot, range, fresh);
    builder.update(belief, fresh, Pose2{robot.x, robot.y, 0.0});
    if (after_update) after_update(updates);
    ++updates;
  };
  scan_and_update();
  while (updates < max_updates) {
    // The frontier with the shortest roadmap path; followed to its end (committing avoids the
    // back-and-forth of re-choosing by straight-line distance).
    const Roadmap& g = builder.graph();
    std::optional<std::vector<RoadmapVertex>> best;
    double best_len = 1e18;
    for (auto f : builder.frontier_nodes()) {
      if (distance(g[f].position, robot) >= best_len) continue;  // cannot be shorter
      if (auto p = astar(g, builder.robot_vertex(), f)) {
        const double len = path_length(g, *p);
        if (len < best_len) {
          best = std::move(p);
          best_len = len;
        }
      }
    }
    if (!best) break;
    const auto points = subgoals(g, *best, 1e9);
    std::vector<Point2> route{robot};
    route.insert(route.end(), points.begin(), points.end());
    const auto steps = densify(route, step);
    for (std::size_t i = 1; i < steps.size() && updates < max_updates; ++i) {
      robot = steps[i];
      scan_and_update();
    }
  }
  return updates;
}

}  // namespace pegnav::testing
