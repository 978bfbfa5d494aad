// ROS map_server loader: YAML fields, PGM (P5 / P2) and PNG images, thresholds, negate, modes.
#include <catch2/catch.hpp>

#include "pegnav/world/map_io.hpp"
#include "test_util.hpp"

using namespace pegnav;
using namespace pegnav::test;
using Catch::Matchers::Contains;

namespace {

/// A 4 x 3 raster, top row first: free (254), occupied (0) and unknown (205) pixels as
/// map_saver writes them, plus two mid grays to exercise the thresholds.
const std::vector<std::uint8_t> pixels = {
    254, 254, 0,   205,  //
    254, 100, 180, 254,  //
    0,   254, 254, 254,  //
};

void write_p5(const std::filesystem::path& f, const std::vector<std::uint8_t>& px, int w, int h) {
  std::string s = "P5\n# CREATOR: test\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  s.append(px.begin(), px.end());
  write_text(f, s);
}

std::string yaml(const std::string& image, const std::string& extra = "negate: 0\n",
                 const std::string& origin = "[-10.0, -5.0, 0.0]") {
  return "image: " + image + "\nresolution: 0.5\norigin: " + origin +
         "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

}  // namespace

TEST_CASE("a P5 map loads in the map_server frame", "[world][ros_map]") {
  TempDir dir;
  write_p5(dir / "m.pgm", pixels, 4, 3);
  write_text(dir / "m.yaml", yaml("m.pgm"));  // relative to the YAML's folder
  auto g = read_ros_map(dir / "m.yaml");
  REQUIRE(g);
  CHECK(g->width() == 4);
  CHECK(g->height() == 3);
  CHECK(g->resolution() == 0.5);
  CHECK(g->origin() == Point2{-10.0, -5.0});
  // Top image row is the highest y.
  CHECK(g->at(CellIndex{0, 2}) == Cell::free);
  CHECK(g->at(CellIndex{2, 2}) == Cell::occupied);
  CHECK(g->at(CellIndex{3, 2}) == Cell::unknown);
  CHECK(g->at(CellIndex{0, 0}) == Cell::occupied);
  // Metres: cell (0, 0) spans x in [-10, -9.5), y in [-5, -4.5).
  CHECK(g->at(Point2{-9.75, -4.75}) == Cell::occupied);
  CHECK(g->at(Point2{-9.25, -4.75}) == Cell::free);
}

TEST_CASE("thresholds and negate follow map_server", "[world][ros_map]") {
  TempDir dir;
  write_p5(dir / "m.pgm", pixels, 4, 3);
  // Pixel 100: occ = 1 - 100/255 = 0.608; pixel 180: occ = 0.294.
  SECTION("default thresholds") {
    write_text(dir / "m.yaml", yaml("m.pgm"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{1, 1}) == Cell::unknown);
    CHECK(g->at(CellIndex{2, 1}) == Cell::unknown);
  }
  SECTION("tighter thresholds") {
    write_text(dir / "m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                               "occupied_thresh: 0.5\nfree_thresh: 0.3\n");
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{1, 1}) == Cell::occupied);
    CHECK(g->at(CellIndex{2, 1}) == Cell::free);
  }
  SECTION("negate") {
    write_text(dir / "m.yaml", yaml("m.pgm", "negate: 1\n"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 2}) == Cell::occupied);  // 254 is now occupied
    CHECK(g->at(CellIndex{2, 2}) == Cell::free);      // 0 is now free
  }
  SECTION("raw mode: values are percent occupancy, > 100 unknown") {
    write_p5(dir / "r.pgm", {0, 100, 255, 50}, 4, 1);
    write_text(dir / "m.yaml", yaml("r.pgm", "negate: 0\nmode: raw\n"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 0}) == Cell::free);
    CHECK(g->at(CellIndex{1, 0}) == Cell::occupied);
    CHECK(g->at(CellIndex{2, 0}) == Cell::unknown);
    CHECK(g->at(CellIndex{3, 0}) == Cell::unknown);
  }
  SECTION("scale mode: intermediate values are unknown") {
    write_text(dir / "m.yaml", yaml("m.pgm", "negate: 0\nmode: scale\n"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 2}) == Cell::free);
    CHECK(g->at(CellIndex{2, 2}) == Cell::occupied);
    CHECK(g->at(CellIndex{2, 1}) == Cell::unknown);
  }
  SECTION("unknown mode") {
    write_text(dir / "m.yaml", yaml("m.pgm", "negate: 0\nmode: fancy\n"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error().message, Contains("mode") && Contains("fancy"));
  }
}

