// Geodesic distances, shortest paths and goal sampling on hand-computed cases.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "pegnav/world/geodesic.hpp"
#include "test_util.hpp"

using namespace pegnav;
using namespace pegnav::test;

namespace {

const float inf = std::numeric_limits<float>::infinity();

/// Every segment of `path` stays in free cells (sampled every 1/20 cell).
bool path_is_free(const OccupancyGrid& g, const std::vector<Point2>& path) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = distance(path[i - 1], path[i]);
    const int n = std::max(1, static_cast<int>(len / g.resolution() * 20));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (g.at(path[i - 1] + t * (path[i] - path[i - 1])) != Cell::free) return false;
    }
  }
  return true;
}

double length(const std::vector<Point2>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += distance(path[i - 1], path[i]);
  return l;
}

}  // namespace

TEST_CASE("a straight corridor gives exact distances", "[world][geodesic]") {
  // 1 cell high, 20 cells long, walls all around.
  const auto g = ascii_grid({"######################", "#....................#",
                             "######################"},
                            0.5);
  const Point2 a = g.center({1, 1});
  const auto f = geodesic_field(g, a);
  REQUIRE(f.width == 22);
  REQUIRE(f.height == 3);
  for (int x = 1; x <= 20; ++x) CHECK(f.at({x, 1}) == Approx(0.5 * (x - 1)));
  CHECK(f.at({0, 1}) == inf);     // wall
  CHECK(f.at({5, 0}) == inf);     // wall
  CHECK(f.at({-1, 1}) == inf);    // outside
  CHECK(f.at({25, 1}) == inf);    // outside
  CHECK_FALSE(f.reachable({0, 1}));
  const Point2 b = g.center({20, 1});
  CHECK(shortest_path_length(g, a, b).value() == Approx(9.5));
  const auto path = shortest_path(g, a, b);
  REQUIRE(path.size() == 2);  // one straight segment after string pulling
  CHECK(path.front() == a);
  CHECK(path.back() == b);
  // Off-centre endpoints: the source cell holds the distance to its centre.
  const auto f2 = geodesic_field(g, {0.6, 0.75});
  CHECK(f2.at({1, 1}) == Approx(0.15).margin(1e-6));
  CHECK(shortest_path_length(g, {0.6, 0.75}, {10.4, 0.75}).value() == Approx(9.8));
}

TEST_CASE("an open field is within the 16-neighbourhood bound", "[world][geodesic]") {
  const OccupancyGrid g(41, 41, 1.0, {}, Cell::free);
  const Point2 s = g.center({0, 0});
  const auto f = geodesic_field(g, s);
  // Exact along the 16 move directions.
  CHECK(f.at({7, 0}) == Approx(7.0));
  CHECK(f.at({5, 5}) == Approx(5 * std::sqrt(2.0)));
  CHECK(f.at({6, 3}) == Approx(3 * std::sqrt(5.0)));
  // In between: 1 + sqrt 5 for (3, 1), whose Euclidean distance is sqrt 10.
  CHECK(f.at({3, 1}) == Approx(1 + std::sqrt(5.0)));
  double worst = 0;
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      if (x == 0 && y == 0) continue;
      const double e = std::hypot(x, y);
      const double d = f.at({x, y});
      CHECK(d >= e - 1e-4);
      worst = std::max(worst, d / e - 1);
    }
  // 1 / cos(atan(1/2) / 2) - 1 = 2.75 %: the widest angle between two move directions.
  CHECK(worst <= 0.0279);
  CHECK(worst > 0.02);
  // The path length itself is exact in an open field (a single segment).
  CHECK(shortest_path_length(g, s, g.center({40, 13})).value() == Approx(std::hypot(40, 13)));
}

