#pragma once
/// The input of the Graph Pooling baseline (paper, Table IV): graph-level pooling over the
/// roadmap's features, mapped to eight uniformly spaced direction actions around the robot,
/// unreachable ones masked.
///
/// Nodes: every roadmap vertex (node i stands for vertex i, categories as in `full_roadmap`),
/// then `direction_count` slot nodes, the last nodes of the graph in a fixed order. Slot k
/// points at the angle of the goal seen from the robot plus k * 45 degrees (slot 0 heads for
/// the goal, the others turn anticlockwise). Its target is the roadmap vertex within the range
/// (graph distance from the robot vertex) whose offset from the robot lies in the slot's
/// 45-degree sector and reaches furthest along the slot's direction; the slot node stands at
/// that vertex and carries its features. Vertices within `min_distance` of the robot are no
/// target (the controller would count them as reached and the robot would stand still). A
/// slot is an action only when it has a target: the
/// roadmap's edges are collision-checked, so a direction with no roadmap node reachable in it
/// is the masked, unreachable action. An empty slot stands at the robot vertex. When no vertex
/// is a target, the robot's direct neighbours are the candidates (the far enough ones, else
/// any), so the robot can always move. No edges: the pooling network reads none.
/// Cost: one pass over the roadmap's vertices and a Dijkstra bounded by the range.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class DirectionActions {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities =
      capability::deterministic | capability::roadmap_actions;
  /// The paper's eight directions; the learned policy's `graph_pooling` head has as many.
  static constexpr int direction_count = 8;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    double range = 0.0;
    double min_distance = 1.0;
    static auto fields() {
      return std::tuple{goal_distance_scale_param(&Params::goal_distance_scale),
                        param("range", &Params::range,
                              "graph distance (m) within which a direction's target lies; 0: "
                              "the state's replan distance")
                            .in(0.0, 1000.0),
                        param("min_distance", &Params::min_distance,
                              "vertices nearer to the robot than this (m) are no target: the "
                              "controller would count such a waypoint as reached at once")
                            .in(0.0, 1000.0)};
    }
  };

  explicit DirectionActions(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) {
    if (auto c = check_nav_state(s, "direction_actions"); !c) return std::move(c).error();
    const Roadmap& g = *s.roadmap;
    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    b.reserve(boost::num_vertices(g) + direction_count, 0);
    add_roadmap_nodes(b, s, category_);

    const auto slots = targets(s);
    for (int k = 0; k < direction_count; ++k) {
      const RoadmapVertex v = slots[static_cast<std::size_t>(k)];
      const RoadmapVertex at = v == no_vertex ? s.robot_vertex : v;
      const auto i = b.add_node(g[at].position, at, category_[at]);
      if (v != no_vertex) b.add_action(i);
    }
    return b.finish();
  }
  void reset() {}

  /// Target vertex of each slot (`no_vertex`: masked), slot 0 towards the goal.
  std::array<RoadmapVertex, direction_count> targets(const NavState& s) const {
    const Roadmap& g = *s.roadmap;
    const double range = p_.range > 0.0 ? p_.range : s.replan_distance;
    const Point2 r = s.robot.position();
    const Point2 to_goal = s.goal - r;
    const double heading = std::atan2(to_goal.y, to_goal.x);
    constexpr double sector = 2.0 * std::numbers::pi / direction_count;
    std::array<RoadmapVertex, direction_count> best;
    best.fill(no_vertex);
    std::array<double, direction_count> reach{};
    auto consider = [&](RoadmapVertex v, double nearest) {
      const Point2 o = g[v].position - r;
      if (v == s.robot_vertex || norm(o) < std::max(nearest, 1e-9)) return;
      const double a = wrap_angle(std::atan2(o.y, o.x) - heading);
      int k = static_cast<int>(std::lround(a / sector));
      k = ((k % direction_count) + direction_count) % direction_count;
      const double along = o.x * std::cos(heading + k * sector) +
                           o.y * std::sin(heading + k * sector);
      auto& slot = best[static_cast<std::size_t>(k)];
      if (slot == no_vertex || along > reach[static_cast<std::size_t>(k)]) {
        slot = v;
        reach[static_cast<std::size_t>(k)] = along;
      }
    };
    auto empty = [&] {
      return std::all_of(best.begin(), best.end(), [](auto v) { return v == no_vertex; });
    };
    for (const auto& [v, d] : within_distance(g, s.robot_vertex, range))
      consider(v, p_.min_distance);
    // Nothing within the range (edges longer than it, or every vertex nearer than
    // min_distance): the direct neighbours, the far enough ones first.
    for (const double nearest : {p_.min_distance, 0.0}) {
      if (!empty()) break;
      for (auto [a, end] = boost::adjacent_vertices(s.robot_vertex, g); a != end; ++a)
        consider(*a, nearest);
    }
    return best;
  }

 private:
  Params p_;
  std::vector<NodeCategory> category_;
};

static_assert(GraphExtractor<DirectionActions>);

}  // namespace pegnav::extractors
