#pragma once
/// The input of the CNN+LSTM baseline (paper, Table IV, after its reference [4]): a sequence of
/// egocentric local occupancy maps and the frontier locations, for a policy that outputs a
/// weight setting the ratio of travel distance to goal distance in the frontier score.
///
/// Nodes: `frames` local maps of `cells` x `cells` grid nodes each (oldest first, row-major,
/// row 0 the rearmost), then `weight_count` slot nodes, the last nodes of the graph. A local
/// map is `window` metres square, centred on the robot and turned so that its +x axis points
/// at the goal; a grid node's three feature columns are not (d, theta, c) but the fractions of
/// its area the belief knows free and occupied, and whether a frontier vertex lies in it, each
/// mapped to [-1, 1] (2 f - 1); its position is the cell's centre in the map frame, it stands
/// for no roadmap vertex. A new map joins the sequence once the robot has driven `spacing`
/// metres since the last one joined (0: the state's replan distance); until then each call
/// replaces the newest map, so a call repeated on the same state gives the same input, and the
/// sequence does not depend on how often the navigator asks. Before there are `frames` maps
/// the missing older ones are all unknown (-1, -1, -1).
///
/// Slot k has the weight w_k = k / (weight_count - 1) and stands at the frontier vertex that
/// minimises w_k * travel + (1 - w_k) * goal, with travel the roadmap distance from the robot
/// vertex and goal the straight-line distance from the frontier to the goal (w = 0: nearest to
/// the goal; w = 1: nearest frontier); ties go to the earlier frontier of the state. Slot
/// nodes carry that vertex's (d, theta, c) features. Slots are actions when some frontier is
/// reachable on the roadmap; several slots may stand at the same frontier. The robot node is
/// the grid node under the robot in the newest map. No edges.
/// Cost: frames x cells^2 x 16 belief look-ups for the newest map only, and one Dijkstra over
/// the robot's part of the roadmap.

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <vector>

#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"
#include "pegnav/roadmap/policy_graph.hpp"

namespace pegnav::extractors {

class LocalMaps {
 public:
  using concept_tag = graph_extractor_tag;
  static constexpr std::uint64_t capabilities = capability::deterministic |
                                                capability::roadmap_actions |
                                                capability::needs_belief_map;
  /// Weight slots; the learned policy's `cnn_lstm` head has as many.
  static constexpr int weight_count = 8;
  /// Belief samples per grid node side (16 per node).
  static constexpr int samples = 4;

  struct Params {
    double goal_distance_scale = default_goal_distance_scale;
    double window = 32.0;
    std::int64_t cells = 16;
    std::int64_t frames = 4;
    double spacing = 0.0;
    static auto fields() {
      return std::tuple{
          goal_distance_scale_param(&Params::goal_distance_scale),
          param("window", &Params::window, "side of a local map (m)").in(1.0, 1000.0),
          param("cells", &Params::cells, "grid nodes per local map side (a multiple of 4)")
              .in(4, 64),
          param("frames", &Params::frames, "local maps in the sequence").in(1, 16),
          param("spacing", &Params::spacing,
                "metres driven between two maps of the sequence (0: the state's replan "
                "distance)")
              .in(0.0, 1000.0)};
    }
    Result<void> validate() const {
      if (cells % 4 != 0)
        return make_error(Errc::invalid_input,
                          "cells (" + std::to_string(cells) + ") must be a multiple of 4");
      return ok();
    }
  };

  explicit LocalMaps(const Params& p) : p_(p) {}

  Result<PolicyInput> extract(const NavState& s) {
    if (auto c = check_nav_state(s, "local_maps"); !c) return std::move(c).error();
    if (!s.belief)
      return make_error(Errc::invalid_input, "local_maps: navigation state has no belief map");
    remember(s);
    const Roadmap& g = *s.roadmap;
    const auto c = static_cast<std::size_t>(p_.cells);
    const std::size_t per_map = c * c;
    const auto frames = static_cast<std::size_t>(p_.frames);

    PolicyInputBuilder b(s.goal, p_.goal_distance_scale);
    b.reserve(frames * per_map + weight_count, 0);
    const double cell = p_.window / static_cast<double>(c);
    const std::size_t missing = frames - history_.size();
    for (std::size_t f = 0; f < frames; ++f) {
      const Frame& at = history_[f < missing ? 0 : f - missing];  // where it was taken
      for (std::size_t i = 0; i < per_map; ++i)
        b.add_node(to_map(at.robot, at.heading, local(i % c, i / c, cell)), no_vertex,
                   NodeCategory::known);
    }
    // The robot's cell of the newest map (the centre of an even grid: the cell ahead-left).
    b.set_robot(static_cast<std::int32_t>((frames - 1) * per_map + (c / 2) * c + c / 2));

    const auto chosen = targets(s);
    for (int k = 0; k < weight_count; ++k) {
      const RoadmapVertex v = chosen[static_cast<std::size_t>(k)];
      const RoadmapVertex at = v == no_vertex ? s.robot_vertex : v;
      const auto i = b.add_node(g[at].position, at, g[at].category);
      if (v != no_vertex) b.add_action(i);
    }
    PolicyInput in = b.finish();
    // The grid nodes' columns: the maps, oldest first, all unknown where none was taken yet.
    for (std::size_t f = 0; f < frames; ++f)
      for (std::size_t i = 0; i < per_map; ++i) {
        const auto row = static_cast<Eigen::Index>(f * per_map + i);
        for (int col = 0; col < 3; ++col)
          in.features(row, col) = f < missing ? -1.0f : history_[f - missing].values[i * 3 + col];
      }
    return in;
  }
  void reset() {
    history_.clear();
    pushed_at_ = -1.0;
  }

