#include "pegnav/geodesic/geodesic_cost.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include <boost/graph/dijkstra_shortest_paths.hpp>

namespace pegnav {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

std::vector<double> roadmap_distances(const Roadmap& g, RoadmapVertex source) {
  const std::size_t n = boost::num_vertices(g);
  std::vector<double> dist(n, inf);
  if (source == no_vertex || source >= n) return dist;
  boost::dijkstra_shortest_paths(g, source,
                                 boost::weight_map(boost::get(&RoadmapEdge::length, g))
                                     .distance_map(boost::make_iterator_property_map(
                                         dist.begin(), boost::get(boost::vertex_index, g)))
                                     .distance_inf(inf));
  return dist;
}

std::uint64_t grid_fingerprint(const OccupancyGrid& g) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  auto bits = [](double d) {
    std::uint64_t u = 0;
    std::memcpy(&u, &d, sizeof u);
    return u;
  };
  mix(static_cast<std::uint64_t>(g.width()));
  mix(static_cast<std::uint64_t>(g.height()));
  mix(bits(g.resolution()));
  mix(bits(g.origin().x));
  mix(bits(g.origin().y));
  const auto& cells = g.cells();
  const auto* bytes = reinterpret_cast<const unsigned char*>(cells.data());
  const std::size_t n = cells.size();
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {  // a word (8 cells) per multiply
    std::uint64_t w = 0;
    std::memcpy(&w, bytes + i, 8);
    mix(w);
  }
  for (; i < n; ++i) mix(bytes[i]);
  return h;
}

const DistanceField& GoalFieldCache::get(const OccupancyGrid& grid, Point2 goal, double clearance,
                                         bool unknown_as_free) {
  const Key key{grid_fingerprint(grid), goal, clearance, unknown_as_free};
  if (key_ && *key_ == key) return field_.field();
  const bool same_task = key_ && key_->goal == goal && key_->clearance == clearance &&
                         key_->unknown_as_free == unknown_as_free && !zero_clearance_;
  grid_ = grid;
  if (unknown_as_free)
    for (Cell& c : grid_.cells())
      if (c == Cell::unknown) c = Cell::free;
  key_ = key;
  const CellIndex at = grid_.to_cell(goal);
  if (same_task && field_.update(grid_)) {
    ++computations_;
    ++updates_;
    if (field_.field().reachable(at)) return field_.field();
  }
  field_.compute(grid_, goal, clearance);
  ++computations_;
  zero_clearance_ = false;
  if (clearance > 0.0 && !field_.field().reachable(at)) {
    field_.compute(grid_, goal, 0.0);
    ++computations_;
    zero_clearance_ = true;
  }
  return field_.field();
}

double field_distance(const DistanceField& field, const OccupancyGrid& grid, Point2 p,
                      double search) {
  const CellIndex c = grid.to_cell(p);
  double best = field.reachable(c) ? field.at(c) + distance(p, grid.center(c)) : inf;
  const int n = static_cast<int>(std::ceil(search / grid.resolution()));
  for (int dy = -n; dy <= n; ++dy)
    for (int dx = -n; dx <= n; ++dx) {
      const CellIndex q{c.x + dx, c.y + dy};
      if (!field.reachable(q)) continue;
      const double d = distance(p, grid.center(q));
      if (d > search) continue;
      best = std::min(best, static_cast<double>(field.at(q)) + d);
    }
  return best;
}

double unknown_metres(const DistanceField& field, const OccupancyGrid& belief, Point2 p,
                      double search) {
  static constexpr int moves[16][2] = {{1, 0},  {-1, 0}, {0, 1},  {0, -1}, {1, 1},   {1, -1},
                                       {-1, 1}, {-1, -1}, {2, 1}, {2, -1}, {-2, 1}, {-2, -1},
                                       {1, 2},  {1, -2},  {-1, 2}, {-1, -2}};
  const double res = belief.resolution();
  const CellIndex c0 = belief.to_cell(p);
  const int n = static_cast<int>(std::ceil(search / res));
  CellIndex c{0, 0};
  double best = inf;
  for (int dy = -n; dy <= n; ++dy)
    for (int dx = -n; dx <= n; ++dx) {
      const CellIndex q{c0.x + dx, c0.y + dy};
      if (!field.reachable(q) || distance(p, belief.center(q)) > search) continue;
      if (field.at(q) < best) {
        best = field.at(q);
        c = q;
      }
    }
  if (!std::isfinite(best)) return inf;
  auto unknown = [&](CellIndex q) { return belief.at(q) == Cell::unknown ? 1.0 : 0.0; };
  double metres = 0.0;
  const long limit = 4L * (belief.width() + belief.height()) + 16;
  for (long step = 0; step < limit; ++step) {
    const float here = field.at(c);
    CellIndex next = c;
    float low = here;
    for (const auto& m : moves) {
      const CellIndex q{c.x + m[0], c.y + m[1]};
      if (field.at(q) < low) {
        low = field.at(q);
        next = q;
      }
    }
    if (next == c) break;  // the goal's cell (or a local minimum)
    metres += 0.5 * (unknown(c) + unknown(next)) * distance(belief.center(c), belief.center(next));
    c = next;
  }
  return metres;
}

std::vector<NodeCost> node_costs(const PolicyInput& in, const NavState& state,
                                 const DistanceField& field, const OccupancyGrid& grid,
                                 double search) {
  const Point2 robot = state.robot.position();
  // Without a usable robot vertex every node falls back to its straight distance.
  const bool has_road = state.roadmap && state.robot_vertex != no_vertex &&
                        state.robot_vertex < boost::num_vertices(*state.roadmap);
  const std::vector<double> road =
      has_road ? roadmap_distances(*state.roadmap, state.robot_vertex) : std::vector<double>{};
  std::vector<NodeCost> out(in.node_count());
  for (std::size_t node = 0; node < out.size(); ++node) {
    const Point2 p = in.positions[node];
    const RoadmapVertex v = node < in.vertices.size() ? in.vertices[node] : no_vertex;
    out[node].to_node = (v != no_vertex && v < road.size()) ? road[v] : distance(robot, p);
    out[node].to_goal = field_distance(field, grid, p, search);
  }
  return out;
}

std::size_t select_by_geodesic(const PolicyInput& in, const NavState& state,
                               const DistanceField& field, const OccupancyGrid& grid,
                               double search, double unknown_weight,
                               const OccupancyGrid* belief) {
  const Point2 robot = state.robot.position();
  const std::vector<NodeCost> costs = node_costs(in, state, field, grid, search);
  const bool weighted = unknown_weight > 0.0 && belief;
  std::size_t best = 0;
  double best_cost = inf;
  for (std::size_t a = 0; a < in.action_indices.size(); ++a) {
    const auto node = static_cast<std::size_t>(in.action_indices[a]);
    double cost = costs[node].total();
    if (weighted && cost < inf)
      cost += unknown_weight * unknown_metres(field, *belief, in.positions[node], search);
    if (cost < best_cost) {
      best_cost = cost;
      best = a;
    }
  }
  if (best_cost < inf) return best;
  for (std::size_t a = 0; a < in.action_indices.size(); ++a) {
    const Point2 p = in.positions[static_cast<std::size_t>(in.action_indices[a])];
    const double cost = distance(robot, p) + distance(state.goal, p);
    if (cost < best_cost) {
      best_cost = cost;
      best = a;
    }
  }
  return best;
}

}  // namespace pegnav
