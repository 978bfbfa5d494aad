#pragma once
/// Free-space-assumption frontier policy (the classical "optimistic" planner of navigation in
/// unknown terrain, e.g. Koenig & Likhachev's D* Lite setting): unknown cells of the belief
/// are assumed free, occupied cells stay blocked and are inflated by the robot radius; the
/// policy picks the action node a minimising
///   d_roadmap(robot, a) + d_optimistic(a, goal)
/// (roadmap Dijkstra from the robot vertex + geodesic on the optimistic grid). The field from
/// the goal is computed once per belief content (cached), O(cells). docs/policies.md.

#include <tuple>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"

namespace pegnav::policies {

class Optimistic {
 public:
  using concept_tag = frontier_policy_tag;
  static constexpr std::uint64_t capabilities =
      capability::needs_belief_map | capability::needs_full_roadmap | capability::deterministic;

  struct Params {
    double unknown_weight = 0.0;
    static auto fields() {
      return std::tuple{param("unknown_weight", &Params::unknown_weight,
                              "extra cost per metre of the route through unknown cells "
                              "(0: the free-space assumption)")
                            .in(0.0, 10.0)};
    }
  };

  explicit Optimistic(const Params& p) : p_(p) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
    if (!ctx.state) return make_error(Errc::internal, "optimistic: no navigation state");
    if (!ctx.state->belief || ctx.state->belief->width() <= 0)
      return make_error(Errc::invalid_input,
                        "optimistic: the navigation state has no belief map "
                        "(the policy needs capability needs_belief_map)");
    const double radius = ctx.state->robot_radius;
    const DistanceField& field =
        cache_.get(*ctx.state->belief, ctx.state->goal, radius, /*unknown_as_free=*/true);
    return select_by_geodesic(in, *ctx.state, field, cache_.grid(),
                              field_search_radius(radius, cache_.grid()),
                              p_.unknown_weight, ctx.state->belief);
  }
  void reset(std::uint64_t) { cache_.clear(); }

  const GoalFieldCache& cache() const noexcept { return cache_; }

 private:
  Params p_;
  GoalFieldCache cache_;
};

static_assert(FrontierPolicy<Optimistic>);

}  // namespace pegnav::policies
