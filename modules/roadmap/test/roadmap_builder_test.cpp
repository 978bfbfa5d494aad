#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "pegnav/roadmap/frontiers.hpp"
#include "pegnav/roadmap/geometry.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"
#include "roadmap_worlds.hpp"

using namespace pegnav;
using namespace pegnav::testing;

namespace {

/// Edges: straight, through known free cells only (exact supercover), free on the ground
/// truth too, lengths = Euclidean distances.
void check_edges(const RoadmapBuilder& b, const OccupancyGrid& belief, const OccupancyGrid& truth) {
  const Roadmap& g = b.graph();
  // Edges: straight, through known free cells only (exact supercover), with clearance, and
  // free on the ground truth too.
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    const Point2 a = g[boost::source(*e, g)].position, c = g[boost::target(*e, g)].position;
    CHECK(g[*e].length == Approx(distance(a, c)));
    for (auto cell : supercover(belief, a, c)) {
      INFO("edge " << boost::source(*e, g) << "-" << boost::target(*e, g));
      REQUIRE(belief.at(cell) == Cell::free);
      REQUIRE(truth.at(cell) == Cell::free);
    }
  }
}

/// Edges made by the last update keep the clearance from the walls known at that time (a wall
/// found later beside an edge is the controller's business), except at path nodes the robot
/// itself stood on near a wall (documented: checked without the clearance band).
/// `seen` is the number of edges already checked, updated here.
void check_new_edges(const RoadmapBuilder& b, const OccupancyGrid& belief, std::size_t& seen) {
  const Roadmap& g = b.graph();
  const double r = b.params().robot_radius;
  auto tight = [&](RoadmapVertex v) {
    const auto cat = g[v].category;
    return (cat == NodeCategory::path || cat == NodeCategory::robot) &&
           !position_clear(belief, g[v].position, r);
  };
  std::size_t i = 0;
  for (auto [e, end] = boost::edges(g); e != end; ++e, ++i) {  // insertion order
    if (i < seen) continue;
    const auto u = boost::source(*e, g), v = boost::target(*e, g);
    if (tight(u) || tight(v)) continue;
    const Point2 a = g[u].position, c = g[v].position;
    const CellIndex lo = belief.to_cell({std::min(a.x, c.x) - 1.0, std::min(a.y, c.y) - 1.0});
    const CellIndex hi = belief.to_cell({std::max(a.x, c.x) + 1.0, std::max(a.y, c.y) + 1.0});
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x)
        if (belief.at(CellIndex{x, y}) == Cell::occupied) {
          INFO("edge " << u << "-" << v);
          REQUIRE(point_segment_distance(belief.center({x, y}), a, c) >= r);
        }
  }
  seen = i;
}

void check_invariants(const RoadmapBuilder& b, const OccupancyGrid& belief,
                      const OccupancyGrid& truth) {
  const Roadmap& g = b.graph();
  const auto& p = b.params();
  const auto n = boost::num_vertices(g);
  check_edges(b, belief, truth);
  // Categories and lists agree.
  std::set<RoadmapVertex> frontier_set(b.frontier_nodes().begin(), b.frontier_nodes().end());
  std::set<RoadmapVertex> path_set(b.path_nodes().begin(), b.path_nodes().end());
  REQUIRE(frontier_set.size() == b.frontier_nodes().size());
  REQUIRE(path_set.size() == b.path_nodes().size());
  int robots = 0;
  for (RoadmapVertex v = 0; v < n; ++v) {
    const auto c = g[v].category;
    INFO("vertex " << v << " " << to_string(c));
    REQUIRE(belief.at(g[v].position) == Cell::free);
    robots += c == NodeCategory::robot;
    CHECK((c == NodeCategory::frontier) == (frontier_set.count(v) == 1));
    CHECK((c == NodeCategory::path || c == NodeCategory::robot) == (path_set.count(v) == 1));
    if (c == NodeCategory::frontier) {
      // Borders unknown space within the observation radius, and came from a path node.
      bool unknown_near = false;
      const int r = static_cast<int>(std::ceil(p.observation_radius / belief.resolution())) + 1;
      const CellIndex c0 = belief.to_cell(g[v].position);
      for (int dy = -r; dy <= r && !unknown_near; ++dy)
        for (int dx = -r; dx <= r && !unknown_near; ++dx) {
          const CellIndex q{c0.x + dx, c0.y + dy};
          unknown_near = belief.contains(q) && belief.at(q) == Cell::unknown &&
                         distance(belief.center(q), g[v].position) <=
                             p.observation_radius + belief.resolution();
        }
      CHECK(unknown_near);
      CHECK(position_clear(belief, g[v].position, p.robot_radius));
      CHECK(is_frontier_cell(belief, b.frontier_witness(v)));
      CHECK(path_set.count(g[v].observed_from) == 1);
    } else if (c == NodeCategory::known && !b.retired(v) &&
               position_clear(belief, g[v].position, p.robot_radius)) {
      // Incremental maintenance equals a from-scratch test.
      CHECK_FALSE(find_frontier_witness(belief, g[v].position, p.observation_radius));
    }
  }
  if (n > 0) {
    CHECK(robots == 1);
    CHECK(g[b.robot_vertex()].category == NodeCategory::robot);
  }
}

}  // namespace

