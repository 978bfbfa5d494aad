#include <catch2/catch.hpp>

#include <cairo.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "pegnav/viz/render.hpp"
#include "temp_dir.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

using pegnav::testing::TempDir;

Rgba8 to8(Rgba c) {
  auto b = [](double v) { return static_cast<std::uint8_t>(std::lround(v * 255.0)); };
  return {b(c.r), b(c.g), b(c.b), b(c.a)};
}

/// Straight colour of `top` (alpha) over the opaque `bottom`.
Rgba over(Rgba top, Rgba bottom) {
  const double a = top.a;
  return {top.r * a + bottom.r * (1 - a), top.g * a + bottom.g * (1 - a),
          top.b * a + bottom.b * (1 - a), 1.0};
}

bool near(Rgba8 a, Rgba8 b, int tol = 3) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol &&
         std::abs(a.a - b.a) <= tol;
}

std::string show(Rgba8 c) {
  return "(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) +
         ", " + std::to_string(c.a) + ")";
}

int luminance(Rgba8 c) {
  return (c.r + c.g + c.b) / 3;
}

/// 10 x 8 free cells of 0.5 m, lower-left corner at (2, -1): a 5 m x 4 m map.
OccupancyGrid small_free_grid() {
  return OccupancyGrid(10, 8, 0.5, {2.0, -1.0}, Cell::free);
}

/// The layers are checked pixel by pixel without the legend and scale bar (which cover the
/// corners); those have their own test.
RenderStyle style_px(int side) {
  RenderStyle s;
  s.max_side_px = side;
  s.legend = false;
  s.scale_bar = false;
  return s;
}

}  // namespace

TEST_CASE("an occupied cell is dark at its place, y up", "[viz]") {
  OccupancyGrid g = small_free_grid();
  g.set({1, 6}, Cell::occupied);  // near the top-left corner of the map
  Scene scene;
  scene.ground_truth = &g;
  auto img = render(scene, style_px(200));  // 40 px per metre, 20 px per cell
  REQUIRE(img);
  REQUIRE(img->width == 200);
  REQUIRE(img->height == 160);
  // Cell (1, 6) spans x in [20, 40) px and, y up, rows [20, 40) from the top.
  const RenderStyle s;
  CHECK(near(img->pixel(30, 30), to8(s.truth_occupied)));
  CHECK(near(img->pixel(21, 21), to8(s.truth_occupied)));
  CHECK(near(img->pixel(38, 38), to8(s.truth_occupied)));
  // Its mirror image about the horizontal mid-line is cell (1, 1): free.
  CHECK(near(img->pixel(30, 130), to8(s.truth_free)));
  CHECK(near(img->pixel(30, 45), to8(s.truth_free)));
  CHECK(near(img->pixel(45, 30), to8(s.truth_free)));
  // Map-frame lookup agrees.
  CHECK(near(img->pixel_at(g.center({1, 6})), to8(s.truth_occupied)));
  CHECK(near(img->pixel_at(g.center({1, 1})), to8(s.truth_free)));
  CHECK(luminance(img->pixel(30, 30)) < 80);
}

TEST_CASE("start and goal markers have their colours at their positions", "[viz]") {
  OccupancyGrid g = small_free_grid();
  Scene scene;
  scene.ground_truth = &g;
  scene.start = Point2{3.0, 0.0};
  scene.goals = {Point2{6.0, 2.5}};
  const RenderStyle s = style_px(200);
  auto img = render(scene, s);
  REQUIRE(img);
  const Point2 sp = img->view.to_pixel(*scene.start);
  CHECK(sp.x == Approx(40.0));
  CHECK(sp.y == Approx(120.0));
  INFO("start " << show(img->pixel_at(*scene.start)) << " goal "
                << show(img->pixel_at(scene.goals[0])));
  CHECK(near(img->pixel_at(*scene.start), to8(s.start)));
  CHECK(near(img->pixel_at(scene.goals[0]), to8(s.goal)));
  // The markers are small: a few radii away the map shows through again.
  CHECK(near(img->pixel_at(Point2{3.0, 0.0} + Point2{0.0, 0.5}), to8(s.truth_free)));
  CHECK(near(img->pixel_at(Point2{6.0, 2.5} + Point2{-0.5, 0.0}), to8(s.truth_free)));
  // Neither is drawn at its place mirrored about the map's mid-line y = 1 m (y up).
  CHECK(near(img->pixel_at(Point2{6.0, -0.5}), to8(s.truth_free)));
  CHECK(near(img->pixel_at(Point2{3.0, 2.0}), to8(s.truth_free)));
}

