#pragma once
/// Ours-RM (paper, Table I): the whole roadmap G_r as the policy input, node i standing for
/// vertex i, every roadmap edge kept. Categories come from the state (robot vertex, path
/// nodes, frontier nodes; everything else is "known"). Actions are the frontier nodes.
/// Reads all of G_r on every call (capability needs_full_roadmap).

#include <vector>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class FullRoadmap {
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

  explicit FullRoadmap(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) {
    if (auto c = check_nav_state(s, "full_roadmap"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    b.reserve(boost::num_vertices(g), boost::num_edges(g));
    add_roadmap_nodes(b, s, category_);
    for (auto [e, end] = boost::edges(g); e != end; ++e)
      b.add_edge(static_cast<std::int32_t>(boost::source(*e, g)),
                 static_cast<std::int32_t>(boost::target(*e, g)));
    for (auto v : s.frontier_nodes)
      if (category_[v] == NodeCategory::frontier) {
        b.add_action(static_cast<std::int32_t>(v));
        category_[v] = NodeCategory::known;  // each frontier once, even if listed twice
      }
    return b.finish();
  }
  void reset() {}

 private:
  Params p_;
  std::vector<NodeCategory> category_;
};

static_assert(GraphExtractor<FullRoadmap>);

}  // namespace pegnav::extractors
