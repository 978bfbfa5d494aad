#include "pegnav/roadmap/policy_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace pegnav {

float goal_distance_feature(Point2 p, Point2 goal, double scale) {
  const double d = distance(goal, p);
  const double s = scale > 0.0 ? scale : 1.0;
  const double f = 2.0 * std::min(d / s, 1.0) - 1.0;
  return std::isfinite(f) ? static_cast<float>(f) : 1.0f;
}

float goal_angle_feature(Point2 p, Point2 goal) {
  const Point2 d = goal - p;
  if (d.x == 0.0 && d.y == 0.0) return 0.0f;
  const double a = std::atan2(d.y, d.x) / std::numbers::pi;
  return std::isfinite(a) ? static_cast<float>(std::clamp(a, -1.0, 1.0)) : 0.0f;
}

float category_feature(NodeCategory c) {
  return static_cast<float>(2.0 * static_cast<int>(c) / 3.0 - 1.0);
}

void PolicyInputBuilder::reserve(std::size_t nodes, std::size_t edges) {
  rows_.reserve(nodes);
  in_.positions.reserve(nodes);
  in_.vertices.reserve(nodes);
  in_.edges.reserve(edges);
}

std::int32_t PolicyInputBuilder::add_node(Point2 p, RoadmapVertex v, NodeCategory c) {
  const auto i = static_cast<std::int32_t>(in_.positions.size());
  in_.positions.push_back(p);
  in_.vertices.push_back(v);
  rows_.push_back(
      {goal_distance_feature(p, goal_, scale_), goal_angle_feature(p, goal_), category_feature(c)});
  return i;
}

void PolicyInputBuilder::add_edge(std::int32_t a, std::int32_t b) {
  if (a == b) return;
  in_.edges.push_back({std::min(a, b), std::max(a, b)});
}

PolicyInput PolicyInputBuilder::finish() {
  const auto n = static_cast<Eigen::Index>(rows_.size());
  in_.features.resize(n, feature::count);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < feature::count; ++c)
      in_.features(i, c) = rows_[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
  std::sort(in_.edges.begin(), in_.edges.end());
  in_.edges.erase(std::unique(in_.edges.begin(), in_.edges.end()), in_.edges.end());
  rows_.clear();
  return std::move(in_);
}

void add_roadmap_nodes(PolicyInputBuilder& b, const NavState& s,
                       std::vector<NodeCategory>& category) {
  const Roadmap& g = *s.roadmap;
  const auto n = boost::num_vertices(g);
  category.assign(n, NodeCategory::known);
  for (auto v : s.frontier_nodes) category[v] = NodeCategory::frontier;
  for (auto v : s.path_nodes) category[v] = NodeCategory::path;
  category[s.robot_vertex] = NodeCategory::robot;
  for (RoadmapVertex v = 0; v < n; ++v) b.add_node(g[v].position, v, category[v]);
  b.set_robot(static_cast<std::int32_t>(s.robot_vertex));
}

Result<void> check_nav_state(const NavState& s, std::string_view who) {
  const std::string w(who);
  if (!s.roadmap) return make_error(Errc::invalid_input, w + ": navigation state has no roadmap");
  const auto n = boost::num_vertices(*s.roadmap);
  if (s.robot_vertex >= n)
    return make_error(Errc::invalid_input,
                      w + ": robot vertex " +
                          (s.robot_vertex == no_vertex
                               ? std::string("is unset")
                               : std::to_string(s.robot_vertex) + " is not in the roadmap") +
                          " (" + std::to_string(n) + " vertices)");
  for (auto v : s.path_nodes)
    if (v >= n)
      return make_error(Errc::invalid_input, w + ": path node " + std::to_string(v) +
                                                 " is not in the roadmap (" + std::to_string(n) +
                                                 " vertices)");
  for (auto v : s.frontier_nodes)
    if (v >= n)
      return make_error(Errc::invalid_input, w + ": frontier node " + std::to_string(v) +
                                                 " is not in the roadmap (" + std::to_string(n) +
                                                 " vertices)");
  if (!std::isfinite(s.goal.x) || !std::isfinite(s.goal.y))
    return make_error(Errc::invalid_input, w + ": the goal is not a finite point");
  return ok();
}

namespace {
std::uint64_t edge_key(RoadmapVertex a, RoadmapVertex b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}
}  // namespace