TEST_CASE("a trajectory line crosses the expected pixels", "[viz]") {
  OccupancyGrid g = small_free_grid();
  const std::vector<Point2> path{{2.5, 0.0}, {6.5, 0.0}, {6.5, 2.5}};
  Scene scene;
  scene.ground_truth = &g;
  scene.trajectory = path;
  const RenderStyle s = style_px(200);
  auto img = render(scene, s);
  REQUIRE(img);
  const Rgba8 line = to8(s.trajectory);
  // Horizontal leg at y = 0 m: image row 120, from x = 20 px to 180 px.
  for (int x = 30; x <= 170; x += 10) {
    INFO("x = " << x << ": " << show(img->pixel(x, 120)));
    CHECK(near(img->pixel(x, 120), line));
    CHECK(near(img->pixel(x, 112), to8(s.truth_free)));  // 8 px above: clear of a 2.5 px line
  }
  // Vertical leg at x = 6.5 m (180 px) from row 120 up to row 20.
  for (int y = 30; y <= 110; y += 10) CHECK(near(img->pixel(180, y), line));
  // Nothing left of the start or above the end.
  CHECK(near(img->pixel(10, 120), to8(s.truth_free)));
  CHECK(near(img->pixel(180, 10), to8(s.truth_free)));
  // The diagonal shortcut the path does not take stays clear.
  CHECK(near(img->pixel(100, 70), to8(s.truth_free)));
}

TEST_CASE("a scene with only a belief renders explored, unknown and obstacles", "[viz]") {
  OccupancyGrid b(8, 4, 0.25, {}, Cell::unknown);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) b.set({x, y}, Cell::free);
  b.set({4, 0}, Cell::occupied);
  Scene scene;
  scene.belief = &b;
  const RenderStyle s = style_px(160);  // 80 px per metre, 20 px per cell
  auto img = render(scene, s);
  REQUIRE(img);
  CHECK(img->width == 160);
  CHECK(img->height == 80);
  CHECK(near(img->pixel_at(b.center({1, 2})), to8(s.belief_free)));
  CHECK(near(img->pixel_at(b.center({4, 0})), to8(s.belief_occupied)));
  CHECK(near(img->pixel_at(b.center({6, 3})), to8(over(s.belief_unknown, s.background))));
  // Explored reads lighter than unknown, as in the paper's Fig. 4.
  CHECK(luminance(img->pixel_at(b.center({1, 2}))) >
        luminance(img->pixel_at(b.center({6, 3}))) + 60);
}

TEST_CASE("the belief dims the unexplored ground truth without hiding it", "[viz]") {
  OccupancyGrid truth = small_free_grid();
  truth.set({8, 6}, Cell::occupied);
  OccupancyGrid belief(10, 8, 0.5, {2.0, -1.0}, Cell::unknown);
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 8; ++y) belief.set({x, y}, Cell::free);
  Scene scene;
  scene.ground_truth = &truth;
  scene.belief = &belief;
  const RenderStyle s = style_px(200);
  auto img = render(scene, s);
  REQUIRE(img);
  const Rgba8 explored = img->pixel_at(truth.center({2, 3}));
  const Rgba8 hidden_free = img->pixel_at(truth.center({7, 3}));
  const Rgba8 hidden_wall = img->pixel_at(truth.center({8, 6}));
  CHECK(near(explored, to8(s.belief_free)));
  CHECK(near(hidden_free, to8(over(s.belief_unknown, s.truth_free))));
  CHECK(near(hidden_wall, to8(over(s.belief_unknown, s.truth_occupied))));
  CHECK(luminance(explored) > luminance(hidden_free));
  CHECK(luminance(hidden_free) > luminance(hidden_wall) + 20);
}