TEST_CASE("exploration keeps every roadmap invariant", "[roadmap][builder]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    OccupancyGrid truth = random_rooms(seed, 150, 100, 18);
    const Point2 start{15.0, 10.0};
    clear_disc(truth, start, 1.0);
    OccupancyGrid belief(truth.width(), truth.height(), truth.resolution(), truth.origin());
    RoadmapBuilder b(RoadmapParams{}, seed);
    std::size_t seen = 0;
    const int updates = explore(b, truth, belief, start, 60, 8.0, 0.4, [&](int i) {
      check_new_edges(b, belief, seen);
      if (i % 6 == 0) check_invariants(b, belief, truth);
    });
    check_invariants(b, belief, truth);
    CHECK(updates > 10);
    CHECK(boost::num_vertices(b.graph()) > 50);
    CHECK(b.path_nodes().size() > 5);
    // The trajectory stays connected through the roadmap.
    CHECK(astar(b.graph(), b.path_nodes().front(), b.robot_vertex()));
  }
}

TEST_CASE("sampled nodes keep the minimum spacing", "[roadmap][builder]") {
  OccupancyGrid truth = random_rooms(7, 120, 120, 10);
  clear_disc(truth, {12, 12}, 1.0);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution());
  RoadmapParams p;
  p.node_density = 5.0;  // far more candidates than fit: the spacing decides
  RoadmapBuilder b(p, 3);
  std::vector<CellIndex> fresh;
  reveal(truth, belief, {12, 12}, 10.0, fresh);
  b.update(belief, fresh, {12, 12, 0});
  const Roadmap& g = b.graph();
  const auto n = boost::num_vertices(g);
  REQUIRE(n > 30);
  for (RoadmapVertex u = 0; u < n; ++u)
    for (RoadmapVertex v = u + 1; v < n; ++v) {
      if (u == b.robot_vertex() || v == b.robot_vertex()) continue;  // placed at the robot
      REQUIRE(distance(g[u].position, g[v].position) >= p.min_spacing);
    }
  // Sparse: at most k new edges per node, so the mean degree is at most 2k.
  CHECK(2.0 * boost::num_edges(g) / n <= 2.0 * p.max_neighbours);
  CHECK(b.last_update().nodes_added == n);
  CHECK(b.last_update().edges_added == boost::num_edges(g));
}

TEST_CASE("revisits reuse nodes instead of duplicating them (loop closure)", "[roadmap][builder]") {
  // A square ring corridor around a central block.
  OccupancyGrid truth(100, 100, 0.2, {}, Cell::occupied);
  for (int y = 5; y < 95; ++y)
    for (int x = 5; x < 95; ++x) {
      const bool inner = x >= 25 && x < 75 && y >= 25 && y < 75;
      if (!inner) truth.set({x, y}, Cell::free);
    }
  OccupancyGrid belief(100, 100, 0.2);
  RoadmapBuilder b(RoadmapParams{}, 11);
  const auto lap = densify({{3, 3}, {17, 3}, {17, 17}, {3, 17}, {3, 3}}, 0.3);
  std::vector<CellIndex> fresh;
  std::size_t seen = 0;
  auto drive = [&] {
    for (auto p : lap) {
      fresh.clear();
      reveal(truth, belief, p, 6.0, fresh);
      b.update(belief, fresh, {p.x, p.y, 0.0});
      check_new_edges(b, belief, seen);
    }
  };
  drive();
  const auto nodes = boost::num_vertices(b.graph());
  const auto path = b.path_nodes().size();
  const auto edges = boost::num_edges(b.graph());
  check_invariants(b, belief, truth);
  drive();
  drive();
  CHECK(boost::num_vertices(b.graph()) == nodes);
  CHECK(b.path_nodes().size() == path);
  CHECK(boost::num_edges(b.graph()) >= edges);
  check_invariants(b, belief, truth);
  // The loop is closed: a node on the last leg is near the first node through the roadmap,
  // not only the long way round (~47 m).
  const auto first = b.path_nodes().front();
  const auto last_leg = b.nearest_node({3.0, 12.0}, 2.0);
  REQUIRE(last_leg != no_vertex);
  const auto route = astar(b.graph(), first, last_leg);
  REQUIRE(route);
  CHECK(path_length(b.graph(), *route) < 15.0);
}

