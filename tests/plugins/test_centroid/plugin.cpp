// One synthetic action node at the centroid of the frontier nodes: an extractor whose actions are
// not roadmap vertices (no `roadmap_actions`), for the compose checks.
#include "pegnav/plugin/plugin.hpp"

namespace {

struct TestCentroid {
  using concept_tag = pegnav::graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      pegnav::capability::deterministic | pegnav::capability::test_only;
  using Params = pegnav::NoParams;
  explicit TestCentroid(const Params&) {}

  pegnav::Result<pegnav::PolicyInput> extract(const pegnav::NavState& s) const {
    using namespace pegnav;
    PolicyInput in;
    Point2 c{};
    for (auto v : s.frontier_nodes) c = c + (*s.roadmap)[v].position;
    if (!s.frontier_nodes.empty()) c = (1.0 / static_cast<double>(s.frontier_nodes.size())) * c;
    in.positions = {s.robot.position(), c};
    in.vertices = {s.robot_vertex, no_vertex};
    in.features = FeatureMatrix::Zero(2, feature::count);
    in.edges = {{0, 1}};
    in.robot_index = 0;
    in.action_indices = {1};
    return in;
  }
  void reset() {}
};

}  // namespace

PEGNAV_PLUGIN(TestCentroid);
