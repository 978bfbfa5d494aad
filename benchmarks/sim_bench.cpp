// pegnav::sim hot paths on a dungeon-like map built in code (640 x 480 cells at 0.2 m, rooms
// joined by corridors, like the paper's maps): one 720-beam, 16 m LiDAR scan, the belief
// update, both together, and the local window cut each control step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pegnav/sim/crowd.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

namespace {

using namespace pegnav;

void fill(OccupancyGrid& g, int x0, int y0, int x1, int y1, Cell c) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) g.set({x, y}, c);
}

/// Rooms of 5-14 m on a 16 m lattice, joined by 1-1.8 m corridors; free fraction ~0.3.
OccupancyGrid dungeon(std::vector<Pose2>* poses) {
  const int w = 640, h = 480, block = 80;
  OccupancyGrid g(w, h, 0.2, {}, Cell::occupied);
  std::mt19937_64 rng(2024);
  auto uni = [&](int lo, int hi) {
    return lo + static_cast<int>(rng() % static_cast<unsigned>(hi - lo + 1));
  };
  const int bx = w / block, by = h / block;
  std::vector<CellIndex> c(static_cast<std::size_t>(bx * by));
  for (int j = 0; j < by; ++j)
    for (int i = 0; i < bx; ++i) {
      const int rw = uni(25, 70), rh = uni(25, 70);
      const int x0 = i * block + uni(4, block - rw - 4), y0 = j * block + uni(4, block - rh - 4);
      fill(g, x0, y0, x0 + rw - 1, y0 + rh - 1, Cell::free);
      // A pillar or two, so that rooms are not plain boxes.
      fill(g, x0 + rw / 3, y0 + rh / 3, x0 + rw / 3 + 2, y0 + rh / 3 + 2, Cell::occupied);
      c[static_cast<std::size_t>(j * bx + i)] = {x0 + rw / 2, y0 + rh / 2};
    }
  for (int j = 0; j < by; ++j)
    for (int i = 0; i < bx; ++i) {
      const CellIndex a = c[static_cast<std::size_t>(j * bx + i)];
      const int half = uni(2, 4);
      if (i + 1 < bx) {
        const CellIndex b = c[static_cast<std::size_t>(j * bx + i + 1)];
        fill(g, a.x, a.y - half, b.x, a.y + half, Cell::free);
        fill(g, b.x - half, std::min(a.y, b.y), b.x + half, std::max(a.y, b.y), Cell::free);
      }
      if (j + 1 < by) {
        const CellIndex b = c[static_cast<std::size_t>((j + 1) * bx + i)];
        fill(g, a.x - half, a.y, a.x + half, b.y, Cell::free);
        fill(g, std::min(a.x, b.x), b.y - half, std::max(a.x, b.x), b.y + half, Cell::free);
      }
    }
  // Sensor poses: random free points, as a robot visits rooms and corridors.
  poses->clear();
  while (poses->size() < 256) {
    const Point2 p{0.2 * uni(0, w - 1) + 0.1, 0.2 * uni(0, h - 1) + 0.1};
    if (!disc_collides(g, p, 0.25)) poses->push_back({p.x, p.y, 0.001 * uni(0, 6283) - 3.14});
  }
  return g;
}

struct World {
  std::vector<Pose2> poses;
  OccupancyGrid truth = dungeon(&poses);
};

const World& world() {
  static const World w;
  return w;
}

/// The machine is shared: with --benchmark_repetitions=N the fastest repetition is the
/// least disturbed estimate of the cost on one core.
double fastest(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

OccupancyGrid unknown_like(const OccupancyGrid& g) {
  return OccupancyGrid(g.width(), g.height(), g.resolution(), g.origin(), Cell::unknown);
}

void BM_sim_lidar_scan(benchmark::State& st) {
  const auto& w = world();
  const Lidar lidar(LidarParams{16.0, 0.5, 0.0});
  std::mt19937_64 rng(1);
  Scan s;
  std::size_t k = 0;
  for (auto _ : st) {
    lidar.scan_into(w.truth, w.poses[k++ % w.poses.size()], {}, rng, s);
    benchmark::DoNotOptimize(s.ranges.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * 720);
}
BENCHMARK(BM_sim_lidar_scan)->ComputeStatistics("min", fastest)->Unit(benchmark::kMicrosecond);

void BM_sim_lidar_scan_noise_crowd(benchmark::State& st) {
  const auto& w = world();
  const Lidar lidar(LidarParams{16.0, 0.5, 0.02});
  Crowd crowd(CrowdParams{30, 0.6, 0.3}, w.truth, 4, {0.0, 0.0});
  std::mt19937_64 rng(1);
  Scan s;
  std::size_t k = 0;
  for (auto _ : st) {
    lidar.scan_into(w.truth, w.poses[k++ % w.poses.size()], crowd.obstacles(), rng, s);
    benchmark::DoNotOptimize(s.ranges.data());
  }
}
BENCHMARK(BM_sim_lidar_scan_noise_crowd)
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMicrosecond);

/// Belief update alone, into a belief that has already seen the scan (the steady state of a
/// robot that moves 0.1 m per step: most cells along the beams are known).
void BM_sim_integrate_known(benchmark::State& st) {
  const auto& w = world();
  const Lidar lidar;
  std::mt19937_64 rng(1);
  std::vector<Scan> scans(w.poses.size());
  auto belief = unknown_like(w.truth);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    lidar.scan_into(w.truth, w.poses[i], {}, rng, scans[i]);
    (void)integrate(belief, scans[i]);
  }
  std::vector<CellIndex> fresh;
  std::size_t k = 0;
  for (auto _ : st) {
    fresh.clear();
    benchmark::DoNotOptimize(integrate(belief, scans[k++ % scans.size()], &fresh));
  }
}
BENCHMARK(BM_sim_integrate_known)->ComputeStatistics("min", fastest)->Unit(benchmark::kMicrosecond);

