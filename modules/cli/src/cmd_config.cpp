// `pegnav config`: load a navigator configuration, build every plugin it names (checking all
// parameters and capabilities) and print the resolved configuration.
#include "commands.hpp"
#include "pegnav/config/config.hpp"
#include "pegnav/nav/compose.hpp"

namespace pegnav::cli {

void add_config_command(CLI::App& app, Common& common, Action& action) {
  auto* cmd = app.add_subcommand(
      "config", "check a navigator configuration and print it resolved (extends + --set)");
  struct Opts {
    std::string config;
    std::vector<std::string> set;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--config,-c", o->config, "navigator YAML file")->required();
  cmd->add_option("--set", o->set, "override a key, e.g. frontier_policy.greedy=true");
  cmd->callback([&common, &action, o] {
    action = [&common, o] {
      auto cfg = load_navigator_config(o->config, o->set);
      if (!cfg) return fail(cfg.error());
      const Registry reg = load_registry(common);
      auto pipeline = compose(*cfg, reg, {.require_map_source = false});
      if (!pipeline) return fail(pipeline.error());
      fmt::print("{}", to_yaml(*cfg));
      for (const auto& n : pipeline->notes) fmt::print(stderr, "pegnav: note: {}\n", n);
      fmt::print(stderr, "pegnav: {}: ok\n", o->config);
      return 0;
    };
  });
}

}  // namespace pegnav::cli