TEST_CASE("an L-shaped corridor goes around the wall corner", "[world][geodesic]") {
  // A 1-cell corridor: right along the bottom, then up. The centre path is the only one.
  const auto g = ascii_grid({"###########", "#########.#", "#########.#", "#########.#",
                             "#.........#", "###########"},
                            1.0);
  const Point2 a = g.center({1, 1}), b = g.center({9, 4});
  const auto f = geodesic_field(g, a);
  CHECK(f.at({9, 1}) == Approx(8.0));
  CHECK(f.at({9, 4}) == Approx(11.0));  // no diagonal cuts the corner
  CHECK(f.at({8, 2}) == inf);
  const auto path = shortest_path(g, a, b);
  REQUIRE(path.size() == 3);
  CHECK(path[1] == g.center({9, 1}));
  CHECK(shortest_path_length(g, a, b).value() == Approx(11.0));

  SECTION("a wide L: distances around the corner of a wall block") {
    // 30 x 30 free field with a wall block x in [10, 20), y in [0, 20): going from (5, 5)
    // to (25, 5) (cell centres) must pass over the block. The exact geodesic touches the block
    // corners (10, 20) and (20, 20); a path through cell centres bends at (9.5, 20.5) and
    // (20.5, 20.5) at best.
    OccupancyGrid w(30, 30, 1.0, {}, Cell::free);
    for (int y = 0; y < 20; ++y)
      for (int x = 10; x < 20; ++x) w.set({x, y}, Cell::occupied);
    const Point2 s = w.center({5, 5}), t = w.center({25, 5});
    const double exact = 2 * std::hypot(4.5, 14.5) + 10;
    const double centres = 2 * std::hypot(4.0, 15.0) + 11;
    const auto p = shortest_path(w, s, t);
    REQUIRE_FALSE(p.empty());
    CHECK(path_is_free(w, p));
    CHECK(length(p) >= exact);
    CHECK(length(p) <= centres + 0.6);
    const auto fw = geodesic_field(w, s);
    CHECK(fw.at({25, 5}) >= length(p) - 1e-4);
    CHECK(fw.at({25, 5}) <= 1.0279 * centres);
  }
}

TEST_CASE("disconnected rooms are unreachable", "[world][geodesic]") {
  const auto g = ascii_grid({"#########", "#...#...#", "#...#...#", "#########"}, 0.2);
  const Point2 a = g.center({1, 1}), b = g.center({6, 2});
  const auto f = geodesic_field(g, a);
  CHECK(f.reachable({3, 2}));
  CHECK_FALSE(f.reachable({5, 1}));
  CHECK_FALSE(f.reachable({7, 2}));
  CHECK_FALSE(shortest_path_length(g, a, b).has_value());
  CHECK(shortest_path(g, a, b).empty());
  // Endpoints in walls, unknown cells or outside the grid.
  CHECK_FALSE(shortest_path_length(g, a, g.center({4, 1})).has_value());
  CHECK_FALSE(shortest_path_length(g, {-1, -1}, a).has_value());
  const auto none = geodesic_field(g, g.center({4, 1}));
  for (float d : none.metres) CHECK(d == inf);
  // Non-finite or far-off points are simply not in free space.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(shortest_path_length(g, {nan, 0.3}, a).has_value());
  CHECK_FALSE(shortest_path_length(g, a, {1e300, -1e300}).has_value());
  CHECK_FALSE(geodesic_field(g, {nan, nan}).reachable({1, 1}));
  CHECK(sample_goal(g, {1e300, 0.0}, 1).error().code == Errc::unreachable);
  // Same point: zero length, two identical waypoints.
  CHECK(shortest_path_length(g, a, a).value() == 0.0);
  CHECK(shortest_path(g, a, a).size() == 2);
}

TEST_CASE("unknown cells are not traversable", "[world][geodesic]") {
  const auto g = ascii_grid({"#######", "#..?..#", "#######"}, 1.0);
  CHECK_FALSE(shortest_path_length(g, g.center({1, 1}), g.center({5, 1})).has_value());
}

TEST_CASE("clearance closes a one-cell gap", "[world][geodesic]") {
  // Two rooms joined by a 1-cell door in the middle wall, and a long detour below.
  const auto g = ascii_grid({"###########",  //
                             "#....#....#",  //
                             "#....#....#",  //
                             "#.........#",  //
                             "#....#....#",  //
                             "#....#....#",  //
                             "#####.#####",  //
                             "#.........#",  //
                             "###########"},
                            1.0);
  const Point2 a = g.center({2, 4}), b = g.center({8, 4});  // rows: y = 8 - row
  // Through the upper door: the exact point geodesic bends at the door's lower corners
  // (2 * hypot(2.5, 0.5) + 1 = 6.10); through cell centres it is a little longer.
  const double direct = *shortest_path_length(g, a, b);
  CHECK(direct >= 2 * std::hypot(2.5, 0.5) + 1);
  CHECK(direct <= 6.4);
  // The door cell (5, 5) is 0.5 m from the walls beside it: blocked above 0.5 m clearance.
  const auto pass = passable_cells(g, 0.4);
  CHECK(pass[g.index({5, 5})] == 1);
  const auto blocked = passable_cells(g, 0.6);
  CHECK(blocked[g.index({5, 5})] == 0);
  CHECK(blocked[g.index({2, 5})] == 1);  // 1.5 m from every wall
  CHECK(blocked[g.index({1, 5})] == 0);  // 0.5 m from the outer wall
  CHECK_FALSE(shortest_path_length(g, a, b, 0.6).has_value());
  CHECK(geodesic_field(g, a, 0.6).at({8, 4}) == inf);
  // Clearance larger than the room: nothing is passable, not even the start.
  CHECK_FALSE(shortest_path_length(g, a, a, 5.0).has_value());
  // The grid border counts as a wall.
  const OccupancyGrid open(5, 5, 1.0, {}, Cell::free);
  const auto edge = passable_cells(open, 0.6);
  CHECK(edge[open.index({0, 2})] == 0);
  CHECK(edge[open.index({1, 2})] == 1);
}

