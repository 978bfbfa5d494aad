#include "pegnav/nav/compose.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "pegnav/core/log.hpp"

namespace pegnav {

namespace {

/// Plugins renamed for what they do; the old names keep working in configs.
struct Renamed {
  PluginKind kind;
  const char* old_name;
  const char* name;
};
constexpr Renamed renamed[] = {
    {PluginKind::motion_controller, "roadmap_astar", "carrot_dwa"},
};

/// The config's block of a kind, with the default global planner and the renamed plugins.
ParamBlock block_of(const NavigatorConfig& cfg, PluginKind kind) {
  ParamBlock block = cfg.block(kind);
  if (block.plugin.empty() && kind == PluginKind::global_planner) {
    block.plugin = default_global_planner;
    block.path = "navigator.global_planner";
  }
  for (const auto& r : renamed)
    if (r.kind == kind && block.plugin == r.old_name) block.plugin = r.name;
  return block;
}

template <class I>
Result<void> make(const ParamBlock& block, const Registry& reg, PluginHandle<I>& out,
                  PluginInfo& info, bool required) {
  if (block.plugin.empty()) {
    if (!required) return ok();
    std::string avail;
    for (const auto& n : reg.names(I::kind)) avail += (avail.empty() ? "" : ", ") + n;
    return make_error(Errc::invalid_input,
                      where(block.file, block.line) + block.path + ": missing (name a " +
                          std::string(to_string(I::kind)) +
                          " plugin: " + (avail.empty() ? "none available" : avail) + ")");
  }
  auto h = reg.template create<I>(block);
  if (!h) return std::move(h).error();
  out = std::move(*h);
  info = *reg.find(I::kind, block.plugin);
  return ok();
}

Error misfit(const ParamBlock& block, const std::string& what) {
  return Error{Errc::invalid_input,
               where(block.file, block.line) +
                   (block.path.empty() ? std::string("navigator") : block.path) + ": " + what};
}

/// The parameter names in a plugin's `params_doc` (one `name (type, ...): doc` per line).
std::vector<std::string> param_names(const std::string& doc) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < doc.size()) {
    const auto end = std::min(doc.find('\n', at), doc.size());
    const auto line = doc.substr(at, end - at);
    if (const auto sp = line.find(' '); sp != 0 && !line.empty()) out.push_back(line.substr(0, sp));
    at = end + 1;
  }
  return out;
}

/// The controller block for the fidelity: the config's, or, when the plugin it names does not
/// drive that fidelity and exactly one installed controller does, that one, with the keys it
/// takes (the others are dropped; `notes` says so). A plugin named on the command line is
/// never replaced.
Result<ParamBlock> controller_for(ParamBlock block, const Registry& reg,
                                  const std::string& fidelity, std::vector<std::string>& notes) {
  const PluginInfo* named = reg.find(PluginKind::motion_controller, block.plugin);
  const auto mode = fidelity == "waypoint" ? capability::waypoint_mode : capability::kinematic_mode;
  if (!named || (named->capabilities & mode)) return block;  // make() reports an unknown one
  std::vector<std::string> fits;
  for (const auto& n : reg.names(PluginKind::motion_controller)) {
    const PluginInfo* i = reg.find(PluginKind::motion_controller, n);
    if ((i->capabilities & mode) && !(i->capabilities & capability::test_only)) fits.push_back(n);
  }
  std::string list;
  for (const auto& f : fits) list += (list.empty() ? "" : ", ") + f;
  if (block.plugin_file.empty() || fits.size() != 1)
    return misfit(block, "plugin '" + block.plugin + "' does not support fidelity '" + fidelity +
                             "'; " +
                             (fits.empty() ? "no installed controller does"
                                           : "set motion_controller.plugin to one that does: " +
                                                 list));
  const PluginInfo* pick = reg.find(PluginKind::motion_controller, fits[0]);
  const auto takes = param_names(pick->params_doc);
  std::string dropped;
  for (auto it = block.values.begin(); it != block.values.end();) {
    if (std::find(takes.begin(), takes.end(), it->first) != takes.end()) {
      ++it;
      continue;
    }
    dropped += (dropped.empty() ? "" : ", ") + it->first;
    it = block.values.erase(it);
  }
  notes.push_back(where(block.file, block.line) + block.path + ": '" + block.plugin +
                  "' does not support fidelity '" + fidelity + "'; using '" + pick->name + "'" +
                  (dropped.empty() ? std::string() : " (its keys " + dropped + " do not apply)"));
  block.plugin = pick->name;
  return block;
}

}  // namespace

