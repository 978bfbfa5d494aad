// A frontier policy built outside pegnav: the action node nearest to the goal.
#include <algorithm>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/plugin/plugin.hpp"

namespace consumer {

class GoalGreedy {
 public:
  using concept_tag = pegnav::frontier_policy_tag;
  static constexpr std::uint64_t capabilities = pegnav::capability::deterministic;

  using Params = pegnav::NoParams;

  explicit GoalGreedy(const Params&) {}

  pegnav::Result<std::size_t> select(const pegnav::PolicyInput& in,
                                     const pegnav::PolicyContext& ctx) const {
    if (!ctx.state) return pegnav::make_error(pegnav::Errc::internal, "goal_greedy: no state");
    const auto& actions = in.action_indices;
    const auto to_goal = [&](auto node) {
      return pegnav::distance(ctx.state->goal, in.positions[static_cast<std::size_t>(node)]);
    };
    const auto best = std::min_element(actions.begin(), actions.end(),
                                       [&](auto a, auto b) { return to_goal(a) < to_goal(b); });
    return static_cast<std::size_t>(best - actions.begin());
  }
  void reset(std::uint64_t) {}
};

static_assert(pegnav::FrontierPolicy<GoalGreedy>);

}  // namespace consumer

PEGNAV_PLUGIN(consumer::GoalGreedy);