TEST_CASE("shortest paths are collision-free polylines from a to b", "[world][geodesic]") {
  const auto g = ascii_grid({"##############",  //
                             "#............#",  //
                             "#.#########..#",  //
                             "#.#.......#..#",  //
                             "#.#.#####.#..#",  //
                             "#...#...#....#",  //
                             "#####.#.######",  //
                             "#.....#......#",  //
                             "##############"},
                            0.5);
  const Point2 a{0.7, 0.7}, b{6.4, 0.8};
  const auto p = shortest_path(g, a, b);
  REQUIRE(p.size() >= 3);
  CHECK(p.front() == a);
  CHECK(p.back() == b);
  CHECK(path_is_free(g, p));
  CHECK(*shortest_path_length(g, a, b) == Approx(length(p)));
  // String pulling never lengthens the search's path: the field bounds it from above, up to
  // the off-centre goal within its cell.
  const auto f = geodesic_field(g, a);
  CHECK(length(p) <= f.at(g.to_cell(b)) + distance(b, g.center(g.to_cell(b))) + 1e-4);
  // Symmetry.
  CHECK(*shortest_path_length(g, b, a) == Approx(length(p)).epsilon(0.02));
}

TEST_CASE("goal sampling is seeded and respects the distance fraction", "[world][geodesic]") {
  // A winding map with an unreachable room on the right.
  const auto g = ascii_grid({"####################",  //
                             "#.......#......#...#",  //
                             "#.#####.#.####.#...#",  //
                             "#.#...#...#....#...#",  //
                             "#.#.#.#####.####...#",  //
                             "#...#.......#..#...#",  //
                             "####################"},
                            0.2);
  const Point2 start = g.center({1, 1});
  const auto f = geodesic_field(g, start);
  float longest = 0;
  for (float d : f.metres)
    if (d < inf) longest = std::max(longest, d);
  std::set<std::pair<double, double>> seen;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    auto goal = sample_goal(g, start, seed);
    REQUIRE(goal);
    const auto c = g.to_cell(*goal);
    CHECK(*goal == g.center(c));
    CHECK(f.reachable(c));
    CHECK(f.at(c) >= 0.6 * longest - 1e-6);
    CHECK(c.x < 15);  // never in the sealed room
    auto again = sample_goal(g, start, seed);
    REQUIRE(again);
    CHECK(*again == *goal);
    seen.insert({goal->x, goal->y});
  }
  CHECK(seen.size() >= 5);  // the seed matters
  // fraction 1: only the farthest cell(s).
  auto far = sample_goal(g, start, 7, 1.0);
  REQUIRE(far);
  CHECK(f.at(g.to_cell(*far)) == Approx(longest));
  // A fixed value guards the "same goal on every standard library" promise: mt19937_64 is
  // specified exactly and the index mapping is ours (std::uniform_int_distribution is not).
  auto fixed = sample_goal(g, start, 42);
  REQUIRE(fixed);
  CHECK(g.to_cell(*fixed) == CellIndex{13, 3});
}

TEST_CASE("goal sampling fails cleanly", "[world][geodesic]") {
  const auto g = ascii_grid({"#####", "#.#.#", "#####"}, 1.0);
  auto lone = sample_goal(g, g.center({1, 1}), 1);
  REQUIRE_FALSE(lone);
  CHECK(lone.error().code == Errc::unreachable);
  auto wall = sample_goal(g, g.center({2, 1}), 1);
  REQUIRE_FALSE(wall);
  CHECK(wall.error().code == Errc::unreachable);
  for (double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    auto r = sample_goal(g, g.center({1, 1}), 1, bad);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::invalid_input);
  }
}

