#pragma once
/// Extension point: the low-level motion controller. Follows a path (metres, map frame)
/// while avoiding obstacles seen in the local gridmap.

#include <concepts>
#include <optional>
#include <span>
#include <utility>

#include "pegnav/core/extension.hpp"
#include "pegnav/core/grid.hpp"
#include "pegnav/core/scenario.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

struct ControlInput {
  Pose2 pose{};
  Twist velocity{};
  const OccupancyGrid* local_map = nullptr;     ///< belief window around the robot
  std::span<const DynamicObstacle> obstacles;   ///< moving obstacles currently seen
  double dt = 0.1;                              ///< control period (s)
  double robot_radius = 0.25;                   ///< the navigator's robot radius (m)
};

struct ControlOutput {
  Twist command{};                 ///< kinematic mode: velocity for the next period
  std::optional<Pose2> next_pose;  ///< waypoint mode: the pose after one discrete step
  ControlStatus status = ControlStatus::following;
};

/// A model: `using concept_tag = motion_controller_tag;`, a `Params` struct, a constructor
/// from it, `set_path(points)`, `compute(input)` once per control step and `reset()`.
template <class C>
concept MotionController =
    Tagged<C, motion_controller_tag> && HasParams<C> &&
    requires(C& c, std::span<const Point2> path, const ControlInput& in) {
      { c.set_path(path) } -> std::same_as<Result<void>>;
      { c.compute(in) } -> std::same_as<Result<ControlOutput>>;
      c.reset();
    };

class MotionControllerInterface : public PluginInterface {
 public:
  static constexpr PluginKind kind = PluginKind::motion_controller;
  virtual Result<void> set_path(std::span<const Point2> path) noexcept = 0;
  virtual Result<ControlOutput> compute(const ControlInput& input) noexcept = 0;
  virtual Result<void> reset() noexcept = 0;
};

template <MotionController C>
class MotionControllerAdapter final : public MotionControllerInterface {
 public:
  explicit MotionControllerAdapter(C impl) : impl_(std::move(impl)) {}
  Result<void> set_path(std::span<const Point2> path) noexcept override {
    return guarded([&] { return impl_.set_path(path); });
  }
  Result<ControlOutput> compute(const ControlInput& input) noexcept override {
    return guarded([&] { return impl_.compute(input); });
  }
  Result<void> reset() noexcept override {
    return guarded([&]() -> Result<void> {
      impl_.reset();
      return ok();
    });
  }
  C& get() noexcept { return impl_; }

 private:
  C impl_;
};

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