TEST_CASE("P2, 16-bit P5 and PNG images load", "[world][ros_map]") {
  TempDir dir;
  SECTION("P2 with comments") {
    write_text(dir / "a.pgm", "P2\n# a comment\n4 1\n# another\n15\n15 0 8\n 15\n");
    write_text(dir / "m.yaml", yaml("a.pgm"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 0}) == Cell::free);
    CHECK(g->at(CellIndex{1, 0}) == Cell::occupied);
    CHECK(g->at(CellIndex{2, 0}) == Cell::unknown);
    CHECK(g->at(CellIndex{3, 0}) == Cell::free);
  }
  SECTION("16-bit P5") {
    std::string s = "P5 2 1 65535\n";
    s += std::string("\xff\xff\x00\x00", 4);
    write_text(dir / "w.pgm", s);
    write_text(dir / "m.yaml", yaml("w.pgm"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 0}) == Cell::free);
    CHECK(g->at(CellIndex{1, 0}) == Cell::occupied);
  }
  SECTION("PNG") {
    write_raw_png(dir / "m.png", 4, 3, 1, pixels);
    write_text(dir / "m.yaml", yaml((dir / "m.png").string()));  // absolute path
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE(g);
    CHECK(g->at(CellIndex{0, 2}) == Cell::free);
    CHECK(g->at(CellIndex{2, 2}) == Cell::occupied);
    CHECK(g->at(CellIndex{3, 2}) == Cell::unknown);
  }
}