TEST_CASE("distances scale with resolution and origin", "[world][geodesic]") {
  const OccupancyGrid g(10, 4, 0.05, {-3.0, 2.0}, Cell::free);
  const Point2 a = g.center({0, 1}), b = g.center({9, 1});
  CHECK(a.x == Approx(-2.975));
  CHECK(*shortest_path_length(g, a, b) == Approx(0.45));
  CHECK(geodesic_field(g, a).at({9, 1}) == Approx(0.45));
}

namespace {

/// A 120 x 90 grid at 0.2 m: walls with doors, scattered blocks, some unknown cells.
OccupancyGrid random_walls(std::mt19937_64& rng) {
  OccupancyGrid g(120, 90, 0.2, {1.0, -2.0}, Cell::free);
  std::uniform_int_distribution<int> x(0, 119), y(0, 89), len(5, 40), kind(0, 9);
  for (int k = 0; k < 14; ++k) {
    const int x0 = x(rng), y0 = y(rng), l = len(rng);
    const bool vertical = kind(rng) < 5;
    for (int i = 0; i < l; ++i)
      if (i % 13 < 10)  // a door every 13 cells
        g.set(vertical ? CellIndex{x0, y0 + i} : CellIndex{x0 + i, y0}, Cell::occupied);
  }
  for (int k = 0; k < 30; ++k) g.set({x(rng), y(rng)}, kind(rng) < 7 ? Cell::occupied : Cell::unknown);
  return g;
}

}  // namespace

TEST_CASE("GeodesicField::update gives the field a new computation gives, float for float",
          "[world][geodesic][incremental]") {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> x(0, 119), y(0, 89), size(0, 6), kind(0, 9);
  const Point2 source{12.3, 6.1};
  std::size_t repaired = 0, updates = 0, cells = 0;
  for (const double clearance : {0.0, 0.25, 0.5}) {
    for (int map = 0; map < 4; ++map) {
      OccupancyGrid g = random_walls(rng);
      for (int dy = -3; dy <= 3; ++dy)  // keep the source's surroundings free
        for (int dx = -3; dx <= 3; ++dx) g.set({56 + dx, 40 + dy}, Cell::free);
      GeodesicField f;
      f.compute(g, source, clearance);
      REQUIRE(f.field().metres == geodesic_field(g, source, clearance).metres);
      for (int step = 0; step < 40; ++step) {
        // A square of cells changes: blocked, opened or made unknown; now and then a long
        // wall (a corridor found closed) or its removal.
        const Cell to = kind(rng) < 5 ? Cell::occupied : kind(rng) < 8 ? Cell::free : Cell::unknown;
        const int x0 = x(rng), y0 = y(rng), s = size(rng);
        if (kind(rng) == 0) {
          for (int i = 0; i < 90; ++i) g.set({x0, i}, to);
        } else {
          for (int j = 0; j <= s; ++j)
            for (int i = 0; i <= s; ++i) g.set({x0 + i, y0 + j}, to);
        }
        for (int dy = -3; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) g.set({56 + dx, 40 + dy}, Cell::free);
        CAPTURE(clearance, map, step);
        REQUIRE(f.update(g));
        const DistanceField fresh = geodesic_field(g, source, clearance);
        REQUIRE(f.field().metres.size() == fresh.metres.size());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < fresh.metres.size(); ++i)
          differ += f.field().metres[i] != fresh.metres[i];
        CHECK(differ == 0);
        repaired += f.relabelled();
        cells += fresh.metres.size();
        ++updates;
      }
    }
  }
  // Small edits relabel a small part of the field on average.
  CHECK(repaired < cells / 4);
  INFO(repaired << " of " << cells << " cells relabelled over " << updates << " updates");
}

TEST_CASE("GeodesicField::update refuses what it cannot repair", "[world][geodesic][incremental]") {
  OccupancyGrid g(40, 30, 0.2, {}, Cell::free);
  GeodesicField f;
  CHECK_FALSE(f.update(g));  // nothing computed
  f.compute(g, {4.0, 3.0}, 0.25);
  CHECK(f.update(g));  // nothing changed
  CHECK(f.relabelled() == 0);
  OccupancyGrid other(41, 30, 0.2, {}, Cell::free);
  CHECK_FALSE(f.update(other));  // another geometry
  g.set(g.to_cell({4.0, 3.0}), Cell::occupied);
  const auto before = f.field().metres;
  CHECK_FALSE(f.update(g));  // the source's own cell is blocked now
  CHECK(f.field().metres == before);
  f.compute(g, {4.0, 3.0}, 0.25);  // all unreachable: not updatable
  CHECK_FALSE(f.update(g));
}
