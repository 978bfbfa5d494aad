#include "pegnav/roadmap/planning.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "astar_visitor.hpp"
#include "pegnav/roadmap/geometry.hpp"

namespace pegnav {

namespace {

/// The search state of `astar`, kept per thread between calls: only the vertices a search
/// discovered are reset after it, so a call costs what it searches, not O(V) of set-up.
/// Untouched entries hold what boost::astar_search would initialise them to (white, and the
/// distance type's maximum as infinity), so the search and its result are the same.
struct AstarWorkspace {
  static constexpr double inf = std::numeric_limits<double>::max();
  std::vector<RoadmapVertex> pred;
  std::vector<double> dist, cost;
  std::vector<boost::default_color_type> color;
  std::vector<std::size_t> heap_index;
  std::vector<RoadmapVertex> touched;

  void fit(std::size_t n) {
    if (dist.size() >= n) return;
    pred.resize(n);
    dist.resize(n, inf);
    cost.resize(n, inf);
    color.resize(n, boost::white_color);
    heap_index.resize(n);
  }
  void clean() noexcept {
    for (const auto v : touched) {
      dist[v] = inf;
      cost[v] = inf;
      color[v] = boost::white_color;
    }
    touched.clear();
  }
};

/// Records every discovered vertex (for the reset) and stops at the goal.
class TrackingGoalVisitor : public detail::GoalVisitor {
 public:
  TrackingGoalVisitor(RoadmapVertex goal, std::vector<RoadmapVertex>& touched)
      : GoalVisitor(goal), touched_(&touched) {}
  void discover_vertex(RoadmapVertex v, const Roadmap&) const { touched_->push_back(v); }

 private:
  std::vector<RoadmapVertex>* touched_;
};

}  // namespace

std::optional<std::vector<RoadmapVertex>> astar(const Roadmap& g, RoadmapVertex from,
                                                RoadmapVertex to) {
  const auto n = boost::num_vertices(g);
  if (from >= n || to >= n) return std::nullopt;
  if (from == to) return std::vector<RoadmapVertex>{from};
  thread_local AstarWorkspace ws;
  ws.fit(n);
  struct Clean {
    AstarWorkspace& w;
    ~Clean() { w.clean(); }
  } clean{ws};
  const auto index = boost::get(boost::vertex_index, g);
  const auto pred = boost::make_iterator_property_map(ws.pred.begin(), index);
  const auto dist = boost::make_iterator_property_map(ws.dist.begin(), index);
  const auto cost = boost::make_iterator_property_map(ws.cost.begin(), index);
  const auto color = boost::make_iterator_property_map(ws.color.begin(), index);
  const auto heap_index = boost::make_iterator_property_map(ws.heap_index.begin(), index);
  const auto weight = boost::get(&RoadmapEdge::length, g);
  const detail::EuclideanHeuristic h(g, to);
  // What boost::astar_search does after its O(V) initialisation (astar_search_no_init), with
  // the heap's position map in the workspace instead of a fresh one per call.
  ws.pred[from] = from;
  ws.dist[from] = 0.0;
  ws.cost[from] = h(from);
  using Queue = boost::d_ary_heap_indirect<RoadmapVertex, 4, decltype(heap_index),
                                           decltype(cost), std::less<double>>;
  Queue queue(cost, heap_index, std::less<double>());
  boost::detail::astar_bfs_visitor<detail::EuclideanHeuristic, TrackingGoalVisitor, Queue,
                                   decltype(pred), decltype(cost), decltype(dist),
                                   decltype(weight), decltype(color), boost::closed_plus<double>,
                                   std::less<double>>
      visitor(h, TrackingGoalVisitor(to, ws.touched), queue, pred, cost, dist, weight, color,
              boost::closed_plus<double>(AstarWorkspace::inf), std::less<double>(), 0.0);
  bool found = false;
  try {
    boost::breadth_first_visit(g, from, queue, visitor, color);
  } catch (const detail::GoalFound&) {
    found = true;
  }
  if (!found) return std::nullopt;
  std::vector<RoadmapVertex> path;
  for (RoadmapVertex v = to;; v = ws.pred[v]) {
    path.push_back(v);
    if (v == from) break;
    if (ws.pred[v] == v || path.size() > n) return std::nullopt;  // defensive: broken chain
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

std::vector<std::pair<RoadmapVertex, double>> within_distance(const Roadmap& g,
                                                              RoadmapVertex from, double range) {
  std::vector<std::pair<RoadmapVertex, double>> order;
  if (from >= boost::num_vertices(g)) return order;
  std::unordered_map<RoadmapVertex, double> dist{{from, 0.0}};
  std::unordered_set<RoadmapVertex> done;
  using Item = std::pair<double, RoadmapVertex>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.push({0.0, from});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (!done.insert(v).second) continue;
    order.emplace_back(v, d);
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
      const auto u = boost::target(*e, g);
      const double du = d + g[*e].length;
      if (du > range) continue;
      auto it = dist.find(u);
      if (it == dist.end() || du < it->second) {
        dist[u] = du;
        open.push({du, u});
      }
    }
  }
  return order;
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

RoadmapVertex RoadmapComponents::find(RoadmapVertex v) {
  while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
  return v;
}

bool RoadmapComponents::connected(RoadmapVertex a, RoadmapVertex b) {
  if (a >= parent_.size() || b >= parent_.size()) return false;
  return find(a) == find(b);
}

void RoadmapComponents::update(const Roadmap& g) {
  const auto n = boost::num_vertices(g);
  const auto m = boost::num_edges(g);
  auto [first, end] = boost::edges(g);
  // The edges since the last update are the last m - edges_ of the list; the one before them
  // must be the last edge merged, otherwise the graph changed in another way.
  auto from = end;
  bool extends = valid_ && graph_ == &g && n >= parent_.size() && m >= edges_;
  if (extends) {
    for (std::size_t k = m; k > edges_; --k) --from;
    if (edges_ > 0) {
      auto last = from;
      --last;
      extends = boost::source(*last, g) == last_source_ && boost::target(*last, g) == last_target_;
    }
  }
  if (!extends) {
    parent_.clear();
    from = first;
  }
  const std::size_t old = parent_.size();
  parent_.resize(n);
  for (std::size_t v = old; v < n; ++v) parent_[v] = v;
  for (auto e = from; e != end; ++e) {
    const RoadmapVertex a = find(boost::source(*e, g)), b = find(boost::target(*e, g));
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    last_source_ = boost::source(*e, g);
    last_target_ = boost::target(*e, g);
  }
  graph_ = &g;
  edges_ = m;
  valid_ = true;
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
