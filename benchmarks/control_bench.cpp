// Control plugins: one carrot_dwa / waypoint compute() on a 200 x 200 local window, and
// one select() of each classical frontier policy on a dungeon-sized decision (640 x 480
// belief at 0.2 m, 50 frontiers, ~400-vertex roadmap). Inputs are built in code.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "optimistic/optimistic.hpp"
#include "oracle/oracle.hpp"
#include "carrot_dwa/carrot_dwa.hpp"
#include "utility/utility.hpp"
#include "waypoint/waypoint.hpp"

namespace {

using namespace pegnav;

/// A 200 x 200 window at 0.2 m (40 m square) with a few walls, the robot in the middle, a
/// 20 m path and five pedestrians.
struct LocalScene {
  OccupancyGrid map{200, 200, 0.2, {}, Cell::free};
  std::vector<Point2> path;
  std::vector<DynamicObstacle> discs;
  ControlInput in;
  LocalScene() {
    for (int i = 0; i < 200; ++i) {
      map.set({i, 90}, Cell::occupied);   // wall below the path, y = 18 m
      map.set({i, 110}, Cell::occupied);  // wall above, y = 22 m
    }
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x)
        if ((x * 7 + y * 13) % 97 == 0 && (y < 88 || y > 112)) map.set({x, y}, Cell::occupied);
    path = {{20, 20}, {30, 20}, {30, 21}, {40, 21}};
    for (int k = 0; k < 5; ++k)
      discs.push_back(DynamicObstacle{{22.0 + 2.0 * k, 19.0 + 0.4 * (k % 3)}, {-0.3, 0.2}, 0.3});
    in.pose = {20, 20, 0.1};
    in.velocity = {0.6, 0.1};
    in.local_map = &map;
    in.obstacles = discs;
    in.dt = 0.1;
  }
};

