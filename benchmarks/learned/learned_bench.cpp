// The learned policy's costs (LibTorch; a separate executable so that pegnav_bench does not
// load torch), with the shipped model's network sizes: one greedy network decision (batching +
// actor forward + argmax) at policy-graph sizes 20 / 100 / 500, the planner inputs (geodesic
// field + per-node costs) on a generated complex dungeon, one decision of learned_subgoal, and
// one SAC update (batch 32, the training config's) at typical graph sizes. Second argument: LibTorch intra-op threads.
#include <benchmark/benchmark.h>

#include <random>

#include "learned/learned_policy.hpp"
#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"
#include "learned/subgoal_net.hpp"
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

/// A decision's situation on generated complex dungeon 7: the belief knows the ground truth
/// within 15 m of the start (unknown elsewhere, so the optimistic field changes with every
/// decision and is computed each time, as in an episode); a policy graph of `n` nodes on known
/// free cells, a path of 3/4 of them with the rest as frontiers (`frontiers` > 0: that many
/// instead); a roadmap of the graph's nodes and edges plus `extra` vertices, each joined to a
/// random earlier one (a roadmap is larger than the graph drawn from it).
struct Situation {
  OccupancyGrid belief;
  std::shared_ptr<PolicyInput> in;
  Roadmap roadmap;
  NavState state;
};
std::unique_ptr<Situation> situation(int n, int frontiers, int extra, std::string& error) {
  auto sc = generate_dungeon(Difficulty::complex, 7);
  if (!sc) {
    error = sc.error().message;
    return nullptr;
  }
  auto s = std::make_unique<Situation>();
  s->belief = sc->ground_truth;
  const Point2 start = sc->start.position();
  std::vector<Point2> known_free;
  for (int y = 0; y < s->belief.height(); ++y)
    for (int x = 0; x < s->belief.width(); ++x) {
      const Point2 c = s->belief.center({x, y});
      if (distance(c, start) > 15.0)
        s->belief.set({x, y}, Cell::unknown);
      else if (s->belief.at(CellIndex{x, y}) == Cell::free)
        known_free.push_back(c);
    }
  const int path = frontiers > 0 ? n - frontiers : std::max(1, 3 * n / 4);
  s->in = std::make_shared<PolicyInput>(
      learned::test::random_graph(path, n - path, 3, feature::count));
  std::mt19937_64 rng(5);
  for (int i = 0; i < n; ++i) {
    s->in->positions[static_cast<std::size_t>(i)] =
        i == 0 ? start : known_free[uniform_index(rng, known_free.size())];
    s->in->vertices[static_cast<std::size_t>(i)] =
        add_node(s->roadmap, s->in->positions[static_cast<std::size_t>(i)]);
  }
  for (const auto& e : s->in->edges)
    connect(s->roadmap, static_cast<RoadmapVertex>(e[0]), static_cast<RoadmapVertex>(e[1]));
  for (int i = 0; i < extra; ++i) {
    const auto v = add_node(s->roadmap, known_free[uniform_index(rng, known_free.size())]);
    connect(s->roadmap, v, static_cast<RoadmapVertex>(uniform_index(rng, v)));
  }
  s->state.roadmap = &s->roadmap;
  s->state.belief = &s->belief;
  s->state.robot = sc->start;
  s->state.robot_vertex = 0;
  s->state.goal = sc->goals.front();
  return s;
}

/// Planner inputs of a 100-node graph (the situation above).
void BM_planner_inputs(benchmark::State& st) {
  std::string error;
  auto s = situation(100, 0, 0, error);
  if (!s) {
    st.SkipWithError(error.c_str());
    return;
  }
  learned::PlannerInputs planner(st.range(0));
  for (auto _ : st) {
    planner.reset();  // a new belief each decision
    benchmark::DoNotOptimize(planner.augment(*s->in, s->state));
  }
  st.counters["cells"] = static_cast<double>(s->belief.width()) * s->belief.height();
}
// The argument is the planner_inputs level (2 adds the layout columns).
BENCHMARK(BM_planner_inputs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

/// One decision of learned_subgoal (docs/subgoal.md) with the shipped predictor's sizes: a
/// 100-node graph with 20 frontiers, a roadmap of 100 + range(0) vertices, the ordering search
/// over 8 of them. range(1) = 0: the predictor reads a graph whose planner columns are already
/// appended (batching, forward, 1 + 8 roadmap Dijkstras, the search); 1: the whole decision,
/// the planner columns computed first on a new belief (what an episode pays at each decision).
void BM_subgoal_decision(benchmark::State& st) {
  policies::tune_allocator_for_torch();
  torch::set_num_threads(1);
  learned::SubgoalNet net = [] {
    auto n = learned::load_subgoal_net(PEGNAV_SHIPPED_SUBGOAL_MODEL);
    if (n) return *n;
    torch::manual_seed(0);
    learned::NetworkConfig c;
    c.planner_inputs = 2;
    c.features = feature::count + learned::planner_columns(2);
    return learned::SubgoalNet(c);
  }();
  net->eval();
  std::string error;
  auto s = situation(100, 20, static_cast<int>(st.range(0)), error);
  if (!s) {
    st.SkipWithError(error.c_str());
    return;
  }
  const auto level = net->config.planner_inputs;
  learned::PlannerInputs planner(level > 0 ? level : 1);
  PolicyInput full = *s->in;
  if (level > 0) {
    auto f = planner.augment(*s->in, s->state);
    if (!f) {
      st.SkipWithError(f.error().message.c_str());
      return;
    }
    full = std::move(*f);
  }
  const bool whole = st.range(1) == 1 && level > 0;
  for (auto _ : st) {
    if (whole) planner.reset();  // a new belief each decision
    auto d = whole ? learned::subgoal_decide(net, *s->in, s->state, &planner)
                   : learned::subgoal_decide(net, full, s->state, nullptr);
    benchmark::DoNotOptimize(d);
  }
  st.counters["roadmap_vertices"] = static_cast<double>(boost::num_vertices(s->roadmap));
  st.counters["embedding"] = static_cast<double>(net->config.embedding);
}
BENCHMARK(BM_subgoal_decision)
    ->Args({0, 0})->Args({400, 0})->Args({1900, 0})->Args({400, 1})
    ->Unit(benchmark::kMillisecond);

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
BENCHMARK(BM_sac_update)->Args({60, 1})->Args({60, 2})->Args({150, 2})->Args({500, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
