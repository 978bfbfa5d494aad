#pragma once
// What the trainer's end-to-end tests share: a scratch folder, a small training config on
// generated easy maps, and the row count of a CSV log.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace pegnav::testing {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary directory, removed at the end of the test.
struct Dir {
  fs::path path;
  explicit Dir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("pegnav_train_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
};

/// DIR/train.yaml: the waypoint navigator on generated easy maps and a small, quick training
/// block, with `training` (lines of `  key: value`) appended to it.
inline fs::path write_config(const fs::path& dir, const std::string& training) {
  const fs::path f = dir / "train.yaml";
  std::ofstream(f) << "navigator:\n"
                      "  fidelity: waypoint\n"
                      "  max_steps: 600\n"
                      "  map_source: {plugin: dungeon_generator, difficulty: easy}\n"
                      "  graph_extractor: {plugin: path_extended}\n"
                      "  motion_controller: {plugin: waypoint}\n"
                      "training:\n"
                      "  threads: 2\n  torch_threads: 1\n  batch_size: 8\n"
                      "  warmup_transitions: 4\n  updates_per_transition: 0.5\n"
                      "  eval_every: 4\n  eval_episodes: 2\n  checkpoint_every: 2\n"
                      "  embedding: 16\n  heads: 2\n  encoder_layers: 1\n"
                   << training;
  return f;
}

/// Data rows of a CSV file (its lines but the header and empty ones).
inline std::size_t rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n - 1;  // header
}

}  // namespace pegnav::testing
