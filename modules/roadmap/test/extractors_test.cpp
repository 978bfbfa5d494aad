// The six graph extractors, on hand-built states and on states of a real exploration.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "adjacent/adjacent.hpp"
#include "clustered_frontiers/clustered_frontiers.hpp"
#include "direction_actions/direction_actions.hpp"
#include "full_roadmap/full_roadmap.hpp"
#include "local_maps/local_maps.hpp"
#include "isolated_frontiers/isolated_frontiers.hpp"
#include "path_extended/path_extended.hpp"
#include "pegnav/core/runtime.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "roadmap_worlds.hpp"
#include "trajectory_graph/trajectory_graph.hpp"

using namespace pegnav;
using namespace pegnav::extractors;
using namespace pegnav::testing;

namespace {

using EdgeSet = std::set<std::pair<RoadmapVertex, RoadmapVertex>>;

/// Edges of a policy input as vertex pairs (smaller first).
EdgeSet vertex_edges(const PolicyInput& in) {
  EdgeSet out;
  for (const auto& e : in.edges) {
    auto a = in.vertices[static_cast<std::size_t>(e[0])];
    auto b = in.vertices[static_cast<std::size_t>(e[1])];
    out.insert({std::min(a, b), std::max(a, b)});
  }
  return out;
}

std::set<RoadmapVertex> action_vertices(const PolicyInput& in) {
  std::set<RoadmapVertex> out;
  for (auto a : in.action_indices) out.insert(in.vertices[static_cast<std::size_t>(a)]);
  return out;
}

bool same(const PolicyInput& a, const PolicyInput& b) {
  return a.positions == b.positions && a.vertices == b.vertices && a.edges == b.edges &&
         a.robot_index == b.robot_index && a.action_indices == b.action_indices &&
         a.features == b.features;
}

/// Graph distances from `from` over the whole roadmap (brute-force reference for adjacent).
std::vector<double> dijkstra_all(const Roadmap& g, RoadmapVertex from) {
  std::vector<double> d(boost::num_vertices(g), 1e18);
  d[from] = 0.0;
  for (bool changed = true; changed;) {  // Bellman-Ford: slow and obviously right
    changed = false;
    for (auto [e, end] = boost::edges(g); e != end; ++e) {
      const auto a = boost::source(*e, g), b = boost::target(*e, g);
      const double w = g[*e].length;
      if (d[a] + w < d[b]) d[b] = d[a] + w, changed = true;
      if (d[b] + w < d[a]) d[a] = d[b] + w, changed = true;
    }
  }
  return d;
}

/// Checks G_p against its definition on state `s`.
void check_path_extended(const PolicyInput& in, const NavState& s) {
  REQUIRE(validate(in));
  const Roadmap& g = *s.roadmap;
  const std::set<RoadmapVertex> path(s.path_nodes.begin(), s.path_nodes.end());
  std::set<RoadmapVertex> frontiers(s.frontier_nodes.begin(), s.frontier_nodes.end());
  for (auto v : path) frontiers.erase(v);
  // Nodes: exactly robot + path + frontier.
  std::set<RoadmapVertex> expect = path;
  expect.insert(s.robot_vertex);
  expect.insert(frontiers.begin(), frontiers.end());
  const std::set<RoadmapVertex> got(in.vertices.begin(), in.vertices.end());
  CHECK(got == expect);
  CHECK(got.size() == in.vertices.size());
  CHECK(in.vertices[static_cast<std::size_t>(in.robot_index)] == s.robot_vertex);
  CHECK(action_vertices(in) == frontiers);
  // Edges: roadmap edges among robot/path nodes, plus frontier -> observed_from.
  EdgeSet want;
  std::set<RoadmapVertex> backbone = path;
  backbone.insert(s.robot_vertex);
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    const auto a = boost::source(*e, g), b = boost::target(*e, g);
    if (backbone.count(a) && backbone.count(b)) want.insert({std::min(a, b), std::max(a, b)});
  }
  for (auto f : frontiers) {
    const auto o = g[f].observed_from;
    REQUIRE(backbone.count(o));
    want.insert({std::min(f, o), std::max(f, o)});
  }
  CHECK(vertex_edges(in) == want);
  // Categories.
  for (std::size_t i = 0; i < in.node_count(); ++i) {
    const auto v = in.vertices[i];
    const auto c = v == s.robot_vertex ? NodeCategory::robot
                   : path.count(v)     ? NodeCategory::path
                                       : NodeCategory::frontier;
    CHECK(in.features(static_cast<Eigen::Index>(i), feature::category) == category_feature(c));
  }
}

