#include <catch2/catch.hpp>

#include <limits>
#include <random>

#include "pegnav/core/random.hpp"
#include "pegnav/roadmap/planning.hpp"

using namespace pegnav;

namespace {

Roadmap random_graph(std::uint64_t seed, int n, double edge_probability) {
  std::mt19937_64 rng(seed);
  Roadmap g;
  for (int i = 0; i < n; ++i)
    add_node(g, {uniform_real(rng, 0.0, 10.0), uniform_real(rng, 0.0, 10.0)});
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (bernoulli(rng, edge_probability)) connect(g, i, j);
  return g;
}

/// Floyd-Warshall all-pairs distances (the brute-force reference).
std::vector<std::vector<double>> floyd_warshall(const Roadmap& g) {
  const auto n = boost::num_vertices(g);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (std::size_t i = 0; i < n; ++i) d[i][i] = 0.0;
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    const auto a = boost::source(*e, g), b = boost::target(*e, g);
    d[a][b] = d[b][a] = std::min(d[a][b], g[*e].length);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  return d;
}

}  // namespace

TEST_CASE("A* equals Floyd-Warshall on small random graphs", "[roadmap][planning]") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int n = 6 + static_cast<int>(seed % 5) * 4;
    const Roadmap g = random_graph(seed, n, seed % 3 == 0 ? 0.08 : 0.25);
    const auto d = floyd_warshall(g);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        INFO("seed " << seed << " " << a << " -> " << b);
        const auto p = astar(g, a, b);
        if (std::isinf(d[a][b])) {
          CHECK_FALSE(p);
          continue;
        }
        REQUIRE(p);
        CHECK(p->front() == static_cast<RoadmapVertex>(a));
        CHECK(p->back() == static_cast<RoadmapVertex>(b));
        for (std::size_t i = 1; i < p->size(); ++i)
          CHECK(boost::edge((*p)[i - 1], (*p)[i], g).second);
        CHECK(path_length(g, *p) == Approx(d[a][b]).epsilon(1e-9));
      }
  }
}

TEST_CASE("A* refuses vertices outside the graph", "[roadmap][planning]") {
  Roadmap g;
  add_node(g, {0, 0});
  add_node(g, {1, 0});
  connect(g, 0, 1);
  CHECK_FALSE(astar(g, 0, 5));
  CHECK_FALSE(astar(g, no_vertex, 0));
  CHECK(astar(g, 1, 1) == std::vector<RoadmapVertex>{1});
  CHECK(astar(g, 0, 1) == std::vector<RoadmapVertex>{0, 1});
  CHECK_FALSE(astar(Roadmap{}, 0, 0));
}

TEST_CASE("subgoals cut the path at the replan distance", "[roadmap][planning]") {
  Roadmap g;
  for (int i = 0; i < 5; ++i) add_node(g, {2.0 * i, 0.0});
  const std::vector<RoadmapVertex> path{0, 1, 2, 3, 4};
  for (int i = 0; i + 1 < 5; ++i) connect(g, i, i + 1);
  CHECK(path_length(g, path) == Approx(8.0));

  auto s = subgoals(g, path, 5.0);
  REQUIRE(s.size() == 4);
  CHECK(s[0] == Point2{0, 0});
  CHECK(s[2] == Point2{4, 0});
  CHECK(s[3].x == Approx(5.0));               // interpolated on the third edge
  CHECK(subgoals(g, path, 4.0).size() == 3);  // exactly on a vertex: no extra point
  CHECK(subgoals(g, path, 100.0).size() == 5);
  CHECK(subgoals(g, path, 0.0).size() == 1);
  CHECK(subgoals(g, {}, 3.0).empty());
}

TEST_CASE("nearest_vertex", "[roadmap][planning]") {
  Roadmap g;
  CHECK(nearest_vertex(g, {0, 0}) == no_vertex);
  add_node(g, {0, 0});
  add_node(g, {5, 5});
  add_node(g, {2, 1});
  CHECK(nearest_vertex(g, {1.6, 0.9}) == 2);
  CHECK(nearest_vertex(g, {9, 9}) == 1);
}

