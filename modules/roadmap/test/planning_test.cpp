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
