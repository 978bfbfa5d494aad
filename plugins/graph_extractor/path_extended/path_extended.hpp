#pragma once
/// The path-extended graph G_p (paper, section IV), the policy input of "Ours":
///   nodes   robot node (index 0), path nodes (path order), frontier nodes (state order);
///   edges   roadmap edges between robot/path nodes ("accessibility through E_r"), and one
///           edge from each frontier node to the path node that observed it (`observed_from`;
///           the nearest path node when that is not a path node of the state);
///   actions the frontier nodes.
/// Features (d, theta, c) as in pegnav/roadmap/policy_graph.hpp.
///
/// Incremental: the robot/path part is kept between calls (PathSubgraphTracker), so a call
/// costs O(|G_p|) whatever the size of the roadmap G_r. `extract_from_scratch` is the
/// reference the tests compare against.

#include <unordered_map>
#include <unordered_set>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class PathExtended {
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

  explicit PathExtended(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) {
    if (auto c = check_nav_state(s, "path_extended"); !c) return std::move(c).error();
    return build(s, tracker_.update(s), p_, index_, frontier_seen_);
  }
  void reset() { tracker_.reset(); }

  static Result<PolicyInput> extract_from_scratch(const NavState& s, const Params& p) {
    if (auto c = check_nav_state(s, "path_extended"); !c) return std::move(c).error();
    std::unordered_map<RoadmapVertex, std::int32_t> index;
    std::unordered_set<RoadmapVertex> seen;
    return build(s, path_subgraph(s), p, index, seen);
  }

 private:
  static PolicyInput build(const NavState& s, const PathSubgraph& sub, const Params& p,
                           std::unordered_map<RoadmapVertex, std::int32_t>& index,
                           std::unordered_set<RoadmapVertex>& seen) {
    const Roadmap& g = *s.roadmap;
    PolicyInputBuilder b(s.goal, p.goal_distance_scale);
    b.reserve(sub.vertices.size() + s.frontier_nodes.size(),
              sub.edges.size() + s.frontier_nodes.size());
    add_path_subgraph(b, s, sub, index);
    seen.clear();
    for (auto f : s.frontier_nodes) {
      if (index.count(f) || !seen.insert(f).second) continue;  // path nodes are no actions
      const auto i = b.add_node(g[f].position, f, NodeCategory::frontier);
      b.add_edge(i, attach_index(s, f, sub, index));
      b.add_action(i);
    }
    return b.finish();
  }

  Params p_;
  PathSubgraphTracker tracker_;
  std::unordered_map<RoadmapVertex, std::int32_t> index_;
  std::unordered_set<RoadmapVertex> frontier_seen_;
};

static_assert(GraphExtractor<PathExtended>);

}  // namespace pegnav::extractors