TEST_CASE("the aspect ratio is kept and the longer side is max_side_px", "[viz]") {
  SECTION("wide") {
    OccupancyGrid g(300, 100, 0.1, {}, Cell::free);
    Scene scene;
    scene.ground_truth = &g;
    auto img = render(scene, style_px(600));
    REQUIRE(img);
    CHECK(img->width == 600);
    CHECK(img->height == 200);
  }
  SECTION("tall, with an odd scale") {
    OccupancyGrid g(30, 70, 0.2, {-3.0, 5.0}, Cell::free);
    Scene scene;
    scene.ground_truth = &g;
    auto img = render(scene, style_px(500));
    REQUIRE(img);
    CHECK(img->height == 500);
    CHECK(img->width == 214);  // 500 * 30 / 70 = 214.3
    CHECK(static_cast<double>(img->width) / img->height == Approx(30.0 / 70.0).epsilon(0.01));
  }
  SECTION("a grid finer than max_side_px gets one pixel per cell") {
    OccupancyGrid g(900, 300, 0.05, {}, Cell::free);
    Scene scene;
    scene.ground_truth = &g;
    auto img = render(scene, style_px(400));
    REQUIRE(img);
    CHECK(img->width == 900);
    CHECK(img->height == 300);
  }
  SECTION("grids of different extents: their union") {
    OccupancyGrid truth(40, 20, 0.5, {0.0, 0.0}, Cell::free);    // 20 m x 10 m
    OccupancyGrid belief(20, 40, 0.5, {10.0, 0.0}, Cell::free);  // 10 m x 20 m
    Scene scene;
    scene.ground_truth = &truth;
    scene.belief = &belief;
    auto img = render(scene, style_px(400));
    REQUIRE(img);
    CHECK(img->width == 400);
    CHECK(img->height == 400);
    // Top-left quarter is covered by no grid: background.
    CHECK(near(img->pixel(50, 50), to8(RenderStyle{}.background)));
  }
}

TEST_CASE("render_png writes a PNG equal to the in-memory render", "[viz]") {
  TempDir dir;
  OccupancyGrid g = small_free_grid();
  g.set({3, 3}, Cell::occupied);
  const std::vector<Point2> path{{2.5, -0.5}, {6.5, 2.5}};
  Scene scene;
  scene.ground_truth = &g;
  scene.trajectory = path;
  scene.start = path.front();
  scene.goals = {path.back()};
  scene.title = "png";
  const fs::path file = dir.path() / "scene.png";
  REQUIRE(render_png(scene, file, style_px(200)));
  auto img = render(scene, style_px(200));
  REQUIRE(img);

  cairo_surface_t* png = cairo_image_surface_create_from_png(file.c_str());
  REQUIRE(cairo_surface_status(png) == CAIRO_STATUS_SUCCESS);
  CHECK(cairo_image_surface_get_width(png) == img->width);
  CHECK(cairo_image_surface_get_height(png) == img->height);
  // An opaque picture is stored as RGB: cairo reads it back as RGB24 (no alpha byte).
  CHECK(cairo_image_surface_get_format(png) == CAIRO_FORMAT_RGB24);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  int differing = 0;
  for (int y = 0; y < img->height; ++y)
    for (int x = 0; x < img->width; ++x) {
      std::uint32_t a, b;
      std::memcpy(&a, data + y * stride + 4 * x, 4);
      std::memcpy(&b, img->data.data() + y * img->stride + 4 * x, 4);
      differing += (a & 0xffffffu) != (b & 0xffffffu) || (b >> 24) != 0xffu;
    }
  cairo_surface_destroy(png);
  CHECK(differing == 0);

  SECTION("a translucent background is kept as RGBA") {
    RenderStyle clear = style_px(200);
    clear.background = Rgba{0.0, 0.0, 0.0, 0.0};
    Scene points;
    points.trajectory = path;
    const fs::path rgba = dir.path() / "rgba.png";
    REQUIRE(render_png(points, rgba, clear));
    auto mem = render(points, clear);
    REQUIRE(mem);
    cairo_surface_t* back = cairo_image_surface_create_from_png(rgba.c_str());
    REQUIRE(cairo_surface_status(back) == CAIRO_STATUS_SUCCESS);
    CHECK(cairo_image_surface_get_format(back) == CAIRO_FORMAT_ARGB32);
    const unsigned char* px = cairo_image_surface_get_data(back);
    const int bs = cairo_image_surface_get_stride(back);
    int transparent = 0, opaque_line = 0, mismatched = 0;
    for (int y = 0; y < mem->height; ++y)
      for (int x = 0; x < mem->width; ++x) {
        std::uint32_t v;
        std::memcpy(&v, px + y * bs + 4 * x, 4);
        const Rgba8 m = mem->pixel(x, y);
        transparent += (v >> 24) == 0;
        opaque_line += (v >> 24) == 0xffu;
        mismatched += std::abs(static_cast<int>(v >> 24) - m.a) > 1;
      }
    cairo_surface_destroy(back);
    CHECK(transparent > mem->width * mem->height / 2);
    CHECK(opaque_line > 100);
    CHECK(mismatched == 0);
  }
}