/// A hand-built state: a corridor of path nodes, frontiers off it, extra known nodes.
struct HandWorld {
  Roadmap g;
  std::vector<RoadmapVertex> path, frontiers;
  NavState s;
  HandWorld() {
    for (int i = 0; i < 5; ++i) path.push_back(add_node(g, {2.0 * i, 0.0}, NodeCategory::path));
    for (int i = 0; i + 1 < 5; ++i) connect(g, path[i], path[i + 1]);
    connect(g, path[0], path[2]);  // a shortcut in G_r between path nodes
    g[path[4]].category = NodeCategory::robot;
    for (int i = 0; i < 4; ++i) {
      const auto f = add_node(g, {2.0 * i + 1.0, 3.0}, NodeCategory::frontier);
      g[f].observed_from = path[static_cast<std::size_t>(i)];
      connect(g, f, path[static_cast<std::size_t>(i)]);
      frontiers.push_back(f);
    }
    const auto k = add_node(g, {4.0, -2.0});  // known, joined to everything near
    connect(g, k, path[2]);
    connect(g, k, path[3]);
    connect(g, k, frontiers[0]);
    s.roadmap = &g;
    s.robot = {8.0, 0.0, 0.0};
    s.robot_vertex = path[4];
    s.goal = {30.0, 10.0};
    s.path_nodes = path;
    s.frontier_nodes = frontiers;
    s.replan_distance = 4.5;
    s.observation_radius = 1.5;
  }
};

}  // namespace

TEST_CASE("path_extended builds G_p by its definition", "[roadmap][extractors]") {
  HandWorld w;
  PathExtended x({});
  auto in = x.extract(w.s);
  REQUIRE(in);
  check_path_extended(*in, w.s);
  CHECK(in->node_count() == 9);
  CHECK(in->edges.size() == 5 + 4);  // 4 corridor + 1 shortcut, 4 frontier edges
  CHECK(in->robot_index == 0);
  // A frontier whose observer is not a path node hangs from the nearest path node.
  w.g[w.frontiers[3]].observed_from = no_vertex;
  PathExtended fresh({});
  auto in2 = fresh.extract(w.s);
  REQUIRE(in2);
  // (7, 3) is equally far from path nodes 3 and 4; the tie goes to the first node of G_p, the
  // robot (path node 4).
  CHECK(vertex_edges(*in2).count({w.path[4], w.frontiers[3]}) == 1);
  CHECK(vertex_edges(*in2).size() == in->edges.size());
}

TEST_CASE("features are (d, theta, c) normalised into -1..1", "[roadmap][extractors]") {
  const Point2 goal{10.0, 0.0};
  CHECK(goal_distance_feature(goal, goal, 160.0) == -1.0f);
  CHECK(goal_distance_feature({-70.0, 0.0}, goal, 160.0) == Approx(0.0));
  CHECK(goal_distance_feature({-1e9, 0.0}, goal, 160.0) == 1.0f);
  CHECK(goal_angle_feature({0.0, 0.0}, goal) == 0.0f);           // goal straight east
  CHECK(goal_angle_feature({10.0, -5.0}, goal) == Approx(0.5));  // north
  CHECK(goal_angle_feature({20.0, 0.0}, goal) == Approx(1.0));   // west
  CHECK(goal_angle_feature(goal, goal) == 0.0f);
  CHECK(category_feature(NodeCategory::known) == -1.0f);
  CHECK(category_feature(NodeCategory::frontier) == Approx(-1.0 / 3.0));
  CHECK(category_feature(NodeCategory::path) == Approx(1.0 / 3.0));
  CHECK(category_feature(NodeCategory::robot) == 1.0f);
}

