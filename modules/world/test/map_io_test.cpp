// Dungeon PNG loader and writer, on tiny images written by the tests themselves.
#include <catch2/catch.hpp>

#include "pegnav/world/map_io.hpp"
#include "test_util.hpp"

using namespace pegnav;
using namespace pegnav::test;
using Catch::Matchers::Contains;

namespace {

constexpr double res = 0.2;

/// 64 x 48 dataset-style image: occupied border, free inside, a start block at cols 8..23 /
/// rows 10..25 (centre (3.2, 6.0) m) and, optionally, a target block at cols 40..55 / rows
/// 20..35 (centre (9.6, 4.0) m).
Raster dataset_image(bool target, std::uint8_t start_g = 217) {
  Raster r(64, 48, 127, 127, 127);
  r.fill(1, 1, 62, 46, 195, 195, 194);
  r.fill(30, 0, 2, 30, 127, 127, 127);  // an inner wall from the top
  r.fill(8, 10, 16, 16, 255, start_g, 0);
  if (target) r.fill(40, 20, 16, 16, 238, 22, 31);
  return r;
}

}  // namespace

TEST_CASE("pixel classes follow the dataset thresholds", "[world][map_io]") {
  CHECK(classify_dungeon_pixel(195, 195, 194) == DungeonPixel::free);
  CHECK(classify_dungeon_pixel(195, 195, 195) == DungeonPixel::free);
  CHECK(classify_dungeon_pixel(151, 151, 151) == DungeonPixel::free);
  CHECK(classify_dungeon_pixel(150, 150, 150) == DungeonPixel::occupied);
  CHECK(classify_dungeon_pixel(127, 127, 127) == DungeonPixel::occupied);
  CHECK(classify_dungeon_pixel(0, 0, 0) == DungeonPixel::occupied);
  CHECK(classify_dungeon_pixel(255, 216, 0) == DungeonPixel::start);
  CHECK(classify_dungeon_pixel(255, 217, 0) == DungeonPixel::start);
  for (auto [r, g, b] : {std::array<int, 3>{238, 22, 31}, {238, 23, 32}, {239, 22, 31},
                         {240, 41, 27}, {242, 80, 19}})
    CHECK(classify_dungeon_pixel(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                 static_cast<std::uint8_t>(b)) == DungeonPixel::target);
}

TEST_CASE("an RGB dataset image loads with start, target and free blocks", "[world][map_io]") {
  TempDir dir;
  const auto file = dir / "map.png";
  const Raster r = dataset_image(true);
  write_raw_png(file, r.width, r.height, 3, r.rgb);
  auto s = load_dungeon_png(file, res);
  REQUIRE(s);
  CHECK(s->map_id == file.string());
  const auto& g = s->ground_truth;
  CHECK(g.width() == 64);
  CHECK(g.height() == 48);
  CHECK(g.resolution() == res);
  CHECK(g.origin() == Point2{0, 0});
  CHECK(s->start.x == Approx(3.2));
  CHECK(s->start.y == Approx(6.0));
  CHECK(s->start.theta == 0.0);
  REQUIRE(s->goals.size() == 1);
  CHECK(s->goals[0].x == Approx(9.6));
  CHECK(s->goals[0].y == Approx(4.0));
  // Image row 0 is the top: pixel (col 30, row 0) is wall, i.e. cell (30, 47).
  CHECK(g.at(CellIndex{30, 47}) == Cell::occupied);
  CHECK(g.at(CellIndex{30, 10}) == Cell::free);
  CHECK(g.at(CellIndex{0, 0}) == Cell::occupied);
  // Both blocks are free space, the target despite its dark gray.
  CHECK(g.at(s->start.position()) == Cell::free);
  CHECK(g.at(s->goals[0]) == Cell::free);
  CHECK(g.at(CellIndex{40, 48 - 1 - 20}) == Cell::free);
  CHECK(g.at(CellIndex{55, 48 - 1 - 35}) == Cell::free);
}

TEST_CASE("an RGBA image with the dungeon/ start colour loads", "[world][map_io]") {
  TempDir dir;
  const auto file = dir / "rgba.png";
  const Raster r = dataset_image(false, 216);
  write_raw_png(file, r.width, r.height, 4, r.rgba());
  auto s = load_dungeon_png(file, res);
  REQUIRE(s);
  CHECK(s->start.x == Approx(3.2));
  CHECK(s->start.y == Approx(6.0));
  CHECK(s->goals.empty());  // no target: the map source samples one
}

TEST_CASE("off-colour target pixels do not become obstacles", "[world][map_io]") {
  TempDir dir;
  const auto file = dir / "offcolour.png";
  Raster r = dataset_image(true);
  r.set(40, 20, 240, 41, 27);
  r.set(47, 27, 242, 80, 19);
  r.set(41, 21, 238, 23, 32);
  r.set(50, 30, 160, 60, 60);  // too far off to classify: still free, being inside the block
  write_raw_png(file, r.width, r.height, 3, r.rgb);
  auto s = load_dungeon_png(file, res);
  REQUIRE(s);
  REQUIRE(s->goals.size() == 1);
  CHECK(s->goals[0].x == Approx(9.6));
  CHECK(s->goals[0].y == Approx(4.0));
  for (int row = 20; row < 36; ++row)
    for (int col = 40; col < 56; ++col)
      CHECK(s->ground_truth.at(CellIndex{col, 47 - row}) == Cell::free);
}

