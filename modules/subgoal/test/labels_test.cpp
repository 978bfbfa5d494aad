// Ground-truth labels of frontiers on a hand-built junction: one branch leads to the goal, the
// other is a dead end.
#include <catch2/catch.hpp>

#include <cmath>

#include "pegnav/subgoal/labels.hpp"

using namespace pegnav;
using namespace pegnav::subgoal;

namespace {

/// 30 x 20 m at 0.2 m: an east-west corridor (y 9..11) and a dead-end branch north
/// (x 5..7, y 11..19). The robot has seen the corridor up to x = 10 and the branch's mouth.
struct Junction {
  OccupancyGrid truth{150, 100, 0.2, {}, Cell::occupied};
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::unknown};
  Point2 goal{28.0, 10.0};
  Junction() {
    auto fill = [&](double x0, double x1, double y0, double y1) {
      for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 150; ++x) {
          const Point2 c = truth.center({x, y});
          if (c.x > x0 && c.x < x1 && c.y > y0 && c.y < y1) truth.set({x, y}, Cell::free);
        }
    };
    fill(0.0, 30.0, 9.0, 11.0);
    fill(5.0, 7.0, 11.0, 19.0);
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 150; ++x) {
        const Point2 c = truth.center({x, y});
        if (c.x < 10.0 && c.y < 12.0) belief.set({x, y}, truth.at(CellIndex{x, y}));
      }
  }
};

}  // namespace

TEST_CASE("frontier labels: the branch to the goal succeeds, the dead end costs its depth twice",
          "[subgoal][labels]") {
  Junction j;
  const std::vector<Point2> frontiers{{9.8, 10.0}, {6.0, 11.8}};
  auto labels = label_frontiers(frontiers, j.truth, j.belief, j.goal);
  REQUIRE(labels);
  REQUIRE(labels->size() == 2);
  const FrontierLabel east = (*labels)[0], north = (*labels)[1];
  CHECK(east.reaches_goal);
  CHECK(east.success_cost == Approx(18.2).margin(0.6));  // along the corridor
  CHECK(east.explore_cost == 0.0);
  CHECK_FALSE(north.reaches_goal);
  CHECK(std::isinf(north.success_cost));
  // The branch runs to y = 19: its far corner with the robot's clearance is about 7.0 m from
  // the frontier (the field's 16 directions add up to 2.75 %), there and back.
  CHECK(north.explore_cost == Approx(2.0 * 7.1).margin(0.8));
  // Once the robot has seen the whole corridor but the goal's end, the east frontier still
  // leads there, through the goal's surroundings.
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 150; ++x)
      if (j.truth.center({x, y}).x < 27.5) j.belief.set({x, y}, j.truth.at(CellIndex{x, y}));
  auto later = label_frontiers({{27.0, 10.0}}, j.truth, j.belief, j.goal);
  REQUIRE(later);
  CHECK((*later)[0].reaches_goal);
  CHECK((*later)[0].success_cost == Approx(1.0).margin(0.3));
}

TEST_CASE("frontier labels refuse grids of different geometry", "[subgoal][labels]") {
  Junction j;
  const OccupancyGrid other(10, 10, 0.2);
  auto r = label_frontiers({{1.0, 1.0}}, j.truth, other, j.goal);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("geometry"));
  LabelParams bad;
  bad.entry_radius = 0.0;
  CHECK_FALSE(label_frontiers({{1.0, 1.0}}, j.truth, j.belief, j.goal, bad));
}