/// Belief update into an unknown belief (every cell along the beams changes); the reset of
/// the belief is excluded from the timing.
void BM_sim_integrate_fresh(benchmark::State& st) {
  const auto& w = world();
  const Lidar lidar;
  std::mt19937_64 rng(1);
  std::vector<Scan> scans(w.poses.size());
  for (std::size_t i = 0; i < scans.size(); ++i)
    lidar.scan_into(w.truth, w.poses[i], {}, rng, scans[i]);
  auto belief = unknown_like(w.truth);
  std::vector<CellIndex> fresh;
  std::size_t k = 0;
  for (auto _ : st) {
    st.PauseTiming();
    std::fill(belief.cells().begin(), belief.cells().end(), Cell::unknown);
    fresh.clear();
    st.ResumeTiming();
    benchmark::DoNotOptimize(integrate(belief, scans[k++ % scans.size()], &fresh));
  }
}
BENCHMARK(BM_sim_integrate_fresh)->ComputeStatistics("min", fastest)->Unit(benchmark::kMicrosecond);

/// The per-step sensing cost of an episode: scan + integrate at free poses in turn, into one
/// belief that fills up as in a run (after one pass over the poses it is the steady state).
void BM_sim_scan_integrate(benchmark::State& st) {
  const auto& w = world();
  const Lidar lidar;
  std::mt19937_64 rng(1);
  auto belief = unknown_like(w.truth);
  Scan s;
  std::vector<CellIndex> fresh;
  std::size_t k = 0;
  for (auto _ : st) {
    lidar.scan_into(w.truth, w.poses[k++ % w.poses.size()], {}, rng, s);
    fresh.clear();
    benchmark::DoNotOptimize(integrate(belief, s, &fresh));
  }
}
BENCHMARK(BM_sim_scan_integrate)->ComputeStatistics("min", fastest)->Unit(benchmark::kMicrosecond);

void BM_sim_local_window(benchmark::State& st) {
  const auto& w = world();
  auto belief = w.truth;  // content does not matter for a copy
  const double half = static_cast<double>(st.range(0));
  std::size_t k = 0;
  for (auto _ : st) {
    const Pose2 p = w.poses[k++ % w.poses.size()];
    benchmark::DoNotOptimize(local_window(belief, p.position(), half));
  }
}
BENCHMARK(BM_sim_local_window)
    ->ComputeStatistics("min", fastest)
    ->Arg(6)
    ->Arg(16)
    ->Unit(benchmark::kMicrosecond);

void BM_sim_sweep_collides(benchmark::State& st) {
  const auto& w = world();
  const double len = static_cast<double>(st.range(0)) / 10.0;
  std::size_t k = 0;
  for (auto _ : st) {
    const Pose2 p = w.poses[k++ % w.poses.size()];
    const Point2 b{p.x + len * std::cos(p.theta), p.y + len * std::sin(p.theta)};
    benchmark::DoNotOptimize(sweep_collides(w.truth, p.position(), b, 0.25));
  }
}
BENCHMARK(BM_sim_sweep_collides)
    ->ComputeStatistics("min", fastest)
    ->Arg(1)
    ->Arg(80)
    ->Unit(benchmark::kNanosecond);

void BM_sim_crowd_step(benchmark::State& st) {
  const auto& w = world();
  Crowd crowd(CrowdParams{static_cast<int>(st.range(0)), 0.6, 0.3}, w.truth, 4, {0.0, 0.0});
  for (auto _ : st) {
    crowd.step(0.1);
    benchmark::DoNotOptimize(crowd.obstacles().data());
  }
}
BENCHMARK(BM_sim_crowd_step)
    ->ComputeStatistics("min", fastest)
    ->Arg(30)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
