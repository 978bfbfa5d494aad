#pragma once
// Subcommands of the pegnav CLI and what they share.

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pegnav/core/result.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/plugin/registry.hpp"

namespace pegnav::cli {

struct Common {
  std::vector<std::string> plugin_dirs;  ///< --plugin-path
  std::string command_line;              ///< as typed, for result files
  bool quiet = false;                    ///< --quiet: errors only, no progress bar
  bool verbose = false;                  ///< --verbose: debug messages too
};

using Action = std::function<int()>;

/// The registry over the default search path plus --plugin-path.
Registry load_registry(const Common& common);

/// Logs `error` (pegnav/core/log.hpp, stderr) and returns its exit code.
int fail(const Error& error);

void add_plugins_command(CLI::App& app, Common& common, Action& action);
void add_config_command(CLI::App& app, Common& common, Action& action);
void add_episode_commands(CLI::App& app, Common& common, Action& action);
void add_maps_command(CLI::App& app, Common& common, Action& action);
void add_plot_command(CLI::App& app, Common& common, Action& action);

}  // namespace pegnav::cli
