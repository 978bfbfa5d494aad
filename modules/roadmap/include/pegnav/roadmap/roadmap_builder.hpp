#pragma once
/// The incremental roadmap G_r (paper, section IV): random nodes in the observed free space,
/// collision-free straight edges, node categories (known / frontier / path / robot) and the
/// path nodes that cluster the robot's trajectory. See docs/roadmap.md for the rules.

#include <cstdint>
#include <random>
#include <span>
#include <tuple>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/scenario.hpp"
#include "pegnav/roadmap/spatial_hash.hpp"

namespace pegnav {

struct RoadmapParams {
  /// Candidate nodes drawn per m^2 of newly observed free space (before the spacing test).
  double node_density = 1.0;
  /// No two sampled nodes closer than this (m); also the bucket scale of the spatial hash.
  double min_spacing = 1.0;
  /// Edges only to nodes within this distance (m)...
  double connection_radius = 3.0;
  /// ...and at most this many new edges per new node, nearest first (PRM's k-nearest).
  int max_neighbours = 6;
  /// Clearance kept by every node and edge from occupied cells (m). Not a config key: the
  /// navigator sets it to its `robot_radius`.
  double robot_radius = 0.25;
  /// A node is a frontier node when it sees a frontier cell within this radius (m).
  double observation_radius = 1.5;
  /// The robot gets a new path node once it is farther than this from its current one (m).
  double path_spacing = 1.0;
  /// Copied into NavState::replan_distance (m); the navigator may override it.
  double replan_distance = 4.0;

  static auto fields() {
    using P = RoadmapParams;
    return std::tuple{
        param("node_density", &P::node_density, "candidate nodes per m^2 of new free space")
            .in(0.01, 20.0),
        param("min_spacing", &P::min_spacing, "minimum distance between sampled nodes (m)")
            .in(0.05, 20.0),
        param("connection_radius", &P::connection_radius, "maximum edge length (m)").in(0.1, 50.0),
        param("max_neighbours", &P::max_neighbours, "new edges per new node (k nearest)").in(1, 64),
        param("observation_radius", &P::observation_radius,
              "radius of the frontier test around a node (m)")
            .in(0.05, 50.0),
        param("path_spacing", &P::path_spacing, "distance between path nodes (m)").in(0.05, 20.0),
        param("replan_distance", &P::replan_distance, "metres between decisions").in(0.1, 1000.0)};
  }
  /// Checks ranges and relations between fields (the edge radius must reach the spacing).
  Result<void> validate() const;
};

/// What one update did (for tests, logs and benchmark counters).
struct RoadmapUpdateStats {
  std::size_t candidates = 0;   ///< positions drawn
  std::size_t nodes_added = 0;  ///< sampled nodes kept, plus a new path node
  std::size_t edges_added = 0;
  std::size_t witnesses_checked = 0;    ///< frontier nodes whose witness was re-checked
  std::size_t frontiers_skipped = 0;    ///< frontier nodes far from every promised change
  std::size_t frontiers_rescanned = 0;  ///< frontier nodes whose witness died (full re-test)
  std::size_t frontiers_removed = 0;
  std::size_t known_rechecked = 0;     ///< known nodes near the new cells re-tested
  std::size_t frontiers_promoted = 0;  ///< known nodes that became frontier nodes
  std::size_t frontiers_reached = 0;   ///< frontier nodes retired by the robot's arrival
};

class RoadmapBuilder {
 public:
  /// `params` should pass `validate()` (use `create` to get the check as a value); values out
  /// of range are clamped into range so that the builder never divides by zero or loops.
  explicit RoadmapBuilder(const RoadmapParams& params = {}, std::uint64_t seed = 0);
  static Result<RoadmapBuilder> create(const RoadmapParams& params, std::uint64_t seed);

  /// After each scan: moves the robot's path node, samples and connects nodes in the newly
  /// observed free cells, and updates the frontier nodes. `newly_free` cells outside `belief`
  /// or not free in it are skipped; an empty belief makes the call a no-op.
  void update(const OccupancyGrid& belief, std::span<const CellIndex> newly_free, Pose2 robot);

  /// A promise for the next `update`: until then the belief changes only in cells whose
  /// centres lie inside the boxes given here (map frame, metres; e.g. a scan's range around
  /// the robot, a prior patch's extent, grown by a cell or two). That update then re-tests only the frontier nodes near a box, i.e. those whose
  /// clearance disc or witness can contain a changed cell; the others keep their status,
  /// which is exact because their cells did not change. Without a promise an update re-tests
  /// every frontier node (the reference the tests compare against). `update` and `reset`
  /// clear the promise.
  void expect_changes_within(Point2 lo, Point2 hi);

