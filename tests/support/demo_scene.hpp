#pragma once
/// A hand-made 640 x 480 map (0.2 m cells: six rooms, corridors, a pillar and a dead end) with
/// a belief revealed by ray casting along a trajectory, a roadmap sampled in the explored free
/// space and a small policy graph. Shared by the demo test and the viz benchmark, so both look
/// at the same picture a navigator would produce once per decision.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pegnav/viz/render.hpp"

namespace pegnav::viz_demo {

struct Demo {
  OccupancyGrid truth;
  OccupancyGrid belief;
  Roadmap roadmap;
  PolicyInput policy;
  std::vector<Point2> trajectory;
  std::vector<CellIndex> frontier_cells;
  std::vector<DynamicObstacle> obstacles;
  Point2 start{};
  Point2 goal{};
  Pose2 robot{};
  Point2 waypoint{};

  Scene scene() const {
    Scene s;
    s.ground_truth = &truth;
    s.belief = &belief;
    s.roadmap = &roadmap;
    s.policy_graph = &policy;
    s.trajectory = trajectory;
    s.frontier_cells = frontier_cells;
    s.obstacles = obstacles;
    s.robot = robot;
    s.start = start;
    s.goals = {goal};
    s.waypoint = waypoint;
    s.title = "demo: 640 x 480 cells, decision 12";
    return s;
  }
};

namespace detail {

inline void carve(OccupancyGrid& g, int x0, int y0, int x1, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) g.set({x, y}, Cell::free);
}

inline Point2 cell_point(const OccupancyGrid& g, double cx, double cy) {
  return {g.origin().x + cx * g.resolution(), g.origin().y + cy * g.resolution()};
}

/// Reveals the truth along 720 rays of `range` metres, stopping at (and including) obstacles.
inline void observe(const OccupancyGrid& truth, OccupancyGrid& belief, Point2 from, double range) {
  constexpr double pi = 3.14159265358979323846;
  const double step = truth.resolution() * 0.5;
  for (int k = 0; k < 720; ++k) {
    const double a = 2.0 * pi * k / 720.0;
    const Point2 d{std::cos(a), std::sin(a)};
    for (double t = 0.0; t <= range; t += step) {
      const CellIndex c = truth.to_cell(from + t * d);
      if (!truth.contains(c)) break;
      const Cell v = truth.at(c);
      belief.set(c, v);
      if (v == Cell::occupied) break;
    }
  }
}

inline bool line_free(const OccupancyGrid& g, Point2 a, Point2 b) {
  const double len = distance(a, b);
  const int n = std::max(1, static_cast<int>(len / (0.5 * g.resolution())));
  for (int i = 0; i <= n; ++i)
    if (g.at(a + (static_cast<double>(i) / n) * (b - a)) != Cell::free) return false;
  return true;
}

}  // namespace detail

