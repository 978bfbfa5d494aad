#pragma once
/// Waypoint-mode motion controller: the robot jumps along the path in discrete steps of
/// `step` metres of arc length (the training mode of the policy: no dynamics, one step per
/// control period). Method and constants: docs/controllers.md.
///
/// Each compute() projects the pose onto the path (monotone arc length s) and proposes the
/// point at s + step (the last step ends on the path's end). The robot moves in a straight
/// line, so when a step rounds a path vertex and that chord would cross a blocking cell of
/// the local map, the step stops at the vertex instead: the robot never cuts a corner through
/// an obstacle. When the path itself grazes an obstacle (an edge laid before the wall beside
/// it was seen), the step slides past with the smallest turn off the path (15-degree
/// increments, up to 60) that keeps the disc clear and still closes in on the target point.
/// A step that cannot be made this way (sweep_collides against local_map, unknown cells
/// passable) gives status `stuck` and no motion. The next pose's heading is the
/// direction of motion.

#include <cstdint>
#include <span>
#include <tuple>

#include "common/polyline.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav::control {

class Waypoint {
 public:
  using concept_tag = motion_controller_tag;
  static constexpr std::uint64_t capabilities = capability::waypoint_mode;

  struct Params {
    double step = 0.5;
    int replan_steps = 10;
    double goal_tolerance = 0.01;

    static auto fields() {
      return std::tuple{
          param("step", &Params::step, "arc length of one discrete step (m)").in(0.01, 100.0),
          param("replan_steps", &Params::replan_steps,
                "steps after set_path before status replan (0: never)")
              .in(0, 1000000),
          param("goal_tolerance", &Params::goal_tolerance,
                "distance to the path end that counts as arrived (m)")
              .in(0.0, 10.0)};
    }
  };

  explicit Waypoint(const Params& p) : p_(p) {}

  Result<void> set_path(std::span<const Point2> path);
  Result<ControlOutput> compute(const ControlInput& in);
  void reset();

  /// Arc length of the last projected pose (for tests and tools).
  double progress() const noexcept { return s_; }

 private:
  Params p_;
  Polyline path_;
  bool has_path_ = false;
  double s_ = 0.0;
  bool first_ = true;  ///< no projection since set_path
  int steps_ = 0;
  bool stuck_ = false;
};

static_assert(MotionController<Waypoint>);

}  // namespace pegnav::control
