#include <catch2/catch.hpp>

#include <algorithm>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/mapgen/stats.hpp"
#include "pegnav/world/geodesic.hpp"

using namespace pegnav;

namespace {

constexpr Difficulty levels[] = {Difficulty::easy, Difficulty::medium, Difficulty::complex};

double free_fraction(const OccupancyGrid& g) {
  const auto n = std::count(g.cells().begin(), g.cells().end(), Cell::free);
  return static_cast<double>(n) / static_cast<double>(g.cells().size());
}

/// Every cell of the 16 x 16 block centred on p (a cell corner) is free.
bool block_free(const OccupancyGrid& g, Point2 p) {
  const int cx = static_cast<int>(std::lround(p.x / g.resolution()));
  const int cy = static_cast<int>(std::lround(p.y / g.resolution()));
  for (int y = cy - 8; y < cy + 8; ++y)
    for (int x = cx - 8; x < cx + 8; ++x)
      if (g.at(CellIndex{x, y}) != Cell::free) return false;
  return true;
}

}  // namespace

TEST_CASE("difficulty parses the three level names and refuses others", "[mapgen]") {
  for (auto d : levels) {
    auto r = parse_difficulty(to_string(d));
    REQUIRE(r);
    CHECK(*r == d);
  }
  auto bad = parse_difficulty("hard");
  REQUIRE_FALSE(bad);
  CHECK(bad.error().code == Errc::invalid_input);
  CHECK_THAT(bad.error().message, Catch::Contains("'hard'") && Catch::Contains("easy"));
}

TEST_CASE("the same seed gives the same map, other seeds other maps", "[mapgen]") {
  for (auto d : levels) {
    INFO(to_string(d));
    auto a = generate_dungeon(d, 42);
    auto b = generate_dungeon(d, 42);
    auto c = generate_dungeon(d, 43);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(c);
    CHECK(a->ground_truth.cells() == b->ground_truth.cells());
    CHECK(a->start == b->start);
    CHECK(a->goals == b->goals);
    CHECK(a->ground_truth.cells() != c->ground_truth.cells());
    CHECK(a->map_id == "generated:" + std::string(to_string(d)) + ":42");
    CHECK(a->ground_truth.width() == 640);
    CHECK(a->ground_truth.height() == 480);
    CHECK(a->ground_truth.resolution() == 0.2);
  }
  // The levels do not share their layouts for one seed.
  CHECK(generate_dungeon(Difficulty::easy, 5)->ground_truth.cells() !=
        generate_dungeon(Difficulty::complex, 5)->ground_truth.cells());
}

TEST_CASE("start and goal are free, their blocks too, and the goal is reachable by a robot",
          "[mapgen]") {
  for (auto d : levels) {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      INFO(to_string(d) << " seed " << seed);
      auto s = generate_dungeon(d, seed);
      REQUIRE(s);
      REQUIRE(s->goals.size() == 1);
      const Point2 start = s->start.position(), goal = s->goals.front();
      CHECK(block_free(s->ground_truth, start));
      CHECK(block_free(s->ground_truth, goal));
      CHECK(std::max(std::abs(start.x - goal.x), std::abs(start.y - goal.y)) >= 16 * 0.2);
      CHECK(shortest_path_length(s->ground_truth, start, goal, 0.25).has_value());
    }
  }
}

TEST_CASE("free fraction lies in a plausible band per level and grows with difficulty",
          "[mapgen]") {
  // Dataset per-map ranges 0.108-0.292 / 0.157-0.268 / 0.196-0.336 and means 0.161 / 0.209 /
  // 0.264 (docs/mapgen.md); per-map bands a little wider than the ranges, means within 15 %.
  const std::pair<double, double> band[] = {{0.09, 0.31}, {0.13, 0.32}, {0.17, 0.36}};
  const double dataset_mean[] = {0.161, 0.209, 0.264};
  double mean[3] = {0, 0, 0};
  constexpr int n = 20;
  for (int l = 0; l < 3; ++l) {
    for (std::uint64_t seed = 100; seed < 100 + n; ++seed) {
      auto s = generate_dungeon(levels[l], seed);
      REQUIRE(s);
      const double f = free_fraction(s->ground_truth);
      INFO(to_string(levels[l]) << " seed " << seed << " free " << f);
      CHECK(f >= band[l].first);
      CHECK(f <= band[l].second);
      mean[l] += f / n;
    }
  }
  for (int l = 0; l < 3; ++l) CHECK(mean[l] == Approx(dataset_mean[l]).epsilon(0.15));
  CHECK(mean[0] < mean[1]);
  CHECK(mean[1] < mean[2]);
}

TEST_CASE("the border stays rock and other sizes work", "[mapgen]") {
  GeneratorParams p;
  p.width = 320;
  p.height = 256;
  auto s = generate_dungeon(Difficulty::medium, 3, p);
  REQUIRE(s);
  const auto& g = s->ground_truth;
  CHECK(g.width() == 320);
  CHECK(g.height() == 256);
  for (int x = 0; x < g.width(); ++x)
    for (int y : {0, 31, g.height() - 32, g.height() - 1})
      CHECK(g.at(CellIndex{x, y}) == Cell::occupied);
  CHECK(g.at(s->start.position()) == Cell::free);
}