TEST_CASE("an unwritable path gives an error naming it", "[viz]") {
  TempDir dir;
  OccupancyGrid g = small_free_grid();
  Scene scene;
  scene.ground_truth = &g;
  SECTION("missing directory") {
    const fs::path file = dir.path() / "no_such_dir" / "out.png";
    auto r = render_png(scene, file);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::io);
    CHECK_THAT(r.error().message, Catch::Contains(file.string()));
    CHECK_THAT(r.error().message, Catch::Contains("No such file"));
  }
  SECTION("the path is a directory") {
    auto r = render_png(scene, dir.path());
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::io);
    CHECK_THAT(r.error().message, Catch::Contains(dir.path().string()));
  }
  SECTION("a write error (full disk) is reported") {
    if (fs::exists("/dev/full")) {
      auto r = render_png(scene, "/dev/full");
      REQUIRE_FALSE(r);
      CHECK(r.error().code == Errc::io);
      CHECK_THAT(r.error().message, Catch::Contains("/dev/full"));
      CHECK_THAT(r.error().message, Catch::Contains("No space left"));
      CHECK(fs::exists("/dev/full"));
    }
  }
  SECTION("empty name") {
    auto r = render_png(scene, "");
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::invalid_input);
  }
  SECTION("a bad scene names the file and the field") {
    const std::vector<Point2> bad{{0.0, std::numeric_limits<double>::quiet_NaN()}};
    scene.trajectory = bad;
    const fs::path file = dir.path() / "bad.png";
    auto r = render_png(scene, file);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::invalid_input);
    CHECK_THAT(r.error().message, Catch::Contains(file.string()));
    CHECK_THAT(r.error().message, Catch::Contains("scene.trajectory[0]"));
    CHECK_FALSE(fs::exists(file));
  }
}

