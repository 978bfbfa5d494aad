#pragma once
/// Ours-Isolated (paper, Table III): the robot node and the frontier nodes with no edges, for
/// policies that attend over the frontiers without graph structure. Actions are the frontiers.

#include <unordered_set>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class IsolatedFrontiers {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::roadmap_actions;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    static auto fields() {
      return std::tuple{goal_distance_scale_param(&Params::goal_distance_scale)};
    }
  };

  explicit IsolatedFrontiers(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) const {
    if (auto c = check_nav_state(s, "isolated_frontiers"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    b.reserve(1 + s.frontier_nodes.size(), 0);
    b.set_robot(b.add_node(g[s.robot_vertex].position, s.robot_vertex, NodeCategory::robot));
    std::unordered_set<RoadmapVertex> seen{s.robot_vertex};
    for (auto f : s.frontier_nodes)
      if (seen.insert(f).second) b.add_action(b.add_node(g[f].position, f, NodeCategory::frontier));
    return b.finish();
  }
  void reset() {}

 private:
  Params p_;
};

static_assert(GraphExtractor<IsolatedFrontiers>);

}  // namespace pegnav::extractors
