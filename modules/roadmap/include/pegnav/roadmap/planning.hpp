#pragma once
/// Planning on the roadmap (paper, section V-B): A* from the robot node to the chosen frontier,
/// and the sub-goals the motion controller follows until the next decision.

#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "pegnav/core/grid.hpp"

#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {

/// Shortest path from `from` to `to` (both included) with `boost::astar_search`: edge weights
/// are the edge lengths, the heuristic is the Euclidean distance to `to` (admissible and
/// consistent because every edge length is the Euclidean distance of its end points). The
/// search stops as soon as `to` is expanded. `nullopt` when no path exists or a vertex is not
/// in the graph.
std::optional<std::vector<RoadmapVertex>> astar(const Roadmap& graph, RoadmapVertex from,
                                                RoadmapVertex to);

/// Lazy edge check (as in Lazy PRM): an edge is laid while the cells beside it may still be
/// unknown, so a wall seen later can stand closer than the robot radius. Returns the edges of
/// `path` (consecutive vertices that are adjacent) that a disc of `radius` can no longer drive
/// along on `belief`; edges at `robot_vertex` keep the relaxed test (radius 0) they were laid
/// with.
std::vector<std::pair<RoadmapVertex, RoadmapVertex>> blocked_edges(
    const Roadmap& graph, const OccupancyGrid& belief, std::span<const RoadmapVertex> path,
    RoadmapVertex robot_vertex, double radius);

/// Sum of the edge lengths along `path` (metres); consecutive vertices that are not adjacent
/// count their Euclidean distance.
double path_length(const Roadmap& graph, std::span<const RoadmapVertex> path);

/// The beginning of `path` up to `replan_distance` metres along it, as map-frame points: the
/// vertices within the distance, then the point at exactly that distance on the next edge
/// (when the path is longer). The first point is `path[0]`. Empty when `path` is empty.
std::vector<Point2> subgoals(const Roadmap& graph, std::span<const RoadmapVertex> path,
                             double replan_distance);

/// The vertices whose shortest-path distance from `from` (over the edge lengths) is at most
/// `range`, with that distance, in the order a Dijkstra search settles them (`from` first;
/// equal distances by vertex number). A search bounded by `range`: local, whatever the size
/// of the graph. Empty when `from` is not in the graph.
std::vector<std::pair<RoadmapVertex, double>> within_distance(const Roadmap& graph,
                                                              RoadmapVertex from, double range);

/// `out[v]` = 1 for every vertex connected to `from` (itself included), 0 for the others;
/// all 0 when `from` is not in the graph. `out` is resized to the vertex count (reuse it to
/// avoid allocations).
void mark_connected(const Roadmap& graph, RoadmapVertex from, std::vector<char>& out);

/// The connected components of a roadmap, kept up to date between calls (union-find): the
/// builder only adds vertices and edges, and new edges are appended to the graph's edge list,
/// so `update` costs O(new edges) after a call on the same graph. After an edge removal
/// (`invalidate`), a roadmap that shrank or one whose edge list does not extend the last one it
/// saw, it rebuilds in O(V + E). Between updates the answers describe the graph at the last
/// update.
class RoadmapComponents {
 public:
  void update(const Roadmap& graph);
  /// An edge was removed: the next update rebuilds (the answers until then stay as they were).
  void invalidate() noexcept { valid_ = false; }
  /// True when `a` and `b` are vertices of the last update's graph and connected in it.
  bool connected(RoadmapVertex a, RoadmapVertex b);

 private:
  RoadmapVertex find(RoadmapVertex v);

  std::vector<RoadmapVertex> parent_;
  const Roadmap* graph_ = nullptr;
  bool valid_ = false;
  std::size_t edges_ = 0;                               ///< edges merged so far
  RoadmapVertex last_source_ = 0, last_target_ = 0;     ///< the last edge merged
};

/// Shortest paths to one target, repaired instead of searched again (D* Lite, Koenig and
/// Likhachev 2002): the search runs backwards from the target with the Euclidean distance to
/// the start as heuristic and keeps its distances between calls. A later call for the same
/// target from another start, on a roadmap that has grown since (vertices and edges appended,
/// as the builder does) or lost edges through `edge_removed`, re-expands only the vertices the
/// change affects; a call that changes nothing costs O(path). A new target, another graph, or a
/// change it cannot follow (the edge list no longer extends the one it saw) starts afresh.
/// The paths are shortest paths, as `astar`'s: the same length, and the same vertices unless
/// two routes tie to the last bit. A path is checked against its kept distance before it is
/// returned and planned again from scratch if they disagree, so a wrong repair cannot leak out.
class DStarLite {
 public:
  /// The shortest path from `from` to `to` (both included), `nullopt` when there is none or a
  /// vertex is not in the graph.
  std::optional<std::vector<RoadmapVertex>> path(const Roadmap& graph, RoadmapVertex from,
                                                 RoadmapVertex to);
  /// The edge a-b, seen by the last `path` on `graph`, was removed from it, and nothing else
  /// changed since that call: the kept distances are repaired on the next call.
  void edge_removed(const Roadmap& graph, RoadmapVertex a, RoadmapVertex b, double length);
  /// Forget everything (the next call searches afresh).
  void clear() noexcept { valid_ = false; }
  /// Vertices expanded by the last `path` call (its cost, for tests and benchmarks).
  std::size_t last_expanded() const noexcept { return expanded_; }

 private:
  using Key = std::pair<double, double>;
  Key key(RoadmapVertex v) const;
  void restart(const Roadmap& g, RoadmapVertex from, RoadmapVertex to);
  bool follow(const Roadmap& g);  ///< merges edges appended since the last call; false: cannot
  void relax_into(RoadmapVertex u, RoadmapVertex v, double length);  ///< edge u-v now exists
  void recompute(const Roadmap& g, RoadmapVertex u);  ///< rhs(u) from all its neighbours
  void touch(RoadmapVertex v);  ///< queue v when it is inconsistent
  void search(const Roadmap& g, RoadmapVertex from);
  std::optional<std::vector<RoadmapVertex>> extract(const Roadmap& g, RoadmapVertex from) const;

  std::vector<double> g_, rhs_;
  std::vector<std::pair<Key, RoadmapVertex>> open_;  ///< a binary min-heap; stale entries skipped
  const Roadmap* graph_ = nullptr;
  bool valid_ = false;
  RoadmapVertex target_ = no_vertex, start_ = no_vertex;
  Point2 start_position_{};
  double km_ = 0.0;  ///< the heuristic's offset after start moves (D* Lite's k_m)
  std::size_t edges_ = 0;                            ///< edges seen (the list's length then)
  RoadmapVertex last_source_ = 0, last_target_ = 0;  ///< the last edge of the list then
  std::size_t expanded_ = 0;
};

/// The index i (>= 1) of the segment path[i-1]-path[i] nearest to `p`, the first on ties;
/// 0 when `path` has fewer than two vertices.
std::size_t nearest_segment(const Roadmap& graph, std::span<const RoadmapVertex> path, Point2 p);

/// The vertex nearest to `p` (linear scan; the builder has a hashed query), `no_vertex` for an
/// empty graph.
RoadmapVertex nearest_vertex(const Roadmap& graph, Point2 p);

}  // namespace pegnav
