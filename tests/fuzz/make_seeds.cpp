// pegnav_fuzz_seeds OUTDIR: writes the seed corpus of every fuzz target into OUTDIR/<target>/,
// with pegnav's own writers where it has them (dungeon images, replay buffers, episodes.csv
// lines) and small hand-made files in the formats it reads otherwise (PGM, map_server and
// navigator YAML, the C API step target's byte layout). The seeds are small on purpose: a fuzzer runs faster on small inputs.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "random_graphs.hpp"
#include "pegnav/nav/eval.hpp"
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
       {"fuzz_dungeon_png", "fuzz_pgm", "fuzz_ros_map", "fuzz_navigator_config", "fuzz_replay",
        "fuzz_episodes_csv", "fuzz_c_api_step"})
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

  // episodes.csv: rows as pegnav eval appends them (a reason with a comma, a quote and a line
  // break; a map folder with a comma), the same with a torn last line, and a file with the
  // pinned columns only (an older pegnav's).
  const std::string header =
      std::string(episodes_csv_header) + "," + episodes_csv_status_columns + "\n";
  std::string rows;
  for (std::size_t i = 0; i < 3; ++i) {
    EpisodeResult r;
    r.episode = i;
    r.map = i == 1 ? "maps, \"v2\"/easy_000001.png" : "generated:easy:" + std::to_string(i);
    r.seed = 7 + i;
    r.policy = "utility";
    r.resolution_m = 0.1;
    r.start = {1.0 + static_cast<double>(i), 2.0, 0.5};
    r.goals = {Point2{9.5, 3.25}};
    r.success = i != 2;
    r.status = i == 2 ? EpisodeStatus::error : EpisodeStatus::reached;
    r.reason = i == 2 ? "frontier policy: exception: \"bad\", again\nline two" : "goal reached";
    r.steps = 120 * (i + 1);
    r.decisions = 12;
    r.path_length_m = 14.2;
    r.shortest_length_m = 11.9;
    r.spl = r.success ? 0.838 : 0.0;
    r.avg_map_nodes = 31.5;
    r.explored_area_m2 = 210.25;
    r.wall_ms = 35.5;
    r.decision_ms_mean = 0.412;
    r.collisions = i;
    rows += episodes_csv_row(r);
  }
  fuzz::write_file(out / "fuzz_episodes_csv/episodes.csv", header + rows);
  fuzz::write_file(out / "fuzz_episodes_csv/torn.csv", header + rows.substr(0, rows.size() - 9));
  std::string pinned = std::string(episodes_csv_header) + "\n";
  pinned += "0,generated:easy:0,7,utility,0.1000,1.000,2.000,9.500,3.250,1,120,12,14.200,"
            "11.900,0.8380,31.50,210.25,35.5,0.412,0\n";
  fuzz::write_file(out / "fuzz_episodes_csv/pinned.csv", pinned);
  for (const std::string& text : {header + rows, pinned}) {
    auto read = parse_episodes_csv(text);
    if (!read) need(std::move(read).error());
    if (read->rows.empty()) need(make_error(Errc::internal, "an episodes.csv seed reads no row"));
  }

  // C API steps (fuzz_c_api_step.cpp's layout): per step a flags byte, then the scan's angles
  // and range limits, the pose, the stamp, the measured velocity, the beam count and 2 bytes a
  // beam (mm; 0xffff no return). Plausible steps driving a scan of 360 beams, one of raw
  // doubles, and one of each refusal.
  auto plausible = [](std::string& b, std::uint8_t flags, int beams, std::uint16_t mm) {
    auto u8 = [&](unsigned v) { b += static_cast<char>(v & 0xff); };
    auto u16 = [&](unsigned v) { u8(v), u8(v >> 8); };
    u8(flags);
    u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(-3.14159 / 4.0 * 32768)));
    u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(0.01745 / 0.05 * 32768)));
    u8(5);        // range_min 0.05 m
    u16(16000);   // range_max 16 m
    u16(0), u16(0), u16(0);  // pose (0, 0, 0)
    u8(0);        // stamp
    u16(0), u16(0);          // v, w
    u16(static_cast<unsigned>(beams - 1));
    for (int i = 0; i < beams; ++i) u16(i % 90 == 0 ? 0xffff : mm + 10 * (i % 7));
  };
  std::string steps;
  plausible(steps, 0x00, 360, 3000);
  plausible(steps, 0x20, 360, 2500);
  fuzz::write_file(out / "fuzz_c_api_step/plausible", steps);
  std::string refusals;
  plausible(refusals, 0x01, 4, 1000);  // count 0
  plausible(refusals, 0x04, 4, 1000);  // ranges NULL
  plausible(refusals, 0x08, 4, 1000);  // pose NULL
  plausible(refusals, 0x00, 4, 0xfffe);  // a NaN range
  fuzz::write_file(out / "fuzz_c_api_step/refusals", refusals);
  std::string raw(1, static_cast<char>(0x40));
  for (double d : {-1.5, 0.01, 0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0,
                   std::numeric_limits<double>::quiet_NaN(), 0.1, 0.0, 0.0}) {
    char bytes[sizeof d];
    std::memcpy(bytes, &d, sizeof d);
    raw.append(bytes, sizeof d);
  }
  raw += std::string("\x02\x00\xb8\x0b\xff\xff\xb8\x0b", 8);
  fuzz::write_file(out / "fuzz_c_api_step/raw", raw);
  return 0;
}
