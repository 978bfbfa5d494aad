#pragma once
/// What both global planners do about waypoints the robot could not reach or got stuck on: the
/// parameters of the blacklist and of the retreat (the filter that takes blacklisted waypoints
/// out of the actions is `erase_actions_near`, pegnav/core/policy_input.hpp).

#include "pegnav/core/params.hpp"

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

}  // namespace pegnav::planning