  /// Frontier vertex of each weight slot (`no_vertex`: no frontier reachable).
  std::array<RoadmapVertex, weight_count> targets(const NavState& s) const {
    const Roadmap& g = *s.roadmap;
    const std::vector<double> travel = roadmap_distances(g, s.robot_vertex);
    std::array<RoadmapVertex, weight_count> best;
    best.fill(no_vertex);
    std::array<double, weight_count> score{};
    for (const RoadmapVertex f : s.frontier_nodes) {
      if (f == s.robot_vertex || !std::isfinite(travel[f])) continue;
      const double goal = distance(g[f].position, s.goal);
      for (int k = 0; k < weight_count; ++k) {
        const double w = static_cast<double>(k) / (weight_count - 1);
        const double x = w * travel[f] + (1.0 - w) * goal;
        auto& slot = best[static_cast<std::size_t>(k)];
        if (slot == no_vertex || x < score[static_cast<std::size_t>(k)]) {
          slot = f;
          score[static_cast<std::size_t>(k)] = x;
        }
      }
    }
    return best;
  }

 private:
  /// Offset of grid node (column i along +x, row j along +y) from the robot, in the map's
  /// goal-aligned frame.
  Point2 local(std::size_t i, std::size_t j, double cell) const {
    const double half = p_.window / 2.0;
    return {(static_cast<double>(i) + 0.5) * cell - half,
            (static_cast<double>(j) + 0.5) * cell - half};
  }
  static Point2 to_map(Point2 robot, double heading, Point2 o) {
    const double cs = std::cos(heading), sn = std::sin(heading);
    return {robot.x + cs * o.x - sn * o.y, robot.y + sn * o.x + cs * o.y};
  }

  /// Takes the newest map and joins it to the sequence, or replaces the newest one.
  void remember(const NavState& s) {
    const double spacing = p_.spacing > 0.0 ? p_.spacing : s.replan_distance;
    if (s.travelled < pushed_at_) reset();  // a new episode without reset
    const bool join = history_.empty() || s.travelled - pushed_at_ >= spacing;
    if (join) {
      if (history_.size() == static_cast<std::size_t>(p_.frames)) history_.pop_front();
      history_.emplace_back();
      pushed_at_ = s.travelled;
    }
    take(s, history_.back());
  }

  struct Frame {
    std::vector<float> values;  ///< 3 columns per grid node
    Point2 robot;               ///< where it was taken
    double heading = 0.0;       ///< its +x axis in the map frame
  };

  void take(const NavState& s, Frame& frame) const {
    const OccupancyGrid& belief = *s.belief;
    const auto c = static_cast<std::size_t>(p_.cells);
    const double cell = p_.window / static_cast<double>(c);
    const Point2 r = s.robot.position();
    const double heading = std::atan2(s.goal.y - r.y, s.goal.x - r.x);
    frame.robot = r;
    frame.heading = heading;
    std::vector<float>& out = frame.values;
    out.assign(c * c * 3, 0.0f);
    constexpr double n = samples * samples;
    for (std::size_t j = 0; j < c; ++j)
      for (std::size_t i = 0; i < c; ++i) {
        int free = 0, occupied = 0;
        const Point2 corner = local(i, j, cell) - Point2{cell / 2.0, cell / 2.0};
        for (int a = 0; a < samples; ++a)
          for (int b = 0; b < samples; ++b) {
            const Point2 o = corner + Point2{(a + 0.5) * cell / samples, (b + 0.5) * cell / samples};
            const Cell v = belief.at(to_map(r, heading, o));
            free += v == Cell::free;
            occupied += v == Cell::occupied;
          }
        float* px = &out[(j * c + i) * 3];
        px[0] = static_cast<float>(2.0 * free / n - 1.0);
        px[1] = static_cast<float>(2.0 * occupied / n - 1.0);
        px[2] = -1.0f;
      }
    // Frontier vertices: the grid node each lies in.
    const double cs = std::cos(heading), sn = std::sin(heading), half = p_.window / 2.0;
    for (const RoadmapVertex f : s.frontier_nodes) {
      const Point2 d = (*s.roadmap)[f].position - r;
      const double x = cs * d.x + sn * d.y + half, y = -sn * d.x + cs * d.y + half;
      if (x < 0.0 || y < 0.0 || x >= p_.window || y >= p_.window) continue;
      const auto i = std::min(c - 1, static_cast<std::size_t>(x / cell));
      const auto j = std::min(c - 1, static_cast<std::size_t>(y / cell));
      out[(j * c + i) * 3 + 2] = 1.0f;
    }
  }

  Params p_;
  std::deque<Frame> history_;  ///< the maps, oldest first
  double pushed_at_ = -1.0;                 ///< odometry when the newest map joined
};

static_assert(GraphExtractor<LocalMaps>);

}  // namespace pegnav::extractors
