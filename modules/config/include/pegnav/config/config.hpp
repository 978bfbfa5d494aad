#pragma once
/// Navigator configuration files (Nav2-style composition):
///
///   extends: base.yaml                  # optional, relative to this file
///   navigator:
///     fidelity: kinematic               # navigator's own keys (scalars)
///     roadmap: {node_spacing: 1.0}      # roadmap construction (not a plugin)
///     map_source:        {plugin: dungeon_generator, difficulty: complex}
///     graph_extractor:   {plugin: path_extended}
///     frontier_policy:   {plugin: utility}
///     global_planner:    {plugin: roadmap_lazy_astar}
///     motion_controller: {plugin: carrot_dwa, replan_steps: 10}
///   training: {episodes: 3000}          # optional, read by `pegnav train` only
///
/// Every value keeps its file and line, so errors found later (unknown key, bad type, value
/// out of range, unknown plugin) can name them.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pegnav/core/extension.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/core/result.hpp"

namespace pegnav {

struct NavigatorConfig {
  std::filesystem::path file;  ///< the config given by the user
  std::string name;            ///< its stem, used as the policy label in results
  ParamBlock navigator;        ///< scalar keys directly under `navigator:`
  ParamBlock roadmap;          ///< `navigator.roadmap:` (roadmap construction, no plugin)
  ParamBlock map_source;       ///< `plugin` empty when the config names none
  ParamBlock graph_extractor;
  ParamBlock frontier_policy;
  ParamBlock global_planner;  ///< `plugin` empty when the config names none (the default)
  ParamBlock motion_controller;
  ParamBlock training;  ///< top-level `training:` (pegnav train only; scalar keys)

  const ParamBlock& block(PluginKind kind) const;
  ParamBlock& block(PluginKind kind);
};

/// Reads `file` (following `extends:`) and applies `overrides`, each `key.path=value` relative
/// to `navigator:` (a leading `navigator.` is accepted; `training.` keys address the training block), e.g. `frontier_policy.greedy=true`.
Result<NavigatorConfig> load_navigator_config(const std::filesystem::path& file,
                                              const std::vector<std::string>& overrides = {});

/// Same, from text (`label` is used as the file name in messages; `extends:` is resolved
/// relative to the current directory).
Result<NavigatorConfig> parse_navigator_config(std::string_view yaml, const std::string& label,
                                               const std::vector<std::string>& overrides = {});

/// The resolved configuration as YAML (after `extends:` and overrides).
std::string to_yaml(const NavigatorConfig& config);

}  // namespace pegnav
