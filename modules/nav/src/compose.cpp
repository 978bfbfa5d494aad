#include "pegnav/nav/compose.hpp"

namespace pegnav {

namespace {

template <class I>
Result<void> make(const NavigatorConfig& cfg, const Registry& reg, PluginHandle<I>& out,
                  PluginInfo& info, bool required) {
  const ParamBlock& block = cfg.block(I::kind);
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

}  // namespace

Result<Pipeline> compose(const NavigatorConfig& cfg, const Registry& reg,
                         const ComposeOptions& options) {
  Pipeline p;
  auto params = parse_params<NavigatorParams>(cfg.navigator);
  if (!params) return std::move(params).error();
  p.params = *params;
  auto roadmap = parse_params<RoadmapParams>(cfg.roadmap);
  if (!roadmap) return std::move(roadmap).error();
  p.roadmap_params = *roadmap;
  if (auto r = make(cfg, reg, p.map_source, p.map_source_info, options.require_map_source); !r)
    return std::move(r).error();
  if (auto r = make(cfg, reg, p.graph_extractor, p.graph_extractor_info, true); !r)
    return std::move(r).error();
  if (options.create_frontier_policy)
    if (auto r = make(cfg, reg, p.frontier_policy, p.frontier_policy_info, true); !r)
      return std::move(r).error();
  if (auto r = make(cfg, reg, p.motion_controller, p.motion_controller_info, true); !r)
    return std::move(r).error();

  // Capability checks: refuse a pipeline that cannot work before it runs.
  const auto mode =
      p.params.fidelity == "waypoint" ? capability::waypoint_mode : capability::kinematic_mode;
  if (!(p.motion_controller_info.capabilities & mode))
    return make_error(Errc::invalid_input,
                      where(cfg.motion_controller.file, cfg.motion_controller.line) +
                          "navigator.motion_controller: plugin '" + p.motion_controller_info.name +
                          "' does not support fidelity '" + p.params.fidelity + "'");
  return p;
}

}  // namespace pegnav
