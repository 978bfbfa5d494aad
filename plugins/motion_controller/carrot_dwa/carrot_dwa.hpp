#pragma once
/// Kinematic motion controller: follows the roadmap A* path the navigator hands over with a
/// carrot (sub-goal) at a lookahead distance, and reaches it with a dynamic-window local
/// planner (DWA, Fox, Burgard & Thrun 1997) that avoids the local gridmap's obstacles and the
/// moving discs it is told about. Method, constants and figures: docs/controllers.md.
///
/// Per compute():
///  1. progress s = arc length of the robot's projection onto the path (monotone);
///  2. carrot = the farthest point of the path within `lookahead` beyond s that the robot's
///     disc can reach in a straight line (sweep in local_map), so the carrot never hides
///     behind a wall corner (the lookahead point itself when none is reachable);
///  3. DWA: (v, omega) sampled in the dynamic window around the current velocity, each
///     forward-simulated over `horizon` with the exact arc model (sim::integrate_motion);
///     trajectories whose swept disc hits an occupied (and, with unknown_blocks, unknown) cell
///     or come within `disc_margin` of a dynamic disc predicted at constant velocity are
///     refused (the margin: a pedestrian may stop or turn within a step); when every one is,
///     the fallback touches a disc as late as possible, then enters its margin as late as
///     possible, then keeps the most clearance; the others are scored
///        heading_weight   * (1 - |heading error to the carrot at the end| / pi)
///      + goal_weight      * (path progress of the end point) / (max_speed * horizon)
///      + clearance_weight * min(clearance, clearance_cap) / clearance_cap
///      + speed_weight     * v / max_speed
///     where clearance is the smallest gap to occupied/unknown cells and predicted discs;
///  4. stuck detector: when the remaining path length did not shrink by `stuck_progress`
///     over `stuck_window` steps, the controller backs off then turns towards the carrot for
///     `recovery_steps` steps; after `max_recoveries` such attempts for the same waypoint it
///     reports `stuck` (and keeps reporting it until a path to another waypoint is set).

#include <cstdint>
#include <span>
#include <tuple>
#include <vector>

#include "common/polyline.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav::control {

class CarrotDwa {
 public:
  using concept_tag = motion_controller_tag;
  static constexpr std::uint64_t capabilities =
      capability::kinematic_mode | capability::dynamic_obstacles;

  struct Params {
    int replan_steps = 10;
    double lookahead = 1.5;
    double max_speed = 1.0;
    double max_turn_rate = 1.5;
    double max_accel = 2.5;
    double max_turn_accel = 10.0;
    double safety_margin = 0.02;
    double disc_margin = 0.1;
    double goal_tolerance = 0.3;
    double horizon = 1.5;
    int v_samples = 7;
    int w_samples = 15;
    double heading_weight = 1.0;
    double goal_weight = 1.0;
    double clearance_weight = 0.5;
    double speed_weight = 0.3;
    double clearance_cap = 1.0;
    bool unknown_blocks = false;
    int stuck_window = 30;
    double stuck_progress = 0.1;
    int recovery_steps = 10;
    int max_recoveries = 2;
    double backoff_speed = 0.2;

