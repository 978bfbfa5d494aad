#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "pegnav/config/config.hpp"
#include "temp_dir.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

constexpr const char* example = R"(navigator:
  fidelity: kinematic
  map_source:        {plugin: dungeon_generator, difficulty: complex}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: utility}
  motion_controller: {plugin: roadmap_astar, replan_steps: 10}
)";

using pegnav::testing::TempDir;

}  // namespace

TEST_CASE("the issue's example composes", "[config]") {
  auto cfg = parse_navigator_config(example, "nav.yaml");
  REQUIRE(cfg);
  CHECK(cfg->name == "nav");
  CHECK(cfg->map_source.plugin == "dungeon_generator");
  CHECK(cfg->map_source.values.at("difficulty").text == "complex");
  CHECK(cfg->map_source.values.at("difficulty").line == 3);
  CHECK(cfg->motion_controller.values.at("replan_steps").text == "10");
  CHECK(cfg->motion_controller.path == "navigator.motion_controller");
  CHECK(cfg->navigator.values.at("fidelity").text == "kinematic");
  CHECK(cfg->frontier_policy.values.empty());
}

TEST_CASE("set overrides keys and records the command line", "[config]") {
  auto cfg = parse_navigator_config(example, "nav.yaml",
                                    {"frontier_policy.greedy=true", "fidelity=waypoint",
                                     "navigator.motion_controller.replan_steps=5"});
  REQUIRE(cfg);
  CHECK(cfg->frontier_policy.values.at("greedy").text == "true");
  CHECK(cfg->frontier_policy.values.at("greedy").file.empty());
  CHECK(cfg->navigator.values.at("fidelity").text == "waypoint");
  CHECK(cfg->motion_controller.values.at("replan_steps").text == "5");
  CHECK(cfg->frontier_policy.plugin == "utility");

  auto swap = parse_navigator_config(example, "nav.yaml", {"frontier_policy.plugin=random"});
  REQUIRE(swap);
  CHECK(swap->frontier_policy.plugin == "random");
}

TEST_CASE("malformed input is refused with file and line", "[config]") {
  auto expect = [](const std::string& text, const std::string& what,
                   std::vector<std::string> set = {}) {
    auto cfg = parse_navigator_config(text, "bad.yaml", set);
    REQUIRE_FALSE(cfg);
    CHECK(cfg.error().code == Errc::invalid_input);
    CHECK_THAT(cfg.error().message, Catch::Contains(what));
  };
  expect("navigator:\n  frontier_policy: {plugin: utility\n", "bad.yaml:");
  expect("navigator:\n  frontier_policy: {plugin: utility\n", "malformed YAML");
  expect("navigator:\n  frontier_policy: {greedy: true}\n", "bad.yaml:2: navigator.frontier_policy: missing 'plugin");
  expect("navigator:\n  policy: {plugin: x}\n", "bad.yaml:2: navigator.policy: unknown block");
  expect("navigatr:\n  fidelity: waypoint\n", "bad.yaml:2: unknown top-level key 'navigatr'");
  expect("- a\n- b\n", "top level must be a map");
  expect("", "empty configuration");
  expect("navigator:\n  frontier_policy: {plugin: utility, weights: [1, 2]}\n",
         "bad.yaml:2: navigator.frontier_policy.weights: expected a scalar");
  expect("navigator:\n  fidelity: kinematic\n  fidelity: waypoint\n", "bad.yaml:3: duplicate key");
  expect(example, "--set 'fidelity': expected key.path=value", {"fidelity"});
  expect(example, "replaces a whole block", {"frontier_policy=utility"});
}

TEST_CASE("bytes that are not YAML text are refused with file and line", "[config]") {
  // Found by tests/fuzz/fuzz_navigator_config: yaml-cpp read invalid UTF-8, control bytes and
  // lone carriage returns as they came and `to_yaml` printed them back as another config.
  for (const std::string bad : {"\xe9t\xe9", "\x02", "\xc2\x80", "\xed\xa0\x80", "\xf4\x90\x80\x80",
                                "\x7f", "\xe2\x82", "x\ry"}) {
    INFO(bad);
    auto cfg = parse_navigator_config("navigator:\n  fidelity: " + bad + "\n", "bad.yaml");
    REQUIRE_FALSE(cfg);
    CHECK_THAT(cfg.error().message, Catch::Contains("bad.yaml:2: not YAML text"));
    auto set = parse_navigator_config(example, "ok.yaml", {"fidelity=" + bad});
    REQUIRE_FALSE(set);
    CHECK_THAT(set.error().message, Catch::StartsWith("--set: not text"));
  }
  // Keys are names; a --set key path too.
  auto key = parse_navigator_config("navigator:\n  \"n: :x\": 1\n", "bad.yaml");
  REQUIRE_FALSE(key);
  CHECK_THAT(key.error().message, Catch::Contains("bad.yaml:2: key 'n: :x'"));
  auto set_key = parse_navigator_config(example, "ok.yaml", {"frontier_policy.a\nb: c=1"});
  REQUIRE_FALSE(set_key);
  CHECK_THAT(set_key.error().message, Catch::Contains("a key holds only letters"));
  // UTF-8 is text: accents, CJK, emoji, and tabs and CRLF line ends.
  auto ok = parse_navigator_config(
      "navigator:\r\n  fidelity: kinematic\t# \xc3\xa9t\xc3\xa9 \xe5\x9c\xb0\xe5\x9b\xb3 "
      "\xf0\x9f\x97\xba\r\n",
      "ok.yaml");
  REQUIRE(ok);
  CHECK(ok->navigator.values.at("fidelity").text == "kinematic");
}

