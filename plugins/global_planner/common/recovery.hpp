#pragma once
/// What both global planners do about waypoints the robot could not reach or got stuck on: the
/// parameters of the blacklist and of the retreat, and the filter that takes blacklisted
/// waypoints out of the actions.

#include <algorithm>
#include <cstdint>
#include <span>

#include "pegnav/core/params.hpp"
#include "pegnav/core/policy_input.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav::planning {

template <class P>
auto blacklist_radius_param(double P::*field) {
  return param("blacklist_radius", field,
               "radius around an unreachable or stuck waypoint that is not offered again (m)")
      .in(0.0, 20.0);
}

template <class P>
auto retreat_length_param(double P::*field) {
  return param("retreat_length", field,
               "metres of its own trajectory the robot retraces when stuck (0: no retreat)")
      .in(0.0, 100.0);
}

/// Removes the actions whose node lies closer than `radius` to one of `points`.
inline void erase_actions_near(PolicyInput& input, std::span<const Point2> points, double radius) {
  if (points.empty()) return;
  std::erase_if(input.action_indices, [&](std::int32_t a) {
    const Point2 q = input.positions[static_cast<std::size_t>(a)];
    return std::any_of(points.begin(), points.end(),
                       [&](Point2 b) { return distance(b, q) < radius; });
  });
}

}  // namespace pegnav::planning