TEST_CASE("the baseline extractors follow their definitions", "[roadmap][extractors]") {
  HandWorld w;
  const auto n = boost::num_vertices(w.g);

  SECTION("full_roadmap: every vertex and edge, actions are the frontiers") {
    FullRoadmap x({});
    auto in = x.extract(w.s);
    REQUIRE(in);
    REQUIRE(validate(*in));
    CHECK(in->node_count() == n);
    CHECK(in->edges.size() == boost::num_edges(w.g));
    CHECK(in->robot_index == static_cast<std::int32_t>(w.s.robot_vertex));
    CHECK(action_vertices(*in) == std::set<RoadmapVertex>(w.frontiers.begin(), w.frontiers.end()));
    CHECK(in->features(static_cast<Eigen::Index>(n - 1), feature::category) == -1.0f);
  }
  SECTION("isolated_frontiers: robot and frontiers, no edges") {
    IsolatedFrontiers x({});
    auto in = x.extract(w.s);
    REQUIRE(in);
    REQUIRE(validate(*in));
    CHECK(in->node_count() == 5);
    CHECK(in->edges.empty());
    CHECK(in->action_count() == 4);
  }
  SECTION("trajectory_graph: temporal + spatial edges, frontiers to the nearest node") {
    TrajectoryGraph::Params p;
    p.neighbour_radius = 2.5;
    TrajectoryGraph x(p);
    auto in = x.extract(w.s);
    REQUIRE(in);
    REQUIRE(validate(*in));
    const auto e = vertex_edges(*in);
    for (int i = 0; i + 1 < 5; ++i) CHECK(e.count({w.path[i], w.path[i + 1]}) == 1);
    CHECK(e.count({w.path[0], w.path[2]}) == 0);  // 4 m apart: not neighbours, not temporal
    // Frontier i at (2i+1, 3) is as near to path node i as to i+1: ties go to the earlier
    // node of the graph (the robot, path node 4, comes first).
    for (int i = 0; i < 3; ++i) CHECK(e.count({w.path[i], w.frontiers[i]}) == 1);
    CHECK(e.count({w.path[4], w.frontiers[3]}) == 1);
    CHECK(in->edges.size() == 4 + 4);
    CHECK(action_vertices(*in) == std::set<RoadmapVertex>(w.frontiers.begin(), w.frontiers.end()));
  }
  SECTION("clustered_frontiers: one node per cluster, at a member vertex") {
    ClusteredFrontiers::Params p;
    p.cluster_radius = 2.5;  // the four frontiers are 2 m apart: one cluster
    ClusteredFrontiers x(p);
    auto in = x.extract(w.s);
    REQUIRE(in);
    REQUIRE(validate(*in));
    REQUIRE(in->action_count() == 1);
    const auto rep = in->vertices[static_cast<std::size_t>(in->action_indices[0])];
    CHECK((rep == w.frontiers[1] || rep == w.frontiers[2]));  // nearest the centroid (4, 3)
    CHECK(in->node_count() == 6);
    // Joined to the four observing path nodes.
    for (int i = 0; i < 4; ++i) CHECK(vertex_edges(*in).count({w.path[i], rep}) == 1);
    p.cluster_radius = 1.0;
    auto split = ClusteredFrontiers(p).extract(w.s);
    REQUIRE(split);
    CHECK(split->action_count() == 4);
  }
  SECTION("adjacent: the roadmap nodes within the range, by graph distance") {
    Adjacent x({});
    auto in = x.extract(w.s);  // range = replan distance 4.5 m
    REQUIRE(in);
    REQUIRE(validate(*in));
    const auto d = dijkstra_all(w.g, w.s.robot_vertex);
    std::set<RoadmapVertex> expect;
    for (RoadmapVertex v = 0; v < n; ++v)
      if (v != w.s.robot_vertex && d[v] <= 4.5) expect.insert(v);
    CHECK(action_vertices(*in) == expect);
    CHECK(expect.size() == 2);  // path nodes 3 (2 m) and 2 (4 m)
    Adjacent::Params tiny;
    tiny.range = 0.5;  // nothing within: the direct neighbours
    auto in2 = Adjacent(tiny).extract(w.s);
    REQUIRE(in2);
    CHECK(action_vertices(*in2) == std::set<RoadmapVertex>{w.path[3]});
  }
}

