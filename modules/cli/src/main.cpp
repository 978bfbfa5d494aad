// pegnav command-line tool: one file per subcommand (cmd_*.cpp), wired up here.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "pegnav/core/log.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pegnav - hierarchical graph-based goal-reaching in unknown environments"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pegnav ") + pegnav::library_version);
  app.footer(
      "Exit codes: 0 ok, 1 the task failed (goal not reached / unreachable), 2 bad usage or "
      "bad input.");

  pegnav::cli::Common common;
  for (int i = 0; i < argc; ++i) common.command_line += (i ? " " : "") + std::string(argv[i]);
  app.add_option("--plugin-path", common.plugin_dirs,
                 "extra plugin directories (searched after the built-in one and "
                 "PEGNAV_PLUGIN_PATH)");
  // On the main app and, through fallthrough, after any subcommand: `pegnav run ... --quiet`.
  auto* quiet = app.add_flag("--quiet,-q", common.quiet,
                             "print nothing on stderr but errors (no notes, no progress bar)");
  app.add_flag("--verbose,-v", common.verbose,
               "also print details: the plugins composed, the files read and written")
      ->excludes(quiet);
  app.fallthrough();

  std::function<int()> action;
  pegnav::cli::add_plugins_command(app, common, action);
  pegnav::cli::add_config_command(app, common, action);
  pegnav::cli::add_episode_commands(app, common, action);
  pegnav::cli::add_maps_command(app, common, action);
  pegnav::cli::add_plot_command(app, common, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  pegnav::log::set_sink(pegnav::log::stderr_sink());
  pegnav::log::set_level(common.quiet     ? pegnav::log::Level::error
                         : common.verbose ? pegnav::log::Level::debug
                                          : pegnav::log::Level::note);
  return action ? action() : 2;
}
