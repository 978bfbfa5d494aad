// The dungeon_generator map source in-process (the conformance suite in modules/plugin/test
// loads the built shared object too).
#include <catch2/catch.hpp>

#include "dungeon_generator/dungeon_generator.hpp"
#include "pegnav/core/runtime.hpp"

using namespace pegnav;
using pegnav::map_sources::DungeonGenerator;

namespace {

ParamBlock block(std::initializer_list<std::pair<const char*, const char*>> values) {
  ParamBlock b;
  b.path = "navigator.map_source";
  b.plugin = "dungeon_generator";
  b.file = "nav.yaml";
  for (const auto& [k, v] : values) b.values[k] = ParamValue{v, "nav.yaml", 3};
  return b;
}

}  // namespace

TEST_CASE("dungeon_generator generates the level's map for the episode seed", "[mapgen][plugin]") {
  auto src = make_runtime<DungeonGenerator>(block({{"difficulty", "easy"}}));
  REQUIRE(src);
  EpisodeRequest req;
  req.seed = 12;
  auto s = (*src)->load(req);
  REQUIRE(s);
  CHECK(s->map_id == "generated:easy:12");
  auto direct = generate_dungeon(Difficulty::easy, 12);
  REQUIRE(direct);
  CHECK(s->ground_truth.cells() == direct->ground_truth.cells());
  CHECK(s->start == direct->start);
  CHECK(s->goals == direct->goals);
}

TEST_CASE("dungeon_generator honours --start / --goal and refuses them in rock",
          "[mapgen][plugin]") {
  auto src = make_runtime<DungeonGenerator>(block({}));
  REQUIRE(src);
  EpisodeRequest req;
  req.seed = 4;
  auto base = (*src)->load(req);
  REQUIRE(base);
  CHECK(base->map_id == "generated:complex:4");
  req.start = base->goals.front();
  req.goals = {base->start.position()};
  auto swapped = (*src)->load(req);
  REQUIRE(swapped);
  CHECK(swapped->start.position() == base->goals.front());
  CHECK(swapped->goals == std::vector<Point2>{base->start.position()});

  req.start = Point2{0.1, 0.1};  // the border is rock
  auto occ = (*src)->load(req);
  REQUIRE_FALSE(occ);
  CHECK(occ.error().code == Errc::start_occupied);
  req.start.reset();
  req.goals = {{0.1, 0.1}};
  auto bad_goal = (*src)->load(req);
  REQUIRE_FALSE(bad_goal);
  CHECK(bad_goal.error().code == Errc::invalid_input);
}

TEST_CASE("dungeon_generator parameters are checked at configure time", "[mapgen][plugin]") {
  auto small = make_runtime<DungeonGenerator>(block({{"width", "100"}}));
  REQUIRE_FALSE(small);
  CHECK_THAT(small.error().message, Catch::Contains("nav.yaml") && Catch::Contains("width"));
  auto level = make_runtime<DungeonGenerator>(block({{"difficulty", "hard"}}));
  REQUIRE_FALSE(level);
  CHECK_THAT(level.error().message, Catch::Contains("nav.yaml:3") && Catch::Contains("hard"));
  auto sized = make_runtime<DungeonGenerator>(
      block({{"width", "320"}, {"height", "256"}, {"resolution", "0.1"}}));
  REQUIRE(sized);
  auto s = (*sized)->load(EpisodeRequest{});
  REQUIRE(s);
  CHECK(s->ground_truth.width() == 320);
  CHECK(s->ground_truth.resolution() == 0.1);
  CHECK(s->ground_truth.at(s->start.position()) == Cell::free);
}