TEST_CASE("direction_actions: the roadmap, then eight slots by sector", "[roadmap][extractors]") {
  HandWorld w;
  const auto n = boost::num_vertices(w.g);
  // Brute force: slot k takes the vertex within `range` (graph distance) whose offset from
  // the robot is within 22.5 degrees of the goal's direction + k * 45 degrees, reaching
  // furthest along that direction.
  auto expected = [&](double range) {
    const auto d = dijkstra_all(w.g, w.s.robot_vertex);
    const Point2 r = w.s.robot.position();
    const double heading = std::atan2(w.s.goal.y - r.y, w.s.goal.x - r.x);
    std::array<RoadmapVertex, 8> best;
    best.fill(no_vertex);
    std::array<double, 8> reach{};
    for (RoadmapVertex v = 0; v < n; ++v) {
      const Point2 o = w.g[v].position - r;
      if (v == w.s.robot_vertex || d[v] > range || norm(o) < 1.0) continue;
      for (int k = 0; k < 8; ++k) {
        const double a = heading + k * std::numbers::pi / 4;
        const double along = o.x * std::cos(a) + o.y * std::sin(a);
        const double across = -o.x * std::sin(a) + o.y * std::cos(a);
        if (std::abs(std::atan2(across, along)) > std::numbers::pi / 8 + 1e-9) continue;
        if (best[k] == no_vertex || along > reach[k]) best[k] = v, reach[k] = along;
      }
    }
    return best;
  };
  for (const double range : {4.5, 6.0, 100.0}) {
    DirectionActions::Params p;
    p.range = range;
    DirectionActions x(p);
    auto in = x.extract(w.s);
    REQUIRE(in);
    REQUIRE(validate(*in));
    REQUIRE(in->node_count() == n + 8);
    CHECK(in->edges.empty());
    CHECK(in->robot_index == static_cast<std::int32_t>(w.s.robot_vertex));
    const auto want = expected(range);
    std::set<std::int32_t> actions(in->action_indices.begin(), in->action_indices.end());
    for (std::size_t k = 0; k < 8; ++k) {
      const auto i = static_cast<std::int32_t>(n + k);
      const RoadmapVertex v = in->vertices[static_cast<std::size_t>(i)];
      CAPTURE(range, k);
      CHECK(actions.count(i) == (want[k] != no_vertex ? 1u : 0u));
      CHECK(v == (want[k] != no_vertex ? want[k] : w.s.robot_vertex));
      CHECK(in->positions[static_cast<std::size_t>(i)] == w.g[v].position);
    }
    for (const auto a : in->action_indices) CHECK(a >= static_cast<std::int32_t>(n));
  }
  // Range 4.5: path nodes 3 and 2, both behind the robot (slot 3, 157 degrees off the goal's
  // direction): one action, the further of the two.
  auto in = DirectionActions({}).extract(w.s);
  REQUIRE(in);
  REQUIRE(in->action_count() == 1);
  CHECK(in->action_indices[0] == static_cast<std::int32_t>(n + 3));
  CHECK(in->vertices[n + 3] == w.path[2]);
  // Nothing within the range: the direct neighbours are the candidates.
  DirectionActions::Params tiny;
  tiny.range = 0.5;
  auto in2 = DirectionActions(tiny).extract(w.s);
  REQUIRE(in2);
  REQUIRE(in2->action_count() == 1);
  CHECK(in2->vertices[static_cast<std::size_t>(in2->action_indices[0])] == w.path[3]);
  // Vertices nearer than min_distance are no target; when that leaves none, a neighbour is.
  DirectionActions::Params near;
  near.min_distance = 3.0;  // path node 3 (2 m) goes, path node 2 (4 m) stays
  auto in3 = DirectionActions(near).extract(w.s);
  REQUIRE(in3);
  REQUIRE(in3->action_count() == 1);
  CHECK(in3->vertices[static_cast<std::size_t>(in3->action_indices[0])] == w.path[2]);
  near.min_distance = 5.0;  // both go: the neighbour path node 3 after all
  auto in4 = DirectionActions(near).extract(w.s);
  REQUIRE(in4);
  REQUIRE(in4->action_count() == 1);
  CHECK(in4->vertices[static_cast<std::size_t>(in4->action_indices[0])] == w.path[3]);
}

