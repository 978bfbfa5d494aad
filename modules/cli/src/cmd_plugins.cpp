// `pegnav plugins`: every plugin the registry found, with kind, version, ABI and capabilities
// (test-only plugins with --all), and the folders it searched.
#include <algorithm>
#include <cstdio>

#include "commands.hpp"
#include "pegnav/core/log.hpp"
#include "pegnav/core/version.hpp"

namespace pegnav::cli {

void add_plugins_command(CLI::App& app, Common& common, Action& action) {
  auto* cmd = app.add_subcommand("plugins", "list the plugins found, by kind");
  auto kind = std::make_shared<std::string>();
  auto params = std::make_shared<bool>(false);
  auto all = std::make_shared<bool>(false);
  cmd->add_option("--kind", *kind, "only this kind")
      ->check(CLI::IsMember({"map_source", "graph_extractor", "frontier_policy",
                             "global_planner", "motion_controller"}));
  cmd->add_flag("--params", *params, "also list each plugin's parameters");
  cmd->add_flag("--all", *all, "also list the test suite's plugins (capability test_only)");
  cmd->callback([&common, &action, kind, params, all] {
    action = [&common, kind, params, all] {
      const Registry reg = load_registry(common);
      auto list = reg.plugins();
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
        return std::pair(a.kind, a.name) < std::pair(b.kind, b.name);
      });
      fmt::print("{:<20} {:<18} {:<9} {:<5} {}\n", "NAME", "KIND", "VERSION", "ABI",
                 "CAPABILITIES");
      std::size_t hidden = 0;
      for (const auto& p : list) {
        if (!kind->empty() && to_string(p.kind) != *kind) continue;
        if (!*all && (p.capabilities & capability::test_only)) {
          ++hidden;
          continue;
        }
        fmt::print("{:<20} {:<18} {:<9} {:<5} {}\n", p.name, to_string(p.kind), p.version,
                   fmt::format("{}.{}", p.abi_major, p.abi_minor),
                   capability::names(p.capabilities));
        if (*params) {
          fmt::print("    file: {}\n", p.file.string());
          if (p.params_doc.empty()) fmt::print("    (no parameters)\n");
          std::string_view doc = p.params_doc;
          while (!doc.empty()) {
            const auto nl = doc.find('\n');
            fmt::print("    {}\n", doc.substr(0, nl));
            if (nl == std::string_view::npos) break;
            doc.remove_prefix(nl + 1);
          }
        }
      }
      std::fflush(stdout);
      for (const auto& pr : reg.problems()) log::warning(pr.reason);
      std::string summary = fmt::format("host ABI {}.{}; {} plugin(s), {} refused",
                                        PEGNAV_ABI_MAJOR, PEGNAV_ABI_MINOR, reg.plugins().size(),
                                        reg.problems().size());
      if (hidden > 0)
        summary += fmt::format(", {} test-only not listed (--all lists them)", hidden);
      log::note(summary);
      for (const auto& dir : reg.searched()) log::note("searched: " + dir.string());
      return 0;
    };
  });
}

}  // namespace pegnav::cli