PathSubgraph path_subgraph(const NavState& s) {
  PathSubgraph out;
  const Roadmap& g = *s.roadmap;
  std::unordered_set<RoadmapVertex> members;
  out.vertices.push_back(s.robot_vertex);
  members.insert(s.robot_vertex);
  for (auto v : s.path_nodes)
    if (members.insert(v).second) out.vertices.push_back(v);
  for (auto v : out.vertices)
    for (auto [a, end] = boost::adjacent_vertices(v, g); a != end; ++a)
      if (v < *a && members.count(*a)) out.edges.push_back({v, *a});
  std::sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  return out;
}

void PathSubgraphTracker::reset() {
  graph_ = nullptr;
  first_ = no_vertex;
  last_ = no_vertex;
  vertices_ = 0;
  seen_ = 0;
  members_.clear();
  tracked_.clear();
  scanned_degree_.clear();
  edge_keys_.clear();
  edges_.clear();
  out_ = {};
}

void PathSubgraphTracker::scan(const Roadmap& g, RoadmapVertex v) {
  for (auto [a, end] = boost::adjacent_vertices(v, g); a != end; ++a) {
    const auto u = *a;
    if (u == v || !members_.count(u)) continue;
    if (edge_keys_.insert(edge_key(u, v)).second)
      edges_.push_back({std::min(u, v), std::max(u, v)});
  }
  scanned_degree_[v] = boost::out_degree(v, g);
}

const PathSubgraph& PathSubgraphTracker::update(const NavState& s) {
  const Roadmap& g = *s.roadmap;
  // The previous call's state must be a prefix of this one: same roadmap object, not fewer
  // vertices, and the same first and last processed path entries.
  const auto vertices = boost::num_vertices(g);
  const bool extends =
      graph_ == s.roadmap && vertices >= vertices_ && seen_ <= s.path_nodes.size() &&
      (seen_ == 0 || (s.path_nodes[0] == first_ && s.path_nodes[seen_ - 1] == last_));
  if (!extends) reset();
  graph_ = s.roadmap;
  vertices_ = vertices;
  if (!s.path_nodes.empty()) first_ = s.path_nodes[0];
  // New path entries join the member set first, so that edges between two new nodes are
  // found whichever is scanned first.
  const std::size_t before = tracked_.size();
  for (; seen_ < s.path_nodes.size(); ++seen_) {
    const auto v = s.path_nodes[seen_];
    if (members_.insert(v).second) tracked_.push_back(v);
  }
  if (seen_ > 0) last_ = s.path_nodes[seen_ - 1];
  for (std::size_t i = before; i < tracked_.size(); ++i) scanned_degree_[tracked_[i]] = 0;
  for (auto v : tracked_) {
    auto& d = scanned_degree_[v];
    if (d != boost::out_degree(v, g)) scan(g, v);
  }
  // Output: robot first, then the path nodes; the robot may stand on a vertex that is not (yet)
  // a path node in a hand-built state, in which case its edges are read on every call.
  out_.vertices.clear();
  out_.vertices.push_back(s.robot_vertex);
  for (auto v : tracked_)
    if (v != s.robot_vertex) out_.vertices.push_back(v);
  out_.edges = edges_;
  if (!members_.count(s.robot_vertex))
    for (auto [a, end] = boost::adjacent_vertices(s.robot_vertex, g); a != end; ++a)
      if (members_.count(*a))
        out_.edges.push_back({std::min(s.robot_vertex, *a), std::max(s.robot_vertex, *a)});
  return out_;
}

void add_path_subgraph(PolicyInputBuilder& b, const NavState& s, const PathSubgraph& sub,
                       std::unordered_map<RoadmapVertex, std::int32_t>& index_of) {
  const Roadmap& g = *s.roadmap;
  index_of.clear();
  for (auto v : sub.vertices) {
    const auto c = v == s.robot_vertex ? NodeCategory::robot : NodeCategory::path;
    index_of[v] = b.add_node(g[v].position, v, c);
  }
  b.set_robot(0);
  for (const auto& e : sub.edges) b.add_edge(index_of.at(e[0]), index_of.at(e[1]));
}

std::int32_t attach_index(const NavState& s, RoadmapVertex frontier, const PathSubgraph& sub,
                          const std::unordered_map<RoadmapVertex, std::int32_t>& index_of) {
  const Roadmap& g = *s.roadmap;
  const auto from = g[frontier].observed_from;
  if (auto it = index_of.find(from); it != index_of.end()) return it->second;
  std::int32_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (auto v : sub.vertices) {
    const double d = distance(g[v].position, g[frontier].position);
    if (d < best_d) {
      best_d = d;
      best = index_of.at(v);
    }
  }
  return best;
}

}  // namespace pegnav
