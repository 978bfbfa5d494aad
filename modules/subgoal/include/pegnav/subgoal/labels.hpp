#pragma once
/// What a frontier leads to, read from the ground truth (Stein et al., "Learned Subgoal
/// Planning", CoRL 2018): the training labels of a predictor that sees only the belief.
///
/// The space beyond a frontier is the part of the true free space the belief does not know
/// yet (cells free in the truth, unknown in the belief, with room for the robot's disc),
/// entered from the frontier node's surroundings (the known cells within `entry_radius` of it).
/// - `reaches_goal`: the goal can be reached from the frontier through that space (the goal's
///   own surroundings count as part of it, so a goal seen but not yet reached still counts);
/// - `success_cost`: the shortest such route from the frontier to the goal (metres; +inf when
///   it does not reach it);
/// - `explore_cost`: when it does not, going to the farthest cell of that space and back: twice
///   its largest geodesic distance from the frontier (0 when the frontier opens on no such
///   space). A robot that must rule the space out pays about that.
/// Method and cost: one Dijkstra from the goal over the space for every frontier at once, and
/// one from each frontier that does not reach the goal, over its part of the space.

#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav::subgoal {

struct FrontierLabel {
  bool reaches_goal = false;
  double success_cost = 0.0;  ///< metres from the frontier to the goal; +inf when not reached
  double explore_cost = 0.0;  ///< metres to explore the space beyond and come back
};

struct LabelParams {
  double clearance = 0.25;     ///< the robot's radius (m)
  double entry_radius = 1.0;   ///< known cells around a frontier node (and the goal) that join
                               ///< it to the space beyond (m)
};

/// Labels of `frontiers` (map-frame points, e.g. the action nodes' positions) for a robot whose
/// belief is `belief` in the world `truth` (same geometry), heading for `goal`. Returns
/// invalid_input when the grids' geometries differ.
Result<std::vector<FrontierLabel>> label_frontiers(const std::vector<Point2>& frontiers,
                                                   const OccupancyGrid& truth,
                                                   const OccupancyGrid& belief, Point2 goal,
                                                   const LabelParams& params = {});

}  // namespace pegnav::subgoal
