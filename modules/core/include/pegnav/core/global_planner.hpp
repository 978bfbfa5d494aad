#pragma once
/// Extension point: global planning and recovery (Nav2's planner + behaviours). Turns the
/// frontier policy's choice into a path for the motion controller, decides when the goal itself
/// becomes the waypoint, filters the actions it cannot serve, and says what to do when the
/// controller is stuck. The navigator loop itself knows nothing about how a waypoint is reached.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "pegnav/core/extension.hpp"
#include "pegnav/core/grid.hpp"
#include "pegnav/core/policy_input.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

/// The one way a global planner may change the roadmap: drop an edge the robot cannot drive
/// (Lazy PRM's late collision check, or an edge the controller got stuck on). The navigator
/// owns the roadmap; this keeps its bookkeeping right.
class RoadmapEditor {
 public:
  /// Removes the edge a-b when there is one; true if it was there.
  virtual bool remove_edge(RoadmapVertex a, RoadmapVertex b) noexcept = 0;

 protected:
  ~RoadmapEditor() = default;
};

/// What a global planner sees at a call (valid for that call only).
struct PlanningContext {
  const Roadmap* roadmap = nullptr;
  RoadmapEditor* editor = nullptr;
  const OccupancyGrid* belief = nullptr;
  Pose2 robot{};
  RoadmapVertex robot_vertex = no_vertex;
  Point2 goal{};
  std::size_t leg = 0;          ///< index of `goal` in the task's goal list
  double goal_tolerance = 1.0;  ///< success radius around the goal (m)
  double robot_radius = 0.25;   ///< the navigator's robot radius (m)
  double sensor_range = 16.0;   ///< range of the robot's scanner (m)
  std::uint64_t decision = 0;   ///< decisions taken so far in the episode
  /// True while the robot follows the path the last `recover` returned.
  bool recovering = false;
  /// The robot's own poses since the start, oldest first, the current one last.
  std::span<const Pose2> trajectory;
};

/// A path for the motion controller (map frame, metres), first point near the robot.
struct GlobalPlan {
  std::vector<Point2> points;
};

/// A model: `using concept_tag = global_planner_tag;`, a `Params` struct, a constructor from
/// it, and
///  - `plan_to_goal(ctx)`: the path to the goal itself when the planner takes it over from the
///    policy (e.g. once the goal is seen), `nullopt` to let the policy choose;
///  - `filter(ctx, input)`: removes the action nodes it cannot serve from
///    `input.action_indices` (unreachable, or given up on);
///  - `plan_to(ctx, input, action)`: the path to action node `input.action_indices[action]`,
///    `nullopt` when there is none (the planner remembers it);
///  - `recover(ctx)`: the controller is stuck on the last path; returns a recovery path to
///    follow before the next decision, or `nullopt` to decide again at once;
///  - `reset()`: start of an episode.
template <class G>
concept GlobalPlanner =
    Tagged<G, global_planner_tag> && HasParams<G> &&
    requires(G& g, const PlanningContext& ctx, PolicyInput& in, std::size_t action) {
      { g.plan_to_goal(ctx) } -> std::same_as<Result<std::optional<GlobalPlan>>>;
      { g.filter(ctx, in) } -> std::same_as<Result<void>>;
      { g.plan_to(ctx, std::as_const(in), action) } -> std::same_as<Result<std::optional<GlobalPlan>>>;
      { g.recover(ctx) } -> std::same_as<Result<std::optional<GlobalPlan>>>;
      g.reset();
    };

class GlobalPlannerInterface : public PluginInterface {
 public:
  static constexpr PluginKind kind = PluginKind::global_planner;
  virtual Result<std::optional<GlobalPlan>> plan_to_goal(const PlanningContext& ctx) noexcept = 0;
  virtual Result<void> filter(const PlanningContext& ctx, PolicyInput& input) noexcept = 0;
  virtual Result<std::optional<GlobalPlan>> plan_to(const PlanningContext& ctx,
                                                    const PolicyInput& input,
                                                    std::size_t action) noexcept = 0;
  virtual Result<std::optional<GlobalPlan>> recover(const PlanningContext& ctx) noexcept = 0;
  virtual Result<void> reset() noexcept = 0;
};

template <GlobalPlanner G>
class GlobalPlannerAdapter final : public GlobalPlannerInterface {
 public:
  explicit GlobalPlannerAdapter(G impl) : impl_(std::move(impl)) {}
  Result<std::optional<GlobalPlan>> plan_to_goal(const PlanningContext& ctx) noexcept override {
    return guarded([&] { return impl_.plan_to_goal(ctx); });
  }
  Result<void> filter(const PlanningContext& ctx, PolicyInput& input) noexcept override {
    return guarded([&]() -> Result<void> {
      const std::size_t before = input.action_indices.size();
      auto r = impl_.filter(ctx, input);
      if (r && input.action_indices.size() > before)
        return make_error(Errc::internal, "global planner: filter added action nodes");
      return r;
    });
  }
  Result<std::optional<GlobalPlan>> plan_to(const PlanningContext& ctx, const PolicyInput& input,
                                            std::size_t action) noexcept override {
    return guarded([&]() -> Result<std::optional<GlobalPlan>> {
      if (action >= input.action_indices.size())
        return make_error(Errc::internal, "global planner: action " + std::to_string(action) +
                                              " of " +
                                              std::to_string(input.action_indices.size()));
      return impl_.plan_to(ctx, input, action);
    });
  }
  Result<std::optional<GlobalPlan>> recover(const PlanningContext& ctx) noexcept override {
    return guarded([&] { return impl_.recover(ctx); });
  }
  Result<void> reset() noexcept override {
    return guarded([&]() -> Result<void> {
      impl_.reset();
      return ok();
    });
  }
  G& get() noexcept { return impl_; }

 private:
  G impl_;
};

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
