// The conformance suite (OMPL's PlannerTest): every plugin the build produced is loaded through
// the registry and must pass the same checks. New plugins are picked up automatically.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/map_source.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/version.hpp"
#include "pegnav/plugin/registry.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

const Registry& registry() { return testing::built_plugins(); }

ParamBlock defaults(const PluginInfo& p) {
  ParamBlock b;
  b.plugin = p.name;
  b.path = "conformance." + p.name;
  return b;
}

/// A small world: a 20 x 20 m free square, the robot in the middle, frontiers on a ring.
struct World {
  Roadmap roadmap;
  OccupancyGrid belief{100, 100, 0.2, {}, Cell::free};
  std::vector<RoadmapVertex> path, frontiers;
  NavState state;
  World() {
    const auto robot = add_node(roadmap, {10, 10}, NodeCategory::robot);
    path.push_back(robot);
    for (int i = 0; i < 6; ++i) {
      const double a = i * 1.047;
      const auto v = add_node(roadmap, {10 + 6 * std::cos(a), 10 + 6 * std::sin(a)},
                              NodeCategory::frontier);
      roadmap[v].observed_from = robot;
      connect(roadmap, robot, v);
      frontiers.push_back(v);
    }
    state.roadmap = &roadmap;
    state.belief = &belief;
    state.robot = {10, 10, 0};
    state.robot_vertex = robot;
    state.goal = {18, 18};
    state.path_nodes = path;
    state.frontier_nodes = frontiers;
    state.replan_distance = 3.0;
    state.observation_radius = 4.0;
  }
};

}  // namespace

TEST_CASE("every shared object in the plugin directory loads", "[conformance]") {
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(PEGNAV_PLUGIN_DIR))
    if (e.path().extension() == ".so") files.insert(e.path().filename().string());
  for (const auto& p : registry().problems()) FAIL_CHECK(p.reason);
  CHECK(registry().problems().empty());
  CHECK(registry().plugins().size() == files.size());
}

TEST_CASE("every kind has at least one plugin", "[conformance]") {
  for (auto k : all_kinds) {
    INFO(to_string(k));
    CHECK_FALSE(registry().names(k).empty());
  }
}

TEST_CASE("entries are well formed", "[conformance]") {
  for (const auto& p : registry().plugins()) {
    INFO(p.file.string());
    CHECK(p.abi_major == PEGNAV_ABI_MAJOR);
    CHECK(p.abi_minor <= PEGNAV_ABI_MINOR);
    CHECK(p.file.filename().string() == "pegnav_" + p.name + ".so");
    CHECK(std::count(p.version.begin(), p.version.end(), '.') == 2);
    CHECK(to_string(p.kind) != "unknown");
  }
}

TEST_CASE("every plugin constructs with default parameters and refuses unknown keys",
          "[conformance]") {
  for (const auto& p : registry().plugins()) {
    INFO(p.name);
    bool created = false;
    switch (p.kind) {
      case PluginKind::map_source:
        created = registry().create<MapSourceInterface>(defaults(p)).ok();
        break;
      case PluginKind::graph_extractor:
        created = registry().create<GraphExtractorInterface>(defaults(p)).ok();
        break;
      case PluginKind::frontier_policy:
        created = registry().create<FrontierPolicyInterface>(defaults(p)).ok();
        break;
      case PluginKind::motion_controller:
        created = registry().create<MotionControllerInterface>(defaults(p)).ok();
        break;
      case PluginKind::global_planner:
        created = registry().create<GlobalPlannerInterface>(defaults(p)).ok();
        break;
    }
    CHECK(created);
    auto bad = defaults(p);
    bad.values["no_such_key_xyz"] = ParamValue{"1", "conf.yaml", 9};
    auto r = registry().create<FrontierPolicyInterface>(bad);  // kind checked first
    if (p.kind == PluginKind::frontier_policy) {
      REQUIRE_FALSE(r);
      CHECK_THAT(r.error().message,
                 Catch::Contains("conf.yaml:9") && Catch::Contains("unknown key"));
    }
  }
}

TEST_CASE("frontier policies pick a valid action", "[conformance]") {
  World w;
  for (const auto& name : registry().names(PluginKind::frontier_policy)) {
    INFO(name);
    const auto* info = registry().find(PluginKind::frontier_policy, name);
    auto p = registry().create<FrontierPolicyInterface>(defaults(*info));
    REQUIRE(p);
    REQUIRE((*p)->reset(1));
    PolicyInput in;
    in.positions = {{10, 10}, {16, 10}, {10, 16}, {4, 10}};
    in.vertices = {0, 1, 2, 3};
    in.features = FeatureMatrix::Zero(4, feature::count);
    in.edges = {{0, 1}, {0, 2}, {0, 3}};
    in.robot_index = 0;
    in.action_indices = {1, 2, 3};
    Scenario truth;
    truth.ground_truth = OccupancyGrid(100, 100, 0.2, {}, Cell::free);
    const bool privileged = info->capabilities & capability::privileged;
    auto a = (*p)->select(in, PolicyContext{&w.state, privileged ? &truth : nullptr});
    REQUIRE(a);
    CHECK(*a < 3);
    if (info->capabilities & capability::deterministic) {
      auto b = (*p)->select(in, PolicyContext{&w.state, privileged ? &truth : nullptr});
      REQUIRE(b);
      CHECK(*a == *b);
    }
  }
}

TEST_CASE("graph extractors produce a valid policy input", "[conformance]") {
  World w;
  for (const auto& name : registry().names(PluginKind::graph_extractor)) {
    INFO(name);
    auto x = registry().create<GraphExtractorInterface>(
        defaults(*registry().find(PluginKind::graph_extractor, name)));
    REQUIRE(x);
    REQUIRE((*x)->reset());
    auto in = (*x)->extract(w.state);
    REQUIRE(in);
    auto v = validate(*in);
    INFO((v.ok() ? std::string() : v.error().message));
    CHECK(v.ok());
    CHECK_FALSE(in->action_indices.empty());
  }
}

