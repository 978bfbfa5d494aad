// Fault injection: the robot node joined to every frontier node, all features NaN. The
// navigator must refuse the input (validate) and end the episode with the reason.
#include <limits>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct FaultExtractor {
  using concept_tag = pegnav::graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      pegnav::capability::roadmap_actions | pegnav::capability::test_only;
  using Params = pegnav::NoParams;
  explicit FaultExtractor(const Params&) {}

  pegnav::Result<pegnav::PolicyInput> extract(const pegnav::NavState& s) const {
    using namespace pegnav;
    PolicyInput in;
    in.positions.push_back(s.robot.position());
    in.vertices.push_back(s.robot_vertex);
    for (auto v : s.frontier_nodes) {
      in.edges.push_back({0, static_cast<std::int32_t>(in.positions.size())});
      in.action_indices.push_back(static_cast<std::int32_t>(in.positions.size()));
      in.positions.push_back((*s.roadmap)[v].position);
      in.vertices.push_back(v);
    }
    in.features = FeatureMatrix::Constant(static_cast<Eigen::Index>(in.positions.size()),
                                          feature::count, std::numeric_limits<float>::quiet_NaN());
    return in;
  }
  void reset() {}
};

}  // namespace

PEGNAV_PLUGIN(FaultExtractor);
