// The geodesic cost shared by the optimistic, oracle and learned policies: the goal field's
// cache and the metres of a route that are only assumed free.
#include <catch2/catch.hpp>

#include "pegnav/geodesic/geodesic_cost.hpp"

using namespace pegnav;

TEST_CASE("unknown_metres measures the part of a route through unknown cells", "[geodesic]") {
  // Known free everywhere but an unknown block x in [10, 20], y in [5, 15]; goal (25, 18.5).
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::free};
  for (int y = 0; y < belief.height(); ++y)
    for (int x = 0; x < belief.width(); ++x) {
      const Point2 c = belief.center({x, y});
      if (c.x > 10.0 && c.x < 20.0 && c.y > 5.0 && c.y < 15.0) belief.set({x, y}, Cell::unknown);
    }
  GoalFieldCache cache;
  const DistanceField& field = cache.get(belief, {25, 18.5}, 0.25, /*unknown_as_free=*/true);
  const double search = field_search_radius(0.25, cache.grid());
  CHECK(unknown_metres(field, belief, {9.8, 10}, search) == Approx(10.2).margin(1.0));  // across
  CHECK(unknown_metres(field, belief, {9.8, 16}, search) == 0.0);  // beside the block
  CHECK(unknown_metres(field, belief, {22, 10}, search) == 0.0);   // past the block
}

TEST_CASE("the goal field is computed once per grid content and recomputed when it changes",
          "[geodesic]") {
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::unknown};
  for (int y = 0; y < belief.height(); ++y)
    for (int x = 0; x < belief.width(); ++x)
      if (belief.center({x, y}).x < 15.0) belief.set({x, y}, Cell::free);
  GoalFieldCache cache;
  cache.get(belief, {25, 10}, 0.25, true);
  cache.get(belief, {25, 10}, 0.25, true);
  CHECK(cache.computations() == 1);
  // Any change of the grid's content invalidates the field; the same goal's field is
  // repaired, to what a new computation gives.
  belief.set({10, 10}, Cell::occupied);
  const DistanceField& repaired = cache.get(belief, {25, 10}, 0.25, true);
  CHECK(cache.computations() == 2);
  CHECK(cache.updates() == 1);
  OccupancyGrid optimistic = belief;
  for (Cell& c : optimistic.cells())
    if (c == Cell::unknown) c = Cell::free;
  CHECK(repaired.metres == geodesic_field(optimistic, {25, 10}, 0.25).metres);
  cache.clear();
  cache.get(belief, {25, 10}, 0.25, true);
  CHECK(cache.computations() == 3);
}