TEST_CASE("loop-closure offsets shift the nodes added since a vertex", "[roadmap][builder]") {
  OccupancyGrid truth = random_rooms(5, 120, 80, 6);
  clear_disc(truth, {6, 6}, 1.0);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution());
  RoadmapBuilder b(RoadmapParams{}, 2);
  explore(b, truth, belief, {6, 6}, 25);
  const Roadmap& g = b.graph();
  const auto n = boost::num_vertices(g);
  REQUIRE(n > 20);
  const RoadmapVertex from = n / 2;
  std::vector<Point2> before;
  for (RoadmapVertex v = 0; v < n; ++v) before.push_back(g[v].position);
  const Point2 off{0.3, -0.2};
  b.apply_loop_closure_offset(off, from);
  REQUIRE(boost::num_vertices(g) == n);
  for (RoadmapVertex v = 0; v < n; ++v) {
    const Point2 expect = v >= from ? before[v] + off : before[v];
    CHECK(g[v].position.x == Approx(expect.x));
    CHECK(g[v].position.y == Approx(expect.y));
  }
  for (auto [e, end] = boost::edges(g); e != end; ++e)
    CHECK(g[*e].length ==
          Approx(distance(g[boost::source(*e, g)].position, g[boost::target(*e, g)].position)));
  // The spatial hash follows the move.
  CHECK(b.nearest_node(g[n - 1].position, 1e-6) == n - 1);
  // Shifted nodes get their frontier status re-tested on the next update.
  b.update(belief, {}, {6, 6, 0});
  for (RoadmapVertex v = from; v < n; ++v)
    if (g[v].category == NodeCategory::known)
      CHECK_FALSE(find_frontier_witness(belief, g[v].position, b.params().observation_radius));
    else if (g[v].category == NodeCategory::frontier)
      CHECK(find_frontier_witness(belief, g[v].position, b.params().observation_radius));
  b.apply_loop_closure_offset(off, n + 5);  // past the end: nothing happens
  CHECK(g[0].position == before[0]);
}

namespace {

/// A belief free on [x0, x1] x [y0, y1] (metres), unknown elsewhere; the new cells appended.
void mark_free(OccupancyGrid& belief, double x0, double y0, double x1, double y1,
               std::vector<CellIndex>& fresh) {
  for (int y = 0; y < belief.height(); ++y)
    for (int x = 0; x < belief.width(); ++x) {
      const Point2 c = belief.center({x, y});
      if (c.x < x0 || c.x > x1 || c.y < y0 || c.y > y1 || belief.at(CellIndex{x, y}) == Cell::free)
        continue;
      belief.set({x, y}, Cell::free);
      fresh.push_back({x, y});
    }
}

std::vector<RoadmapVertex> frontiers_in(const RoadmapBuilder& b, double x0, double y0, double x1,
                                        double y1) {
  std::vector<RoadmapVertex> out;
  for (auto v : b.frontier_nodes()) {
    const Point2 p = b.graph()[v].position;
    if (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) out.push_back(v);
  }
  return out;
}

}  // namespace