TEST_CASE("a stray block-coloured pixel does not move the start", "[world][map_io]") {
  TempDir dir;
  const auto file = dir / "stray.png";
  Raster r = dataset_image(false);
  r.set(60, 44, 255, 217, 0);
  write_raw_png(file, r.width, r.height, 3, r.rgb);
  auto s = load_dungeon_png(file, res);
  REQUIRE(s);
  CHECK(s->start.x == Approx(3.2));
  CHECK(s->start.y == Approx(6.0));
}

TEST_CASE("gray and palette PNGs are accepted", "[world][map_io]") {
  TempDir dir;
  SECTION("gray") {
    std::vector<std::uint8_t> px(8 * 4, 100);
    px[1 * 8 + 2] = 200;  // row 1, col 2
    write_raw_png(dir / "gray.png", 8, 4, 1, px);
    auto img = read_dungeon_png(dir / "gray.png", 0.5);
    REQUIRE(img);
    CHECK(img->grid.at(CellIndex{2, 2}) == Cell::free);
    CHECK(img->grid.at(CellIndex{2, 1}) == Cell::occupied);
    CHECK_FALSE(img->start);
    // Without a start block the scenario loader refuses the image, naming it.
    auto s = load_dungeon_png(dir / "gray.png", 0.5);
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
    CHECK_THAT(s.error().message, Contains("gray.png") && Contains("no start block"));
  }
  SECTION("palette") {
    const std::vector<std::uint8_t> palette = {127, 127, 127, 195, 195, 194, 255, 217, 0};
    std::vector<std::uint8_t> idx(20 * 20, 1);
    for (int row = 2; row < 18; ++row)
      for (int col = 0; col < 16; ++col) idx[static_cast<std::size_t>(row * 20 + col)] = 2;
    idx[19] = 0;  // top-right pixel occupied
    write_palette_png(dir / "pal.png", 20, 20, idx, palette);
    auto s = load_dungeon_png(dir / "pal.png", 1.0);
    REQUIRE(s);
    CHECK(s->start.x == Approx(8.0));
    CHECK(s->start.y == Approx(10.0));
    CHECK(s->ground_truth.at(CellIndex{19, 19}) == Cell::occupied);
    CHECK(s->ground_truth.at(CellIndex{18, 19}) == Cell::free);
  }
}

TEST_CASE("write then load gives the same grid, start and goal", "[world][map_io]") {
  TempDir dir;
  OccupancyGrid g(60, 40, res, {}, Cell::free);
  for (int x = 0; x < 60; ++x) {
    g.set({x, 0}, Cell::occupied);
    g.set({x, 39}, Cell::occupied);
  }
  for (int y = 0; y < 30; ++y) g.set({35, y}, Cell::occupied);
  g.set({50, 30}, Cell::unknown);  // written as occupied
  const Point2 start{2.0, 2.4};    // cell corners: (10, 12) and (46, 20) in cells
  const Point2 goal{9.2, 4.0};
  REQUIRE(write_dungeon_png(dir / "rt.png", g, start, goal));
  auto s = load_dungeon_png(dir / "rt.png", res);
  REQUIRE(s);
  CHECK(s->start.x == Approx(start.x));
  CHECK(s->start.y == Approx(start.y));
  REQUIRE(s->goals.size() == 1);
  CHECK(s->goals[0].x == Approx(goal.x));
  CHECK(s->goals[0].y == Approx(goal.y));
  g.set({50, 30}, Cell::occupied);
  CHECK(s->ground_truth.cells() == g.cells());
  // Deterministic bytes.
  REQUIRE(write_dungeon_png(dir / "rt2.png", g, start, goal));
  CHECK(read_bytes(dir / "rt.png") == read_bytes(dir / "rt2.png"));
  // Without a goal no target block is written.
  REQUIRE(write_dungeon_png(dir / "nogoal.png", g, start, std::nullopt));
  auto n = load_dungeon_png(dir / "nogoal.png", res);
  REQUIRE(n);
  CHECK(n->goals.empty());
}

TEST_CASE("a block centre snaps to the nearest cell corner", "[world][map_io]") {
  TempDir dir;
  const OccupancyGrid g(40, 40, 1.0, {}, Cell::free);
  REQUIRE(write_dungeon_png(dir / "snap.png", g, {20.4, 19.6}, std::nullopt));
  auto s = load_dungeon_png(dir / "snap.png", 1.0);
  REQUIRE(s);
  CHECK(s->start.x == Approx(20.0));
  CHECK(s->start.y == Approx(20.0));
}

