// The geodesic field from the goal as a belief grows (issue 20, item 3): the belief of a
// robot driving the ground-truth route of a generated complex dungeon, scanning every 0.5 m,
// taken every 5 m (the trainer's decision cadence); one iteration brings the cache of the
// optimistic policy from one taken belief to the next. `update` repairs the last field
// (GoalFieldCache's incremental path), `compute` computes it from scratch as before.
#include <benchmark/benchmark.h>

#include <map>
#include <random>
#include <vector>

#include "pegnav/geodesic/geodesic_cost.hpp"
#include "pegnav/mapgen/generator.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/world/geodesic.hpp"

namespace {

using namespace pegnav;

/// The beliefs of the drive, one per 5 m, and the goal.
struct Drive {
  std::vector<OccupancyGrid> beliefs;
  Point2 goal;
};

const Drive& drive(std::uint64_t seed) {
  static std::map<std::uint64_t, Drive> cache;
  auto [it, fresh] = cache.try_emplace(seed);
  if (!fresh) return it->second;
  const Scenario s = generate_dungeon(Difficulty::complex, seed).value();
  const OccupancyGrid& truth = s.ground_truth;
  const Point2 start = s.start.position();
  it->second.goal = s.goals.front();
  const auto path = shortest_path(truth, start, it->second.goal, 0.25);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution(), truth.origin(),
                       Cell::unknown);
  const Lidar lidar;
  std::mt19937_64 rng(1);
  Scan scan;
  double along = 0.0, next_scan = 0.0, next_take = 5.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2 a = path[i - 1], b = path[i];
    const double len = distance(a, b);
    for (; next_scan <= along + len; next_scan += 0.5) {
      const Point2 p = a + ((next_scan - along) / len) * (b - a);
      lidar.scan_into(truth, Pose2{p.x, p.y, 0.0}, {}, rng, scan);
      integrate(belief, scan, nullptr);
      if (next_scan >= next_take) {
        it->second.beliefs.push_back(belief);
        next_take += 5.0;
      }
    }
    along += len;
  }
  return it->second;
}

void BM_goal_field_drive(benchmark::State& st) {
  const bool incremental = st.range(0) == 1;
  const Drive& d = drive(static_cast<std::uint64_t>(st.range(1)));
  GoalFieldCache cache;
  std::size_t k = 0;
  double relabelled = 0.0, cells = 0.0;
  for (auto _ : st) {
    if (k % d.beliefs.size() == 0) {  // back to the start of the drive: a fresh field
      st.PauseTiming();
      cache.clear();
      cache.get(d.beliefs.front(), d.goal, 0.25, true);
      k = 1;
      st.ResumeTiming();
    }
    if (!incremental) cache.clear();
    benchmark::DoNotOptimize(cache.get(d.beliefs[k++], d.goal, 0.25, true));
    relabelled += static_cast<double>(cache.relabelled());
    cells += static_cast<double>(d.beliefs.front().cells().size());
  }
  st.counters["relabelled_share"] = relabelled / cells;
  st.counters["decisions"] = static_cast<double>(d.beliefs.size());
  st.counters["updates"] = static_cast<double>(cache.updates());
}

}  // namespace

BENCHMARK(BM_goal_field_drive)
    ->ArgNames({"incremental", "seed"})
    ->ArgsProduct({{0, 1}, {1, 2, 3}})
    ->Unit(benchmark::kMicrosecond);
