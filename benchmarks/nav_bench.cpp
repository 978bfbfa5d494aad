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
#include "pegnav/nav/simulated_scan.hpp"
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
/// roadmap of about `range(0)` nodes (default roadmap density) and a policy graph of about 100
/// nodes, as issue 14 asks. The large roadmap comes from prior knowledge: the first step hands
/// the navigator the ground truth of a generated complex map (scaled up by `prior_scale` per
/// side) as a nav_msgs/OccupancyGrid-shaped patch, except for square holes the prior does not
/// know: one around the goal (so the goal is unseen and every decision goes through the
/// extractor and the policy) and `prior_holes` more at seeded free cells far from the start.
/// The frontier nodes are those along the holes' edges. The robot then drives 20 m along the
/// ground-truth shortest path towards the goal, scanning every 0.5 m (its own trajectory: the
/// path part of G_p), and stands still, so the roadmap update sees no new cells (its cost while
/// exploring is in BM_roadmap_update). Counters: mean microseconds per part of the step, and
/// the sizes reached (roadmap nodes, policy-graph nodes).
/// BM_navigator_drive is the same state with a robot that keeps driving: each timed step
/// moves it 5 cm further along the route (1 m/s at 20 Hz), for 800 steps (40 m), so its roadmap
/// node, the nodes the scan sees and the route change from step to step. The drive ends 35 m of
/// route before the goal, short of seeing into the goal's hole.
struct StepBenchSetup {
  int scale;   ///< map width and height multiplied by this
  int holes;   ///< unknown squares besides the one around the goal
};

/// The map scale for about `target` roadmap nodes: 1 135 nodes on the dataset-sized map, about
/// the area factor (scale^2) times that on larger ones. Issue 20's scaling rows: map area 1x,
/// 4x, 9x, 16x and 100x, roadmaps of 1k to 100k nodes.
StepBenchSetup step_setup(std::size_t target) {
  if (target <= 1000) return {1, 4};
  if (target <= 5000) return {2, 4};
  if (target <= 10000) return {3, 5};
  if (target <= 20000) return {4, 6};
  return {10, 12};
}