TEST_CASE("a frontier node crowded by a wall seen later is no frontier any more",
          "[roadmap][builder]") {
  // A free room whose right side borders unknown space: its nodes there are frontier nodes.
  OccupancyGrid belief(60, 60, 0.2);
  std::vector<CellIndex> fresh;
  mark_free(belief, 1.0, 1.0, 6.0, 11.0, fresh);
  RoadmapParams params;
  params.node_density = 20.0;
  RoadmapBuilder b(params, 3);
  b.update(belief, fresh, {2.0, 6.0, 0.0});
  const auto right = frontiers_in(b, 5.0, 1.0, 6.0, 11.0);
  REQUIRE(!right.empty());
  const RoadmapVertex v = right.front();
  const Point2 p = b.graph()[v].position;
  // A wall turns up one cell beside the node: inside the robot's clearance.
  belief.set(belief.to_cell(p + Point2{0.0, 0.2}), Cell::occupied);
  REQUIRE_FALSE(position_clear(belief, p, params.robot_radius));
  b.update(belief, {}, {2.0, 6.0, 0.0});
  CHECK(b.graph()[v].category == NodeCategory::known);
  // New cells nearby re-test the known nodes there: it is not promoted again.
  fresh.clear();
  mark_free(belief, 6.0, 1.0, 6.6, 11.0, fresh);
  b.update(belief, fresh, {2.0, 6.0, 0.0});
  CHECK(b.graph()[v].category != NodeCategory::frontier);
  for (auto u : b.frontier_nodes())
    CHECK(position_clear(belief, b.graph()[u].position, params.robot_radius));
}

TEST_CASE("a frontier node left without edges connects once the gap is seen",
          "[roadmap][builder]") {
  // The room, an unknown strip 0.4 m wide (the cells between two beams), and a small free
  // patch beyond it bordering unknown space: the patch's node has no edge across the strip.
  OccupancyGrid belief(60, 60, 0.2);
  std::vector<CellIndex> fresh;
  mark_free(belief, 1.0, 1.0, 5.0, 9.0, fresh);
  mark_free(belief, 5.5, 4.6, 6.1, 5.4, fresh);
  RoadmapParams params;
  params.node_density = 20.0;
  RoadmapBuilder b(params, 4);  // a seed whose samples place one node in the patch
  b.update(belief, fresh, {3.0, 5.0, 0.0});
  const auto patch = frontiers_in(b, 5.4, 4.5, 6.2, 5.5);
  REQUIRE(patch.size() == 1);
  const RoadmapVertex v = patch.front();
  REQUIRE(boost::out_degree(v, b.graph()) == 0);
  const auto before = boost::num_vertices(b.graph());
  // The strip is observed; the patch's far side stays unknown, so it is still a frontier.
  fresh.clear();
  mark_free(belief, 5.0, 4.6, 5.5, 5.4, fresh);
  b.update(belief, fresh, {3.0, 5.0, 0.0});
  REQUIRE(b.graph()[v].category == NodeCategory::frontier);
  // It connected to a node of the room (not only to a node sampled in the strip just now).
  bool to_room = false;
  for (const auto u : boost::make_iterator_range(boost::adjacent_vertices(v, b.graph())))
    to_room = to_room || u < before;
  CHECK(to_room);
  CHECK(astar(b.graph(), b.robot_vertex(), v));
}

TEST_CASE("remove_edge drops one edge and reports whether it was there", "[roadmap][builder]") {
  OccupancyGrid belief(40, 40, 0.2);
  std::vector<CellIndex> fresh;
  mark_free(belief, 0.2, 0.2, 7.8, 7.8, fresh);
  RoadmapBuilder b(RoadmapParams{}, 1);
  b.update(belief, fresh, {4.0, 4.0, 0.0});
  const Roadmap& g = b.graph();
  REQUIRE(boost::num_edges(g) > 0);
  const auto e = *boost::edges(g).first;
  const auto s = boost::source(e, g), t = boost::target(e, g);
  const auto edges = boost::num_edges(g);
  CHECK(b.remove_edge(t, s));
  CHECK_FALSE(boost::edge(s, t, g).second);
  CHECK(boost::num_edges(g) == edges - 1);
  CHECK_FALSE(b.remove_edge(s, t));
  CHECK_FALSE(b.remove_edge(s, no_vertex));
}

TEST_CASE("the builder is deterministic per seed", "[roadmap][builder]") {
  OccupancyGrid truth = random_rooms(9, 100, 100, 8);
  clear_disc(truth, {10, 10}, 1.0);
  auto run = [&](std::uint64_t seed) {
    OccupancyGrid belief(truth.width(), truth.height(), truth.resolution());
    RoadmapBuilder b(RoadmapParams{}, seed);
    explore(b, truth, belief, {10, 10}, 15);
    std::vector<Point2> pos;
    for (RoadmapVertex v = 0; v < boost::num_vertices(b.graph()); ++v)
      pos.push_back(b.graph()[v].position);
    return pos;
  };
  CHECK(run(4) == run(4));
  CHECK(run(4) != run(5));
}