TEST_CASE("roadmap and policy graph nodes are coloured by category and role", "[viz]") {
  OccupancyGrid g(40, 40, 0.25, {}, Cell::free);  // 10 m square, 40 px per metre at 400 px
  Roadmap rm;
  const auto a = add_node(rm, {1.0, 1.0}, NodeCategory::known);
  const auto b = add_node(rm, {1.0, 9.0}, NodeCategory::frontier);
  const auto c = add_node(rm, {9.0, 9.0}, NodeCategory::path);
  const auto d = add_node(rm, {9.0, 1.0}, NodeCategory::robot);
  connect(rm, a, b);
  connect(rm, b, c);
  connect(rm, c, d);

  PolicyInput pi;
  pi.positions = {{3.0, 5.0}, {5.0, 5.0}, {7.0, 5.0}, {5.0, 7.5}};
  pi.vertices = {no_vertex, no_vertex, no_vertex, no_vertex};
  pi.features = FeatureMatrix::Zero(4, feature::count);
  const NodeCategory cats[] = {NodeCategory::path, NodeCategory::known, NodeCategory::frontier,
                               NodeCategory::frontier};
  for (int i = 0; i < 4; ++i)
    pi.features(i, feature::category) = static_cast<float>(static_cast<int>(cats[i])) / 1.5f - 1.0f;
  pi.edges = {{0, 1}, {1, 2}, {1, 3}};
  pi.robot_index = 1;  // drawn as the robot whatever its category feature says
  pi.action_indices = {2, 3};

  Scene scene;
  scene.ground_truth = &g;
  scene.roadmap = &rm;
  scene.policy_graph = &pi;
  const RenderStyle s = style_px(400);
  auto img = render(scene, s);
  REQUIRE(img);
  CHECK(near(img->pixel_at({1.0, 1.0}), to8(s.node_known)));
  CHECK(near(img->pixel_at({1.0, 9.0}), to8(s.node_frontier)));
  CHECK(near(img->pixel_at({9.0, 9.0}), to8(s.node_path)));
  CHECK(near(img->pixel_at({9.0, 1.0}), to8(s.node_robot)));
  // Roadmap edge a-b along x = 1 m: a 1 px line on a pixel boundary, half over each column.
  const Rgba8 edge = img->pixel_at({1.0, 5.0});
  CHECK(luminance(edge) < luminance(to8(s.truth_free)) - 20);
  CHECK(edge.b > edge.r);
  CHECK(near(img->pixel_at({1.5, 5.0}), to8(s.truth_free)));

  CHECK(near(img->pixel_at({3.0, 5.0}), to8(s.node_path)));
  CHECK(near(img->pixel_at({5.0, 5.0}), to8(s.node_robot)));
  CHECK(near(img->pixel_at({7.0, 5.0}), to8(s.node_frontier)));
  // Policy edge between nodes 0 and 1, at x = 4 m.
  CHECK(near(img->pixel_at({4.0, 5.0}), to8(over(s.policy_edge, s.truth_free)), 6));
  // Action ring: just outside node 2's disc (radius 4.5 px, ring centred at 6.5 px).
  const Point2 n2 = img->view.to_pixel({7.0, 5.0});
  CHECK(near(img->pixel(static_cast<int>(n2.x), static_cast<int>(n2.y - 6.5)), to8(s.action_ring),
             12));
  // Node 0 is no action: no ring.
  const Point2 n0 = img->view.to_pixel({3.0, 5.0});
  CHECK(near(img->pixel(static_cast<int>(n0.x), static_cast<int>(n0.y - 6.5)), to8(s.truth_free)));

  SECTION("switched off by the style") {
    RenderStyle off = s;
    off.draw_roadmap = false;
    off.draw_policy_graph = false;
    auto plain = render(scene, off);
    REQUIRE(plain);
    CHECK(near(plain->pixel_at({1.0, 1.0}), to8(s.truth_free)));
    CHECK(near(plain->pixel_at({5.0, 5.0}), to8(s.truth_free)));
  }
}

TEST_CASE("category feature decodes to the nearest NodeCategory", "[viz]") {
  for (auto c :
       {NodeCategory::known, NodeCategory::frontier, NodeCategory::path, NodeCategory::robot})
    CHECK(category_from_feature(static_cast<float>(static_cast<int>(c)) / 1.5f - 1.0f) == c);
  CHECK(category_from_feature(-0.4f) == NodeCategory::frontier);
  CHECK(category_from_feature(5.0f) == NodeCategory::robot);
  CHECK(category_from_feature(-7.0f) == NodeCategory::known);
  CHECK(category_from_feature(std::numeric_limits<float>::quiet_NaN()) == NodeCategory::known);
}

TEST_CASE("frontier cells, waypoint, robot and obstacles are drawn where they are", "[viz]") {
  OccupancyGrid belief(20, 20, 0.5, {}, Cell::free);  // 10 m, 40 px per metre, 20 px per cell
  const std::vector<CellIndex> frontiers{{17, 2}};
  const std::vector<DynamicObstacle> obstacles{{{2.0, 8.0}, {1.0, 0.0}, 0.5}};
  Scene scene;
  scene.belief = &belief;
  scene.frontier_cells = frontiers;
  scene.obstacles = obstacles;
  scene.waypoint = Point2{5.0, 5.0};
  scene.robot = Pose2{8.0, 8.0, 0.0};
  const RenderStyle s = style_px(400);
  auto img = render(scene, s);
  REQUIRE(img);
  CHECK(near(img->pixel_at(belief.center({17, 2})), to8(over(s.frontier_cell, s.belief_free))));
  CHECK(near(img->pixel_at(belief.center({2, 17})), to8(s.belief_free)));
  CHECK(near(img->pixel_at({5.0, 5.0}), to8(s.waypoint)));
  CHECK(near(img->pixel_at(Point2{7.92, 8.08}), to8(s.robot)));
  // Heading tick along +x (theta = 0), dark outline colour, beyond the disc.
  const Point2 r = img->view.to_pixel({8.0, 8.0});
  CHECK(luminance(img->pixel(static_cast<int>(r.x + 10), static_cast<int>(r.y))) < 60);
  CHECK(near(img->pixel_at(Point2{1.8, 8.2}), to8(over(s.obstacle, s.belief_free))));
}

