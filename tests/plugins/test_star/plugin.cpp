// The robot node joined to every frontier node: the smallest extractor, for tests.
#include <algorithm>
#include <cmath>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct TestStar {
  using concept_tag = pegnav::graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      pegnav::capability::deterministic | pegnav::capability::roadmap_actions |
      pegnav::capability::test_only;
  using Params = pegnav::NoParams;
  explicit TestStar(const Params&) {}

  pegnav::Result<pegnav::PolicyInput> extract(const pegnav::NavState& s) const {
    using namespace pegnav;
    PolicyInput in;
    const auto n = static_cast<Eigen::Index>(1 + s.frontier_nodes.size());
    in.features = FeatureMatrix::Zero(n, feature::count);
    auto add = [&](Point2 p, RoadmapVertex v, NodeCategory c) {
      const auto i = static_cast<Eigen::Index>(in.positions.size());
      in.positions.push_back(p);
      in.vertices.push_back(v);
      const Point2 d = s.goal - p;
      in.features(i, feature::goal_distance) =
          static_cast<float>(std::min(1.0, norm(d) / 100.0) * 2.0 - 1.0);
      in.features(i, feature::goal_angle) = static_cast<float>(std::atan2(d.y, d.x) / M_PI);
      in.features(i, feature::category) = static_cast<float>(static_cast<int>(c)) / 1.5f - 1.0f;
    };
    add(s.robot.position(), s.robot_vertex, NodeCategory::robot);
    in.robot_index = 0;
    for (auto v : s.frontier_nodes) {
      add((*s.roadmap)[v].position, v, NodeCategory::frontier);
      const auto i = static_cast<std::int32_t>(in.positions.size() - 1);
      in.edges.push_back({0, i});
      in.action_indices.push_back(i);
    }
    return in;
  }
  void reset() {}
};

}  // namespace

PEGNAV_PLUGIN(TestStar);