TEST_CASE("bad files are refused with the file and the reason", "[world][map_io]") {
  TempDir dir;
  SECTION("missing") {
    auto s = load_dungeon_png(dir / "nope.png");
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::io);
    CHECK_THAT(s.error().message, Contains("nope.png") && Contains("no such file"));
  }
  SECTION("a directory") {
    auto s = load_dungeon_png(dir.path());
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::io);
  }
  SECTION("a text file named .png") {
    write_text(dir / "text.png", "hello, I am not an image\n");
    auto s = load_dungeon_png(dir / "text.png");
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
    CHECK_THAT(s.error().message, Contains("text.png") && Contains("not a PNG"));
  }
  SECTION("truncated") {
    const Raster r = dataset_image(true);
    write_raw_png(dir / "full.png", r.width, r.height, 3, r.rgb);
    const std::string bytes = read_bytes(dir / "full.png");
    for (std::size_t keep : {std::size_t{8}, std::size_t{40}, bytes.size() / 2, bytes.size() - 13}) {
      INFO(keep);
      write_text(dir / "cut.png", bytes.substr(0, keep));
      auto s = load_dungeon_png(dir / "cut.png");
      REQUIRE_FALSE(s);
      CHECK(s.error().code == Errc::invalid_input);
      CHECK_THAT(s.error().message, Contains("cut.png"));
    }
  }
  SECTION("16-bit") {
    const Raster r = dataset_image(true);
    write_raw_png(dir / "deep.png", r.width, r.height, 3, r.rgb, true);
    auto s = load_dungeon_png(dir / "deep.png");
    REQUIRE_FALSE(s);
    CHECK(s.error().code == Errc::invalid_input);
    CHECK_THAT(s.error().message, Contains("deep.png") && Contains("16-bit"));
  }
  SECTION("bad resolution") {
    const Raster r = dataset_image(true);
    write_raw_png(dir / "ok.png", r.width, r.height, 3, r.rgb);
    for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
      auto s = load_dungeon_png(dir / "ok.png", bad);
      REQUIRE_FALSE(s);
      CHECK(s.error().code == Errc::invalid_input);
    }
  }
}

TEST_CASE("a tiny PNG claiming a huge raster is refused before it is allocated",
          "[world][map_io]") {
  // 69 bytes: a 16384 x 16384 1-bit gray header (valid CRC) and 100 bytes of deflated data.
  // libpng accepts the header; decoding used to allocate the 1 GiB RGBA raster first (a minute
  // and 1.2 GB under ASan) and only then find the data short. Found while fuzzing.
  static const char forged[] =
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
      "\x00\x00\x40\x00\x00\x00\x40\x00\x01\x00\x00\x00\x00\x81\xb3\x2d"
      "\x29\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\x60\xa0\x3d\x00"
      "\x00\x00\x64\x00\x01\x86\x64\x3c\x35\x00\x00\x00\x00\x49\x45\x4e"
      "\x44\xae\x42\x60\x82";
  TempDir dir;
  write_text(dir / "forged.png", std::string(forged, sizeof forged - 1));
  auto s = read_dungeon_png(dir / "forged.png");
  REQUIRE_FALSE(s);
  CHECK(s.error().code == Errc::invalid_input);
  CHECK_THAT(s.error().message, Contains("forged.png") && Contains("16384 x 16384") &&
                                    Contains("truncated"));

  // The bound is deflate's best ratio: a large uniform image, which compresses well, loads.
  write_raw_png(dir / "uniform.png", 1024, 1024, 1, std::vector<std::uint8_t>(1024 * 1024, 200));
  auto u = read_dungeon_png(dir / "uniform.png");
  REQUIRE(u);
  CHECK(u->grid.width() == 1024);
}

TEST_CASE("writing refuses an empty grid and reports unwritable paths", "[world][map_io]") {
  TempDir dir;
  CHECK(write_dungeon_png(dir / "e.png", OccupancyGrid{}, {0, 0}, std::nullopt).error().code ==
        Errc::invalid_input);
  const OccupancyGrid g(4, 4, 1.0, {}, Cell::free);
  auto w = write_dungeon_png(dir / "no_dir" / "x.png", g, {1, 1}, std::nullopt);
  REQUIRE_FALSE(w);
  CHECK(w.error().code == Errc::io);
  CHECK_THAT(w.error().message, Contains("x.png"));
}

TEST_CASE("points parse strictly from 'x,y'", "[world][map_io]") {
  CHECK(parse_point2("1.5,2").value() == Point2{1.5, 2.0});
  CHECK(parse_point2(" -3 , +4.25 ").value() == Point2{-3.0, 4.25});
  CHECK(parse_point2("1e1,0").value() == Point2{10.0, 0.0});
  for (const char* bad : {"", "1", "1,", ",2", "1,2,3", "a,b", "1;2", "1,2x", "nan,1", "inf,2",
                          "1 2,3"}) {
    INFO(bad);
    auto p = parse_point2(bad);
    REQUIRE_FALSE(p);
    CHECK(p.error().code == Errc::invalid_input);
  }
}
