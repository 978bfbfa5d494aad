// The learned policy's costs (LibTorch; a separate executable so that pegnav_bench does not
// load torch), with the shipped model's network sizes: one greedy network decision (batching +
// actor forward + argmax) at policy-graph sizes 20 / 100 / 500, the planner inputs (geodesic
// field + per-node costs) on a generated complex dungeon, and one SAC update (batch 32, the
// training config's) at typical graph sizes. Second argument: LibTorch intra-op threads.
#include <benchmark/benchmark.h>

#include <random>

#include "learned/learned_policy.hpp"
#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"
#include "pegnav/mapgen/generator.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/train/sac.hpp"
#include "random_graphs.hpp"

namespace {

using namespace pegnav;

/// A path-extended-like graph: `n` nodes, a path of 3/4 of them (robot first), the rest
/// frontiers hanging off random path nodes; `features` columns (the model's).
std::shared_ptr<PolicyInput> graph(int n, std::uint64_t seed, std::int64_t features) {
  const int path = std::max(1, 3 * n / 4);
  return std::make_shared<PolicyInput>(learned::test::random_graph(path, n - path, seed, features));
}

/// The shipped model (its sizes and weights), or the default sizes when it is missing.
learned::Actor shipped() {
  auto a = learned::load_actor(PEGNAV_SHIPPED_MODEL);
  if (a) return *a;
  torch::manual_seed(0);
  return learned::Actor(learned::NetworkConfig{});
}

void BM_learned_decision(benchmark::State& st) {
  policies::tune_allocator_for_torch();
  torch::set_num_threads(static_cast<int>(st.range(1)));
  learned::Actor actor = shipped();
  actor->eval();
  const auto g = graph(static_cast<int>(st.range(0)), 1, actor->config.features);
  const PolicyInput* gs[] = {g.get()};
  for (auto _ : st) {
    c10::InferenceMode guard;
    const auto batch = learned::make_batch(gs, actor->config.hops, actor->config.features);
    benchmark::DoNotOptimize(actor->forward(batch).argmax().item<std::int64_t>());
  }
  st.counters["nodes"] = static_cast<double>(st.range(0));
  st.counters["embedding"] = static_cast<double>(actor->config.embedding);
}
BENCHMARK(BM_learned_decision)
    ->Args({20, 1})->Args({100, 1})->Args({500, 1})->Args({100, 2})
    ->Unit(benchmark::kMillisecond);

/// Planner inputs of a 100-node graph on generated complex dungeon 7: the belief knows the
/// ground truth within 15 m of the start (unknown elsewhere, so the optimistic field changes
/// with every decision and is computed each time, as in an episode); the nodes sit on known
/// free cells, a path of 3/4 of them with the rest as frontiers.
void BM_planner_inputs(benchmark::State& st) {
  auto sc = generate_dungeon(Difficulty::complex, 7);
  if (!sc) {
    st.SkipWithError(sc.error().message.c_str());
    return;
  }
  OccupancyGrid belief = sc->ground_truth;
  const Point2 start = sc->start.position();
  std::vector<Point2> known_free;
  for (int y = 0; y < belief.height(); ++y)
    for (int x = 0; x < belief.width(); ++x) {
      const Point2 c = belief.center({x, y});
      if (distance(c, start) > 15.0)
        belief.set({x, y}, Cell::unknown);
      else if (belief.at(CellIndex{x, y}) == Cell::free)
        known_free.push_back(c);
    }
  const int n = 100;
  auto in = graph(n, 3, feature::count);
  Roadmap roadmap;
  std::mt19937_64 rng(5);
  for (int i = 0; i < n; ++i) {
    in->positions[static_cast<std::size_t>(i)] =
        i == 0 ? start : known_free[uniform_index(rng, known_free.size())];
    in->vertices[static_cast<std::size_t>(i)] =
        add_node(roadmap, in->positions[static_cast<std::size_t>(i)]);
  }
  for (const auto& e : in->edges)
    connect(roadmap, static_cast<RoadmapVertex>(e[0]), static_cast<RoadmapVertex>(e[1]));
  NavState state;
  state.roadmap = &roadmap;
  state.belief = &belief;
  state.robot = sc->start;
  state.robot_vertex = 0;
  state.goal = sc->goals.front();
  learned::PlannerInputs planner(st.range(0));
  for (auto _ : st) {
    planner.reset();  // a new belief each decision
    benchmark::DoNotOptimize(planner.augment(*in, state));
  }
  st.counters["cells"] = static_cast<double>(belief.width()) * belief.height();
}
// The argument is the planner_inputs level (2 adds the layout columns).
BENCHMARK(BM_planner_inputs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_sac_update(benchmark::State& st) {
  policies::tune_allocator_for_torch();
  train::set_torch_threads(static_cast<int>(st.range(1)));
  train::SacAgent agent(shipped()->config, train::SacParams{}, 0);
  train::ReplayBuffer replay(2048);
  std::mt19937_64 rng(2);
  const int lo = static_cast<int>(st.range(0)) / 2, hi = 3 * static_cast<int>(st.range(0)) / 2;
  auto size = [&](std::mt19937_64& r) { return uniform_int(r, lo, hi); };
  for (int i = 0; i < 512; ++i) {
    const std::int64_t f = agent.network().features;
    auto s = graph(size(rng), rng(), f), n = graph(size(rng), rng(), f);
    replay.push({s, 0, -0.1, n, i % 20 == 0, {}});
  }
  for (auto _ : st) benchmark::DoNotOptimize(agent.update(replay.sample(32, rng)));
  st.counters["updates/s"] = benchmark::Counter(static_cast<double>(st.iterations()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_sac_update)->Args({60, 1})->Args({60, 2})->Args({150, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
