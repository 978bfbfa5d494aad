#pragma once
/// The C++20 side of the bridge: a bridge over a Navigator you composed yourself, read access
/// to it (tests, displays), and the marker builder over any Navigator.

#include <memory>
#include <vector>

#include "pegnav/nav/navigator.hpp"
#include "pegnav/ros_bridge/bridge.hpp"

namespace pegnav::ros_bridge {

std::unique_ptr<Bridge> make_bridge(Navigator navigator, const BridgeParams& params);
const Navigator& navigator_of(const Bridge& bridge);

/// The rviz picture of a navigator: the roadmap (edges, known and frontier nodes), the policy
/// graph of the last extraction (edges, nodes, action candidates), the chosen waypoint and the
/// goal. Always the same (ns, id) set, so a marker that empties is deleted.
std::vector<Marker> build_markers(const Navigator& navigator);

}  // namespace pegnav::ros_bridge