TEST_CASE("extends merges a base file, the child wins", "[config]") {
  TempDir dir;
  dir.write("base.yaml", example);
  const auto child = dir.write("child.yaml",
                               "extends: base.yaml\nnavigator:\n  frontier_policy: {plugin: random, seed_offset: 3}\n");
  auto cfg = load_navigator_config(child);
  REQUIRE(cfg);
  CHECK(cfg->name == "child");
  CHECK(cfg->frontier_policy.plugin == "random");
  CHECK(cfg->frontier_policy.values.at("seed_offset").file == child.string());
  CHECK(cfg->map_source.plugin == "dungeon_generator");
  CHECK(cfg->map_source.values.at("difficulty").file == (dir.path() / "base.yaml").string());
}

TEST_CASE("extends reports missing files and cycles", "[config]") {
  TempDir dir;
  auto missing = dir.write("a.yaml", "extends: nope.yaml\nnavigator: {}\n");
  auto r = load_navigator_config(missing);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("nope.yaml") && Catch::Contains("a.yaml:1"));

  dir.write("x.yaml", "extends: y.yaml\nnavigator: {}\n");
  auto y = dir.write("y.yaml", "extends: x.yaml\nnavigator: {}\n");
  auto c = load_navigator_config(y);
  REQUIRE_FALSE(c);
  CHECK_THAT(c.error().message, Catch::Contains("cycle"));

  auto none = load_navigator_config(dir.path() / "absent.yaml");
  REQUIRE_FALSE(none);
  CHECK(none.error().code == Errc::io);
}

TEST_CASE("to_yaml round-trips", "[config]") {
  auto cfg = parse_navigator_config(example, "nav.yaml", {"frontier_policy.greedy=true"});
  REQUIRE(cfg);
  auto again = parse_navigator_config(to_yaml(*cfg), "again.yaml");
  REQUIRE(again);
  CHECK(again->frontier_policy.values.at("greedy").text == "true");
  CHECK(again->motion_controller.plugin == "roadmap_astar");
}

TEST_CASE("the roadmap block holds scalars and round-trips", "[config]") {
  auto cfg = parse_navigator_config(std::string(example) + "  roadmap: {node_spacing: 1.5}\n",
                                    "nav.yaml", {"roadmap.connection_radius=4"});
  REQUIRE(cfg);
  CHECK(cfg->roadmap.path == "navigator.roadmap");
  CHECK(cfg->roadmap.values.at("node_spacing").text == "1.5");
  CHECK(cfg->roadmap.values.at("node_spacing").line == 7);
  CHECK(cfg->roadmap.values.at("connection_radius").text == "4");
  auto again = parse_navigator_config(to_yaml(*cfg), "again.yaml");
  REQUIRE(again);
  CHECK(again->roadmap.values.at("node_spacing").text == "1.5");
  auto nested = parse_navigator_config(std::string(example) + "  roadmap: {a: {b: 1}}\n", "n.yaml");
  REQUIRE_FALSE(nested);
  CHECK_THAT(nested.error().message, Catch::Contains("navigator.roadmap.a: expected a scalar"));
}

TEST_CASE("a plugin named by a .so path is relative to the file that names it", "[config]") {
  TempDir dir;
  fs::create_directories(dir.path() / "sub");
  dir.write("base.yaml", example);
  const auto child = dir.write(
      "sub/child.yaml",
      "extends: ../base.yaml\nnavigator:\n"
      "  frontier_policy: {plugin: ../plugins/pegnav_mine.so}\n"
      "  graph_extractor: {plugin: /opt/x/pegnav_abs.so}\n"
      "  motion_controller: {plugin: pegnav_here.so}\n");
  auto cfg = load_navigator_config(child, {"map_source.plugin=./cli/pegnav_cli.so"});
  REQUIRE(cfg);
  CHECK(cfg->frontier_policy.plugin == (dir.path() / "plugins/pegnav_mine.so").string());
  CHECK(cfg->graph_extractor.plugin == "/opt/x/pegnav_abs.so");
  CHECK(cfg->motion_controller.plugin == (dir.path() / "sub/pegnav_here.so").string());
  // --set values are relative to the current directory; plain names are names.
  CHECK(cfg->map_source.plugin == (fs::current_path() / "cli/pegnav_cli.so").string());
  // A relative path from --set printed by to_yaml reads back as the same file from the config's
  // own folder (tests/fuzz/fuzz_navigator_config found it printing a path that did not).
  const auto file = dir.write("sub/set.yaml", "navigator: {}\n");
  auto set = load_navigator_config(file, {"frontier_policy.plugin=randZr:\nnt/om"});
  REQUIRE(set);
  CHECK(set->frontier_policy.plugin == (fs::current_path() / "randZr:\nnt/om").string());
  auto again = parse_navigator_config(to_yaml(*set), file.string());
  REQUIRE(again);
  CHECK(to_yaml(*again) == to_yaml(*set));
  auto named = load_navigator_config(dir.path() / "base.yaml");
  REQUIRE(named);
  CHECK(named->frontier_policy.plugin == "utility");
}
