// The dungeon_png and ros_map map sources, in-process through make_runtime (the same adapter
// the dlopen factory uses).
#include <catch2/catch.hpp>

#include "dungeon_png/dungeon_png.hpp"
#include "pegnav/core/runtime.hpp"
#include "pegnav/world/geodesic.hpp"
#include "ros_map/ros_map.hpp"
#include "test_util.hpp"

using namespace pegnav;
using namespace pegnav::test;
using Catch::Matchers::Contains;

namespace {

ParamBlock block(std::map<std::string, std::string> values) {
  ParamBlock b;
  b.path = "map_source";
  b.file = "test.yaml";
  b.line = 3;
  int line = 4;
  for (auto& [k, v] : values) b.values[k] = ParamValue{v, "test.yaml", line++};
  return b;
}

template <class T>
std::unique_ptr<MapSourceInterface> make(std::map<std::string, std::string> values) {
  auto r = make_runtime<T>(block(std::move(values)));
  REQUIRE(r);
  return std::move(r.value());
}

/// 48 x 32 px: walls around, a wall splitting it except for a gap at the top, a start block
/// in the left half; optionally a target block in the right half.
void write_map(const std::filesystem::path& f, bool start, bool target) {
  Raster r(48, 32, 127, 127, 127);
  r.fill(1, 1, 46, 30, 195, 195, 194);
  r.fill(24, 6, 1, 25, 127, 127, 127);
  if (start) r.fill(4, 12, 16, 16, 255, 216, 0);
  if (target) r.fill(28, 12, 16, 16, 238, 22, 31);
  write_raw_png(f, r.width, r.height, 4, r.rgba());
}

}  // namespace

TEST_CASE("dungeon_png loads a target map", "[world][plugins]") {
  STATIC_REQUIRE(MapSource<map_sources::DungeonPng>);
  TempDir dir;
  write_map(dir / "t.png", true, true);
  auto m = make<map_sources::DungeonPng>({{"file", (dir / "t.png").string()}});
  auto s = m->load(EpisodeRequest{});
  REQUIRE(s);
  CHECK(s->map_id == (dir / "t.png").string());
  CHECK(s->start.x == Approx(12 * 0.2));
  CHECK(s->start.y == Approx(12 * 0.2));
  REQUIRE(s->goals.size() == 1);
  CHECK(s->goals[0].x == Approx(36 * 0.2));
  // The request wins over the image.
  EpisodeRequest r;
  r.start = Point2{1.0, 1.0};
  r.goals = {{8.0, 2.0}, {5.0, 5.0}};
  auto o = m->load(r);
  REQUIRE(o);
  CHECK(o->start.position() == Point2{1.0, 1.0});
  CHECK(o->goals == r.goals);
}

TEST_CASE("dungeon_png samples a seeded goal when the map has no target", "[world][plugins]") {
  TempDir dir;
  write_map(dir / "n.png", true, false);
  auto m = make<map_sources::DungeonPng>({{"goal_fraction", "0.8"}});
  EpisodeRequest r;
  r.map_path = (dir / "n.png").string();  // --map, with no `file` param
  r.seed = 11;
  auto a = m->load(r);
  REQUIRE(a);
  auto b = m->load(r);
  REQUIRE(b);
  REQUIRE(a->goals.size() == 1);
  CHECK(a->goals == b->goals);
  const auto f = geodesic_field(a->ground_truth, a->start.position());
  float longest = 0;
  for (float d : f.metres)
    if (d < std::numeric_limits<float>::infinity()) longest = std::max(longest, d);
  CHECK(f.at(a->ground_truth.to_cell(a->goals[0])) >= 0.8 * longest - 1e-6);
  CHECK(a->goals[0].x > 24 * 0.2);  // far: beyond the splitting wall
}

