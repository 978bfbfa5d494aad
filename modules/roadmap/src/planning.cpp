#include "pegnav/roadmap/planning.hpp"

#include <algorithm>
#include <limits>

#include "astar_visitor.hpp"
#include "pegnav/roadmap/geometry.hpp"

namespace pegnav {

std::optional<std::vector<RoadmapVertex>> astar(const Roadmap& g, RoadmapVertex from,
                                                RoadmapVertex to) {
  const auto n = boost::num_vertices(g);
  if (from >= n || to >= n) return std::nullopt;
  if (from == to) return std::vector<RoadmapVertex>{from};
  std::vector<RoadmapVertex> pred(n);
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<boost::default_color_type> color(n);
  const auto index = boost::get(boost::vertex_index, g);
  bool found = false;
  try {
    boost::astar_search(g, from, detail::EuclideanHeuristic(g, to),
                        boost::weight_map(boost::get(&RoadmapEdge::length, g))
                            .predecessor_map(boost::make_iterator_property_map(pred.begin(), index))
                            .distance_map(boost::make_iterator_property_map(dist.begin(), index))
                            .rank_map(boost::make_iterator_property_map(cost.begin(), index))
                            .color_map(boost::make_iterator_property_map(color.begin(), index))
                            .visitor(detail::GoalVisitor(to)));
  } catch (const detail::GoalFound&) {
    found = true;
  }
  if (!found) return std::nullopt;
  std::vector<RoadmapVertex> path;
  for (RoadmapVertex v = to;; v = pred[v]) {
    path.push_back(v);
    if (v == from) break;
    if (pred[v] == v || path.size() > n) return std::nullopt;  // defensive: broken chain
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<std::pair<RoadmapVertex, RoadmapVertex>> blocked_edges(
    const Roadmap& g, const OccupancyGrid& belief, std::span<const RoadmapVertex> path,
    RoadmapVertex robot_vertex, double radius) {
  std::vector<std::pair<RoadmapVertex, RoadmapVertex>> out;
  const auto n = boost::num_vertices(g);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const RoadmapVertex a = path[i - 1], b = path[i];
    if (a >= n || b >= n || !boost::edge(a, b, g).second) continue;
    const double clearance = (a == robot_vertex || b == robot_vertex) ? 0.0 : radius;
    if (!segment_clear(belief, g[a].position, g[b].position, clearance)) out.emplace_back(a, b);
  }
  return out;
}

double path_length(const Roadmap& g, std::span<const RoadmapVertex> path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto [e, exists] = boost::edge(path[i - 1], path[i], g);
    len += exists ? g[e].length : distance(g[path[i - 1]].position, g[path[i]].position);
  }
  return len;
}

std::vector<Point2> subgoals(const Roadmap& g, std::span<const RoadmapVertex> path,
                             double replan_distance) {
  std::vector<Point2> out;
  if (path.empty()) return out;
  out.push_back(g[path[0]].position);
  double travelled = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2 a = g[path[i - 1]].position, b = g[path[i]].position;
    const double len = distance(a, b);
    if (travelled + len <= replan_distance) {
      out.push_back(b);
      travelled += len;
      continue;
    }
    const double rest = replan_distance - travelled;
    if (rest > 1e-9 && len > 0.0) out.push_back(a + (rest / len) * (b - a));
    break;
  }
  return out;
}

void mark_connected(const Roadmap& g, RoadmapVertex from, std::vector<char>& out) {
  const auto n = boost::num_vertices(g);
  out.assign(n, 0);
  if (from >= n) return;
  std::vector<RoadmapVertex> stack{from};
  out[from] = 1;
  while (!stack.empty()) {
    const RoadmapVertex v = stack.back();
    stack.pop_back();
    for (const auto u : boost::make_iterator_range(boost::adjacent_vertices(v, g)))
      if (!out[u]) {
        out[u] = 1;
        stack.push_back(u);
      }
  }
}

std::size_t nearest_segment(const Roadmap& g, std::span<const RoadmapVertex> path, Point2 p) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = point_segment_distance(p, g[path[i - 1]].position, g[path[i]].position);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

RoadmapVertex nearest_vertex(const Roadmap& g, Point2 p) {
  RoadmapVertex best = no_vertex;
  double best_d = std::numeric_limits<double>::infinity();
  for (RoadmapVertex v = 0; v < boost::num_vertices(g); ++v) {
    const double d = distance(g[v].position, p);
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  return best;
}

}  // namespace pegnav
