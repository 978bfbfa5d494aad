#pragma once
/// Building blocks of the graph extractors: node features, a policy-input builder, checks of
/// the navigation state, and the path part of the path-extended graph G_p (from scratch and
/// incrementally).
///
/// Features (paper, section IV: z = (d, theta, c), normalised to [-1, 1]):
///   d     = 2 * min(|goal - p| / goal_distance_scale, 1) - 1
///   theta = atan2(goal.y - p.y, goal.x - p.x) / pi            (map frame, 0 at the goal)
///   c     = known -1, frontier -1/3, path 1/3, robot 1        (2 * category / 3 - 1)
/// theta is measured in the map frame, not the robot's, so that (d, theta) of a node stay
/// constant over an episode as the paper requires (only c changes).

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "pegnav/core/policy_input.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/core/scenario.hpp"

namespace pegnav {

/// Goal distance (m) mapped to d = 1. One default for every extractor, so that the inputs the
/// paper compares are normalised alike (160 m spans the dataset maps' 128 x 96 m diagonal).
inline constexpr double default_goal_distance_scale = 160.0;

/// The `goal_distance_scale` parameter every extractor declares.
template <class P>
auto goal_distance_scale_param(double P::*member) {
  return param("goal_distance_scale", member,
               "goal distance (m) mapped to feature d = 1; farther is clipped")
      .in(1e-3, 1e6);
}

float goal_distance_feature(Point2 p, Point2 goal, double goal_distance_scale);
float goal_angle_feature(Point2 p, Point2 goal);
float category_feature(NodeCategory c);

/// Accumulates the nodes, edges and actions of a policy input; `finish` writes the feature
/// matrix and sorts the edges (each once, smaller index first) so outputs compare exactly.
class PolicyInputBuilder {
 public:
  PolicyInputBuilder(Point2 goal, double goal_distance_scale)
      : goal_(goal), scale_(goal_distance_scale) {}
  void reserve(std::size_t nodes, std::size_t edges);
  std::int32_t add_node(Point2 p, RoadmapVertex v, NodeCategory c);
  /// Self loops are dropped; duplicates are removed by `finish`.
  void add_edge(std::int32_t a, std::int32_t b);
  void add_action(std::int32_t i) { in_.action_indices.push_back(i); }
  void set_robot(std::int32_t i) { in_.robot_index = i; }
  std::size_t node_count() const noexcept { return in_.positions.size(); }
  PolicyInput finish();

 private:
  Point2 goal_;
  double scale_;
  std::vector<std::array<float, feature::count>> rows_;
  PolicyInput in_;
};

/// Checks what every extractor reads: a roadmap, a robot vertex in it, path and frontier
/// vertices in it. `who` prefixes the message (the plugin name). Cost O(path + frontiers).
Result<void> check_nav_state(const NavState& s, std::string_view who);

/// Adds every roadmap vertex of `s` as node i = vertex i with its category from the state
/// (robot vertex, path nodes, frontier nodes; "known" for the rest) and sets the robot node.
/// `category` is scratch space (kept by the caller to avoid allocations); on return it holds
/// each vertex's category. Cost O(V).
void add_roadmap_nodes(PolicyInputBuilder& b, const NavState& s,
                       std::vector<NodeCategory>& category);

/// The robot and path part of G_p: vertices (robot first, then the path nodes in path order,
/// each once) and the roadmap edges among them, as vertex pairs (smaller first, each once).
struct PathSubgraph {
  std::vector<RoadmapVertex> vertices;
  std::vector<std::array<RoadmapVertex, 2>> edges;
};

/// From scratch: O(sum of the path nodes' degrees).
PathSubgraph path_subgraph(const NavState& s);

/// The same, kept up to date between calls of one episode. Each call costs O(path nodes)
/// plus the degrees of the path nodes whose roadmap degree changed since the last call: the
/// roadmap only grows and its out-edge lists only get appended to, so a path node whose degree
/// is unchanged has no new edge. A roadmap or path list that does not extend the previous one
/// (new episode without reset) makes it start again.
class PathSubgraphTracker {
 public:
  const PathSubgraph& update(const NavState& s);
  void reset();

 private:
  void scan(const Roadmap& g, RoadmapVertex v);

  const Roadmap* graph_ = nullptr;
  RoadmapVertex first_ = no_vertex, last_ = no_vertex;  ///< first / last processed entries
  std::size_t vertices_ = 0;                            ///< roadmap size at the last call
  std::size_t seen_ = 0;                                ///< path entries processed
  std::unordered_set<RoadmapVertex> members_;
  std::vector<RoadmapVertex> tracked_;  ///< members in path order (robot may be extra)
  std::unordered_map<RoadmapVertex, std::size_t> scanned_degree_;
  std::unordered_set<std::uint64_t> edge_keys_;
  std::vector<std::array<RoadmapVertex, 2>> edges_;
  PathSubgraph out_;
};

/// Adds robot + path nodes and their edges to `b` (robot first). Returns the node index of
/// every vertex in `sub.vertices` through `index_of` (cleared first).
void add_path_subgraph(PolicyInputBuilder& b, const NavState& s, const PathSubgraph& sub,
                       std::unordered_map<RoadmapVertex, std::int32_t>& index_of);

/// The path node a frontier node hangs from in G_p: its `observed_from` when that is a node of
/// the subgraph, otherwise the subgraph node nearest to it (hand-built states).
std::int32_t attach_index(const NavState& s, RoadmapVertex frontier, const PathSubgraph& sub,
                          const std::unordered_map<RoadmapVertex, std::int32_t>& index_of);

}  // namespace pegnav
