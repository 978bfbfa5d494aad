// Dispatch cost of one frontier-policy decision: a direct call on the concept model, a call
// through the runtime interface (adapter, virtual), and a call into the dlopen'ed plugin.
// Same policy (nearest_to_goal), same input; the argument is the number of action nodes.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "nearest_to_goal/nearest_to_goal.hpp"
#include "pegnav/core/runtime.hpp"
#include "pegnav/plugin/registry.hpp"

namespace {

using namespace pegnav;

PolicyInput make_input(int actions) {
  PolicyInput in;
  in.positions.push_back({0, 0});
  in.vertices.push_back(0);
  for (int i = 0; i < actions; ++i) {
    in.positions.push_back({std::cos(i * 0.7) * (5 + i % 7), std::sin(i * 0.7) * (5 + i % 7)});
    in.vertices.push_back(static_cast<RoadmapVertex>(i + 1));
    in.action_indices.push_back(i + 1);
  }
  in.features = FeatureMatrix::Zero(static_cast<Eigen::Index>(in.positions.size()), feature::count);
  in.robot_index = 0;
  return in;
}

struct Fixture {
  PolicyInput input;
  NavState state;
  PolicyContext ctx;
  explicit Fixture(int actions) : input(make_input(actions)) {
    state.goal = {40, 30};
    ctx.state = &state;
  }
};

void BM_dispatch_direct(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  policies::NearestToGoal p(policies::NearestToGoal::Params{});
  for (auto _ : st) benchmark::DoNotOptimize(p.select(f.input, f.ctx));
}

void BM_dispatch_runtime_interface(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  auto p = make_runtime<policies::NearestToGoal>(ParamBlock{});
  FrontierPolicyInterface* iface = p.value().get();
  for (auto _ : st) benchmark::DoNotOptimize(iface->select(f.input, f.ctx));
}

void BM_dispatch_dlopen_plugin(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  Registry reg;
  reg.scan(Registry::default_search_path());
  ParamBlock b;
  b.plugin = "nearest_to_goal";
  b.path = "bench";
  auto p = reg.create<FrontierPolicyInterface>(b);
  if (!p) {
    st.SkipWithError(p.error().message.c_str());
    return;
  }
  for (auto _ : st) benchmark::DoNotOptimize((*p)->select(f.input, f.ctx));
}

}  // namespace

BENCHMARK(BM_dispatch_direct)->Arg(1)->Arg(16)->Arg(128);
BENCHMARK(BM_dispatch_runtime_interface)->Arg(1)->Arg(16)->Arg(128);
BENCHMARK(BM_dispatch_dlopen_plugin)->Arg(1)->Arg(16)->Arg(128);
