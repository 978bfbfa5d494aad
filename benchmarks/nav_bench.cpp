// Navigator benchmarks: one full decision step per policy (roadmap update + extraction +
// selection + A*), and evaluation throughput in episodes per minute per fidelity mode.
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include "pegnav/core/random.hpp"
#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/roadmap/planning.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/world/geodesic.hpp"

namespace {

using namespace pegnav;

const Registry& registry() {
  static const Registry reg = [] {
    Registry r;
    r.scan(Registry::default_search_path());
    return r;
  }();
  return reg;
}

Result<Pipeline> make_pipeline(const std::string& policy, const std::string& fidelity,
                               const std::vector<std::string>& overrides = {}) {
  auto cfg = parse_navigator_config(
      "navigator:\n  fidelity: " + fidelity +
          "\n  map_source: {plugin: dungeon_generator, difficulty: complex}\n"
          "  graph_extractor: {plugin: path_extended}\n"
          "  frontier_policy: {plugin: " + policy + "}\n  motion_controller: {plugin: " +
          (fidelity == "waypoint" ? "waypoint" : "carrot_dwa") + "}\n",
      policy + ".yaml", overrides);
  if (!cfg) return std::move(cfg).error();
  return compose(*cfg, registry());
}

/// A mid-episode state: the robot has driven along the ground-truth shortest path towards the
/// goal for 40 m, scanning every 0.5 m.
struct MidEpisode {
  Scenario scenario;
  OccupancyGrid belief;
  RoadmapBuilder builder;
  Lidar lidar;
  Pose2 pose;
  std::mt19937_64 rng{1};
  Scan scan;
  std::vector<CellIndex> fresh;