TEST_CASE("mark_connected marks the component of a vertex", "[roadmap][planning]") {
  Roadmap g;
  for (int i = 0; i < 6; ++i) add_node(g, {1.0 * i, 0.0});
  connect(g, 0, 1);
  connect(g, 1, 2);
  connect(g, 3, 4);  // 5 is isolated
  std::vector<char> in;
  mark_connected(g, 1, in);
  CHECK(in == std::vector<char>{1, 1, 1, 0, 0, 0});
  mark_connected(g, 4, in);
  CHECK(in == std::vector<char>{0, 0, 0, 1, 1, 0});
  mark_connected(g, 5, in);
  CHECK(in == std::vector<char>{0, 0, 0, 0, 0, 1});
  mark_connected(g, no_vertex, in);
  CHECK(in == std::vector<char>(6, 0));
}

TEST_CASE("nearest_segment picks the segment of a path closest to a point",
          "[roadmap][planning]") {
  Roadmap g;
  add_node(g, {0, 0});
  add_node(g, {0, 2});
  add_node(g, {2, 2});
  add_node(g, {2, 0});
  const std::vector<RoadmapVertex> path{0, 1, 2, 3};
  CHECK(nearest_segment(g, path, {-0.5, 1.0}) == 1);
  CHECK(nearest_segment(g, path, {1.0, 2.3}) == 2);
  CHECK(nearest_segment(g, path, {2.4, 0.5}) == 3);
  CHECK(nearest_segment(g, path, {1.0, 1.0}) == 1);  // equidistant from all: the first
  CHECK(nearest_segment(g, std::vector<RoadmapVertex>{2}, {0, 0}) == 0);
  CHECK(nearest_segment(g, {}, {0, 0}) == 0);
}

TEST_CASE("RoadmapComponents kept up to date equal a traversal after every change",
          "[roadmap][planning]") {
  // A roadmap that grows by vertices and edges, now and then loses an edge (reported through
  // invalidate, as the planner does) or is cleared for a new episode.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    std::mt19937_64 rng(seed);
    Roadmap g;
    RoadmapComponents comps;
    std::vector<char> reach;
    std::size_t incremental = 0;
    for (int round = 0; round < 300; ++round) {
      const double r = uniform01(rng);
      const auto n = boost::num_vertices(g);
      if (r < 0.3 || n < 2) {
        add_node(g, {uniform_real(rng, 0.0, 10.0), uniform_real(rng, 0.0, 10.0)});
      } else if (r < 0.85) {
        const auto a = uniform_index(rng, n), b = uniform_index(rng, n);
        if (a != b && !boost::edge(a, b, g).second) connect(g, a, b);
      } else if (r < 0.97) {
        if (boost::num_edges(g) > 0) {
          auto e = boost::edges(g).first;
          std::advance(e, static_cast<long>(uniform_index(rng, boost::num_edges(g))));
          boost::remove_edge(*e, g);
          comps.invalidate();
        }
      } else {
        g.clear();
      }
      comps.update(g);
      incremental += r < 0.85 && n >= 2;
      const auto m = boost::num_vertices(g);
      for (int probe = 0; probe < 5 && m > 0; ++probe) {
        const RoadmapVertex from = uniform_index(rng, m);
        mark_connected(g, from, reach);
        for (RoadmapVertex v = 0; v < m; ++v) REQUIRE(comps.connected(from, v) == (reach[v] != 0));
      }
      CHECK_FALSE(comps.connected(0, m));  // outside the graph
    }
    CHECK(incremental > 100);
  }
}