TEST_CASE("bad input never crashes the builder", "[roadmap][builder]") {
  RoadmapBuilder b;
  b.update(OccupancyGrid{}, {}, {0, 0, 0});
  CHECK(boost::num_vertices(b.graph()) == 0);
  CHECK(b.robot_vertex() == no_vertex);
  OccupancyGrid belief(20, 20, 0.2, {}, Cell::free);
  const std::vector<CellIndex> junk{{-5, 3}, {100, 100}, {3, 3}};
  b.update(belief, junk, {std::nan(""), 1.0, 0.0});
  CHECK(boost::num_vertices(b.graph()) == 0);
  b.update(belief, junk, {2.0, 2.0, 0.0});  // robot node; junk cells skipped
  CHECK(boost::num_vertices(b.graph()) >= 1);
  b.update(belief, {}, {-50.0, -50.0, 0.0});  // off the map: no new path node
  CHECK(b.graph()[b.robot_vertex()].position == Point2{2.0, 2.0});
  const auto s = b.nav_state(belief, {2, 2, 0}, {3, 3});
  CHECK(s.roadmap == &b.graph());
  CHECK(s.path_nodes.size() == 1);
  b.reset(1);
  CHECK(boost::num_vertices(b.graph()) == 0);
  CHECK(b.path_nodes().empty());
}

TEST_CASE("roadmap parameters are validated", "[roadmap][builder]") {
  CHECK(RoadmapParams{}.validate());
  RoadmapParams p;
  p.min_spacing = -1.0;
  auto v = p.validate();
  REQUIRE_FALSE(v);
  CHECK_THAT(v.error().message, Catch::Contains("min_spacing"));
  p = {};
  p.connection_radius = 0.5;
  auto w = RoadmapBuilder::create(p, 0);
  REQUIRE_FALSE(w);
  CHECK_THAT(w.error().message, Catch::Contains("connection_radius"));
  CHECK(w.error().code == Errc::invalid_input);
  // The constructor clamps instead: the edge radius stays above the spacing.
  RoadmapBuilder clamped(p, 0);
  CHECK(clamped.params().connection_radius > clamped.params().min_spacing);
  // The fields parse from a configuration block.
  ParamBlock block;
  block.path = "navigator.roadmap";
  block.values["node_density"] = ParamValue{"0.8", "c.yaml", 3};
  auto parsed = parse_params<RoadmapParams>(block);
  REQUIRE(parsed);
  CHECK(parsed->node_density == 0.8);
  block.values["bogus"] = ParamValue{"1", "c.yaml", 4};
  CHECK_FALSE(parse_params<RoadmapParams>(block));
}