  explicit MidEpisode(std::uint64_t seed)
      : scenario(generate_dungeon(Difficulty::complex, seed).value()),
        belief(scenario.ground_truth.width(), scenario.ground_truth.height(),
               scenario.ground_truth.resolution(), scenario.ground_truth.origin(),
               Cell::unknown),
        builder(RoadmapParams{}, seed) {
    const auto path = shortest_path(scenario.ground_truth, scenario.start.position(),
                                    scenario.goals[0], 0.25);
    double travelled = 0.0;
    pose = scenario.start;
    for (std::size_t i = 0; i < path.size() && travelled < 40.0; ++i) {
      if (i > 0) travelled += distance(path[i - 1], path[i]);
      pose = Pose2{path[i].x, path[i].y, 0.0};
      sense();
    }
  }
  void sense() {
    lidar.scan_into(scenario.ground_truth, pose, {}, rng, scan);
    fresh.clear();
    integrate(belief, scan, &fresh);
    builder.update(belief, fresh, pose);
  }
};

void BM_decision_step(benchmark::State& st, const std::string& policy) {
  auto p = make_pipeline(policy, "kinematic");
  if (!p) {
    st.SkipWithError(p.error().message.c_str());
    return;
  }
  MidEpisode m(3);
  std::size_t nodes = 0;
  for (auto _ : st) {
    m.sense();
    NavState s = m.builder.nav_state(m.belief, m.pose, m.scenario.goals[0]);
    auto in = p->graph_extractor->extract(s);
    PolicyContext ctx{&s, &m.scenario};
    auto a = p->frontier_policy->select(*in, ctx);
    if (!a) {
      st.SkipWithError(a.error().message.c_str());
      return;
    }
    const auto v = in->vertices[static_cast<std::size_t>(in->action_indices[*a])];
    benchmark::DoNotOptimize(astar(m.builder.graph(), m.builder.robot_vertex(), v));
    nodes = in->node_count();
  }
  st.counters["policy_nodes"] = static_cast<double>(nodes);
  st.counters["roadmap_nodes"] = static_cast<double>(boost::num_vertices(m.builder.graph()));
}

/// Navigator::step with a decision in every call (`replan_steps: 1`), a 720-ray scan, at a
/// roadmap of `range(0)` nodes or more with the default roadmap density: the generated complex
/// map is scaled up (`range(1)` times its width and height) and the robot explores it along
/// ground-truth shortest paths to seeded random free cells (never within 2 m of the goal),
/// scanning every 0.5 m, until the roadmap has grown that big. The robot then stands still, so
/// the roadmap update sees no new cells (its cost while exploring is in BM_roadmap_update).
/// Counters: mean microseconds per part of the step, and the sizes reached.
void BM_navigator_step(benchmark::State& st, const std::string& policy) {
  const auto target = static_cast<std::size_t>(st.range(0));
  const int scale = static_cast<int>(st.range(1));
  auto p = make_pipeline(policy, "kinematic",
                         {"motion_controller.replan_steps=1", "max_steps=10000000",
                          "episode_time_limit=0"});
  if (!p) {
    st.SkipWithError(p.error().message.c_str());
    return;
  }
  GeneratorParams gp;
  gp.width *= scale;
  gp.height *= scale;
  const Scenario s = generate_dungeon(Difficulty::complex, 3, gp).value();
  Navigator nav(*p, NavigatorOptions{&s});
  if (!nav.reset(s.start, s.goals, extent_of(s.ground_truth), 3)) {
    st.SkipWithError("reset failed");
    return;
  }
  Lidar lidar;
  std::mt19937_64 rng{1};
  Scan scan;
  std::vector<float> ranges;
  auto observe = [&](Pose2 pose) {
    lidar.scan_into(s.ground_truth, pose, {}, rng, scan);
    laser_ranges(scan, ranges);
    Observation o;
    o.pose = pose;
    o.scan.ranges = ranges;
    o.scan.angle_min = -M_PI;
    o.scan.angle_increment = 2.0 * M_PI / static_cast<double>(ranges.size());
    o.scan.range_max = 16.0;
    return nav.step(o);
  };
  std::vector<Point2> free;
  const OccupancyGrid& g = s.ground_truth;
  for (int y = 0; y < g.height(); y += 4)
    for (int x = 0; x < g.width(); x += 4)
      if (g.at(CellIndex{x, y}) == Cell::free) free.push_back(g.center(CellIndex{x, y}));
  Pose2 pose = s.start;
  std::mt19937_64 picks{7};
  for (int leg = 0; leg < 400 && boost::num_vertices(nav.roadmap()) < target; ++leg) {
    const Point2 to = free[uniform_index(picks, free.size())];
    for (const Point2 q : shortest_path(g, pose.position(), to, 0.25)) {
      if (boost::num_vertices(nav.roadmap()) >= target) break;
      if (distance(q, s.goals[0]) < 2.0) break;        // never finish the task
      if (distance(q, pose.position()) < 0.5) continue;  // a scan every 0.5 m
      pose = Pose2{q.x, q.y, 0.0};
      if (auto c = observe(pose); !c || c->state != NavigationState::driving) {
        st.SkipWithError("the navigation ended while building the roadmap");
        return;
      }
    }
  }
  StepTiming sum;
  std::size_t nodes = 0;
  for (auto _ : st) {
    auto c = observe(pose);
    if (!c || c->state != NavigationState::driving) {
      st.SkipWithError("the navigation ended");
      return;
    }
    const StepTiming& t = nav.last_timing();
    sum.sensing += t.sensing;
    sum.roadmap += t.roadmap;
    sum.extraction += t.extraction;
    sum.policy += t.policy;
    sum.planning += t.planning;
    sum.control += t.control;
    nodes = nav.policy_graph().node_count();
  }
  const auto n = static_cast<double>(st.iterations());
  st.counters["sensing_us"] = sum.sensing / n;
  st.counters["roadmap_us"] = sum.roadmap / n;
  st.counters["extraction_us"] = sum.extraction / n;
  st.counters["policy_us"] = sum.policy / n;
  st.counters["planning_us"] = sum.planning / n;
  st.counters["control_us"] = sum.control / n;
  st.counters["policy_nodes"] = static_cast<double>(nodes);
  st.counters["roadmap_nodes"] = static_cast<double>(boost::num_vertices(nav.roadmap()));
}

void BM_eval_throughput(benchmark::State& st, const std::string& fidelity) {
  auto p = make_pipeline("nearest_to_goal", fidelity);
  if (!p) {
    st.SkipWithError(p.error().message.c_str());
    return;
  }
  const int episodes = static_cast<int>(st.range(0));
  int succeeded = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    for (int i = 0; i < episodes; ++i) {
      EpisodeRequest req;
      req.seed = static_cast<std::uint64_t>(i);
      auto s = p->map_source->load(req);
      succeeded += run_episode(*p, *s, req.seed).success ? 1 : 0;
    }
  }
  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  st.counters["episodes_per_min"] =
      static_cast<double>(episodes) * static_cast<double>(st.iterations()) / minutes;
  st.counters["success"] = static_cast<double>(succeeded) / static_cast<double>(episodes);
}

}  // namespace

BENCHMARK_CAPTURE(BM_decision_step, nearest_to_goal, std::string("nearest_to_goal"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_decision_step, random, std::string("random"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_decision_step, utility, std::string("utility"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_decision_step, optimistic, std::string("optimistic"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_decision_step, oracle, std::string("oracle"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, nearest_to_goal, std::string("nearest_to_goal"))
    ->Args({1000, 2})->Args({10000, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, utility, std::string("utility"))
    ->Args({1000, 2})->Args({10000, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, random, std::string("random"))
    ->Args({1000, 2})->Args({10000, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, optimistic, std::string("optimistic"))
    ->Args({1000, 2})->Args({10000, 6})->Unit(benchmark::kMicrosecond);
// 50 complex episodes, one thread, run once (minutes of work: filter it in on purpose).
BENCHMARK_CAPTURE(BM_eval_throughput, waypoint, std::string("waypoint"))
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_eval_throughput, kinematic, std::string("kinematic"))
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