TEST_CASE("A* gives the same path when called again and after other searches",
          "[roadmap][planning]") {
  // The per-thread workspace must leave nothing behind: repeated and interleaved searches on
  // graphs of different sizes agree with the first answer.
  const Roadmap big = random_graph(7, 60, 0.08), small = random_graph(8, 15, 0.3);
  std::vector<std::optional<std::vector<RoadmapVertex>>> first;
  for (RoadmapVertex t = 0; t < 60; ++t) first.push_back(astar(big, 0, t));
  for (int round = 0; round < 3; ++round)
    for (RoadmapVertex t = 0; t < 60; ++t) {
      (void)astar(small, t % 15, (t * 7) % 15);
      REQUIRE(astar(big, 0, t) == first[t]);
    }
}

TEST_CASE("D* Lite kept across changes gives A*'s path lengths", "[roadmap][planning]") {
  // A roadmap that grows by vertices and edges and loses reported edges, a start that moves and
  // a target that changes now and then: every answer has A*'s length (or both have none), runs
  // along edges of the graph, and a repeated call expands nothing.
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    INFO("seed " << seed);
    std::mt19937_64 rng(seed);
    Roadmap g = random_graph(seed + 100, 30, 0.12);
    DStarLite search;
    RoadmapVertex from = 0, to = 1;
    std::size_t repaired = 0, found = 0;
    for (int round = 0; round < 400; ++round) {
      const double r = uniform01(rng);
      const auto n = boost::num_vertices(g);
      if (r < 0.2) {
        const auto v = add_node(g, {uniform_real(rng, 0.0, 10.0), uniform_real(rng, 0.0, 10.0)});
        for (int k = 0; k < 3; ++k) connect(g, v, uniform_index(rng, n));
      } else if (r < 0.45) {
        connect(g, uniform_index(rng, n), uniform_index(rng, n));
      } else if (r < 0.6 && boost::num_edges(g) > 0) {
        auto e = boost::edges(g).first;
        std::advance(e, static_cast<long>(uniform_index(rng, boost::num_edges(g))));
        const auto a = boost::source(*e, g), b = boost::target(*e, g);
        const double length = g[*e].length;
        boost::remove_edge(a, b, g);
        search.edge_removed(g, a, b, length);
      } else if (r < 0.8) {
        from = uniform_index(rng, boost::num_vertices(g));
      } else if (r < 0.85) {
        to = uniform_index(rng, boost::num_vertices(g));
      }
      const auto want = astar(g, from, to);
      const auto got = search.path(g, from, to);
      REQUIRE(got.has_value() == want.has_value());
      if (!got) continue;
      ++found;
      REQUIRE(got->front() == from);
      REQUIRE(got->back() == to);
      for (std::size_t i = 1; i < got->size(); ++i)
        REQUIRE(boost::edge((*got)[i - 1], (*got)[i], g).second);
      REQUIRE(path_length(g, *got) == Approx(path_length(g, *want)).epsilon(1e-9));
      repaired += search.last_expanded() < boost::num_vertices(g) / 4;
      REQUIRE(search.path(g, from, to) == got);  // nothing changed: the same path, no work
      CHECK(search.last_expanded() == 0);
    }
    CHECK(found > 100);
    CHECK(repaired > 50);  // most calls repair rather than search the graph again
  }
}

TEST_CASE("D* Lite starts afresh on another graph or when it cannot follow a change",
          "[roadmap][planning]") {
  Roadmap a = random_graph(11, 40, 0.15), b = random_graph(12, 40, 0.15);
  DStarLite search;
  REQUIRE(search.path(a, 0, 5) == astar(a, 0, 5));
  CHECK(search.path(b, 0, 5).has_value() == astar(b, 0, 5).has_value());
  // An edge removed without telling it: the edge list no longer extends the one it saw.
  auto e = boost::edges(b).first;
  boost::remove_edge(*e, b);
  const auto want = astar(b, 0, 5);
  const auto got = search.path(b, 0, 5);
  REQUIRE(got.has_value() == want.has_value());
  if (got) CHECK(path_length(b, *got) == Approx(path_length(b, *want)));
  CHECK_FALSE(search.path(b, 0, 40));  // outside the graph
  CHECK(search.path(b, 3, 3) == std::vector<RoadmapVertex>{3});
  b.clear();
  CHECK_FALSE(search.path(b, 0, 1));
}
