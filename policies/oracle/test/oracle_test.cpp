// oracle: the ground truth reveals a dead end that belief-only policies walk into.
#include <catch2/catch.hpp>

#include <vector>

#include "nearest_to_goal/nearest_to_goal.hpp"
#include "optimistic/optimistic.hpp"
#include "oracle/oracle.hpp"
#include "wall_world.hpp"
#include "utility/utility.hpp"

using namespace pegnav;
using namespace pegnav::policies;

namespace {

struct Box {
  double x0, y0, x1, y1;
  bool holds(Point2 c) const { return c.x > x0 && c.x < x1 && c.y > y0 && c.y < y1; }
};

/// Truth 30 x 20 m at 0.2 m: a room around the robot (5, 10); a corridor east towards the
/// goal (25, 10) that ends in a dead end 1 m short of the goal's corridor; the real route
/// goes north, east along the top and down to the goal. The belief knows only the box
/// x in [1, 13], y in [5, 15] (copied from the truth), the rest is unknown.
/// Frontier A (12.6, 10) is the dead-end corridor's entrance, B (5, 14.6) the way north.
struct DeadEnd : test::TwoFrontiers {
  Scenario truth;
  OccupancyGrid belief{150, 100, 0.2, {}, Cell::unknown};
  DeadEnd() {
    truth.ground_truth = OccupancyGrid(150, 100, 0.2, {}, Cell::occupied);
    const std::vector<Box> free = {
        {2, 6, 8, 14}, {8, 8, 22, 12}, {3, 14, 7, 18}, {3, 16, 28, 19}, {23, 5, 28, 19}};
    OccupancyGrid& g = truth.ground_truth;
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        const Point2 c = g.center({x, y});
        for (const Box& b : free)
          if (b.holds(c)) g.set({x, y}, Cell::free);
        if (Box{1, 5, 13, 15}.holds(c)) belief.set({x, y}, g.at(CellIndex{x, y}));
      }
    truth.goals = {{25, 10}};
    build(&belief, {5, 10}, {12.6, 10}, {5, 14.6}, {25, 10});
  }
};

}  // namespace

TEST_CASE("oracle sees through the dead end the belief-only policies fall into",
          "[control][oracle]") {
  DeadEnd w;
  const PolicyContext blind{&w.state, nullptr};
  auto greedy = NearestToGoal(NearestToGoal::Params{}).select(w.in, blind);
  auto optimistic = Optimistic(Optimistic::Params{}).select(w.in, blind);
  auto utility = Utility(Utility::Params{}).select(w.in, blind);
  REQUIRE(greedy);
  REQUIRE(optimistic);
  REQUIRE(utility);
  CHECK(*greedy == 0);
  CHECK(*optimistic == 0);
  CHECK(*utility == 0);
  Oracle oracle(Oracle::Params{});
  auto o = oracle.select(w.in, PolicyContext{&w.state, &w.truth});
  REQUIRE(o);
  CHECK(*o == 1);
}

TEST_CASE("oracle computes the truth field once per goal", "[control][oracle]") {
  DeadEnd w;
  Oracle oracle(Oracle::Params{});
  const PolicyContext ctx{&w.state, &w.truth};
  REQUIRE(oracle.select(w.in, ctx));
  w.belief.set({5, 5}, Cell::free);  // the belief does not matter to the oracle
  REQUIRE(oracle.select(w.in, ctx));
  CHECK(oracle.cache().computations() == 1);
  w.state.goal = {25, 17};
  REQUIRE(oracle.select(w.in, ctx));
  CHECK(oracle.cache().computations() == 2);
}

TEST_CASE("oracle refuses to run without the ground truth", "[control][oracle]") {
  DeadEnd w;
  Oracle oracle(Oracle::Params{});
  auto r = oracle.select(w.in, PolicyContext{&w.state, nullptr});
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_input);
  CHECK_THAT(r.error().message, Catch::Contains("ground truth"));
  STATIC_REQUIRE((Oracle::capabilities & capability::privileged) != 0);
}
