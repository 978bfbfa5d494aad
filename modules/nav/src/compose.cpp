#include "pegnav/nav/compose.hpp"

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

template <class I>
Result<void> make(const NavigatorConfig& cfg, const Registry& reg, PluginHandle<I>& out,
                  PluginInfo& info, bool required) {
  ParamBlock block = cfg.block(I::kind);
  if (block.plugin.empty() && I::kind == PluginKind::global_planner) {
    block.plugin = default_global_planner;
    block.path = "navigator.global_planner";
  }
  for (const auto& r : renamed)
    if (r.kind == I::kind && block.plugin == r.old_name) block.plugin = r.name;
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

}  // namespace

static Result<void> check_pairing(const NavigatorConfig& cfg, const Pipeline& p) {
  const NavigatorParams& n = p.params;
  const auto& ctl = p.motion_controller_info;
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
    if (auto r = make(cfg, reg, p.map_source, p.map_source_info, options.require_map_source); !r)
      return std::move(r).error();
  if (auto r = make(cfg, reg, p.graph_extractor, p.graph_extractor_info, true); !r)
    return std::move(r).error();
  if (options.create_frontier_policy)
    if (auto r = make(cfg, reg, p.frontier_policy, p.frontier_policy_info, true); !r)
      return std::move(r).error();
  if (auto r = make(cfg, reg, p.global_planner, p.global_planner_info, true); !r)
    return std::move(r).error();
  if (auto r = make(cfg, reg, p.motion_controller, p.motion_controller_info, true); !r)
    return std::move(r).error();
  if (auto r = check_pairing(cfg, p); !r) return std::move(r).error();
  return p;
}

}  // namespace pegnav
