// pegnav_consumer <config> [key=value ...]: composes the navigator a config describes, from the
// plugins the installed registry finds, and prints the plugin of each block.
#include <iostream>
#include <string>
#include <vector>

#include "pegnav/config/config.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/plugin/registry.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: pegnav_consumer <config> [key=value ...]\n";
    return 2;
  }
  const std::vector<std::string> overrides(argv + 2, argv + argc);
  auto config = pegnav::load_navigator_config(argv[1], overrides);
  if (!config) {
    std::cerr << "pegnav_consumer: " << config.error().message << "\n";
    return 2;
  }
  pegnav::Registry registry;
  registry.scan(pegnav::Registry::default_search_path());
  auto pipeline = pegnav::compose(*config, registry);
  if (!pipeline) {
    std::cerr << "pegnav_consumer: " << pipeline.error().message << "\n";
    return 2;
  }
  for (const auto* info : {&pipeline->map_source_info, &pipeline->graph_extractor_info,
                           &pipeline->frontier_policy_info, &pipeline->motion_controller_info})
    std::cout << pegnav::to_string(info->kind) << ": " << info->name << " " << info->version
              << " (" << info->file.string() << ")\n";
  return 0;
}
