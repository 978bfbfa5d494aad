// Roadmap micro-benchmarks: one roadmap update per scan, every graph extractor and A*, at
// roadmap sizes of 100 / 1,000 / 10,000 nodes (the size is each benchmark's last argument).
//
// Extractors and A* run on a synthetic roadmap (a jittered 1.2 m lattice, ~6 edges per node)
// with a fixed trajectory of 40 path nodes and 20 frontier nodes, so that only G_r grows
// with the argument: path_extended must stay flat, full_roadmap grows with G_r.
// The update runs the real builder on a procedurally drawn open map explored along a
// lawn-mower route until the roadmap holds N nodes, then times the next scan's update.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "../plugins/graph_extractor/adjacent/adjacent.hpp"
#include "../plugins/graph_extractor/clustered_frontiers/clustered_frontiers.hpp"
#include "../plugins/graph_extractor/full_roadmap/full_roadmap.hpp"
#include "../plugins/graph_extractor/isolated_frontiers/isolated_frontiers.hpp"
#include "../plugins/graph_extractor/path_extended/path_extended.hpp"
#include "../plugins/graph_extractor/trajectory_graph/trajectory_graph.hpp"
#include "pegnav/core/random.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "pegnav/roadmap/roadmap_builder.hpp"
#include "roadmap_worlds.hpp"  // maps and the ray-cast reveal