TEST_CASE("local_maps: a sequence of goal-aligned local maps, then eight weight slots",
          "[roadmap][extractors]") {
  HandWorld w;
  w.s.goal = {30.0, 0.0};  // straight ahead: the local maps are axis-aligned
  // Belief: free over x in [-10, 30], y in [-10, 10]; one occupied and one unknown 2 m square.
  OccupancyGrid belief(200, 100, 0.2, {-10.0, -10.0}, Cell::free);
  for (int y = 50; y < 60; ++y)
    for (int x = 100; x < 110; ++x) belief.set({x, y}, Cell::occupied);  // x 10..12, y 0..2
  for (int y = 50; y < 60; ++y)
    for (int x = 110; x < 120; ++x) belief.set({x, y}, Cell::unknown);  // x 12..14, y 0..2
  w.s.belief = &belief;
  const auto n = boost::num_vertices(w.g);
  LocalMaps x({});  // 32 m window, 16 x 16 nodes of 2 m, 4 frames, spacing = replan 4.5 m
  constexpr std::size_t per = 256, total = 4 * per + 8;
  auto in = x.extract(w.s);
  REQUIRE(in);
  REQUIRE(validate(*in));
  REQUIRE(in->node_count() == total);
  CHECK(in->edges.empty());
  CHECK(in->robot_index == static_cast<std::int32_t>(3 * per + 8 * 16 + 8));
  auto at = [&](const PolicyInput& p, std::size_t frame, int i, int j, int col) {
    return p.features(static_cast<Eigen::Index>(frame * per + static_cast<std::size_t>(j * 16 + i)),
                      col);
  };
  // Older frames are missing: all unknown.
  for (std::size_t f = 0; f < 3; ++f)
    for (int c = 0; c < 3; ++c) CHECK(at(*in, f, 5, 7, c) == -1.0f);
  // The newest: node (i, j) covers x in 8 - 16 + 2i .. + 2, y in -16 + 2j .. + 2.
  CHECK(in->positions[3 * per + 8 * 16 + 9] == Point2{11.0, 1.0});
  CHECK(at(*in, 3, 0, 5, 0) == 1.0f);   // free
  CHECK(at(*in, 3, 0, 5, 1) == -1.0f);
  CHECK(at(*in, 3, 0, 1, 0) == -1.0f);  // beyond the belief: occupied
  CHECK(at(*in, 3, 0, 1, 1) == 1.0f);
  CHECK(at(*in, 3, 9, 8, 0) == -1.0f);  // the occupied square
  CHECK(at(*in, 3, 9, 8, 1) == 1.0f);
  CHECK(at(*in, 3, 10, 8, 0) == -1.0f);  // the unknown square
  CHECK(at(*in, 3, 10, 8, 1) == -1.0f);
  for (int i = 0; i < 16; ++i)  // frontiers at (1..7, 3): nodes 4..7 of row 9
    CHECK(at(*in, 3, i, 9, 2) == (i >= 4 && i <= 7 ? 1.0f : -1.0f));
  // Slot k: the frontier minimising w travel + (1 - w) goal, w = k / 7.
  const auto d = dijkstra_all(w.g, w.s.robot_vertex);
  for (std::size_t k = 0; k < 8; ++k) {
    const double wk = static_cast<double>(k) / 7.0;
    RoadmapVertex best = no_vertex;
    double score = 1e18;
    for (const auto f : w.frontiers) {
      const double sc = wk * d[f] + (1.0 - wk) * distance(w.g[f].position, w.s.goal);
      if (sc < score) best = f, score = sc;
    }
    CAPTURE(k);
    CHECK(in->vertices[4 * per + k] == best);
    CHECK(in->action_indices[k] == static_cast<std::int32_t>(4 * per + k));
  }
  CHECK(in->vertices[4 * per] == w.frontiers[3]);      // w = 0: nearest the goal
  CHECK(in->vertices[4 * per + 7] == w.frontiers[3]);  // w = 1: nearest by the roadmap too
  // The same state again: the same input (the newest map is replaced, not appended).
  auto again = x.extract(w.s);
  REQUIRE(again);
  CHECK(same(*in, *again));
  // 5 m driven (over the 4.5 m spacing): a second map joins; then a change within the spacing
  // replaces only the newest.
  w.s.travelled = 5.0;
  auto second = x.extract(w.s);
  REQUIRE(second);
  CHECK(at(*second, 1, 0, 5, 0) == -1.0f);  // still missing
  CHECK(at(*second, 2, 0, 5, 0) == 1.0f);   // the first map
  for (int y = 60; y < 70; ++y)  // x 2..4, y 2..4: node (5, 9)
    for (int x = 60; x < 70; ++x) belief.set({x, y}, Cell::occupied);
  w.s.travelled = 6.0;
  auto third = x.extract(w.s);
  REQUIRE(third);
  CHECK(at(*third, 3, 5, 9, 1) > at(*second, 3, 5, 9, 1));
  CHECK(at(*third, 2, 5, 9, 1) == at(*second, 2, 5, 9, 1));
  CHECK(at(*third, 1, 5, 9, 1) == -1.0f);
  // Odometry going back is a new episode: one map again.
  w.s.travelled = 0.0;
  auto fresh = x.extract(w.s);
  REQUIRE(fresh);
  CHECK(at(*fresh, 2, 0, 5, 0) == -1.0f);
  // No frontier reachable: no action.
  w.s.frontier_nodes = {};
  auto none = x.extract(w.s);
  REQUIRE(none);
  CHECK(none->action_indices.empty());
  // It needs the belief, and its cells a multiple of 4.
  w.s.belief = nullptr;
  auto r = x.extract(w.s);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("local_maps") && Catch::Contains("belief"));
  ParamBlock b;
  b.path = "navigator.graph_extractor";
  b.values["cells"] = ParamValue{"10", "c.yaml", 3};
  auto bad = make_runtime<LocalMaps>(b);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("multiple of 4"));
  (void)n;
}

