#include "pegnav/roadmap/roadmap_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pegnav/core/random.hpp"
#include "pegnav/roadmap/frontiers.hpp"
#include "pegnav/roadmap/geometry.hpp"

namespace pegnav {

namespace {

bool is_path_category(NodeCategory c) {
  return c == NodeCategory::path || c == NodeCategory::robot;
}

/// Every numeric field clamped into its declared range (NaN goes to the lower bound).
RoadmapParams clamped(RoadmapParams p) {
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              auto& v = p.*(f.member);
              using T = std::remove_cvref_t<decltype(v)>;
              if constexpr (std::is_arithmetic_v<T>) {
                const double d = static_cast<double>(v);
                if (f.lo && !(d >= *f.lo)) v = static_cast<T>(*f.lo);
                if (f.hi && !(d <= *f.hi)) v = static_cast<T>(*f.hi);
              }
            }(),
            ...);
      },
      RoadmapParams::fields());
  if (!(p.connection_radius > p.min_spacing)) p.connection_radius = 1.5 * p.min_spacing;
  return p;
}

}  // namespace

Result<void> RoadmapParams::validate() const {
  Result<void> out;
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              if (!out) return;
              const double d = static_cast<double>(this->*(f.member));
              if ((f.lo && !(d >= *f.lo)) || (f.hi && !(d <= *f.hi)))
                out = make_error(Errc::invalid_input, "roadmap." + std::string(f.name) + " = " +
                                                          std::to_string(d) + " is out of range [" +
                                                          std::to_string(f.lo.value_or(0)) + ", " +
                                                          std::to_string(f.hi.value_or(0)) + "]");
            }(),
            ...);
      },
      fields());
  if (!out) return out;
  if (!(connection_radius > min_spacing))
    return make_error(Errc::invalid_input,
                      "roadmap.connection_radius (" + std::to_string(connection_radius) +
                          ") must exceed roadmap.min_spacing (" + std::to_string(min_spacing) +
                          "), otherwise sampled nodes can never be connected");
  return ok();
}

RoadmapBuilder::RoadmapBuilder(const RoadmapParams& params, std::uint64_t seed)
    : p_(clamped(params)), seed_(seed), rng_(seed), hash_(p_.connection_radius) {}

Result<RoadmapBuilder> RoadmapBuilder::create(const RoadmapParams& params, std::uint64_t seed) {
  if (auto v = params.validate(); !v) return std::move(v).error();
  return RoadmapBuilder(params, seed);
}

void RoadmapBuilder::reset(std::uint64_t seed) {
  seed_ = seed;
  rng_.seed(seed);
  graph_.clear();
  hash_.clear();
  node_state_.clear();
  path_.clear();
  frontiers_.clear();
  retest_.clear();
  change_boxes_.clear();
  robot_vertex_ = no_vertex;
  sample_carry_ = 0.0;
  stats_ = {};
}

RoadmapVertex RoadmapBuilder::add_vertex(Point2 p, NodeCategory c) {
  const auto v = add_node(graph_, p, c);
  hash_.insert(v, p);
  node_state_.emplace_back();
  return v;
}

bool RoadmapBuilder::clear_of_nodes(Point2 p, double spacing) const {
  bool clear = true;
  const double s2 = spacing * spacing;
  hash_.for_each_near(p, spacing, [&](RoadmapVertex u) {
    const Point2 d = graph_[u].position - p;
    if (d.x * d.x + d.y * d.y < s2) clear = false;
  });
  return clear;
}

RoadmapVertex RoadmapBuilder::nearest_node(Point2 p, double max_distance) const {
  RoadmapVertex best = no_vertex;
  double best_d = max_distance;
  hash_.for_each_near(p, max_distance, [&](RoadmapVertex u) {
    const double d = distance(graph_[u].position, p);
    if (d <= best_d) {
      if (d < best_d || u < best) best = u;
      best_d = d;
    }
  });
  return best;
}

CellIndex RoadmapBuilder::frontier_witness(RoadmapVertex v) const {
  return v < node_state_.size() ? node_state_[v].witness : CellIndex{};
}

bool RoadmapBuilder::remove_edge(RoadmapVertex a, RoadmapVertex b) {
  const auto n = boost::num_vertices(graph_);
  if (a >= n || b >= n || !boost::edge(a, b, graph_).second) return false;
  boost::remove_edge(a, b, graph_);
  return true;
}

bool RoadmapBuilder::try_edge(const OccupancyGrid& belief, RoadmapVertex a, RoadmapVertex b,
                              double clearance) {
  if (!segment_clear(belief, graph_[a].position, graph_[b].position, clearance)) return false;
  connect(graph_, a, b);
  ++stats_.edges_added;
  return true;
}