namespace {

using namespace pegnav;

struct Synthetic {
  Roadmap g;
  std::vector<RoadmapVertex> path, frontiers;
  NavState s;
  int side = 0;
};

/// N nodes on a jittered lattice, a serpentine trajectory of 40 path nodes in one corner and
/// 20 frontier nodes just outside it.
const Synthetic& synthetic(int n) {
  static std::map<int, std::unique_ptr<Synthetic>> cache;
  auto& slot = cache[n];
  if (slot) return *slot;
  slot = std::make_unique<Synthetic>();
  Synthetic& w = *slot;
  w.side = static_cast<int>(std::ceil(std::sqrt(n)));
  std::mt19937_64 rng(7);
  auto id = [&](int x, int y) { return static_cast<RoadmapVertex>(y * w.side + x); };
  for (int i = 0; i < n; ++i)
    add_node(w.g, {1.2 * (i % w.side) + uniform_real(rng, -0.3, 0.3),
                   1.2 * (i / w.side) + uniform_real(rng, -0.3, 0.3)});
  for (int i = 0; i < n; ++i) {
    const int x = i % w.side, y = i / w.side;
    for (auto [dx, dy] : {std::pair{1, 0}, {0, 1}, {1, 1}})
      if (x + dx < w.side && static_cast<int>(id(x + dx, y + dy)) < n)
        connect(w.g, id(x, y), id(x + dx, y + dy));
  }
  for (int y = 0; y < 5; ++y)  // serpentine over an 8 x 5 block
    for (int k = 0; k < 8; ++k) {
      const int x = (y % 2 == 0) ? k : 7 - k;
      w.path.push_back(id(x, y));
      w.g[id(x, y)].category = NodeCategory::path;
    }
  w.g[w.path.back()].category = NodeCategory::robot;
  for (int x = 0; x < 8; ++x) w.frontiers.push_back(id(x, 5));  // the row above the block
  for (int y = 0; y < 6; ++y) w.frontiers.push_back(id(8, y));  // the column to its right
  for (int y = 0; y < 6 && w.frontiers.size() < 20; ++y) w.frontiers.push_back(id(9, y));
  for (auto f : w.frontiers) {
    w.g[f].category = NodeCategory::frontier;
    w.g[f].observed_from = nearest_vertex(w.g, w.g[f].position);  // itself; fixed below
    double best = 1e18;
    for (auto p : w.path)
      if (distance(w.g[p].position, w.g[f].position) < best) {
        best = distance(w.g[p].position, w.g[f].position);
        w.g[f].observed_from = p;
      }
  }
  w.s.roadmap = &w.g;
  w.s.robot_vertex = w.path.back();
  w.s.robot = {w.g[w.path.back()].position.x, w.g[w.path.back()].position.y, 0.0};
  w.s.goal = {1.2 * w.side, 1.2 * w.side};
  w.s.path_nodes = w.path;
  w.s.frontier_nodes = w.frontiers;
  w.s.replan_distance = 4.0;
  w.s.observation_radius = 1.5;
  return w;
}

template <class X>
void BM_extract(benchmark::State& st) {
  const Synthetic& w = synthetic(static_cast<int>(st.range(0)));
  X x(typename X::Params{});
  std::size_t nodes = 0;
  for (auto _ : st) {
    auto in = x.extract(w.s);
    nodes = in->node_count();
    benchmark::DoNotOptimize(in);
  }
  st.counters["policy_nodes"] = static_cast<double>(nodes);
}

void BM_extract_path_extended_from_scratch(benchmark::State& st) {
  const Synthetic& w = synthetic(static_cast<int>(st.range(0)));
  for (auto _ : st)
    benchmark::DoNotOptimize(extractors::PathExtended::extract_from_scratch(w.s, {}));
}

void BM_astar(benchmark::State& st) {
  const Synthetic& w = synthetic(static_cast<int>(st.range(0)));
  const auto n = boost::num_vertices(w.g);
  std::size_t len = 0;
  for (auto _ : st) {  // corner to opposite corner: the longest search
    auto p = astar(w.g, 0, n - 1);
    len = p ? p->size() : 0;
    benchmark::DoNotOptimize(p);
  }
  st.counters["path_vertices"] = static_cast<double>(len);
}

/// A builder explored to `n` nodes, plus the next scan (belief after it, its new cells).
struct UpdateCase {
  RoadmapBuilder builder;
  OccupancyGrid belief_after;
  std::vector<CellIndex> fresh;
  Pose2 pose;
};

const UpdateCase& update_case(int n) {
  static std::map<int, std::unique_ptr<UpdateCase>> cache;
  auto& slot = cache[n];
  if (slot) return *slot;
  const double area = n / 0.25;  // >= 0.25 nodes per m^2 explored with the defaults
  const int cells = static_cast<int>(std::ceil(std::sqrt(area) / 0.2)) + 80;
  OccupancyGrid truth = testing::random_rooms(3, cells, cells, cells * cells / 4000);
  OccupancyGrid belief(cells, cells, 0.2);
  RoadmapBuilder b(RoadmapParams{}, 1);
  std::vector<CellIndex> fresh;
  const double lo = 4.0, hi = cells * 0.2 - 4.0;
  for (double y = lo;; y += 24.0) {
    for (double t = lo; t <= hi; t += 0.5) {
      const double x = (static_cast<int>((y - lo) / 24.0) % 2 == 0) ? t : hi + lo - t;
      const Point2 p{x, std::min(y, hi)};
      if (truth.at(p) != Cell::free) continue;
      fresh.clear();
      testing::reveal(truth, belief, p, 16.0, fresh);
      if (static_cast<int>(boost::num_vertices(b.graph())) >= n && !fresh.empty()) {
        slot = std::make_unique<UpdateCase>(UpdateCase{b, belief, fresh, {p.x, p.y, 0.0}});
        return *slot;
      }
      b.update(belief, fresh, {p.x, p.y, 0.0});
    }
    if (y >= hi) break;
  }
  slot = std::make_unique<UpdateCase>(UpdateCase{b, belief, fresh, {hi, hi, 0.0}});
  return *slot;
}

void BM_roadmap_update(benchmark::State& st) {
  const UpdateCase& c = update_case(static_cast<int>(st.range(0)));
  std::unique_ptr<RoadmapBuilder> b;
  for (auto _ : st) {
    st.PauseTiming();
    b.reset();  // the copy and its destruction stay out of the timed region
    b = std::make_unique<RoadmapBuilder>(c.builder);
    st.ResumeTiming();
    b->update(c.belief_after, c.fresh, c.pose);
    benchmark::DoNotOptimize(b->robot_vertex());
  }
  const auto& u = b->last_update();
  st.counters["added"] = static_cast<double>(u.nodes_added);
  st.counters["edges"] = static_cast<double>(u.edges_added);
  st.counters["rescanned"] = static_cast<double>(u.frontiers_rescanned + u.known_rechecked);
  st.counters["nodes"] = static_cast<double>(boost::num_vertices(c.builder.graph()));
  st.counters["new_cells"] = static_cast<double>(c.fresh.size());
  st.counters["frontiers"] = static_cast<double>(c.builder.frontier_nodes().size());
}

template <class X>
void register_extractor(const char* name) {
  benchmark::RegisterBenchmark((std::string("BM_extract/") + name).c_str(), BM_extract<X>)
      ->Arg(100)
      ->Arg(1000)
      ->Arg(10000)
      ->Unit(benchmark::kMicrosecond);
}

const bool registered = [] {
  register_extractor<extractors::PathExtended>("path_extended");
  register_extractor<extractors::FullRoadmap>("full_roadmap");
  register_extractor<extractors::TrajectoryGraph>("trajectory_graph");
  register_extractor<extractors::ClusteredFrontiers>("clustered_frontiers");
  register_extractor<extractors::IsolatedFrontiers>("isolated_frontiers");
  register_extractor<extractors::Adjacent>("adjacent");
  benchmark::RegisterBenchmark("BM_extract/path_extended_from_scratch",
                               BM_extract_path_extended_from_scratch)
      ->Arg(100)
      ->Arg(1000)
      ->Arg(10000)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_astar", BM_astar)
      ->Arg(100)
      ->Arg(1000)
      ->Arg(10000)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_roadmap_update", BM_roadmap_update)
      ->Arg(100)
      ->Arg(1000)
      ->Arg(10000)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
