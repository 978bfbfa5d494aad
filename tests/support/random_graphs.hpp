#pragma once
// Small policy graphs for the learned policy's tests and benchmarks: a path of `path` nodes
// (robot first) with `frontiers` frontier nodes hanging off random path nodes, random features
// in [-1, 1].
#include <random>

#include "pegnav/core/policy_input.hpp"
#include "pegnav/core/random.hpp"

namespace pegnav::learned::test {

inline PolicyInput random_graph(int path, int frontiers, std::uint64_t seed,
                                Eigen::Index features = feature::count) {
  std::mt19937_64 rng(seed);
  PolicyInput in;
  const int n = path + frontiers;
  in.features = FeatureMatrix(n, features);
  for (int i = 0; i < n; ++i) {
    for (Eigen::Index f = 0; f < features; ++f)
      in.features(i, f) = static_cast<float>(uniform_real(rng, -1.0, 1.0));
    in.positions.push_back({static_cast<double>(i), 0.0});
    in.vertices.push_back(static_cast<RoadmapVertex>(i));
  }
  for (int i = 1; i < path; ++i) in.edges.push_back({i - 1, i});
  for (int k = 0; k < frontiers; ++k) {
    in.edges.push_back({uniform_int(rng, 0, path - 1), path + k});
    in.action_indices.push_back(path + k);
  }
  in.robot_index = 0;
  return in;
}

}  // namespace pegnav::learned::test
