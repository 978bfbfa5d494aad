#pragma once
// What the learned module's tests share: a small network config and a scratch folder.
#include <filesystem>
#include <string>
#include <unistd.h>

#include "learned/config.hpp"

namespace pegnav::learned::test {

/// One layer of each kind, 16 wide, 2 heads, 3 hops: quick to run and to check by hand.
inline NetworkConfig small_config() {
  NetworkConfig c;
  c.embedding = 16;
  c.heads = 2;
  c.gat_layers = 1;
  c.encoder_layers = 1;
  c.frontier_layers = 1;
  c.hops = 3;
  return c;
}

/// A fresh folder under the system's temporary directory, unique to this process.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("pegnav_learned_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pegnav::learned::test