TEST_CASE("bad generator parameters are refused with the field named", "[mapgen]") {
  GeneratorParams p;
  p.width = 100;
  auto r = generate_dungeon(Difficulty::easy, 1, p);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_input);
  CHECK_THAT(r.error().message, Catch::Contains("width") && Catch::Contains("100"));
  GeneratorParams q;
  q.complex.room_max = 2;
  auto r2 = generate_dungeon(Difficulty::complex, 1, q);
  REQUIRE_FALSE(r2);
  CHECK_THAT(r2.error().message, Catch::Contains("complex.room_max"));
  GeneratorParams z;
  z.resolution = 0.0;
  CHECK_FALSE(z.validate());
}

TEST_CASE("tunnel networks: targets in a cycle, long legs, junctions and dead ends",
          "[mapgen]") {
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    INFO("seed " << seed);
    auto s = generate_tunnel(seed, {}, 3);
    REQUIRE(s);
    REQUIRE(s->goals.size() == 3);
    CHECK(s->map_id == "generated:tunnel:" + std::to_string(seed));
    // Legs 1 -> 2 -> 3 -> 1: the last goal is the start, every leg is long.
    CHECK(s->goals.back().x == s->start.x);
    CHECK(s->goals.back().y == s->start.y);
    Point2 from = s->start.position();
    for (const auto& g : s->goals) {
      CHECK(block_free(s->ground_truth, g));
      const auto leg = shortest_path_length(s->ground_truth, from, g);
      REQUIRE(leg);
      CHECK(*leg > 60.0);
      from = g;
    }
    // Junctions (a free tile with free tiles on 3 sides) and dead ends (1 side), on the 16-cell
    // tiles the generator carves.
    const auto& g = s->ground_truth;
    const int tile = GeneratorParams{}.tile;
    auto free_tile = [&](int tx, int ty) {
      return tx >= 0 && ty >= 0 && (tx + 1) * tile <= g.width() && (ty + 1) * tile <= g.height() &&
             g.at(CellIndex{tx * tile, ty * tile}) == Cell::free;
    };
    int junctions = 0, dead_ends = 0;
    // The lattice's corridor squares (2 x 2 tiles, 4 tiles apart from the 2-tile margin): how
    // many of a square's four sides are open.
    for (int ty = 2; ty + 2 <= g.height() / tile; ty += 4)
      for (int tx = 2; tx + 2 <= g.width() / tile; tx += 4) {
        if (!free_tile(tx, ty)) continue;
        const int open = free_tile(tx + 2, ty) + free_tile(tx - 1, ty) + free_tile(tx, ty + 2) +
                         free_tile(tx, ty - 1);
        junctions += open >= 3;
        dead_ends += open == 1;
      }
    CHECK(junctions >= 1);
    CHECK(dead_ends >= 3);  // the side galleries' ends, beyond the targets
    auto again = generate_tunnel(seed, {}, 3);
    REQUIRE(again);
    CHECK(again->ground_truth.cells() == s->ground_truth.cells());
  }
  CHECK_FALSE(generate_tunnel(0, {}, 1));
  CHECK_FALSE(generate_tunnel(0, {}, 17));
}

TEST_CASE("maps are pinned: the same bytes on every standard library", "[mapgen]") {
  // FNV-1a over the cells, the start and the goal. mt19937_64's output is fixed by the
  // standard and the uniform mappings are ours, so these values may only change together with
  // a deliberate change of the generator (then docs/mapgen.md's table must be measured again).
  auto fingerprint = [](const Scenario& s) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](std::uint64_t v) {
      for (int i = 0; i < 8; ++i) {
        h ^= (v >> (8 * i)) & 0xffu;
        h *= 1099511628211ull;
      }
    };
    for (const Cell c : s.ground_truth.cells()) mix(static_cast<std::uint64_t>(c));
    for (double v : {s.start.x, s.start.y, s.goals.front().x, s.goals.front().y})
      mix(static_cast<std::uint64_t>(std::llround(v * 1000.0)));
    return h;
  };
  CHECK(fingerprint(*generate_dungeon(Difficulty::easy, 0)) == 0xe0872227b4e92893ull);
  CHECK(fingerprint(*generate_dungeon(Difficulty::medium, 1)) == 0xb6fac18607dd4f85ull);
  CHECK(fingerprint(*generate_dungeon(Difficulty::complex, 7)) == 0x448e3f8cc266a139ull);
}

TEST_CASE("the dead-end knobs move the dead-end count the documented way", "[mapgen]") {
  auto mean_dead_ends = [](Difficulty d, const GeneratorParams& p) {
    double sum = 0.0;
    constexpr int n = 12;
    for (std::uint64_t seed = 0; seed < n; ++seed) {
      auto s = generate_dungeon(d, seed, p);
      REQUIRE(s);
      CHECK(shortest_path_length(s->ground_truth, s->start.position(), s->goals.front(), 0.25));
      sum += count_dead_ends(s->ground_truth, s->start.position());
    }
    return sum / n;
  };
  GeneratorParams stubs;
  stubs.easy.stub_probability = 1.0;
  CHECK(mean_dead_ends(Difficulty::easy, stubs) > mean_dead_ends(Difficulty::easy, {}) + 0.5);
  GeneratorParams leaves, no_leaves;
  leaves.complex.leaf_link_probability = 1.0;
  no_leaves.complex.leaf_link_probability = 0.0;
  CHECK(mean_dead_ends(Difficulty::complex, leaves) <
        mean_dead_ends(Difficulty::complex, no_leaves));
}
