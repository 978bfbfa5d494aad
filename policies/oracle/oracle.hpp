#pragma once
/// Privileged upper-bound policy, never for deployment: like `optimistic`, but the geodesic
/// from the goal is computed on the GROUND TRUTH (ctx.ground_truth), so it sees through dead
/// ends the robot has not observed yet. Picks argmin_a d_roadmap(robot, a) + d_truth(a, goal).
/// Refuses to run without the ground truth. docs/policies.md.

#include <tuple>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"

namespace pegnav::policies {

class Oracle {
 public:
  using concept_tag = frontier_policy_tag;
  static constexpr std::uint64_t capabilities =
      capability::privileged | capability::needs_full_roadmap | capability::deterministic;

  /// The geodesic's obstacle inflation is the navigator's robot radius.
  using Params = NoParams;

  explicit Oracle(const Params&) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
    if (!ctx.state) return make_error(Errc::internal, "oracle: no navigation state");
    if (!ctx.ground_truth)
      return make_error(Errc::invalid_input,
                        "oracle: no ground truth in the policy context (a privileged policy; "
                        "the host passes the truth only to plugins declaring "
                        "capability privileged)");
    const OccupancyGrid& truth = ctx.ground_truth->ground_truth;
    if (truth.width() <= 0 || truth.height() <= 0)
      return make_error(Errc::invalid_input, "oracle: the ground-truth grid is empty");
    // The truth has no unknown cells worth keeping: unknown is not traversable there.
    const DistanceField& field =
        cache_.get(truth, ctx.state->goal, ctx.state->robot_radius, /*unknown_as_free=*/false);
    return select_by_geodesic(in, *ctx.state, field, cache_.grid(),
                              field_search_radius(ctx.state->robot_radius, truth));
  }
  void reset(std::uint64_t) { cache_.clear(); }

  const GoalFieldCache& cache() const noexcept { return cache_; }

 private:
  GoalFieldCache cache_;
};

static_assert(FrontierPolicy<Oracle>);

}  // namespace pegnav::policies