TEST_CASE("motion controllers follow a straight path", "[conformance]") {
  World w;
  for (const auto& name : registry().names(PluginKind::motion_controller)) {
    INFO(name);
    const auto* info = registry().find(PluginKind::motion_controller, name);
    CHECK((info->capabilities & (capability::kinematic_mode | capability::waypoint_mode)));
    auto c = registry().create<MotionControllerInterface>(defaults(*info));
    REQUIRE(c);
    const std::vector<Point2> path = {{10, 10}, {12, 10}};
    REQUIRE((*c)->set_path(path));
    ControlInput in;
    in.pose = {10, 10, 0};
    in.local_map = &w.belief;
    auto out = (*c)->compute(in);
    REQUIRE(out);
    CHECK(out->status != ControlStatus::stuck);
    if (info->capabilities & capability::waypoint_mode) CHECK(out->next_pose.has_value());
  }
}

namespace {
struct Editor final : RoadmapEditor {
  Roadmap* g = nullptr;
  bool remove_edge(RoadmapVertex a, RoadmapVertex b) noexcept override {
    if (!boost::edge(a, b, *g).second) return false;
    boost::remove_edge(a, b, *g);
    return true;
  }
};
}  // namespace

TEST_CASE("global planners plan to an action node, filter, and recover", "[conformance]") {
  for (const auto& name : registry().names(PluginKind::global_planner)) {
    INFO(name);
    World w;
    Editor editor;
    editor.g = &w.roadmap;
    auto g = registry().create<GlobalPlannerInterface>(
        defaults(*registry().find(PluginKind::global_planner, name)));
    REQUIRE(g);
    REQUIRE((*g)->reset());
    const std::vector<Pose2> trajectory = {{7, 10, 0}, {8.5, 10, 0}, {10, 10, 0}};
    PlanningContext ctx;
    ctx.roadmap = &w.roadmap;
    ctx.editor = &editor;
    ctx.belief = &w.belief;
    ctx.robot = w.state.robot;
    ctx.robot_vertex = w.state.robot_vertex;
    ctx.goal = {30, 30};  // outside the belief: never "seen"
    ctx.trajectory = trajectory;
    auto direct = (*g)->plan_to_goal(ctx);
    REQUIRE(direct);
    CHECK_FALSE(direct->has_value());
    PolicyInput in;
    in.positions = {{10, 10}, w.roadmap[w.frontiers[0]].position, w.roadmap[w.frontiers[3]].position};
    in.vertices = {w.state.robot_vertex, w.frontiers[0], w.frontiers[3]};
    in.features = FeatureMatrix::Zero(3, feature::count);
    in.edges = {{0, 1}, {0, 2}};
    in.robot_index = 0;
    in.action_indices = {1, 2};
    REQUIRE((*g)->filter(ctx, in));
    REQUIRE(in.action_indices.size() == 2);  // both reachable, nothing blacklisted
    auto plan = (*g)->plan_to(ctx, in, 1);
    REQUIRE(plan);
    REQUIRE(plan->has_value());
    REQUIRE((*plan)->points.size() >= 2);
    CHECK(distance((*plan)->points.front(), Point2{10, 10}) < 1e-9);
    CHECK(distance((*plan)->points.back(), in.positions[2]) < 1e-9);
    CHECK_FALSE((*g)->plan_to(ctx, in, 2));  // out of range: refused by the adapter
    auto back = (*g)->recover(ctx);
    REQUIRE(back);  // a recovery path (or none): never an error
    PolicyInput again = in;
    REQUIRE((*g)->filter(ctx, again));
    CHECK(again.action_indices.size() <= in.action_indices.size());
  }
}

TEST_CASE("map sources give the same scenario for the same seed", "[conformance]") {
  for (const auto& name : registry().names(PluginKind::map_source)) {
    INFO(name);
    auto m = registry().create<MapSourceInterface>(
        defaults(*registry().find(PluginKind::map_source, name)));
    REQUIRE(m);
    EpisodeRequest req;
    req.seed = 3;
    auto a = (*m)->load(req);
    if (!a) {  // sources that need a file must say so as bad input, not crash
      CHECK(a.error().code == Errc::invalid_input);
      continue;
    }
    auto b = (*m)->load(req);
    REQUIRE(b);
    CHECK(a->ground_truth.cells() == b->ground_truth.cells());
    CHECK(a->start == b->start);
    CHECK_FALSE(a->goals.empty());
    CHECK(a->ground_truth.at(a->start.position()) == Cell::free);
  }
}

namespace {
/// Whether a shared object whose path contains `part` is mapped into this process.
bool mapped(const std::string& part) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find(part) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("scanning does not load LibTorch, creating the learned policy does", "[conformance]") {
  // Run in its own process (ctest runs one test case per process): nothing created before.
  const bool before = mapped("libtorch");
  Registry reg;
  reg.scan({PEGNAV_PLUGIN_DIR});
  const auto* info = reg.find(PluginKind::frontier_policy, "learned");
  if (!info) {
    WARN("no learned plugin in this build (PEGNAV_WITH_TORCH=OFF)");
    return;
  }
  CHECK_FALSE(info->params_doc.empty());  // described without the backend
  if (!before) CHECK_FALSE(mapped("libtorch"));
  auto p = reg.create<FrontierPolicyInterface>(defaults(*info));
  REQUIRE(p);
  CHECK(mapped("pegnav/backends/pegnav_learned.so"));
  CHECK(mapped("libtorch"));
}
