// `pegnav config`: load a navigator configuration, build every plugin it names (checking all
// parameters and capabilities) and print the resolved configuration; with --all, every key the
// pipeline reads, with its effective value and a comment giving its type, default, range and
// meaning (YAML that `--config` accepts back).
#include <cctype>
#include <string_view>

#include "commands.hpp"
#include "pegnav/core/log.hpp"
#include "pegnav/config/config.hpp"
#include "pegnav/nav/compose.hpp"

namespace pegnav::cli {

namespace {

/// One line of a `describe_params` text: `name (type, default D, ...): doc`.
struct KeyDoc {
  std::string name, default_text, comment;
};

std::vector<KeyDoc> parse_params_doc(std::string_view doc) {
  std::vector<KeyDoc> out;
  while (!doc.empty()) {
    const auto nl = doc.find('\n');
    const std::string_view line = doc.substr(0, nl);
    doc.remove_prefix(nl == std::string_view::npos ? doc.size() : nl + 1);
    const auto sp = line.find(" (");
    if (sp == std::string_view::npos || sp == 0) continue;
    KeyDoc k{std::string(line.substr(0, sp)), {}, std::string(line.substr(sp + 1))};
    if (auto d = line.find(", default "); d != std::string_view::npos) {
      std::string_view v = line.substr(d + 10);
      if (v.starts_with('"')) {  // a string default, shown quoted
        const auto close = v.find('"', 1);
        v = v.substr(1, close == std::string_view::npos ? v.size() : close - 1);
      } else {
        v = v.substr(0, v.find_first_of(",)"));
      }
      k.default_text = std::string(v);
    }
    out.push_back(std::move(k));
  }
  return out;
}

/// `text` as a YAML scalar that reads back as the same text.
std::string yaml_scalar(const std::string& text) {
  bool plain = !text.empty() && text.front() != '-' && text.front() != '.';
  for (unsigned char c : text)
    plain = plain && (std::isalnum(c) || c == '_' || c == '.' || c == '/' || c == '-' || c == '+');
  if (plain || (!text.empty() && text.find_first_not_of("0123456789.-+e") == std::string::npos))
    return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

/// The keys of `docs` under `indent`, each with the value `set` gives it or its default.
void print_keys(const std::vector<KeyDoc>& docs, const ParamBlock& set, int indent) {
  for (const auto& k : docs) {
    const auto it = set.values.find(k.name);
    const std::string value = it != set.values.end() ? it->second.text : k.default_text;
    fmt::print("{:{}}{}: {}  # {}{}\n", "", indent, k.name, yaml_scalar(value), k.comment,
               it != set.values.end() ? " [set]" : "");
  }
}

void print_all(const NavigatorConfig& cfg, const Pipeline& p) {
  fmt::print("# every key the pipeline reads: the value in effect, then (type, default, "
             "range): meaning; [set] marks the ones the configuration sets\n");
  fmt::print("navigator:\n");
  print_keys(parse_params_doc(describe_params<NavigatorParams>()), cfg.navigator, 2);
  fmt::print("  roadmap:  # roadmap construction (its clearance is navigator.robot_radius)\n");
  print_keys(parse_params_doc(describe_params<RoadmapParams>()), cfg.roadmap, 4);
  const std::pair<PluginKind, const PluginInfo*> blocks[] = {
      {PluginKind::map_source, &p.map_source_info},
      {PluginKind::graph_extractor, &p.graph_extractor_info},
      {PluginKind::frontier_policy, &p.frontier_policy_info},
      {PluginKind::global_planner, &p.global_planner_info},
      {PluginKind::motion_controller, &p.motion_controller_info}};
  for (const auto& [kind, info] : blocks) {
    if (info->name.empty()) continue;  // a map source the config does not name
    const ParamBlock& set = cfg.block(kind);
    // A plugin named by its file stays so; otherwise the name compose chose (a default, a
    // renamed plugin, the controller of the fidelity).
    const bool by_file = set.plugin.find('/') != std::string::npos;
    fmt::print("  {}:\n    plugin: {}  # {} {}\n", to_string(kind),
               yaml_scalar(by_file ? set.plugin : info->name), info->name, info->version);
    print_keys(parse_params_doc(info->params_doc), set, 4);
  }
  if (!cfg.training.values.empty()) {
    fmt::print("training:  # read by pegnav train (pegnav train --help lists its keys)\n");
    for (const auto& [k, v] : cfg.training.values)
      fmt::print("  {}: {}\n", k, yaml_scalar(v.text));
  }
}

}  // namespace

void add_config_command(CLI::App& app, Common& common, Action& action) {
  auto* cmd = app.add_subcommand(
      "config", "check a navigator configuration and print it resolved (extends + --set)");
  struct Opts {
    std::string config;
    std::vector<std::string> set;
    bool all = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--config,-c", o->config, "navigator YAML file")->required();
  cmd->add_option("--set", o->set, "override a key, e.g. frontier_policy.greedy=true");
  cmd->add_flag("--all", o->all,
                "print every key the pipeline reads (navigator, roadmap, each plugin) with the "
                "value in effect and a comment giving its type, default and range");
  cmd->callback([&common, &action, o] {
    action = [&common, o] {
      auto cfg = load_navigator_config(o->config, o->set);
      if (!cfg) return fail(cfg.error());
      const Registry reg = load_registry(common);
      auto pipeline = compose(*cfg, reg, {.require_map_source = false});
      if (!pipeline) return fail(pipeline.error());
      if (o->all)
        print_all(*cfg, *pipeline);
      else
        fmt::print("{}", to_yaml(*cfg));
      log_pipeline(*pipeline);
      log::note(o->config + ": ok");
      return 0;
    };
  });
}

}  // namespace pegnav::cli