TEST_CASE("extractors refuse broken states with a message", "[roadmap][extractors]") {
  HandWorld w;
  NavState s = w.s;
  s.roadmap = nullptr;
  auto r = PathExtended({}).extract(s);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_input);
  CHECK_THAT(r.error().message, Catch::Contains("path_extended") && Catch::Contains("roadmap"));
  s = w.s;
  s.robot_vertex = no_vertex;
  auto r2 = FullRoadmap({}).extract(s);
  REQUIRE_FALSE(r2);
  CHECK_THAT(r2.error().message, Catch::Contains("robot vertex is unset"));
  s = w.s;
  const std::vector<RoadmapVertex> bad{999};
  s.frontier_nodes = bad;
  auto r3 = TrajectoryGraph({}).extract(s);
  REQUIRE_FALSE(r3);
  CHECK_THAT(r3.error().message, Catch::Contains("frontier node 999"));
  // Parameters are checked by the runtime factory (unknown keys and ranges).
  ParamBlock b;
  b.path = "navigator.graph_extractor";
  b.values["cluster_radius"] = ParamValue{"-1", "c.yaml", 7};
  auto x = make_runtime<ClusteredFrontiers>(b);
  REQUIRE_FALSE(x);
  CHECK_THAT(x.error().message, Catch::Contains("c.yaml:7") && Catch::Contains("out of range"));
  b.values.clear();
  b.values["replan"] = ParamValue{"1", "c.yaml", 8};
  CHECK_FALSE(make_runtime<Adjacent>(b));
}