void RoadmapBuilder::connect_nearby(const OccupancyGrid& belief, RoadmapVertex v,
                                    RoadmapVertex must_try, double clearance) {
  const Point2 p = graph_[v].position;
  const double r = p_.connection_radius;
  const auto k = static_cast<std::size_t>(p_.max_neighbours);
  std::size_t added = 0, attempts = 0;
  if (must_try != no_vertex && must_try != v && !boost::edge(v, must_try, graph_).second &&
      distance(graph_[must_try].position, p) <= 2.0 * r) {
    ++attempts;
    if (try_edge(belief, v, must_try, clearance)) ++added;
  }
  scratch_.clear();
  hash_.for_each_near(p, r, [&](RoadmapVertex u) {
    if (u == v) return;
    const double d = distance(graph_[u].position, p);
    if (d <= r) scratch_.push_back({d, u});
  });
  std::sort(scratch_.begin(), scratch_.end());
  // Nearest first; blocked candidates count as attempts so that a cluttered spot costs at
  // most 2k edge tests.
  for (const auto& [d, u] : scratch_) {
    if (added >= k || attempts >= 2 * k) break;
    if (boost::edge(v, u, graph_).second) continue;
    ++attempts;
    if (try_edge(belief, v, u, clearance)) ++added;
  }
}

void RoadmapBuilder::set_frontier(RoadmapVertex v, bool frontier, CellIndex witness) {
  auto& s = node_state_[v];
  if (frontier) {
    graph_[v].category = NodeCategory::frontier;
    s.witness = witness;
    s.has_witness = true;
    if (graph_[v].observed_from == no_vertex) graph_[v].observed_from = robot_vertex_;
  } else {
    s.has_witness = false;
    if (graph_[v].category == NodeCategory::frontier) graph_[v].category = NodeCategory::known;
  }
}

void RoadmapBuilder::update_path_node(const OccupancyGrid& belief, Pose2 robot) {
  const Point2 r = robot.position();
  if (robot_vertex_ != no_vertex && distance(graph_[robot_vertex_].position, r) <= p_.path_spacing)
    return;
  // Candidates within the spacing: existing path nodes first (revisits must not grow the path
  // list), then the nearest node; each needs line of sight from the robot.
  scratch_.clear();
  hash_.for_each_near(r, p_.path_spacing, [&](RoadmapVertex u) {
    if (u == robot_vertex_) return;
    const double d = distance(graph_[u].position, r);
    if (d > p_.path_spacing) return;
    const bool path = is_path_category(graph_[u].category);
    scratch_.push_back({d + (path ? 0.0 : 1e6), u});
  });
  std::sort(scratch_.begin(), scratch_.end());
  RoadmapVertex next = no_vertex;
  for (const auto& [key, u] : scratch_)
    if (line_of_sight(belief, r, graph_[u].position)) {
      next = u;
      break;
    }
  const RoadmapVertex previous = robot_vertex_;
  if (next == no_vertex) {
    // Fresh ground (or a spot the sampler skipped): the robot's own position becomes a node.
    if (belief.at(r) != Cell::free) return;
    next = add_vertex(r, NodeCategory::known);
    ++stats_.nodes_added;
  }
  // The robot stands there, so a path node closer to a wall than the clearance is still
  // valid; its edges are checked without the clearance band (known free cells only),
  // otherwise the robot's node would be cut off from the roadmap.
  const double clearance =
      position_clear(belief, graph_[next].position, p_.robot_radius) ? p_.robot_radius : 0.0;
  // Loop closure: a reused node is connected to what is around it now, so a revisit joins
  // the old and new parts of the roadmap instead of adding duplicates.
  connect_nearby(belief, next, previous, clearance);
  if (graph_[next].category == NodeCategory::frontier) set_frontier(next, false, {});
  if (!is_path_category(graph_[next].category)) path_.push_back(next);
  if (previous != no_vertex) graph_[previous].category = NodeCategory::path;
  graph_[next].category = NodeCategory::robot;
  robot_vertex_ = next;
}

void RoadmapBuilder::retire_reached_frontiers(Point2 robot) {
  // Arrival consumes a frontier: the robot's scans from here saw all they can of it.
  const double reach = 0.5 * p_.path_spacing;
  hash_.for_each_near(robot, reach, [&](RoadmapVertex v) {
    if (graph_[v].category != NodeCategory::frontier) return;
    if (distance(graph_[v].position, robot) > reach) return;
    set_frontier(v, false, {});
    node_state_[v].retired = true;
    ++stats_.frontiers_reached;
  });
}