void BM_CarrotDwaCompute(benchmark::State& state) {
  LocalScene s;
  control::CarrotDwa::Params p;
  p.replan_steps = 0;
  p.stuck_window = 100000;  // measure the DWA, never a (cheaper) recovery step
  control::CarrotDwa c(p);
  if (!c.set_path(s.path)) state.SkipWithError("set_path failed");
  for (auto _ : state) {
    auto out = c.compute(s.in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_CarrotDwaCompute)->Unit(benchmark::kMicrosecond);

void BM_WaypointCompute(benchmark::State& state) {
  LocalScene s;
  control::Waypoint::Params p;
  p.replan_steps = 0;
  control::Waypoint c(p);
  if (!c.set_path(s.path)) state.SkipWithError("set_path failed");
  for (auto _ : state) {
    auto out = c.compute(s.in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_WaypointCompute)->Unit(benchmark::kMicrosecond);

/// A dungeon-like 640 x 480 truth (rooms on an 8 x 6 lattice joined by 6-px corridors), a
/// belief that knows a disc of 200 px around the robot, a lattice roadmap over the known free
/// space and 50 frontier nodes on the known/unknown border.
struct Decision {
  Scenario truth;
  OccupancyGrid belief;
  Roadmap roadmap;
  std::vector<RoadmapVertex> frontiers;
  NavState state;
  PolicyInput in;

  Decision() {
    const int W = 640, H = 480;
    OccupancyGrid g(W, H, 0.2, {}, Cell::occupied);
    std::mt19937 rng(7);
    auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    auto carve = [&](int x0, int y0, int x1, int y1) {
      for (int y = std::max(1, y0); y <= std::min(H - 2, y1); ++y)
        for (int x = std::max(1, x0); x <= std::min(W - 2, x1); ++x) g.set({x, y}, Cell::free);
    };
    std::vector<CellIndex> centres;
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 8; ++i) {
        const int cx = i * 80 + 40, cy = j * 80 + 40;
        carve(cx - uni(12, 30), cy - uni(12, 30), cx + uni(12, 30), cy + uni(12, 30));
        centres.push_back({cx, cy});
      }
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 8; ++i) {
        const CellIndex c = centres[static_cast<std::size_t>(j * 8 + i)];
        if (i + 1 < 8 && uni(0, 3) > 0) carve(c.x, c.y - 3, c.x + 80, c.y + 3);
        if (j + 1 < 6 && uni(0, 3) > 0) carve(c.x - 3, c.y, c.x + 3, c.y + 80);
      }
    truth.ground_truth = g;
    const CellIndex robot_cell{280, 200};
    carve(robot_cell.x - 3, robot_cell.y - 3, robot_cell.x + 3, robot_cell.y + 3);
    truth.ground_truth = g;
    belief = OccupancyGrid(W, H, 0.2, {}, Cell::unknown);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (std::hypot(x - robot_cell.x, y - robot_cell.y) < 200.0)
          belief.set({x, y}, g.at(CellIndex{x, y}));

    // Lattice roadmap every 10 px over known free cells, 8-connected.
    const int step = 10;
    std::vector<RoadmapVertex> lattice(static_cast<std::size_t>((W / step) * (H / step)),
                                       no_vertex);
    auto at = [&](int i, int j) -> RoadmapVertex& {
      return lattice[static_cast<std::size_t>(j * (W / step) + i)];
    };
    for (int j = 0; j < H / step; ++j)
      for (int i = 0; i < W / step; ++i) {
        const CellIndex c{i * step + step / 2, j * step + step / 2};
        if (belief.at(c) == Cell::free) at(i, j) = add_node(roadmap, belief.center(c));
      }
    for (int j = 0; j < H / step; ++j)
      for (int i = 0; i < W / step; ++i) {
        if (at(i, j) == no_vertex) continue;
        for (auto [di, dj] :
             {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{-1, 1}}) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b >= H / step || a >= W / step || at(a, b) == no_vertex) continue;
          const Point2 m = 0.5 * (roadmap[at(i, j)].position + roadmap[at(a, b)].position);
          if (belief.at(m) == Cell::free) connect(roadmap, at(i, j), at(a, b));
        }
      }
    // Frontier cells: known free with an unknown 4-neighbour; 50 of them, evenly spread.
    std::vector<CellIndex> border;
    for (int y = 1; y < H - 1; ++y)
      for (int x = 1; x < W - 1; ++x) {
        if (belief.at(CellIndex{x, y}) != Cell::free) continue;
        for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}})
          if (belief.at(CellIndex{x + dx, y + dy}) == Cell::unknown) {
            border.push_back({x, y});
            break;
          }
      }
    const auto robot_v = add_node(roadmap, belief.center(robot_cell), NodeCategory::robot);
    auto nearest = [&](Point2 p) {
      RoadmapVertex best = no_vertex;
      double bd = 1e18;
      for (RoadmapVertex v = 0; v < boost::num_vertices(roadmap); ++v) {
        if (v == robot_v || roadmap[v].category == NodeCategory::frontier) continue;
        const double d = distance(roadmap[v].position, p);
        if (d < bd) {
          bd = d;
          best = v;
        }
      }
      return best;
    };
    connect(roadmap, robot_v, nearest(roadmap[robot_v].position));
    in.positions.push_back(roadmap[robot_v].position);
    in.vertices.push_back(robot_v);
    const std::size_t n = std::min<std::size_t>(50, border.size());
    for (std::size_t k = 0; k < n; ++k) {
      const CellIndex c = border[k * border.size() / n];
      const auto v = add_node(roadmap, belief.center(c), NodeCategory::frontier);
      connect(roadmap, v, nearest(roadmap[v].position));
      frontiers.push_back(v);
      in.positions.push_back(roadmap[v].position);
      in.vertices.push_back(v);
      in.action_indices.push_back(static_cast<std::int32_t>(k + 1));
      in.edges.push_back({0, static_cast<std::int32_t>(k + 1)});
    }
    in.features =
        FeatureMatrix::Zero(static_cast<Eigen::Index>(in.positions.size()), feature::count);
    in.robot_index = 0;
    state.roadmap = &roadmap;
    state.belief = &belief;
    state.robot = {roadmap[robot_v].position.x, roadmap[robot_v].position.y, 0.0};
    state.robot_vertex = robot_v;
    state.goal = g.center({600, 440});
    state.frontier_nodes = frontiers;
  }
};

const Decision& decision() {
  static const Decision d;
  return d;
}

void BM_UtilitySelect(benchmark::State& state) {
  const Decision& d = decision();
  policies::Utility p(policies::Utility::Params{});
  const PolicyContext ctx{&d.state, nullptr};
  for (auto _ : state) benchmark::DoNotOptimize(p.select(d.in, ctx));
  state.counters["actions"] = static_cast<double>(d.in.action_count());
}
BENCHMARK(BM_UtilitySelect)->Unit(benchmark::kMicrosecond);

/// New belief every decision: the field is recomputed (reset() drops the cache).
template <class P>
void BM_GeodesicSelectCold(benchmark::State& state) {
  const Decision& d = decision();
  P p(typename P::Params{});
  const PolicyContext ctx{&d.state, &d.truth};
  for (auto _ : state) {
    p.reset(0);
    benchmark::DoNotOptimize(p.select(d.in, ctx));
  }
  state.counters["vertices"] = static_cast<double>(boost::num_vertices(d.roadmap));
}
/// Same belief again (the navigator asking twice in one decision): the cached field.
template <class P>
void BM_GeodesicSelectCached(benchmark::State& state) {
  const Decision& d = decision();
  P p(typename P::Params{});
  const PolicyContext ctx{&d.state, &d.truth};
  benchmark::DoNotOptimize(p.select(d.in, ctx));
  for (auto _ : state) benchmark::DoNotOptimize(p.select(d.in, ctx));
}
BENCHMARK(BM_GeodesicSelectCold<policies::Optimistic>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicSelectCached<policies::Optimistic>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GeodesicSelectCold<policies::Oracle>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicSelectCached<policies::Oracle>)->Unit(benchmark::kMicrosecond);

}  // namespace
