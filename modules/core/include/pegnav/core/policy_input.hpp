#pragma once
/// The policy input every graph extractor produces and every frontier policy consumes:
/// a small graph with per-node features, the robot node and the candidate action nodes.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pegnav/core/result.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Column layout of `PolicyInput::features` (paper: node features (d, theta, c) in [-1, 1]).
namespace feature {
inline constexpr int goal_distance = 0;  ///< distance to the goal, normalised
inline constexpr int goal_angle = 1;     ///< angle of the goal seen from the node, / pi
inline constexpr int category = 2;       ///< NodeCategory mapped to [-1, 1]
inline constexpr int count = 3;
}  // namespace feature

struct PolicyInput {
  /// One row per node, `feature::count` columns at least, values in [-1, 1].
  FeatureMatrix features;
  /// Node positions in the map frame (metres), one per row of `features`.
  std::vector<Point2> positions;
  /// Roadmap vertex each node stands for (`no_vertex` for synthetic nodes such as clusters).
  std::vector<RoadmapVertex> vertices;
  /// Undirected edges as pairs of node indices (each pair once).
  std::vector<std::array<std::int32_t, 2>> edges;
  /// Index of the robot node.
  std::int32_t robot_index = -1;
  /// Node indices the policy may choose from (frontiers, or adjacent nodes for `adjacent`).
  std::vector<std::int32_t> action_indices;

  std::size_t node_count() const noexcept { return positions.size(); }
  std::size_t action_count() const noexcept { return action_indices.size(); }
};

/// Checks the structural invariants every extractor must uphold; the conformance suite and
/// the navigator call it. Returns a message naming the first violation.
Result<void> validate(const PolicyInput& input);

/// Removes the actions whose node lies closer than `radius` to one of `points` (the global
/// planners' blacklist; the navigator's waypoints reached where the robot stands).
inline void erase_actions_near(PolicyInput& input, std::span<const Point2> points, double radius) {
  if (points.empty()) return;
  std::erase_if(input.action_indices, [&](std::int32_t a) {
    const Point2 q = input.positions[static_cast<std::size_t>(a)];
    return std::any_of(points.begin(), points.end(),
                       [&](Point2 b) { return distance(b, q) < radius; });
  });
}

/// Dense symmetric adjacency (with self loops when `self_loops`), handy for attention masks.
Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> dense_adjacency(
    const PolicyInput& input, bool self_loops = true);

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
