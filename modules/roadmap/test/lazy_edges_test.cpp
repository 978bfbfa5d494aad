// Lazy edge checks: edges a later-seen wall blocks are removed on demand.
#include <catch2/catch.hpp>

#include <vector>

#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"

using namespace pegnav;

TEST_CASE("blocked_edges names exactly the edges a new wall blocks", "[roadmap][lazy]") {
  OccupancyGrid belief(100, 100, 0.2, {}, Cell::free);
  std::vector<CellIndex> fresh;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) fresh.push_back({x, y});
  RoadmapBuilder b(RoadmapParams{}, 3);
  b.update(belief, fresh, Pose2{10, 10, 0});
  const Roadmap& g = b.graph();
  REQUIRE(boost::num_edges(g) > 10);

  // An edge away from the robot's node, and a wall cell on its midpoint.
  RoadmapVertex a = no_vertex, c = no_vertex;
  for (auto e : boost::make_iterator_range(boost::edges(g))) {
    const auto s = boost::source(e, g), t = boost::target(e, g);
    if (s != b.robot_vertex() && t != b.robot_vertex()) {
      a = s;
      c = t;
      break;
    }
  }
  REQUIRE(a != no_vertex);
  const std::vector<RoadmapVertex> path = {a, c};
  const double r = b.params().robot_radius;
  CHECK(blocked_edges(g, belief, path, b.robot_vertex(), r).empty());  // nothing blocks it yet
  OccupancyGrid walled = belief;
  walled.set(walled.to_cell(0.5 * (g[a].position + g[c].position)), Cell::occupied);
  const auto blocked = blocked_edges(g, walled, path, b.robot_vertex(), r);
  REQUIRE(blocked.size() == 1);
  CHECK(blocked[0] == std::pair{a, c});
  // At the robot's own node the relaxed test holds: only a wall on the segment itself blocks.
  const std::vector<RoadmapVertex> reversed = {c, a};
  CHECK(blocked_edges(g, walled, reversed, a, r).size() == 1);
  const auto before = boost::num_edges(g);
  CHECK(b.remove_edge(a, c));
  CHECK(boost::num_edges(g) == before - 1);
  CHECK(blocked_edges(g, walled, path, b.robot_vertex(), r).empty());  // already gone
}