TEST_CASE("a scene without grids frames its points", "[viz]") {
  const std::vector<Point2> path{{-5.0, 0.0}, {5.0, 2.0}};
  Scene scene;
  scene.trajectory = path;
  auto view = compute_viewport(scene, style_px(300));
  REQUIRE(view);
  CHECK(view->width == 300);
  // 10 m x 2 m plus a 1 m margin each side: 12 m x 4 m.
  CHECK(view->height == 100);
  const Point2 a = view->to_pixel(path[0]);
  const Point2 b = view->to_pixel(path[1]);
  CHECK(a.x == Approx(25.0));
  CHECK(b.x == Approx(275.0));
  CHECK(a.y == Approx(75.0));
  CHECK(b.y == Approx(25.0));
  auto img = render(scene, style_px(300));
  REQUIRE(img);
  CHECK(near(img->pixel(150, 50), to8(RenderStyle{}.trajectory)));
}

TEST_CASE("bad scenes and styles are refused with the field named", "[viz]") {
  OccupancyGrid g = small_free_grid();
  Scene scene;
  scene.ground_truth = &g;
  auto fails_with = [&](const Scene& sc, const std::string& text, const RenderStyle& st = {}) {
    auto r = render(sc, st);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::invalid_input);
    CHECK_THAT(r.error().message, Catch::Contains(text));
  };
  SECTION("nothing to draw") {
    fails_with(Scene{}, "nothing to draw");
  }
  SECTION("frontier cell outside the belief") {
    OccupancyGrid b = small_free_grid();
    scene.belief = &b;
    const std::vector<CellIndex> cells{{0, 0}, {10, 3}};
    scene.frontier_cells = cells;
    fails_with(scene, "scene.frontier_cells[1] = (10, 3) outside the 10 x 8 belief");
  }
  SECTION("frontier cells without a grid") {
    Scene bare;
    const std::vector<CellIndex> cells{{0, 0}};
    bare.frontier_cells = cells;
    bare.start = Point2{0, 0};
    fails_with(bare, "scene.frontier_cells");
  }
  SECTION("policy graph edge out of range") {
    PolicyInput pi;
    pi.positions = {{3, 0}, {4, 0}};
    pi.edges = {{0, 1}, {1, 2}};
    pi.robot_index = 0;
    scene.policy_graph = &pi;
    fails_with(scene, "scene.policy_graph: edge 1 (1, 2) out of range for 2 nodes");
  }
  SECTION("policy graph action out of range") {
    PolicyInput pi;
    pi.positions = {{3, 0}};
    pi.robot_index = 0;
    pi.action_indices = {1};
    scene.policy_graph = &pi;
    fails_with(scene, "scene.policy_graph: action 0");
  }
  SECTION("grid whose cell array does not match its size") {
    OccupancyGrid bad = small_free_grid();
    bad.cells().pop_back();
    scene.ground_truth = &bad;
    fails_with(scene, "scene.ground_truth: 79 cells for a 10 x 8 grid");
  }
  SECTION("non-positive resolution") {
    OccupancyGrid bad(4, 4, 0.0);
    scene.ground_truth = &bad;
    fails_with(scene, "scene.ground_truth: resolution 0 m");
  }
  SECTION("image too large for cairo") {
    OccupancyGrid huge(40000, 1, 0.01, {}, Cell::free);
    scene.ground_truth = &huge;
    fails_with(scene, "cairo's limit");
  }
  SECTION("goal not finite") {
    scene.goals = {Point2{0, std::numeric_limits<double>::infinity()}};
    fails_with(scene, "scene.goals[0]");
  }
  SECTION("style out of range") {
    RenderStyle st;
    st.max_side_px = 0;
    fails_with(scene, "style.max_side_px", st);
    st = RenderStyle{};
    st.goal.a = 1.5;
    fails_with(scene, "style.goal", st);
    st = RenderStyle{};
    st.trajectory_width_px = -1.0;
    fails_with(scene, "style.trajectory_width_px", st);
  }
}

