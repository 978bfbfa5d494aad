// pegnav_fuzz_seeds OUTDIR: writes the seed corpus of every fuzz target into OUTDIR/<target>/,
// with pegnav's own writers where it has them (dungeon images, replay buffers) and
// small hand-made files in the formats it reads otherwise (PGM, map_server and navigator
// YAML). The seeds are small on purpose: a fuzzer runs faster on small inputs.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "graphs.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/world/map_io.hpp"

namespace fs = std::filesystem;
using namespace pegnav;

namespace {

void need(const Result<void>& r) {
  if (!r) {
    std::fprintf(stderr, "pegnav_fuzz_seeds: %s\n", r.error().message.c_str());
    std::exit(1);
  }
}

/// A room with a wall across it, `w` x `h` cells of 0.2 m.
OccupancyGrid room(int w, int h) {
  OccupancyGrid g(w, h, 0.2, {}, Cell::free);
  for (int x = 0; x < w; ++x) g.set({x, 0}, Cell::occupied), g.set({x, h - 1}, Cell::occupied);
  for (int y = 0; y < h; ++y) g.set({0, y}, Cell::occupied), g.set({w - 1, y}, Cell::occupied);
  for (int y = 0; y < 2 * h / 3; ++y) g.set({w / 2, y}, Cell::occupied);
  return g;
}

std::string pgm_p5(int w, int h, int maxval) {
  std::string s = "P5\n# pegnav fuzz seed\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                  std::to_string(maxval) + "\n";
  for (int i = 0; i < w * h; ++i) {
    const int v = i % 5 == 0 ? 0 : i % 7 == 0 ? maxval / 2 : maxval;  // occupied, unknown, free
    if (maxval > 255) s += static_cast<char>(v >> 8);
    s += static_cast<char>(v & 0xff);
  }
  return s;
}

std::string pgm_p2(int w, int h) {
  std::string s = "P2\n" + std::to_string(w) + " " + std::to_string(h) + "\n100 # comment\n";
  for (int i = 0; i < w * h; ++i) s += std::to_string(i % 3 == 0 ? 0 : 100) + (i % w ? " " : "\n");
  return s;
}

std::string map_yaml(const std::string& mode, int negate) {
  return "image: map.pgm\nresolution: 0.1\norigin: [-0.5, -0.5, 0.0]\nnegate: " +
         std::to_string(negate) + "\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " + mode +
         "\n";
}

std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? std::string(1, '\0') : "") + parts[i];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pegnav_fuzz_seeds OUTDIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* t :
       {"fuzz_dungeon_png", "fuzz_pgm", "fuzz_ros_map", "fuzz_navigator_config", "fuzz_replay"})
    fs::create_directories(out / t);

  // Dungeon images: with and without a target, and one too small for a whole block.
  need(write_dungeon_png(out / "fuzz_dungeon_png/room.png", room(40, 24), {1.6, 1.6},
                         Point2{6.4, 1.6}));
  need(write_dungeon_png(out / "fuzz_dungeon_png/no_target.png", room(24, 24), {1.6, 3.2}, {}));
  need(write_dungeon_png(out / "fuzz_dungeon_png/tiny.png", room(6, 5), {0.6, 0.5}, {}));

  // ROS map images: 8- and 16-bit P5, P2, and a PNG (map_server reads those too).
  fuzz::write_file(out / "fuzz_pgm/p5.pgm", pgm_p5(12, 9, 255));
  fuzz::write_file(out / "fuzz_pgm/p5_16.pgm", pgm_p5(7, 5, 1000));
  fuzz::write_file(out / "fuzz_pgm/p2.pgm", pgm_p2(8, 6));
  fs::copy_file(out / "fuzz_dungeon_png/tiny.png", out / "fuzz_pgm/tiny.png",
                fs::copy_options::overwrite_existing);

  // ROS maps: YAML \0 image \0 start \0 goal.
  fuzz::write_file(out / "fuzz_ros_map/trinary",
                   joined({map_yaml("trinary", 0), pgm_p5(12, 9, 255), "0.6,0.6", "0.2, 0.3"}));
  fuzz::write_file(out / "fuzz_ros_map/scale",
                   joined({map_yaml("scale", 1), pgm_p2(8, 6), "0.1,0.1", "0.4,0.2"}));
  fuzz::write_file(out / "fuzz_ros_map/raw_no_task",
                   joined({map_yaml("raw", 0), pgm_p5(7, 5, 1000)}));

  // Navigator configs: config \0 base.yaml \0 --set overrides.
  const std::string base =
      "navigator:\n  fidelity: kinematic\n  roadmap: {node_spacing: 1.0}\n"
      "  map_source: {plugin: dungeon_generator, difficulty: complex}\n"
      "  graph_extractor: {plugin: path_extended}\n  frontier_policy: {plugin: utility}\n"
      "  motion_controller: {plugin: roadmap_astar, replan_steps: 10}\n"
      "training:\n  episodes: 3000\n";
  fuzz::write_file(
      out / "fuzz_navigator_config/extends",
      joined({"extends: base.yaml\nnavigator:\n  frontier_policy:\n"
              "    plugin: nearest_to_goal\n    goal_weight: 1.0\n",
              base, "fidelity=waypoint", "frontier_policy.goal_weight=2", "training.episodes=10"}));
  fuzz::write_file(out / "fuzz_navigator_config/plain",
                   "navigator:\n  fidelity: waypoint  # comment\n"
                   "  map_source: {plugin: test_room, width: 20, height: 12}\n"
                   "  graph_extractor: {plugin: test_star}\n"
                   "  frontier_policy: {plugin: nearest_to_goal, goal_weight: 1.0}\n"
                   "  motion_controller: {plugin: test_straight, step: 0.5}\n");
  fuzz::write_file(out / "fuzz_navigator_config/set_only",
                   joined({"navigator: {}\n", "", "frontier_policy.plugin=random",
                           "navigator.roadmap.node_spacing=0.5"}));

  // Replay buffers: an episode of three decisions (shared graphs, oracle costs on one).
  train::ReplayBuffer buffer(8);
  std::vector<std::shared_ptr<const PolicyInput>> g;
  for (int i = 0; i < 4; ++i)
    g.push_back(std::make_shared<PolicyInput>(learned::test::random_graph(2 + i % 2, 1 + i, i)));
  for (std::size_t i = 0; i < 3; ++i) {
    train::Transition t;
    t.state = g[i];
    t.action = i % t.state->action_count();
    t.reward = -0.1 * static_cast<double>(i);
    t.done = i == 2;
    if (!t.done) t.next = g[i + 1];
    if (i == 1) t.oracle_cost.assign(t.state->action_count(), 2.5f);
    buffer.push(t);
  }
  need(buffer.save(out / "fuzz_replay/episode.bin"));
  need(train::ReplayBuffer(8).save(out / "fuzz_replay/empty.bin"));
  // A seed the loader refuses teaches the fuzzer little.
  for (const char* f : {"episode.bin", "empty.bin"}) {
    auto loaded = train::ReplayBuffer::load(out / "fuzz_replay" / f, 8);
    if (!loaded) need(std::move(loaded).error());
  }
  return 0;
}
