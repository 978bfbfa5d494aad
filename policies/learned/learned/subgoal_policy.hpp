#pragma once
/// Learned subgoal planning as a frontier policy (issue 19, docs/subgoal.md): the predictor
/// (`learned/subgoal_net.hpp`) estimates for each frontier of the policy graph the probability
/// that the goal is reached through it and the costs beyond it, and the policy takes the frontier
/// that begins the ordering of least expected cost (`subgoal::best_ordering`). Sees only what a
/// deployed robot has: the policy graph, the roadmap and the belief. Deterministic. The weights
/// file is written by `pegnav train` with `training.algorithm: subgoal`; missing, corrupt or
/// foreign files are refused at creation.
///
/// This header does not include torch (the network lives behind a pointer).

#include <cstdint>
#include <memory>
#include <string>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav::policies {

class SubgoalPolicy {
 public:
  using concept_tag = frontier_policy_tag;
  static constexpr std::uint64_t capabilities = capability::needs_full_roadmap |
                                                capability::needs_belief_map |
                                                capability::deterministic;

  struct Params {
    /// Predictor file; empty: the shipped model `model` (lib/pegnav/models/<model>.pt).
    std::string weights;
    std::string model = "learned_subgoal";
    std::int64_t max_frontiers = 8;
    std::int64_t threads = 1;
    double decision_interval = 0.0;
    std::string estimates = "learned";
    static auto fields() {
      return std::tuple{
          param("weights", &Params::weights,
                "predictor file written by pegnav train with training.algorithm: subgoal "
                "(empty: the shipped model `model`)"),
          param("model", &Params::model,
                "shipped model used when weights is empty: lib/pegnav/models/<model>.pt"),
          param("max_frontiers", &Params::max_frontiers,
                "frontiers of lowest one-step cost the ordering search spans (exact over "
                "their subsets, O(2^k k^2))")
              .in(1, 16),
          param("threads", &Params::threads, "LibTorch intra-op threads for inference")
              .in(1, 64),
          param("decision_interval", &Params::decision_interval,
                "metres driven before a new choice replaces the previous waypoint while that "
                "is still a frontier and the robot moves (0: choose anew at every call)")
              .in(0.0, 1e4),
          param("estimates", &Params::estimates,
                "learned: every estimate of the predictor; sure_success: P_S = 1 everywhere "
                "(only the predicted excess over the optimistic geodesic counts); no_excess: "
                "the success cost is the optimistic geodesic (only P_S and R_E count). The "
                "last two are ablations (docs/subgoal.md)")
              .one_of({"learned", "sure_success", "no_excess"})};
    }
  };

  /// Loads the predictor; throws ErrorException (invalid_input) naming the file and the reason.
  explicit SubgoalPolicy(const Params& params);
  SubgoalPolicy(SubgoalPolicy&&) noexcept;
  SubgoalPolicy& operator=(SubgoalPolicy&&) noexcept;
  ~SubgoalPolicy();

  Result<std::size_t> select(const PolicyInput& input, const PolicyContext& context);
  void reset(std::uint64_t seed);

  /// The predictor file in use.
  const std::string& weights_file() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pegnav::policies