TEST_CASE("FrameWriter numbers frames and creates its directory", "[viz]") {
  TempDir dir;
  OccupancyGrid g = small_free_grid();
  std::vector<Point2> path{{2.5, 0.0}};
  const fs::path frames = dir.path() / "frames" / "ep0";
  FrameWriter writer(frames, "step", style_px(100));
  CHECK(writer.next_path() == frames / "step_000000.png");
  for (int i = 0; i < 3; ++i) {
    path.push_back(path.back() + Point2{1.0, 0.5});
    Scene scene;
    scene.ground_truth = &g;
    scene.trajectory = path;
    auto p = writer.add(scene);
    REQUIRE(p);
    CHECK(*p == frames / ("step_00000" + std::to_string(i) + ".png"));
    CHECK(fs::file_size(*p) > 100);
  }
  CHECK(writer.frames_written() == 3);
  // A failed frame leaves no gap in the numbering.
  Scene empty;
  REQUIRE_FALSE(writer.add(empty));
  CHECK(writer.next_path() == frames / "step_000003.png");
  CHECK_FALSE(fs::exists(frames / "step_000003.png"));
  Scene scene;
  scene.ground_truth = &g;
  auto p = writer.add(scene);
  REQUIRE(p);
  CHECK(p->filename() == "step_000003.png");

  SECTION("a prefix with a slash is refused") {
    FrameWriter bad(frames, "a/b");
    auto r = bad.add(scene);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains("prefix 'a/b'"));
  }
  SECTION("a directory that cannot be created is named") {
    std::ofstream(dir.path() / "file") << "x";
    FrameWriter bad(dir.path() / "file" / "sub", "f");
    auto r = bad.add(scene);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == Errc::io);
    CHECK_THAT(r.error().message, Catch::Contains((dir.path() / "file" / "sub").string()));
  }
}

TEST_CASE("the scale bar is 1, 2 or 5 x 10^k metres, at most a fifth of the view", "[viz]") {
  CHECK(scale_bar_length(10.0) == Approx(2.0));
  CHECK(scale_bar_length(100.0) == Approx(20.0));
  CHECK(scale_bar_length(7.0) == Approx(1.0));
  CHECK(scale_bar_length(3.0) == Approx(0.5));
  CHECK(scale_bar_length(320.0) == Approx(50.0));
  CHECK(scale_bar_length(1e-3) == Approx(2e-4));
  CHECK(scale_bar_length(0.0) == 0.0);
  CHECK(scale_bar_length(-4.0) == 0.0);
  CHECK(scale_bar_length(std::numeric_limits<double>::quiet_NaN()) == 0.0);
  CHECK(scale_bar_length(std::numeric_limits<double>::infinity()) == 0.0);
}

