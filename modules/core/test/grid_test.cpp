#include <catch2/catch.hpp>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/roadmap.hpp"

using namespace pegnav;

TEST_CASE("grid follows the map_server frame", "[core][grid]") {
  OccupancyGrid g(640, 480, 0.2, {0.0, 0.0}, Cell::free);
  // Pixel (col, row) of the image is cell (col, H - 1 - row), centred at
  // x = (col + 0.5) res, y = (H - row - 0.5) res.
  const int col = 10, row = 5;
  const CellIndex c{col, 480 - 1 - row};
  const Point2 p = g.center(c);
  CHECK(p.x == Approx((col + 0.5) * 0.2));
  CHECK(p.y == Approx((480 - row - 0.5) * 0.2));
  CHECK(g.to_cell(p) == c);
}

TEST_CASE("grid with a non-zero origin", "[core][grid]") {
  OccupancyGrid g(100, 50, 0.05, {-10.0, 3.0}, Cell::unknown);
  CHECK(g.to_cell({-10.0 + 0.025, 3.0 + 0.025}) == CellIndex{0, 0});
  CHECK(g.to_cell({-10.001, 3.5}).x == -1);
  CHECK(g.at(Point2{-10.001, 3.5}) == Cell::occupied);  // outside is occupied
  CHECK(g.at(Point2{-9.9, 3.1}) == Cell::unknown);
  CHECK(g.extent_x() == Approx(5.0));
  // Far beyond int's range, or NaN: a cell outside the grid, not an overflow.
  for (Point2 far : {Point2{1e300, 3.5}, Point2{-9.9, -1e300}, Point2{std::nan(""), 3.5}})
    CHECK_FALSE(g.contains(g.to_cell(far)));
  CHECK(g.to_cell({1e300, -1e300}).x > 0);
}

TEST_CASE("roadmap edges carry their length", "[core][roadmap]") {
  Roadmap g;
  auto a = add_node(g, {0, 0});
  auto b = add_node(g, {3, 4}, NodeCategory::frontier);
  connect(g, a, b);
  connect(g, b, a);  // no duplicate
  CHECK(boost::num_edges(g) == 1);
  CHECK(g[boost::edge(a, b, g).first].length == Approx(5.0));
  CHECK(g[b].category == NodeCategory::frontier);
}

TEST_CASE("angles wrap into the interval from -pi (open) to pi (closed)", "[core][types]") {
  CHECK(wrap_angle(3 * M_PI) == Approx(M_PI));
  CHECK(wrap_angle(-M_PI) == Approx(M_PI));
  CHECK(wrap_angle(0.5) == Approx(0.5));
  CHECK(wrap_angle(-0.5 - 4 * M_PI) == Approx(-0.5));
}
