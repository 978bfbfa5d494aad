#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include "pegnav/nav/compose.hpp"

using namespace pegnav;

namespace {

const Registry& registry() { return testing::built_plugins(); }

constexpr const char* good = R"(navigator:
  fidelity: waypoint
  map_source:        {plugin: test_room, width: 12}
  graph_extractor:   {plugin: test_star}
  frontier_policy:   {plugin: nearest_to_goal, goal_weight: 2.0}
  motion_controller: {plugin: test_straight, step: 0.4}
)";

Result<Pipeline> compose_text(const std::string& text, std::vector<std::string> set = {}) {
  auto cfg = parse_navigator_config(text, "nav.yaml", set);
  if (!cfg) return std::move(cfg).error();
  return compose(*cfg, registry());
}

}  // namespace

TEST_CASE("a config composes into its plugin instances", "[nav][compose]") {
  auto p = compose_text(good);
  REQUIRE(p);
  CHECK(p->params.fidelity == "waypoint");
  CHECK(p->map_source);
  CHECK(p->graph_extractor);
  CHECK(p->frontier_policy);
  CHECK(p->motion_controller);
  CHECK(p->frontier_policy_info.name == "nearest_to_goal");
  auto s = p->map_source->load(EpisodeRequest{});
  REQUIRE(s);
  CHECK(s->ground_truth.extent_x() == Approx(12.0));
}

TEST_CASE("composition errors name file, line and key", "[nav][compose]") {
  auto expect = [](std::vector<std::string> set, std::string what) {
    auto p = compose_text(good, set);
    REQUIRE_FALSE(p);
    CHECK(exit_code(p.error().code) == 2);
    CHECK_THAT(p.error().message, Catch::Contains(what));
  };
  // (`learned` is listed too in builds with LibTorch)
  expect({"frontier_policy.plugin=utilty"}, "unknown frontier_policy plugin 'utilty'; available: ");
  expect({"frontier_policy.plugin=utilty"}, "nearest_to_goal, optimistic, oracle, random, utility");
  expect({"motion_controller.step=0"}, "navigator.motion_controller.step: value 0 out of range");
  expect({"fidelity=fast"}, "navigator.fidelity: 'fast' is not one of: kinematic, waypoint");
  expect({"speed=3"}, "navigator.speed: unknown key 'speed'");
  expect({"frontier_policy.greedy=true"}, "navigator.frontier_policy.greedy: unknown key");

  auto line = compose_text("navigator:\n  fidelity: waypoint\n  map_source: {plugin: test_room}\n"
                           "  graph_extractor: {plugin: test_star}\n"
                           "  frontier_policy: {plugin: random, seed_offset: -3}\n"
                           "  motion_controller: {plugin: test_straight}\n");
  REQUIRE_FALSE(line);
  CHECK_THAT(line.error().message, Catch::StartsWith("nav.yaml:5: navigator.frontier_policy.seed_offset"));
}

TEST_CASE("a missing extension point lists the candidates", "[nav][compose]") {
  auto p = compose_text("navigator:\n  map_source: {plugin: test_room}\n"
                        "  graph_extractor: {plugin: test_star}\n"
                        "  motion_controller: {plugin: test_straight}\n");
  REQUIRE_FALSE(p);
  CHECK_THAT(p.error().message,
             Catch::Contains("navigator.frontier_policy: missing") &&
                 Catch::Contains("nearest_to_goal, optimistic, oracle, random, utility"));
}

TEST_CASE("the map source may come from the command line", "[nav][compose]") {
  auto cfg = parse_navigator_config("navigator:\n  graph_extractor: {plugin: test_star}\n"
                                    "  frontier_policy: {plugin: random}\n"
                                    "  motion_controller: {plugin: test_straight}\n",
                                    "nav.yaml");
  REQUIRE(cfg);
  auto p = compose(*cfg, registry(), {.require_map_source = false});
  REQUIRE(p);
  CHECK_FALSE(p->map_source);
}

TEST_CASE("compose refuses every misfit the capabilities show, with the reason",
          "[nav][compose]") {
  auto refused = [](std::vector<std::string> set, std::vector<std::string> words) {
    auto p = compose_text(good, set);
    REQUIRE_FALSE(p);
    CHECK(exit_code(p.error().code) == 2);
    for (const auto& w : words) CHECK_THAT(p.error().message, Catch::Contains(w));
  };
  // controller <-> fidelity
  refused({"fidelity=kinematic", "motion_controller.plugin=waypoint", "motion_controller.step=0.5"},
          {"navigator.motion_controller: plugin ", "'waypoint' does not support fidelity "
                                                      "'kinematic'"});
  // moving obstacles <-> controller
  refused({"motion_controller.plugin=waypoint", "motion_controller.step=0.5", "crowd_count=3"},
          {"navigator.motion_controller", "does not avoid moving obstacles", "crowd_count is 3"});
  // extractor <-> global planner
  refused({"graph_extractor.plugin=test_centroid"},
          {"navigator.graph_extractor: plugin", "'test_centroid'", "roadmap_lazy_astar",
           "roadmap_actions"});
  // a global planner that does not exist
  refused({"global_planner.plugin=nope"}, {"unknown global_planner plugin 'nope'"});
}

TEST_CASE("the global planner defaults to roadmap_lazy_astar, a renamed plugin keeps its old name",
          "[nav][compose]") {
  auto p = compose_text(good);
  REQUIRE(p);
  CHECK(p->global_planner);
  CHECK(p->global_planner_info.name == "roadmap_lazy_astar");
  auto old = compose_text("navigator:\n  map_source: {plugin: test_room}\n"
                          "  graph_extractor: {plugin: test_star}\n"
                          "  frontier_policy: {plugin: nearest_to_goal}\n"
                          "  motion_controller: {plugin: roadmap_astar, replan_steps: 10}\n");
  REQUIRE(old);
  CHECK(old->motion_controller_info.name == "carrot_dwa");
}

TEST_CASE("setting the fidelity is enough: compose picks the controller that drives it",
          "[nav][compose]") {
  constexpr const char* kinematic = R"(navigator:
  map_source:        {plugin: test_room}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: carrot_dwa, replan_steps: 7, lookahead: 1.5}
)";
  auto p = compose_text(kinematic, {"fidelity=waypoint"});
  REQUIRE(p);
  CHECK(p->motion_controller_info.name == "waypoint");
  REQUIRE(p->notes.size() == 1);
  CHECK_THAT(p->notes[0], Catch::StartsWith("nav.yaml:5: navigator.motion_controller: 'carrot_dwa' "
                                            "does not support fidelity 'waypoint'; using "
                                            "'waypoint' (its keys lookahead do not apply)"));
  auto back = compose_text(kinematic);
  REQUIRE(back);
  CHECK(back->motion_controller_info.name == "carrot_dwa");
  CHECK(back->notes.empty());
  // A controller named on the command line is what the user asked for: refused, with the fix.
  auto named = compose_text(kinematic, {"fidelity=waypoint", "motion_controller.plugin=carrot_dwa"});
  REQUIRE_FALSE(named);
  CHECK_THAT(named.error().message,
             Catch::Contains("'carrot_dwa' does not support fidelity 'waypoint'; set "
                             "motion_controller.plugin to one that does: waypoint"));
}