TEST_CASE("a legend and a scale bar annotate pictures large enough for them", "[viz]") {
  OccupancyGrid belief(40, 40, 0.25, {}, Cell::free);  // 10 m, 400 px: 40 px per metre
  const std::vector<Point2> path{{1.0, 5.0}, {9.0, 5.0}};
  Scene scene;
  scene.belief = &belief;
  scene.trajectory = path;
  scene.start = path.front();
  scene.goals = {path.back()};
  RenderStyle on;
  on.max_side_px = 400;
  RenderStyle off = on;
  off.legend = false;
  off.scale_bar = false;
  auto a = render(scene, on), b = render(scene, off);
  REQUIRE(a);
  REQUIRE(b);
  const double t = on.legend_text_px;
  // The legend's box, bottom right: nearly white over the explored gray.
  const Rgba8 legend = a->pixel(a->width - static_cast<int>(t) - 3, a->height - static_cast<int>(t) - 3);
  CHECK(legend.r > 235);
  CHECK(near(b->pixel(b->width - static_cast<int>(t) - 3, b->height - static_cast<int>(t) - 3),
             to8(on.belief_free)));
  // The bar, bottom left: 2 m = 80 px long, in the outline colour.
  const int bar_y = a->height - static_cast<int>(t) - 2;
  for (int x : {static_cast<int>(t) + 2, static_cast<int>(t) + 78}) {
    INFO("x " << x);
    CHECK(near(a->pixel(x, bar_y), to8(on.outline)));
    CHECK(near(b->pixel(x, bar_y), to8(on.belief_free)));
  }
  CHECK_FALSE(near(a->pixel(static_cast<int>(t) + 86, bar_y), to8(on.outline)));  // past 2 m
  // Too small a picture gets neither.
  RenderStyle small = on;
  small.max_side_px = 200;
  RenderStyle small_off = small;
  small_off.legend = small_off.scale_bar = false;
  auto c = render(scene, small), d = render(scene, small_off);
  REQUIRE(c);
  REQUIRE(d);
  CHECK(c->data == d->data);
}

TEST_CASE("a robot standing on its goal hides neither marker", "[viz]") {
  OccupancyGrid belief(20, 20, 0.5, {}, Cell::free);  // 10 m, 40 px per metre
  Scene scene;
  scene.belief = &belief;
  scene.goals = {Point2{5.0, 5.0}};
  scene.robot = Pose2{5.0, 5.0, M_PI / 2};  // heading up: the tick is away from the probe
  const RenderStyle s = style_px(400);
  auto img = render(scene, s);
  REQUIRE(img);
  const double m_per_px = 1.0 / img->view.px_per_m;
  std::string along;
  for (int k = 0; k <= 14; ++k) along += show(img->pixel_at({5.0 + k * m_per_px, 5.0})) + " ";
  INFO("from the centre outwards, 1 px apart: " << along);
  CHECK(near(img->pixel_at({5.0, 5.0}), to8(s.goal)));  // the goal's dot
  // Between the dot (0.55 r) and the ring (1.3 r): the robot.
  CHECK(near(img->pixel_at({5.0 + 0.75 * s.marker_radius_px * m_per_px, 5.0}), to8(s.robot)));
  // On the ring (1.3 r .. 1.9 r): the goal again.
  CHECK(near(img->pixel_at({5.0 + 1.6 * s.marker_radius_px * m_per_px, 5.0}), to8(s.goal)));
}

TEST_CASE("tile puts pictures side by side on white, row by row", "[viz]") {
  auto solid = [](int w, int h, std::uint32_t argb) {
    Image im;
    im.width = w;
    im.height = h;
    im.stride = 4 * w;
    im.data.resize(static_cast<std::size_t>(im.stride) * h);
    for (std::size_t i = 0; i < im.data.size(); i += 4) std::memcpy(&im.data[i], &argb, 4);
    return im;
  };
  const std::vector<Image> images{solid(10, 6, 0xffff0000u), solid(8, 8, 0xff00ff00u),
                                  solid(4, 4, 0xff0000ffu)};
  auto t = tile(images, 2, 3);
  REQUIRE(t);
  CHECK(t->width == 2 * 10 + 3);   // cells as large as the largest image
  CHECK(t->height == 2 * 8 + 3);   // two rows
  CHECK(t->pixel(0, 0) == Rgba8{255, 0, 0, 255});
  CHECK(t->pixel(9, 5) == Rgba8{255, 0, 0, 255});
  CHECK(t->pixel(9, 7) == Rgba8{255, 255, 255, 255});   // below the smaller first picture
  CHECK(t->pixel(11, 0) == Rgba8{255, 255, 255, 255});  // the gap
  CHECK(t->pixel(13, 7) == Rgba8{0, 255, 0, 255});
  CHECK(t->pixel(0, 11) == Rgba8{0, 0, 255, 255});      // second row
  CHECK(t->pixel(5, 11) == Rgba8{255, 255, 255, 255});
  CHECK_FALSE(tile({}, 2));
  CHECK_FALSE(tile(images, 0));
  Image broken = images[0];
  broken.data.resize(3);
  CHECK_FALSE(tile(std::vector<Image>{broken}, 1));
}
