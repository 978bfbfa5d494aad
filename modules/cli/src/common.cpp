#include "commands.hpp"
#include "pegnav/core/log.hpp"

namespace pegnav::cli {

Registry load_registry(const Common& common) {
  Registry reg;
  auto dirs = Registry::default_search_path();
  for (const auto& d : common.plugin_dirs) dirs.emplace_back(d);
  reg.scan(dirs);
  return reg;
}

int fail(const Error& error) {
  log::error(error.message);
  return exit_code(error.code);
}

void log_pipeline(const Pipeline& p) {
  for (const auto& n : p.notes) log::note(n);
  if (!log::enabled(log::Level::debug)) return;
  for (const PluginInfo* i : {&p.map_source_info, &p.graph_extractor_info, &p.frontier_policy_info,
                              &p.global_planner_info, &p.motion_controller_info})
    if (!i->name.empty())
      log::debug(fmt::format("{}: {} {} ({})", to_string(i->kind), i->name, i->version,
                             i->file.string()));
}

}  // namespace pegnav::cli