TEST_CASE("bad ROS maps name the file and the field", "[world][ros_map]") {
  TempDir dir;
  write_p5(dir / "m.pgm", pixels, 4, 3);
  const std::string full = yaml("m.pgm");
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    INFO(key);
    // Drop the line that defines `key`.
    std::string text;
    std::size_t pos = 0;
    while (pos < full.size()) {
      const auto end = full.find('\n', pos);
      const std::string line = full.substr(pos, end - pos + 1);
      if (line.rfind(std::string(key) + ":", 0) != 0) text += line;
      pos = end + 1;
    }
    write_text(dir / "bad.yaml", text);
    auto g = read_ros_map(dir / "bad.yaml");
    REQUIRE_FALSE(g);
    CHECK(g.error().code == Errc::invalid_input);
    CHECK_THAT(g.error().message, Contains("bad.yaml") && Contains(key));
  }
  auto refuse = [&](const std::string& text, const std::string& what) {
    INFO(text);
    write_text(dir / "bad.yaml", text);
    auto g = read_ros_map(dir / "bad.yaml");
    REQUIRE_FALSE(g);
    CHECK(g.error().code == Errc::invalid_input);
    CHECK_THAT(g.error().message, Contains("bad.yaml") && Contains(what));
  };
  refuse(yaml("m.pgm", "negate: 0\n", "[1, 2, 0.5]"), "yaw");
  refuse(yaml("m.pgm", "negate: 0\n", "[1, 2]"), "origin");
  refuse(yaml("m.pgm", "negate: maybe\n"), "negate");
  refuse("image: m.pgm\nresolution: -1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.6\n"
         "free_thresh: 0.2\n", "resolution");
  refuse("image: m.pgm\nresolution: abc\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.6\n"
         "free_thresh: 0.2\n", "resolution");
  refuse("image: m.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.2\n"
         "free_thresh: 0.6\n", "free_thresh");
  refuse("image: [m.pgm\nresolution: 1\n", "YAML");
  refuse("- just\n- a list\n", "mapping");

  SECTION("missing image file") {
    write_text(dir / "m.yaml", yaml("gone.pgm"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK(g.error().code == Errc::io);
    CHECK_THAT(g.error().message, Contains("m.yaml") && Contains("gone.pgm"));
  }
  SECTION("truncated P5") {
    write_text(dir / "t.pgm", "P5\n4 3\n255\n" + std::string(5, '\xfe'));
    write_text(dir / "m.yaml", yaml("t.pgm"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK(g.error().code == Errc::invalid_input);
    CHECK_THAT(g.error().message, Contains("t.pgm") && Contains("truncated"));
  }
  SECTION("truncated P2 and bad header") {
    write_text(dir / "t.pgm", "P2\n4 3\n255\n1 2 3\n");
    write_text(dir / "m.yaml", yaml("t.pgm"));
    CHECK(read_ros_map(dir / "m.yaml").error().code == Errc::invalid_input);
    write_text(dir / "t.pgm", "P5\nfour 3\n255\n");
    CHECK_THAT(read_ros_map(dir / "m.yaml").error().message, Contains("header"));
  }
  SECTION("a PGM header claiming a raster the file cannot hold") {
    // Found by tests/fuzz/fuzz_pgm: these headers made the loader allocate the raster (0.5 GB)
    // before finding the data missing, 12 s per file under ASan.
    write_text(dir / "m.yaml", yaml("t.pgm"));
    write_text(dir / "t.pgm", std::string("P5\n100 #cent\n 2622006 03 0 \xe8"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error().message, Contains("t.pgm") && Contains("truncated PGM raster"));
    write_text(dir / "t.pgm", "P2\n16384 16384\n255\n0 0 0\n");
    g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error().message,
               Contains("t.pgm") && Contains("truncated P2 raster") && Contains("at least"));
  }
  SECTION("unsupported image") {
    write_text(dir / "x.bmp", "BM....");
    write_text(dir / "m.yaml", yaml("x.bmp"));
    auto g = read_ros_map(dir / "m.yaml");
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error().message, Contains("x.bmp") && Contains("unsupported"));
  }
  SECTION("missing YAML") {
    CHECK(read_ros_map(dir / "none.yaml").error().code == Errc::io);
  }
}

TEST_CASE("a ROS scenario needs a start in free space and a goal", "[world][ros_map]") {
  TempDir dir;
  write_p5(dir / "m.pgm", pixels, 4, 3);
  write_text(dir / "m.yaml", yaml("m.pgm"));
  const Point2 free_pt{-9.75, -3.75};  // cell (0, 2): 254
  const Point2 wall_pt{-8.75, -3.75};  // cell (2, 2): 0
  const Point2 unknown_pt{-8.25, -3.75};
  auto s = load_ros_map(dir / "m.yaml", free_pt, Point2{-8.25, -4.25});
  REQUIRE(s);
  CHECK(s->map_id == (dir / "m.yaml").string());
  CHECK(s->start.position() == free_pt);
  REQUIRE(s->goals.size() == 1);
  CHECK(s->goals[0] == Point2{-8.25, -4.25});

  auto no_start = load_ros_map(dir / "m.yaml", std::nullopt, free_pt);
  REQUIRE_FALSE(no_start);
  CHECK(no_start.error().code == Errc::invalid_input);
  CHECK_THAT(no_start.error().message, Contains("start"));
  auto no_goal = load_ros_map(dir / "m.yaml", free_pt, std::nullopt);
  REQUIRE_FALSE(no_goal);
  CHECK_THAT(no_goal.error().message, Contains("goal"));
  auto neither = load_ros_map(dir / "m.yaml", std::nullopt, std::nullopt);
  CHECK_THAT(neither.error().message, Contains("start and goal"));
  for (Point2 bad : {wall_pt, unknown_pt, Point2{100, 100}, Point2{1e300, -1e300}}) {
    auto w = load_ros_map(dir / "m.yaml", bad, free_pt);
    REQUIRE_FALSE(w);
    CHECK(w.error().code == Errc::start_occupied);
    CHECK_THAT(w.error().message, Contains("m.yaml"));
  }
  SECTION("a start some 10^48 cells from the map is outside it") {
    // Found by tests/fuzz/fuzz_ros_map: the cell index of such a start overflowed int
    // (undefined behaviour, which UBSan reports) before the start was found outside the map.
    write_text(dir / "far.yaml", yaml("m.pgm", "negate: 1\n",
                                      "[-0.5, -2" + std::string(46, '2') + "0.5, 0.0]"));
    auto far = load_ros_map(dir / "far.yaml", Point2{0.1, 0.1}, Point2{0.2, 0.2});
    REQUIRE_FALSE(far);
    CHECK(far.error().code == Errc::start_occupied);
    CHECK_THAT(far.error().message, Contains("far.yaml") && Contains("outside the map"));
  }
}