void RoadmapBuilder::sample_nodes(const OccupancyGrid& belief,
                                  std::span<const CellIndex> newly_free) {
  if (newly_free.empty()) return;
  const double res = belief.resolution();
  const double want =
      sample_carry_ + p_.node_density * static_cast<double>(newly_free.size()) * res * res;
  const auto n = static_cast<std::size_t>(std::floor(want));
  sample_carry_ = want - static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CellIndex c = newly_free[uniform_index(rng_, newly_free.size())];
    const double ux = uniform01(rng_), uy = uniform01(rng_);
    ++stats_.candidates;
    if (belief.at(c) != Cell::free) continue;
    const Point2 p{belief.origin().x + (c.x + ux) * res, belief.origin().y + (c.y + uy) * res};
    if (!clear_of_nodes(p, p_.min_spacing)) continue;
    if (!position_clear(belief, p, p_.robot_radius)) continue;
    const auto v = add_vertex(p, NodeCategory::known);
    ++stats_.nodes_added;
    connect_nearby(belief, v, no_vertex, p_.robot_radius);
    if (auto w = find_frontier_witness(belief, p, p_.observation_radius)) {
      graph_[v].observed_from = robot_vertex_;
      set_frontier(v, true, *w);
      node_state_[v].retest = false;
      frontiers_.push_back(v);
    }
  }
}

void RoadmapBuilder::refresh_frontiers(const OccupancyGrid& belief) {
  // Nodes moved by a loop-closure offset: full re-test (they may gain or lose the status).
  for (auto v : retest_) {
    if (v >= node_state_.size() || !node_state_[v].retest) continue;
    node_state_[v].retest = false;
    if (is_path_category(graph_[v].category) || node_state_[v].retired) continue;
    const bool was = graph_[v].category == NodeCategory::frontier;
    if (!position_clear(belief, graph_[v].position, p_.robot_radius)) {
      set_frontier(v, false, {});
    } else if (auto w = find_frontier_witness(belief, graph_[v].position, p_.observation_radius)) {
      set_frontier(v, true, *w);
      if (!was) frontiers_.push_back(v);
    } else {
      set_frontier(v, false, {});
    }
  }
  retest_.clear();
  // With a promise (expect_changes_within), a node far from every box keeps its status: its
  // clearance disc (robot_radius) and its witness with the witness's 4-neighbours
  // (observation_radius + 1 cell) hold no changed cell, and both tests passed at the end of the
  // last update (every node in the list passes them then). Re-testing only the others, in list
  // order, gives the same list, witnesses and edges as re-testing all.
  const double margin =
      std::max(p_.robot_radius, p_.observation_radius) + 2.0 * belief.resolution();
  auto may_have_changed = [&](Point2 q) {
    if (change_boxes_.empty()) return true;
    return std::any_of(change_boxes_.begin(), change_boxes_.end(), [&](const auto& b) {
      return q.x >= b.first.x - margin && q.x <= b.second.x + margin &&
             q.y >= b.first.y - margin && q.y <= b.second.y + margin;
    });
  };
  std::size_t keep = 0;
  for (std::size_t i = 0; i < frontiers_.size(); ++i) {
    const auto v = frontiers_[i];
    if (graph_[v].category != NodeCategory::frontier) continue;  // became a path node
    if (!may_have_changed(graph_[v].position)) {
      ++stats_.frontiers_skipped;
      frontiers_[keep++] = v;
      continue;
    }
    ++stats_.witnesses_checked;
    auto& s = node_state_[v];
    // A wall seen within the clearance since the node was sampled: the robot cannot stand
    // there, and the node's edges would all fail the clearance test.
    if (!position_clear(belief, graph_[v].position, p_.robot_radius)) {
      set_frontier(v, false, {});
      ++stats_.frontiers_removed;
      continue;
    }
    bool alive = s.has_witness && witness_valid(belief, s.witness);
    if (!alive) {
      ++stats_.frontiers_rescanned;
      if (auto w = find_frontier_witness(belief, graph_[v].position, p_.observation_radius)) {
        s.witness = *w;
        alive = true;
      }
      // The node's surroundings were just observed: edges that unknown cells blocked may be
      // clear now. Only under-connected nodes try, to keep the update cheap.
      if (boost::out_degree(v, graph_) < static_cast<std::size_t>(p_.max_neighbours))
        connect_nearby(belief, v, no_vertex, p_.robot_radius);
    }
    if (!alive) {
      set_frontier(v, false, {});
      ++stats_.frontiers_removed;
      continue;
    }
    frontiers_[keep++] = v;
  }
  frontiers_.resize(keep);
}

