#pragma once
/// Ours-ADJ (paper, Table II): the action space is the roadmap around the robot instead of the
/// frontiers. Nodes are the robot and every roadmap vertex whose shortest-path distance from
/// the robot vertex (through G_r) is at most the range, which matches the replan range of the
/// other methods so that one step covers a comparable distance; edges are the roadmap edges
/// among them; actions are all nodes but the robot. When nothing lies within the range (edges
/// longer than it), the robot's direct neighbours are the actions, so the robot can always
/// move. Cost: a Dijkstra bounded by the range, i.e. local, whatever the size of G_r.

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class Adjacent {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::roadmap_actions;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    double range = 0.0;
    static auto fields() {
      return std::tuple{goal_distance_scale_param(&Params::goal_distance_scale),
                        param("range", &Params::range,
                              "graph distance (m) of the action nodes; 0: the state's "
                              "replan distance")
                            .in(0.0, 1000.0)};
    }
  };

  explicit Adjacent(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) const {
    if (auto c = check_nav_state(s, "adjacent"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    const double range = p_.range > 0.0 ? p_.range : s.replan_distance;
    // Bounded Dijkstra from the robot vertex, in settling order (deterministic).
    std::vector<RoadmapVertex> order;
    for (const auto& [v, d] : within_distance(g, s.robot_vertex, range)) order.push_back(v);
    if (order.size() == 1)  // nothing within the range: the direct neighbours
      for (auto [a, end] = boost::adjacent_vertices(s.robot_vertex, g); a != end; ++a)
        if (std::find(order.begin(), order.end(), *a) == order.end()) order.push_back(*a);
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    std::unordered_map<RoadmapVertex, std::int32_t> index;
    for (auto v : order) {
      NodeCategory c = g[v].category;
      if (v == s.robot_vertex)
        c = NodeCategory::robot;
      else if (c == NodeCategory::robot)
        c = NodeCategory::path;  // stale robot mark
      index[v] = b.add_node(g[v].position, v, c);
    }
    b.set_robot(0);
    for (auto v : order)
      for (auto [a, end] = boost::adjacent_vertices(v, g); a != end; ++a)
        if (auto it = index.find(*a); it != index.end() && v < *a)
          b.add_edge(index.at(v), it->second);
    for (std::size_t i = 1; i < order.size(); ++i) b.add_action(static_cast<std::int32_t>(i));
    return b.finish();
  }
  void reset() {}

 private:
  Params p_;
};

static_assert(GraphExtractor<Adjacent>);

}  // namespace pegnav::extractors
