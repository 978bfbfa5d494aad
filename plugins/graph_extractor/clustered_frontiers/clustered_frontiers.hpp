#pragma once
/// Ours-Cluster (paper, Table II): G_p with the frontier nodes replaced by frontier clusters
/// (single linkage within `cluster_radius`, see pegnav/roadmap/frontiers.hpp). A cluster node
/// stands at its member closest to the centroid, so it is a real roadmap vertex the planner
/// can reach; it is joined to every distinct path node that observed one of its members.
/// Actions are the cluster nodes.

#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/frontiers.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class ClusteredFrontiers {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::roadmap_actions;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    double cluster_radius = 2.0;
    static auto fields() {
      return std::tuple{goal_distance_scale_param(&Params::goal_distance_scale),
                        param("cluster_radius", &Params::cluster_radius,
                              "frontier nodes closer than this (m) share a cluster")
                            .in(1e-3, 1000.0)};
    }
  };

  explicit ClusteredFrontiers(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) const {
    if (auto c = check_nav_state(s, "clustered_frontiers"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    const PathSubgraph sub = path_subgraph(s);
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    std::unordered_map<RoadmapVertex, std::int32_t> index;
    add_path_subgraph(b, s, sub, index);
    std::vector<RoadmapVertex> frontiers;
    std::unordered_set<RoadmapVertex> seen;
    for (auto f : s.frontier_nodes)
      if (!index.count(f) && seen.insert(f).second) frontiers.push_back(f);
    for (const auto& cluster : cluster_frontier_nodes(g, frontiers, p_.cluster_radius)) {
      const auto rep = cluster.representative;
      const auto i = b.add_node(g[rep].position, rep, NodeCategory::frontier);
      for (auto m : cluster.members) b.add_edge(i, attach_index(s, m, sub, index));
      b.add_action(i);
    }
    return b.finish();
  }
  void reset() {}

 private:
  Params p_;
};

static_assert(GraphExtractor<ClusteredFrontiers>);

}  // namespace pegnav::extractors