TEST_CASE("dungeon_png errors name the file and the reason", "[world][plugins]") {
  TempDir dir;
  SECTION("default parameters: no file is bad input") {
    auto m = make<map_sources::DungeonPng>({});
    auto s = m->load(EpisodeRequest{});
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
  }
  SECTION("no start block") {
    write_map(dir / "ns.png", false, true);
    auto m = make<map_sources::DungeonPng>({{"file", (dir / "ns.png").string()}});
    auto s = m->load(EpisodeRequest{});
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
    CHECK_THAT(s.error().message, Contains("ns.png") && Contains("start"));
    // ... but a --start makes it usable.
    EpisodeRequest r;
    r.start = Point2{2.0, 2.0};
    CHECK(m->load(r).ok());
  }
  SECTION("start in a wall") {
    write_map(dir / "w.png", true, true);
    auto m = make<map_sources::DungeonPng>({{"file", (dir / "w.png").string()}});
    EpisodeRequest r;
    r.start = Point2{0.1, 0.1};
    auto s = m->load(r);
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::start_occupied);
    CHECK_THAT(s.error().message, Contains("w.png"));
  }
  SECTION("unreadable files") {
    write_text(dir / "bad.png", "not a png");
    auto m = make<map_sources::DungeonPng>({{"file", (dir / "bad.png").string()}});
    auto s = m->load(EpisodeRequest{});
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
    CHECK_THAT(s.error().message, Contains("bad.png"));
    auto missing = make<map_sources::DungeonPng>({{"file", (dir / "none.png").string()}});
    CHECK(missing->load(EpisodeRequest{}).error().code == Errc::io);
  }
  SECTION("parameters are checked") {
    auto r = make_runtime<map_sources::DungeonPng>(block({{"goal_fraction", "1.5"}}));
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Contains("test.yaml") && Contains("goal_fraction"));
    auto u = make_runtime<map_sources::DungeonPng>(block({{"resolutoin", "0.1"}}));
    REQUIRE_FALSE(u);
    CHECK_THAT(u.error().message, Contains("unknown key"));
  }
}

TEST_CASE("dungeon_png reports an isolated start as unreachable", "[world][plugins]") {
  TempDir dir;
  // All wall but the start block (cells 8..23) and one lone free cell (5, 5).
  OccupancyGrid g(30, 30, 0.2, {}, Cell::occupied);
  g.set({5, 5}, Cell::free);
  REQUIRE(write_dungeon_png(dir / "iso.png", g, {3.2, 3.2}, std::nullopt));
  auto m = make<map_sources::DungeonPng>({{"file", (dir / "iso.png").string()}});
  auto ok = m->load(EpisodeRequest{});  // the 16 x 16 start block is free: a goal exists
  REQUIRE(ok);
  CHECK(ok->ground_truth.at(ok->goals[0]) == Cell::free);
  EpisodeRequest r;
  r.start = g.center({5, 5});
  auto s = m->load(r);
  REQUIRE_FALSE(s);
  CHECK(s.error().code == Errc::unreachable);
  CHECK_THAT(s.error().message, Contains("iso.png"));
}

TEST_CASE("ros_map loads with start and goal parameters", "[world][plugins]") {
  STATIC_REQUIRE(MapSource<map_sources::RosMap>);
  TempDir dir;
  std::string pgm = "P5\n6 4\n255\n";
  pgm += std::string(24, '\xfe');
  pgm[pgm.size() - 1] = '\0';  // bottom-right pixel occupied
  write_text(dir / "m.pgm", pgm);
  write_text(dir / "m.yaml", "image: m.pgm\nresolution: 1.0\norigin: [-1.0, -1.0, 0.0]\n"
                             "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  auto m = make<map_sources::RosMap>(
      {{"file", (dir / "m.yaml").string()}, {"start", "0.5,0.5"}, {"goal", "3.5, 1.5"}});
  auto s = m->load(EpisodeRequest{});
  REQUIRE(s);
  CHECK(s->start.position() == Point2{0.5, 0.5});
  CHECK(s->goals == std::vector<Point2>{{3.5, 1.5}});
  CHECK(s->ground_truth.at(Point2{4.5, -0.5}) == Cell::occupied);
  CHECK(s->ground_truth.origin() == Point2{-1.0, -1.0});
  EpisodeRequest r;
  r.start = Point2{1.5, 1.5};
  r.goals = {{2.5, 2.5}};
  auto o = m->load(r);
  REQUIRE(o);
  CHECK(o->start.position() == Point2{1.5, 1.5});
  CHECK(o->goals == r.goals);
  // Start in the occupied pixel.
  r.start = Point2{4.5, -0.5};
  CHECK(m->load(r).error().code == Errc::start_occupied);
  // No goal anywhere.
  auto ng = make<map_sources::RosMap>({{"file", (dir / "m.yaml").string()}, {"start", "0.5,0.5"}});
  auto e = ng->load(EpisodeRequest{});
  REQUIRE_FALSE(e);
  CHECK(e.error().code == Errc::invalid_input);
  CHECK_THAT(e.error().message, Contains("goal"));
}

TEST_CASE("ros_map refuses malformed points at configure time", "[world][plugins]") {
  for (const char* bad : {"1;2", "1,", "x,y", "1,2,3"}) {
    INFO(bad);
    auto r = make_runtime<map_sources::RosMap>(block({{"start", bad}}));
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::invalid_input);
    CHECK_THAT(r.error().message, Contains("test.yaml") && Contains("start") && Contains(bad));
  }
  auto m = make<map_sources::RosMap>({});
  auto s = m->load(EpisodeRequest{});
  REQUIRE_FALSE(s);
  CHECK(s.error().code == Errc::invalid_input);
}