void RoadmapBuilder::promote_known_nodes(const OccupancyGrid& belief,
                                         std::span<const CellIndex> newly_free,
                                         RoadmapVertex first_new) {
  if (newly_free.empty()) return;
  // The new cells, grouped in blocks of about 1 m: one hash query per block, not per cell.
  const double res = belief.resolution();
  const int block = std::max(1, static_cast<int>(std::round(1.0 / res)));
  blocks_.clear();
  for (const auto c : newly_free) {
    if (!belief.contains(c)) continue;
    const std::int64_t bx = c.x / block, by = c.y / block;
    blocks_.push_back((bx << 32) ^ (by & 0xffffffffLL));
  }
  std::sort(blocks_.begin(), blocks_.end());
  blocks_.erase(std::unique(blocks_.begin(), blocks_.end()), blocks_.end());
  ++stamp_;
  const double half = 0.5 * block * res;
  const double reach = p_.observation_radius + half * std::sqrt(2.0);
  for (const auto key : blocks_) {
    const auto bx = static_cast<std::int32_t>(key >> 32);
    const auto by = static_cast<std::int32_t>(key & 0xffffffffLL);
    const Point2 centre{belief.origin().x + bx * block * res + half,
                        belief.origin().y + by * block * res + half};
    hash_.for_each_near(centre, reach, [&](RoadmapVertex v) {
      if (v >= first_new || graph_[v].category != NodeCategory::known) return;
      auto& s = node_state_[v];
      if (s.retired) return;
      if (s.stamp == stamp_ || distance(graph_[v].position, centre) > reach) return;
      s.stamp = stamp_;
      ++stats_.known_rechecked;
      if (!position_clear(belief, graph_[v].position, p_.robot_radius)) return;
      if (auto w = find_frontier_witness(belief, graph_[v].position, p_.observation_radius)) {
        graph_[v].observed_from = robot_vertex_;
        set_frontier(v, true, *w);
        frontiers_.push_back(v);
        ++stats_.frontiers_promoted;
      }
    });
  }
}

void RoadmapBuilder::update(const OccupancyGrid& belief, std::span<const CellIndex> newly_free,
                            Pose2 robot) {
  stats_ = {};
  // An update that does not run keeps the promised boxes: the next one re-tests their nodes.
  if (belief.width() <= 0 || belief.height() <= 0 || !(belief.resolution() > 0.0)) return;
  if (!std::isfinite(robot.x) || !std::isfinite(robot.y)) return;
  const RoadmapVertex first_new = boost::num_vertices(graph_);
  update_path_node(belief, robot);
  retire_reached_frontiers(robot.position());
  sample_nodes(belief, newly_free);  // new nodes get the full frontier test here
  promote_known_nodes(belief, newly_free, first_new);
  refresh_frontiers(belief);
  change_boxes_.clear();
}

void RoadmapBuilder::expect_changes_within(Point2 lo, Point2 hi) {
  // A box that is not finite promises nothing, which must not turn into "no change": a huge box.
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(std::isfinite(lo.x) && std::isfinite(lo.y) && std::isfinite(hi.x) && std::isfinite(hi.y)))
    lo = {-inf, -inf}, hi = {inf, inf};
  change_boxes_.emplace_back(Point2{std::min(lo.x, hi.x), std::min(lo.y, hi.y)},
                             Point2{std::max(lo.x, hi.x), std::max(lo.y, hi.y)});
}

void RoadmapBuilder::apply_loop_closure_offset(Point2 offset, RoadmapVertex from) {
  const auto n = boost::num_vertices(graph_);
  if (from >= n || !std::isfinite(offset.x) || !std::isfinite(offset.y)) return;
  for (RoadmapVertex v = from; v < n; ++v) {
    hash_.erase(v, graph_[v].position);
    graph_[v].position = graph_[v].position + offset;
    hash_.insert(v, graph_[v].position);
    node_state_[v].retest = true;
    retest_.push_back(v);
  }
  for (RoadmapVertex v = from; v < n; ++v)
    for (auto [e, end] = boost::out_edges(v, graph_); e != end; ++e) {
      const auto u = boost::target(*e, graph_);
      if (u < from) graph_[*e].length = distance(graph_[u].position, graph_[v].position);
    }
}

NavState RoadmapBuilder::nav_state(const OccupancyGrid& belief, Pose2 robot, Point2 goal) const {
  NavState s;
  s.roadmap = &graph_;
  s.belief = &belief;
  s.robot = robot;
  s.robot_vertex = robot_vertex_;
  s.goal = goal;
  s.path_nodes = path_;
  s.frontier_nodes = frontiers_;
  s.replan_distance = p_.replan_distance;
  s.observation_radius = p_.observation_radius;
  return s;
}

}  // namespace pegnav