void BM_navigator_step(benchmark::State& st, const std::string& policy, bool drive) {
  const auto target = static_cast<std::size_t>(st.range(0));
  const StepBenchSetup setup = step_setup(target);
  // The robot stands still on purpose: the controller's stuck detector is off
  // (stuck_progress 0), otherwise each "stuck" would cut an edge at the robot and blacklist
  // its waypoint, and the state would drift until no frontier is reachable.
  auto p = make_pipeline(policy, "kinematic",
                         {"motion_controller.replan_steps=1", "motion_controller.stuck_progress=0",
                          "max_steps=10000000", "episode_time_limit=0"});
  if (!p) {
    st.SkipWithError(p.error().message.c_str());
    return;
  }
  GeneratorParams gp;
  gp.width *= setup.scale;
  gp.height *= setup.scale;
  const Scenario s = generate_dungeon(Difficulty::complex, 3, gp).value();
  const OccupancyGrid& g = s.ground_truth;
  Navigator nav(*p, NavigatorOptions{&s});
  if (!nav.reset(s.start, s.goals, extent_of(g), 3)) {
    st.SkipWithError("reset failed");
    return;
  }
  // The prior: the ground truth with unknown holes (side 10 m).
  std::vector<std::int8_t> prior(static_cast<std::size_t>(g.width()) * g.height());
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      prior[g.index({x, y})] = g.at(CellIndex{x, y}) == Cell::free ? 0 : 100;
  std::vector<Point2> centres{s.goals[0]};
  {
    std::vector<Point2> free;
    for (int y = 0; y < g.height(); y += 4)
      for (int x = 0; x < g.width(); x += 4) {
        const Point2 q = g.center(CellIndex{x, y});
        if (g.at(CellIndex{x, y}) == Cell::free && distance(q, s.start.position()) > 50.0 &&
            distance(q, s.goals[0]) > 20.0)
          free.push_back(q);
      }
    std::mt19937_64 picks{7};
    for (int i = 0; i < setup.holes && !free.empty(); ++i)
      centres.push_back(free[uniform_index(picks, free.size())]);
  }
  const int half = static_cast<int>(std::round(5.0 / g.resolution()));
  for (const Point2 c : centres) {
    const CellIndex k = g.to_cell(c);
    for (int y = k.y - half; y < k.y + half; ++y)
      for (int x = k.x - half; x < k.x + half; ++x)
        if (g.contains({x, y})) prior[g.index({x, y})] = -1;
  }
  GridPatch patch;
  patch.resolution = g.resolution();
  patch.origin = Pose2{g.origin().x, g.origin().y, 0.0};
  patch.width = g.width();
  patch.height = g.height();
  patch.data = prior;

  Lidar lidar;
  std::mt19937_64 rng{1};
  Scan scan;
  std::vector<float> ranges;
  auto observe = [&](Pose2 pose, const GridPatch* with) {
    lidar.scan_into(g, pose, {}, rng, scan);
    Observation o;
    o.pose = pose;
    o.scan = simulated_laser_scan(scan, 16.0, ranges);
    o.prior = with;
    return nav.step(o);
  };
  auto ended = [&](const Result<Command>& c, const char* when) {
    if (c && c->state == NavigationState::driving) return false;
    const std::string why = std::string("the navigation ended ") + when + ": " +
                            (c ? c->reason : c.error().message) + " (roadmap " +
                            std::to_string(boost::num_vertices(nav.roadmap())) + " nodes, " +
                            std::to_string(nav.policy_graph().action_indices.size()) +
                            " reachable frontier nodes)";
    st.SkipWithError(why.c_str());
    return true;
  };
  Pose2 pose = s.start;
  if (ended(observe(pose, &patch), "on the prior")) return;
  double travelled = 0.0;
  const auto route = shortest_path(g, pose.position(), s.goals[0], 0.25);
  for (std::size_t i = 1; i < route.size() && travelled < 20.0; ++i) {
    const double len = distance(route[i - 1], route[i]);
    for (double along = 0.5; along <= len && travelled < 20.0; along += 0.5) {  // every 0.5 m
      const Point2 q = route[i - 1] + (along / len) * (route[i] - route[i - 1]);
      travelled += 0.5;
      pose = Pose2{q.x, q.y, 0.0};
      if (ended(observe(pose, nullptr), "while driving")) return;
    }
  }
  // The drive after the warm-up: a point every 5 cm from where the robot stands.
  std::vector<Point2> ahead;
  if (drive) {
    double along_route = 0.0, total = 0.0;
    for (std::size_t i = 1; i < route.size(); ++i) total += distance(route[i - 1], route[i]);
    for (std::size_t i = 1; i < route.size(); ++i) {
      const double len = distance(route[i - 1], route[i]);
      for (double t = 0.0; t < len; t += 0.05) {
        const double at = along_route + t;
        if (at > travelled && at < total - 35.0)
          ahead.push_back(route[i - 1] + (t / len) * (route[i] - route[i - 1]));
      }
      along_route += len;
    }
  }
  StepTiming sum;
  std::size_t nodes = 0, step = 0;
  for (auto _ : st) {
    if (!ahead.empty()) {
      const Point2 q = ahead[std::min(step++, ahead.size() - 1)];
      pose = Pose2{q.x, q.y, 0.0};
    }
    if (ended(observe(pose, nullptr), "")) return;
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
  st.counters["frontier_nodes"] = static_cast<double>(nav.policy_graph().action_indices.size());
  st.counters["roadmap_nodes"] = static_cast<double>(boost::num_vertices(nav.roadmap()));
  st.counters["area_factor"] = static_cast<double>(setup.scale * setup.scale);
  if (drive) st.counters["driven_m"] = 0.05 * static_cast<double>(std::min(step, ahead.size()));
}

void BM_navigator_drive(benchmark::State& st, const std::string& policy, bool drive) {
  BM_navigator_step(st, policy, drive);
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
BENCHMARK_CAPTURE(BM_navigator_step, nearest_to_goal, std::string("nearest_to_goal"), false)
    ->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, utility, std::string("utility"), false)
    ->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, random, std::string("random"), false)
    ->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, optimistic, std::string("optimistic"), false)
    ->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_drive, nearest_to_goal, std::string("nearest_to_goal"), true)
    ->Arg(1000)->Arg(10000)->Iterations(800)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_drive, utility, std::string("utility"), true)
    ->Arg(1000)->Arg(10000)->Iterations(800)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_drive, random, std::string("random"), true)
    ->Arg(1000)->Arg(10000)->Iterations(800)->Unit(benchmark::kMicrosecond);
// Issue 20's scaling: map area 4x, 16x and 100x (roadmaps of about 4.5k, 18k and 110k nodes)
// beside the 1x and 9x rows above; the 100x set-up (a 1 280 x 960 m map) takes minutes.
BENCHMARK_CAPTURE(BM_navigator_step, nearest_to_goal, std::string("nearest_to_goal"), false)
    ->Arg(4000)->Arg(16000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, utility, std::string("utility"), false)
    ->Arg(4000)->Arg(16000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_step, optimistic, std::string("optimistic"), false)
    ->Arg(4000)->Arg(16000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_navigator_drive, nearest_to_goal, std::string("nearest_to_goal"), true)
    ->Arg(4000)->Arg(16000)->Arg(100000)->Iterations(800)->Unit(benchmark::kMicrosecond);
// 50 complex episodes, one thread, run once (minutes of work: filter it in on purpose).
BENCHMARK_CAPTURE(BM_eval_throughput, waypoint, std::string("waypoint"))
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_eval_throughput, kinematic, std::string("kinematic"))
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