TEST_CASE("frontier re-tests limited to the promised changes equal re-testing every frontier",
          "[roadmap][builder]") {
  // Two builders of one seed see the same beliefs; one is told where each update's changes
  // lie (the scan's range around the robot, a block changed far away as a prior would, a
  // loop-closure offset now and then) and must end every update exactly like the other.
  std::size_t skipped = 0, updates = 0;
  for (std::uint64_t seed : {1u, 4u, 9u, 12u}) {
    INFO("seed " << seed);
    OccupancyGrid truth = random_rooms(seed, 160, 110, 20);
    const Point2 start{12.0, 10.0};
    clear_disc(truth, start, 1.0);
    OccupancyGrid belief(truth.width(), truth.height(), truth.resolution(), truth.origin());
    RoadmapBuilder full(RoadmapParams{}, seed), promised(RoadmapParams{}, seed);
    const double range = 8.0, res = belief.resolution();
    std::mt19937_64 rng(seed);
    std::vector<CellIndex> fresh;
    auto same = [&] {
      const Roadmap &a = full.graph(), &b = promised.graph();
      REQUIRE(boost::num_vertices(a) == boost::num_vertices(b));
      REQUIRE(boost::num_edges(a) == boost::num_edges(b));
      REQUIRE(std::equal(full.frontier_nodes().begin(), full.frontier_nodes().end(),
                         promised.frontier_nodes().begin(), promised.frontier_nodes().end()));
      REQUIRE(std::equal(full.path_nodes().begin(), full.path_nodes().end(),
                         promised.path_nodes().begin(), promised.path_nodes().end()));
      for (RoadmapVertex v = 0; v < boost::num_vertices(a); ++v) {
        REQUIRE(a[v].category == b[v].category);
        REQUIRE(a[v].position == b[v].position);
        REQUIRE(a[v].observed_from == b[v].observed_from);
        REQUIRE(full.frontier_witness(v) == promised.frontier_witness(v));
        REQUIRE(boost::out_degree(v, a) == boost::out_degree(v, b));
      }
      for (auto [e, end] = boost::edges(a); e != end; ++e)
        REQUIRE(boost::edge(boost::source(*e, a), boost::target(*e, a), b).second);
    };
    Point2 robot = start;
    auto scan_and_update = [&](int i) {
      fresh.clear();
      reveal(truth, belief, robot, range, fresh);
      const double reach = range + 2.0 * res;
      promised.expect_changes_within(robot - Point2{reach, reach}, robot + Point2{reach, reach});
      if (i % 7 == 3) {
        // A block of the truth copied in far from the robot, as a prior patch would.
        const CellIndex c{static_cast<int>(uniform_index(rng, truth.width())),
                          static_cast<int>(uniform_index(rng, truth.height()))};
        for (int y = c.y; y < c.y + 15; ++y)
          for (int x = c.x; x < c.x + 15; ++x)
            if (belief.contains({x, y}) && belief.at(CellIndex{x, y}) == Cell::unknown) {
              belief.set({x, y}, truth.at(CellIndex{x, y}));
              if (truth.at(CellIndex{x, y}) == Cell::free) fresh.push_back({x, y});
            }
        promised.expect_changes_within(belief.center(c), belief.center({c.x + 14, c.y + 14}));
      }
      if (i % 11 == 5) {
        const auto n = boost::num_vertices(full.graph());
        full.apply_loop_closure_offset({0.1, -0.05}, n / 2);
        promised.apply_loop_closure_offset({0.1, -0.05}, n / 2);
      }
      const Pose2 pose{robot.x, robot.y, 0.0};
      full.update(belief, fresh, pose);
      promised.update(belief, fresh, pose);
      skipped += promised.last_update().frontiers_skipped;
      ++updates;
      same();
    };
    int i = 0;
    scan_and_update(i++);
    while (i < 70) {
      // Towards the frontier with the shortest roadmap path, in 0.4 m steps.
      const Roadmap& g = full.graph();
      std::optional<std::vector<RoadmapVertex>> best;
      double best_len = 1e18;
      for (auto f : full.frontier_nodes())
        if (auto p = astar(g, full.robot_vertex(), f); p && path_length(g, *p) < best_len) {
          best_len = path_length(g, *p);
          best = std::move(p);
        }
      if (!best) break;
      std::vector<Point2> route{robot};
      for (const Point2 q : subgoals(g, *best, 1e9)) route.push_back(q);
      const auto steps = densify(route, 0.4);
      for (std::size_t k = 1; k < steps.size() && i < 70; ++k) {
        robot = steps[k];
        scan_and_update(i++);
      }
    }
    CHECK(i >= 40);
    CHECK(full.frontier_nodes().size() > 5);
  }
  // The promise did spare work (otherwise this test compares the full re-test with itself).
  CHECK(skipped > updates);
}

TEST_CASE("a promise that is not finite re-tests every frontier node", "[roadmap][builder]") {
  OccupancyGrid truth = random_rooms(3, 120, 80, 8);
  clear_disc(truth, {6, 6}, 1.0);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution());
  RoadmapBuilder b(RoadmapParams{}, 1);
  explore(b, truth, belief, {6, 6}, 10);
  REQUIRE(b.frontier_nodes().size() > 0);
  const Point2 at = b.graph()[b.robot_vertex()].position;
  const Pose2 robot{at.x, at.y, 0.0};
  b.update(belief, {}, robot);  // settles: the updates below change nothing
  const double nan = std::numeric_limits<double>::quiet_NaN();
  b.expect_changes_within({nan, 0.0}, {1.0, 1.0});
  b.update(belief, {}, robot);
  CHECK(b.last_update().frontiers_skipped == 0);
  CHECK(b.last_update().witnesses_checked == b.frontier_nodes().size());
  // A promise far from every frontier node skips them all; no promise skips none.
  b.expect_changes_within({-100.0, -100.0}, {-99.0, -99.0});
  b.update(belief, {}, robot);
  CHECK(b.last_update().witnesses_checked == 0);
  CHECK(b.last_update().frontiers_skipped == b.frontier_nodes().size());
  b.update(belief, {}, robot);
  CHECK(b.last_update().frontiers_skipped == 0);
}