  /// Odometry-drift correction: shifts the nodes added since `from` (vertex indices grow with
  /// insertion, so these are vertices from..end) by `offset`, moves them in the spatial hash,
  /// and recomputes the lengths of edges between shifted and unshifted nodes. Topology is
  /// kept: the correction says where the nodes really are, not that the edges changed. Shifted
  /// nodes get their frontier status re-tested on the next update. No-op when `from` is past
  /// the end.
  void apply_loop_closure_offset(Point2 offset, RoadmapVertex from);
  /// Clears everything (new episode); the random stream restarts from `seed`.
  void reset(std::uint64_t seed);

  /// The robot's current path node (`no_vertex` before the first update).
  RoadmapVertex robot_vertex() const noexcept { return robot_vertex_; }
  /// Path nodes, oldest first, each once (revisits reuse the node).
  std::span<const RoadmapVertex> path_nodes() const noexcept { return path_; }
  /// Current frontier nodes in the order they were found.
  std::span<const RoadmapVertex> frontier_nodes() const noexcept { return frontiers_; }
  const Roadmap& graph() const noexcept { return graph_; }
  const RoadmapParams& params() const noexcept { return p_; }
  const RoadmapUpdateStats& last_update() const noexcept { return stats_; }

  /// Removes the edge a-b if there is one (the robot could not drive along it); true if it
  /// was there.
  bool remove_edge(RoadmapVertex a, RoadmapVertex b);

  /// The decision-time view (spans into this builder: valid until the next update).
  NavState nav_state(const OccupancyGrid& belief, Pose2 robot, Point2 goal) const;

  /// Nearest node within `max_distance` of `p` (hashed; `no_vertex` when none).
  RoadmapVertex nearest_node(Point2 p, double max_distance) const;

  /// The witness cell of a frontier node (see frontiers.hpp); for tests and drawings.
  CellIndex frontier_witness(RoadmapVertex v) const;
  /// True for a node the robot reached while it was a frontier node: what is still unknown
  /// around it cannot be observed from there (sensor shadows, grazing beams), so it is never a
  /// frontier node again.
  bool retired(RoadmapVertex v) const noexcept {
    return v < node_state_.size() && node_state_[v].retired;
  }

 private:
  struct NodeState {
    CellIndex witness{};
    bool has_witness = false;
    bool retest = false;      ///< re-run the frontier test on the next update (moved nodes)
    std::uint32_t stamp = 0;  ///< last update that examined the node (deduplication)
    bool retired = false;     ///< reached by the robot: never a frontier again
  };

  void update_path_node(const OccupancyGrid& belief, Pose2 robot);
  void retire_reached_frontiers(Point2 robot);
  void sample_nodes(const OccupancyGrid& belief, std::span<const CellIndex> newly_free);
  void refresh_frontiers(const OccupancyGrid& belief);
  /// Known nodes near the newly observed cells may now see a frontier cell: a new one, or an
  /// old one whose line of sight the scan just cleared.
  void promote_known_nodes(const OccupancyGrid& belief, std::span<const CellIndex> newly_free,
                           RoadmapVertex first_new);
  RoadmapVertex add_vertex(Point2 p, NodeCategory c);
  /// Tries straight edges to the nearest nodes within the connection radius, stopping after
  /// `max_neighbours` new edges; `must_try` (when a vertex) is tried first.
  void connect_nearby(const OccupancyGrid& belief, RoadmapVertex v, RoadmapVertex must_try,
                      double clearance);
  bool try_edge(const OccupancyGrid& belief, RoadmapVertex a, RoadmapVertex b, double clearance);
  void set_frontier(RoadmapVertex v, bool frontier, CellIndex witness);
  bool clear_of_nodes(Point2 p, double spacing) const;

  RoadmapParams p_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  Roadmap graph_;
  SpatialHash hash_;
  std::vector<NodeState> node_state_;
  std::vector<RoadmapVertex> path_;
  std::vector<RoadmapVertex> frontiers_;
  std::vector<RoadmapVertex> retest_;  ///< nodes moved by a loop-closure offset
  std::vector<std::pair<Point2, Point2>> change_boxes_;  ///< expect_changes_within, until update
  RoadmapVertex robot_vertex_ = no_vertex;
  double sample_carry_ = 0.0;  ///< fractional candidate count carried to the next scan
  RoadmapUpdateStats stats_;
  std::vector<std::pair<double, RoadmapVertex>> scratch_;
  std::vector<std::int64_t> blocks_;
  std::uint32_t stamp_ = 0;
};

}  // namespace pegnav
