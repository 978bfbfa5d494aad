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

}  // namespace pegnav::cli
