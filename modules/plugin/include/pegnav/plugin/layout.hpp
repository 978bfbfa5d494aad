#pragma once
/// A fingerprint of the C++ types that cross the plugin boundary (sizeof / alignof guards, as
/// in CLAP and gz-plugin), plus the standard library release. A plugin compiled against other
/// headers or another libstdc++ ABI gets another fingerprint and is refused.

#include <cstdint>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/map_source.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

constexpr std::uint64_t layout_fingerprint() {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the sizes below
  auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (std::uint64_t v : {sizeof(Point2), sizeof(Pose2), sizeof(Twist), sizeof(OccupancyGrid),
                          sizeof(Roadmap), sizeof(RoadmapNode), sizeof(PolicyInput),
                          alignof(PolicyInput), sizeof(FeatureMatrix), sizeof(Scenario),
                          sizeof(EpisodeRequest), sizeof(NavState), sizeof(PolicyContext),
                          sizeof(ControlInput), sizeof(ControlOutput),
                          sizeof(PlanningContext), sizeof(GlobalPlan), sizeof(ParamBlock),
                          sizeof(ParamValue), sizeof(Error), sizeof(Result<PolicyInput>),
                          sizeof(std::string)})
    mix(v);
#if defined(_GLIBCXX_RELEASE)
  mix(_GLIBCXX_RELEASE);
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI)
  mix(_GLIBCXX_USE_CXX11_ABI);
#endif
  return h;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