TEST_CASE("extractors on a real exploration: valid, and G_p incremental equals from scratch",
          "[roadmap][extractors]") {
  OccupancyGrid truth = random_rooms(21, 150, 100, 16);
  const Point2 start{12.0, 10.0};
  clear_disc(truth, start, 1.0);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution());
  RoadmapBuilder b(RoadmapParams{}, 21);
  PathExtended incremental({});
  FullRoadmap full({});
  TrajectoryGraph traj({});
  ClusteredFrontiers clustered({});
  IsolatedFrontiers isolated({});
  Adjacent adjacent({});
  DirectionActions directions({});
  LocalMaps maps({});
  const Point2 goal{28.0, 18.0};
  int checked = 0;
  explore(b, truth, belief, start, 50, 8.0, 0.4, [&](int i) {
    const NavState s = b.nav_state(belief, {0, 0, 0}, goal);
    auto inc = incremental.extract(s);
    REQUIRE(inc);
    check_path_extended(*inc, s);
    auto ref = PathExtended::extract_from_scratch(s, {});
    REQUIRE(ref);
    CHECK(same(*inc, *ref));
    if (i % 5 != 0) return;
    ++checked;
    for (auto r : {full.extract(s), traj.extract(s), clustered.extract(s), isolated.extract(s),
                   adjacent.extract(s), directions.extract(s), maps.extract(s)}) {
      REQUIRE(r);
      auto v = validate(*r);
      INFO((v ? std::string() : v.error().message));
      CHECK(v);
      for (auto a : r->action_indices) CHECK(r->vertices[static_cast<std::size_t>(a)] != no_vertex);
      CHECK_FALSE(r->action_indices.empty());
    }
  });
  CHECK(checked >= 5);
  // After a reset the incremental extractor starts again and agrees.
  incremental.reset();
  const NavState s = b.nav_state(belief, {0, 0, 0}, goal);
  auto again = incremental.extract(s);
  REQUIRE(again);
  CHECK(same(*again, *PathExtended::extract_from_scratch(s, {})));
  // The same builder restarted for a new episode, the extractor not reset: detected.
  b.reset(5);
  OccupancyGrid belief2(truth.width(), truth.height(), truth.resolution());
  explore(b, truth, belief2, {20.0, 12.0}, 8, 8.0, 0.4, [&](int) {
    const NavState s2 = b.nav_state(belief2, {0, 0, 0}, goal);
    auto r = incremental.extract(s2);
    REQUIRE(r);
    CHECK(same(*r, *PathExtended::extract_from_scratch(s2, {})));
  });
  // A new episode without reset (another roadmap) is detected, not merged.
  HandWorld w;
  auto other = incremental.extract(w.s);
  REQUIRE(other);
  check_path_extended(*other, w.s);
}