inline Demo make_demo() {
  using detail::carve;
  Demo d;
  d.truth = OccupancyGrid(640, 480, 0.2, {0.0, 0.0}, Cell::occupied);
  OccupancyGrid& g = d.truth;
  // Rooms (cells, y up).
  carve(g, 20, 20, 140, 140);
  carve(g, 220, 30, 360, 150);
  carve(g, 440, 20, 620, 170);
  carve(g, 30, 240, 170, 440);
  carve(g, 240, 250, 400, 420);
  carve(g, 470, 260, 620, 460);
  // Corridors, 16 cells (3.2 m) wide.
  carve(g, 140, 70, 220, 86);
  carve(g, 360, 80, 440, 96);
  carve(g, 70, 140, 86, 240);
  carve(g, 170, 330, 240, 346);
  carve(g, 400, 350, 470, 366);
  carve(g, 300, 150, 316, 250);
  carve(g, 530, 170, 546, 230);  // dead end above the lower-right room
  // A pillar in the middle room and a partition in the goal room.
  for (int y = 310; y < 360; ++y)
    for (int x = 300; x < 340; ++x) g.set({x, y}, Cell::occupied);
  for (int y = 330; y < 460; ++y)
    for (int x = 540; x < 546; ++x) g.set({x, y}, Cell::occupied);

  d.start = detail::cell_point(g, 80, 80);
  d.goal = detail::cell_point(g, 590, 420);

  // The robot's way so far, densified to 0.25 m steps.
  const std::array<std::array<double, 2>, 12> corners{{{80, 80},
                                                       {180, 78},
                                                       {290, 90},
                                                       {308, 160},
                                                       {308, 240},
                                                       {280, 300},
                                                       {280, 380},
                                                       {360, 392},
                                                       {380, 358},
                                                       {430, 358},
                                                       {480, 360},
                                                       {505, 372}}};
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const Point2 a = detail::cell_point(g, corners[i][0], corners[i][1]);
    const Point2 b = detail::cell_point(g, corners[i + 1][0], corners[i + 1][1]);
    const int n = std::max(1, static_cast<int>(distance(a, b) / 0.25));
    for (int k = 0; k < n; ++k) d.trajectory.push_back(a + (static_cast<double>(k) / n) * (b - a));
  }
  d.trajectory.push_back(detail::cell_point(g, corners.back()[0], corners.back()[1]));
  const Point2 last = d.trajectory.back();
  const Point2 before = d.trajectory[d.trajectory.size() - 2];
  d.robot = {last.x, last.y, std::atan2(last.y - before.y, last.x - before.x)};

  // Belief: a 16 m LiDAR every 2 m along the way.
  d.belief = OccupancyGrid(640, 480, 0.2, {0.0, 0.0}, Cell::unknown);
  for (std::size_t i = 0; i < d.trajectory.size(); i += 8)
    detail::observe(g, d.belief, d.trajectory[i], 16.0);
  detail::observe(g, d.belief, last, 16.0);

  const OccupancyGrid& b = d.belief;
  // Frontier cells: explored free cells with an unknown 4-neighbour.
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width(); ++x)
      if (b.at(CellIndex{x, y}) == Cell::free && (b.at(CellIndex{x + 1, y}) == Cell::unknown ||
                                                  b.at(CellIndex{x - 1, y}) == Cell::unknown ||
                                                  b.at(CellIndex{x, y + 1}) == Cell::unknown ||
                                                  b.at(CellIndex{x, y - 1}) == Cell::unknown))
        d.frontier_cells.push_back({x, y});

  // Frontier nodes see frontier cells (free next to unknown) within 1.6 m.
  std::vector<std::uint8_t> is_frontier(b.cells().size(), 0);
  for (CellIndex c : d.frontier_cells) is_frontier[b.index(c)] = 1;
  auto frontier_near = [&](CellIndex c, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (b.contains({c.x + dx, c.y + dy}) && is_frontier[b.index({c.x + dx, c.y + dy})])
          return true;
    return false;
  };

  // Roadmap: a jittered 2.4 m lattice in explored free space with clearance, edges up to 3.6 m.
  std::uint64_t lcg = 12345;
  auto jitter = [&lcg] {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(lcg >> 11) / 9007199254740992.0 - 0.5) * 1.2;
  };
  for (double y = 1.2; y < g.extent_y(); y += 2.4)
    for (double x = 1.2; x < g.extent_x(); x += 2.4) {
      const Point2 p{x + jitter(), y + jitter()};
      const CellIndex c = b.to_cell(p);
      bool clear = true;
      for (int dy = -2; dy <= 2 && clear; ++dy)
        for (int dx = -2; dx <= 2 && clear; ++dx)
          clear = b.at(CellIndex{c.x + dx, c.y + dy}) == Cell::free;
      if (!clear) continue;
      NodeCategory cat = NodeCategory::known;
      if (frontier_near(c, 8)) cat = NodeCategory::frontier;
      double near = std::numeric_limits<double>::infinity();
      for (Point2 t : d.trajectory) near = std::min(near, distance(t, p));
      if (near < 1.2) cat = NodeCategory::path;
      add_node(d.roadmap, p, cat);
    }
  const auto n = boost::num_vertices(d.roadmap);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point2 a = d.roadmap[i].position;
      const Point2 c = d.roadmap[j].position;
      if (distance(a, c) < 3.6 && detail::line_free(b, a, c)) connect(d.roadmap, i, j);
    }
  std::size_t robot_v = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (distance(d.roadmap[i].position, last) < distance(d.roadmap[robot_v].position, last))
      robot_v = i;
  d.roadmap[robot_v].category = NodeCategory::robot;

  // Policy graph: path nodes every ~5 m along the trajectory, the robot, and the frontier
  // roadmap nodes, each linked to its nearest path node.
  std::vector<Point2> pos;
  std::vector<NodeCategory> cats;
  std::vector<RoadmapVertex> verts;
  double since = 1e9;
  for (std::size_t i = 0; i + 1 < d.trajectory.size(); ++i) {
    if (i > 0) since += distance(d.trajectory[i], d.trajectory[i - 1]);
    if (since >= 5.0) {
      pos.push_back(d.trajectory[i]);
      cats.push_back(NodeCategory::path);
      verts.push_back(no_vertex);
      since = 0.0;
    }
  }
  for (std::size_t i = 0; i + 1 < pos.size(); ++i)
    d.policy.edges.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(i + 1)});
  const auto path_count = static_cast<std::int32_t>(pos.size());
  d.policy.robot_index = path_count;
  pos.push_back(last);
  cats.push_back(NodeCategory::robot);
  verts.push_back(robot_v);
  d.policy.edges.push_back({path_count - 1, path_count});
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < n; ++v) {
    if (d.roadmap[v].category != NodeCategory::frontier) continue;
    const Point2 p = d.roadmap[v].position;
    std::int32_t nearest = 0;
    for (std::int32_t k = 0; k <= path_count; ++k)
      if (distance(pos[static_cast<std::size_t>(k)], p) <
          distance(pos[static_cast<std::size_t>(nearest)], p))
        nearest = k;
    const auto idx = static_cast<std::int32_t>(pos.size());
    pos.push_back(p);
    cats.push_back(NodeCategory::frontier);
    verts.push_back(v);
    d.policy.edges.push_back({nearest, idx});
    d.policy.action_indices.push_back(idx);
    if (distance(p, d.goal) < best) {
      best = distance(p, d.goal);
      d.waypoint = p;
    }
  }
  constexpr double pi = 3.14159265358979323846;
  d.policy.features = FeatureMatrix::Zero(static_cast<Eigen::Index>(pos.size()), feature::count);
  const double diag = std::hypot(g.extent_x(), g.extent_y());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    d.policy.features(r, feature::goal_distance) =
        static_cast<float>(std::min(1.0, 2.0 * distance(pos[i], d.goal) / diag - 1.0));
    d.policy.features(r, feature::goal_angle) =
        static_cast<float>(std::atan2(d.goal.y - pos[i].y, d.goal.x - pos[i].x) / pi);
    d.policy.features(r, feature::category) =
        static_cast<float>(static_cast<int>(cats[i])) / 1.5f - 1.0f;
  }
  d.policy.positions = std::move(pos);
  d.policy.vertices = std::move(verts);

  d.obstacles = {{detail::cell_point(g, 580, 300), {-0.6, 0.3}, 0.3},
                 {detail::cell_point(g, 500, 430), {0.4, -0.5}, 0.3}};
  return d;
}

}  // namespace pegnav::viz_demo