    static auto fields() {
      return std::tuple{
          param("replan_steps", &Params::replan_steps,
                "control steps after set_path before status replan (0: never)")
              .in(0, 1000000),
          param("lookahead", &Params::lookahead, "carrot distance along the path (m)")
              .in(0.05, 100.0),
          param("max_speed", &Params::max_speed, "forward speed limit (m/s)").in(0.01, 20.0),
          param("max_turn_rate", &Params::max_turn_rate, "turn rate limit (rad/s)").in(0.01, 20.0),
          param("max_accel", &Params::max_accel, "linear acceleration of the window (m/s^2)")
              .in(0.01, 1000.0),
          param("max_turn_accel", &Params::max_turn_accel,
                "angular acceleration of the window (rad/s^2)")
              .in(0.01, 1000.0),
          param("safety_margin", &Params::safety_margin,
                "added to the radius in the collision checks (m)")
              .in(0.0, 1.0),
          param("disc_margin", &Params::disc_margin,
                "gap kept from moving discs, which may stop or turn within a step (m)")
              .in(0.0, 1.0),
          param("goal_tolerance", &Params::goal_tolerance,
                "distance to the path end that counts as arrived (m)")
              .in(0.01, 10.0),
          param("horizon", &Params::horizon, "forward-simulation time of a trajectory (s)")
              .in(0.1, 10.0),
          param("v_samples", &Params::v_samples, "speeds sampled in the window").in(1, 50),
          param("w_samples", &Params::w_samples, "turn rates sampled in the window").in(1, 101),
          param("heading_weight", &Params::heading_weight, "weight of the heading to the carrot")
              .in(0.0, 100.0),
          param("goal_weight", &Params::goal_weight, "weight of the progress along the path")
              .in(0.0, 100.0),
          param("clearance_weight", &Params::clearance_weight, "weight of the clearance")
              .in(0.0, 100.0),
          param("speed_weight", &Params::speed_weight, "weight of the forward speed")
              .in(0.0, 100.0),
          param("clearance_cap", &Params::clearance_cap,
                "clearance beyond which the clearance term is full (m)")
              .in(0.05, 10.0),
          param("unknown_blocks", &Params::unknown_blocks,
                "refuse trajectories through unknown cells too (not only occupied)"),
          param("stuck_window", &Params::stuck_window, "steps over which progress is measured")
              .in(2, 100000),
          param("stuck_progress", &Params::stuck_progress,
                "least path progress per window before a recovery (m)")
              .in(0.0, 100.0),
          param("recovery_steps", &Params::recovery_steps, "steps of one recovery").in(1, 10000),
          param("max_recoveries", &Params::max_recoveries,
                "recoveries per waypoint before status stuck")
              .in(0, 100),
          param("backoff_speed", &Params::backoff_speed, "reverse speed while recovering (m/s)")
              .in(0.0, 10.0)};
    }
  };

  explicit CarrotDwa(const Params& p) : p_(p) {}

  Result<void> set_path(std::span<const Point2> path);
  Result<ControlOutput> compute(const ControlInput& in);
  void reset();

  /// Introspection for tests and tools.
  double progress() const noexcept { return s_; }
  int recoveries() const noexcept { return recoveries_; }
  bool recovering() const noexcept { return recovery_left_ > 0; }
  Point2 carrot() const noexcept { return carrot_; }

 private:
  struct Rollout {
    Twist cmd{};
    bool static_ok = true;
    double ttc = 0.0;        ///< first predicted time within disc_margin of a disc (s)
    double contact = 0.0;    ///< first predicted time touching a disc (gap < 0, s); +inf: none
    double clearance = 0.0;  ///< smallest gap over the trajectory (m), may be negative
    double score = 0.0;
  };
  struct LocalField;  // distance transform of the blocking cells around the robot

  Twist plan(const ControlInput& in, Point2 carrot, const LocalField& field);
  Rollout rollout(const ControlInput& in, Twist cmd, Point2 carrot, const LocalField& field,
                  bool escape) const;
  Twist recover(const ControlInput& in, Point2 carrot) const;
  Point2 pick_carrot(const ControlInput& in) const;
  void reset_detector();

  Params p_;
  Polyline path_;
  bool has_path_ = false;
  double s_ = 0.0;
  bool first_ = true;  ///< no projection since set_path
  int steps_ = 0;      ///< compute() calls since set_path (the replan clock)
  Point2 carrot_{};
  double carrot_heading_ = 0.0;  ///< path direction at the lookahead point
  // Stuck detector: survives set_path to the same waypoint (replans every few steps would
  // otherwise reset it before it could ever fire).
  int detector_steps_ = 0;
  int window_start_ = 0;
  double window_remaining_ = 0.0;
  int recoveries_ = 0;
  int recovery_left_ = 0;
  bool stuck_ = false;
};

static_assert(MotionController<CarrotDwa>);

}  // namespace pegnav::control
