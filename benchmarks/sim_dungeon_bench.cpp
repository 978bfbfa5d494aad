// The sensing cost on dataset-like maps: scan + belief update at the free poses of generated
// complex dungeons (the sim suite's own map is more open than the dataset, so its beams are
// longer). Same protocol as BM_sim_scan_integrate: one belief that fills up over the poses.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/sim/lidar.hpp"

namespace {

using namespace pegnav;

void BM_sim_scan_integrate_dungeon(benchmark::State& st) {
  const Scenario s = generate_dungeon(Difficulty::complex, static_cast<std::uint64_t>(st.range(0)))
                         .value();
  const OccupancyGrid& truth = s.ground_truth;
  // Every 40th free cell (with a 0.4 m margin) as a pose, headings varied.
  std::vector<Pose2> poses;
  for (int y = 0, i = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const Point2 c = truth.center({x, y});
      if (truth.at(CellIndex{x, y}) == Cell::free && ++i % 40 == 0)
        poses.push_back(Pose2{c.x, c.y, 0.1 * static_cast<double>(i % 63)});
    }
  const Lidar lidar;
  std::mt19937_64 rng(1);
  OccupancyGrid belief(truth.width(), truth.height(), truth.resolution(), truth.origin(),
                       Cell::unknown);
  Scan scan;
  std::vector<CellIndex> fresh;
  std::size_t k = 0;
  for (auto _ : st) {
    lidar.scan_into(truth, poses[k++ % poses.size()], {}, rng, scan);
    fresh.clear();
    benchmark::DoNotOptimize(integrate(belief, scan, &fresh));
  }
  st.counters["poses"] = static_cast<double>(poses.size());
}

}  // namespace

BENCHMARK(BM_sim_scan_integrate_dungeon)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
