#pragma once
/// Ours-TRAJ (paper, Table I, after [8]): a trajectory graph. Nodes are the robot node and the
/// path nodes (the trajectory clustered to roadmap vertices); edges join temporally consecutive
/// nodes (consecutive entries of the path list, then the last one and the robot) and spatially
/// neighbouring ones (closer than `neighbour_radius`), whatever the roadmap says. Each
/// frontier node is attached to the nearest trajectory node (Euclidean). Actions are the
/// frontier nodes.

#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/policy_graph.hpp"
#include "pegnav/roadmap/spatial_hash.hpp"

namespace pegnav::extractors {

class TrajectoryGraph {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::roadmap_actions;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    double neighbour_radius = 1.5;
    static auto fields() {
      return std::tuple{goal_distance_scale_param(&Params::goal_distance_scale),
                        param("neighbour_radius", &Params::neighbour_radius,
                              "trajectory nodes closer than this (m) are joined")
                            .in(0.0, 100.0)};
    }
  };

  explicit TrajectoryGraph(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) const {
    if (auto c = check_nav_state(s, "trajectory_graph"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    b.reserve(1 + s.path_nodes.size() + s.frontier_nodes.size(),
              3 * s.path_nodes.size() + s.frontier_nodes.size());
    std::unordered_map<RoadmapVertex, std::int32_t> index;
    std::vector<RoadmapVertex> order;
    index[s.robot_vertex] =
        b.add_node(g[s.robot_vertex].position, s.robot_vertex, NodeCategory::robot);
    order.push_back(s.robot_vertex);
    b.set_robot(0);
    for (auto v : s.path_nodes)
      if (!index.count(v)) {
        index[v] = b.add_node(g[v].position, v, NodeCategory::path);
        order.push_back(v);
      }
    // Temporal edges.
    for (std::size_t i = 1; i < s.path_nodes.size(); ++i)
      b.add_edge(index.at(s.path_nodes[i - 1]), index.at(s.path_nodes[i]));
    if (!s.path_nodes.empty()) b.add_edge(0, index.at(s.path_nodes.back()));
    // Spatial edges.
    const double r = p_.neighbour_radius;
    SpatialHash hash(r > 0.0 ? r : 1.0);
    for (std::size_t i = 0; i < order.size(); ++i) hash.insert(i, g[order[i]].position);
    if (r > 0.0)
      for (std::size_t i = 0; i < order.size(); ++i) {
        const Point2 p = g[order[i]].position;
        hash.for_each_near(p, r, [&](std::size_t j) {
          if (j > i && distance(g[order[j]].position, p) <= r)
            b.add_edge(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
        });
      }
    // Frontiers, each attached to its nearest trajectory node.
    std::unordered_set<RoadmapVertex> seen;
    for (auto f : s.frontier_nodes) {
      if (index.count(f) || !seen.insert(f).second) continue;
      const Point2 p = g[f].position;
      const auto i = b.add_node(p, f, NodeCategory::frontier);
      b.add_edge(i, nearest(g, order, hash, p));
      b.add_action(i);
    }
    return b.finish();
  }
  void reset() {}

 private:
  /// Nearest trajectory node: hashed rings of doubling radius, then a linear scan as a bound.
  std::int32_t nearest(const Roadmap& g, const std::vector<RoadmapVertex>& order,
                       const SpatialHash& hash, Point2 p) const {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    auto consider = [&](std::size_t j) {
      const double d = distance(g[order[j]].position, p);
      if (d < best_d || (d == best_d && j < best)) {
        best_d = d;
        best = j;
      }
    };
    for (double r = hash.cell(); r < 64.0 * hash.cell(); r *= 2.0) {
      hash.for_each_near(p, r, consider);
      if (best_d <= r) return static_cast<std::int32_t>(best);  // nothing outside is nearer
    }
    for (std::size_t j = 0; j < order.size(); ++j) consider(j);
    return static_cast<std::int32_t>(best);
  }

  Params p_;
};

static_assert(GraphExtractor<TrajectoryGraph>);

}  // namespace pegnav::extractors