static Result<void> check_pairing(const NavigatorConfig& cfg, const Pipeline& p) {
  const NavigatorParams& n = p.params;
  const auto& ctl = p.motion_controller_info;
  // controller_for picked one for the fidelity; a plugin given by its .so path is known only now.
  const auto mode = n.fidelity == "waypoint" ? capability::waypoint_mode : capability::kinematic_mode;
  if (!(ctl.capabilities & mode))
    return misfit(cfg.motion_controller, "plugin '" + ctl.name + "' does not support fidelity '" +
                                             n.fidelity + "'");
  if (n.crowd_count > 0 && !(ctl.capabilities & capability::dynamic_obstacles))
    return misfit(cfg.motion_controller,
                  "plugin '" + ctl.name + "' does not avoid moving obstacles (no "
                  "dynamic_obstacles capability), and crowd_count is " +
                      std::to_string(n.crowd_count));
  const auto& gp = p.global_planner_info;
  if ((gp.capabilities & capability::roadmap_actions) &&
      !(p.graph_extractor_info.capabilities & capability::roadmap_actions))
    return misfit(cfg.graph_extractor,
                  "plugin '" + p.graph_extractor_info.name +
                      "' does not guarantee roadmap vertices as action nodes, which global "
                      "planner '" + gp.name + "' plans to (roadmap_actions)");
  return ok();
}

Result<Pipeline> compose(const NavigatorConfig& cfg, const Registry& reg,
                         const ComposeOptions& options) {
  Pipeline p;
  auto params = parse_params<NavigatorParams>(cfg.navigator);
  if (!params) return std::move(params).error();
  p.params = *params;
  auto roadmap = parse_params<RoadmapParams>(cfg.roadmap);
  if (!roadmap) return std::move(roadmap).error();
  p.roadmap_params = *roadmap;
  p.roadmap_params.robot_radius = p.params.robot_radius;
  if (auto v = p.roadmap_params.validate(); !v)
    return make_error(Errc::invalid_input,
                      where(cfg.roadmap.file, cfg.roadmap.line) + "navigator.roadmap: " +
                          v.error().message);
  if (options.create_map_source)
    if (auto r = make(block_of(cfg, PluginKind::map_source), reg, p.map_source,
                      p.map_source_info, options.require_map_source);
        !r)
      return std::move(r).error();
  if (auto r = make(block_of(cfg, PluginKind::graph_extractor), reg, p.graph_extractor,
                    p.graph_extractor_info, true);
      !r)
    return std::move(r).error();
  if (options.create_frontier_policy)
    if (auto r = make(block_of(cfg, PluginKind::frontier_policy), reg, p.frontier_policy,
                      p.frontier_policy_info, true);
        !r)
      return std::move(r).error();
  if (auto r = make(block_of(cfg, PluginKind::global_planner), reg, p.global_planner,
                    p.global_planner_info, true);
      !r)
    return std::move(r).error();
  auto controller = controller_for(block_of(cfg, PluginKind::motion_controller), reg,
                                   p.params.fidelity, p.notes);
  if (!controller) return std::move(controller).error();
  if (auto r = make(*controller, reg, p.motion_controller, p.motion_controller_info, true); !r)
    return std::move(r).error();
  if (auto r = check_pairing(cfg, p); !r) return std::move(r).error();
  return p;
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

}  // namespace pegnav
