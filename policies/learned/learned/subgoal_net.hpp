#pragma once
/// The predictor of learned subgoal planning (issue 19, docs/subgoal.md): the graph trunk of the
/// learned policy over the whole policy graph (non-local context), then a per-node head with
/// three outputs — the logit of P_S (the goal is reached through this frontier), and
/// log(1 + (R_S - o) / s) and log(1 + R_E / s) with s = `subgoal_cost_scale` metres: the cost
/// beyond it if so, as its excess over the optimistic planner's geodesic o from the frontier to
/// the goal (unknown cells free; 0 when the model reads no planner columns or o is infinite), and
/// the cost of exploring it and coming back if not. A predictor that outputs 0 for the excess
/// and P_S = 1 therefore decides as the optimistic planner does, and learns where to differ.
/// Read on the action nodes only. Trained by supervision on `subgoal::label_frontiers`
/// (`subgoal_loss`).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"
#include "pegnav/core/scenario.hpp"
#include "pegnav/subgoal/labels.hpp"
#include "pegnav/subgoal/search.hpp"

namespace pegnav::learned {

/// Metres per unit of the cost outputs' log(1 + R / s).
inline constexpr double subgoal_cost_scale = 100.0;

struct SubgoalNetImpl : torch::nn::Module {
  explicit SubgoalNetImpl(const NetworkConfig& config);
  /// [B, N, 3]: logit P_S, log(1 + R_S / s), log(1 + R_E / s) per node (0 off the action nodes).
  torch::Tensor forward(const GraphBatch& batch);
  NetworkConfig config;
  GraphTrunk trunk{nullptr};
  torch::nn::Linear hidden{nullptr}, out{nullptr};
};
TORCH_MODULE(SubgoalNet);

/// The estimates of `input`'s action nodes, in `action_indices` order (one forward pass, no
/// gradient). Costs in metres, p in [0, 1]. `optimistic[i]`: action i's optimistic geodesic to
/// the goal, the base of its success cost (empty, or a non-finite entry: 0).
std::vector<subgoal::FrontierEstimate> subgoal_estimates(SubgoalNet& net, const PolicyInput& input,
                                                         std::span<const double> optimistic = {});

/// The decision of learned subgoal planning: the predictor's estimates on `input`'s action
/// nodes (with `planner`, on the input with the planner columns appended from `state`'s
/// belief, and the optimistic geodesics as the success costs' base), the travel distances on the roadmap (Dijkstra from the robot vertex, then from each
/// of the `max_frontiers` frontiers of lowest one-step cost D + P R_S + (1 - P) R_E; the straight
/// distance for a node without a roadmap vertex, and for every node when none is reachable on
/// the roadmap), and the first frontier of the cheapest ordering (`subgoal::best_ordering`).
/// Returns an index into `input.action_indices`. Deterministic. Fails (invalid_input) without a
/// roadmap, or without a belief when `planner` is given.
/// Which of the predictor's estimates the decision uses (an ablation switch): all of them; sure
/// success (P_S = 1 everywhere: only the predicted excess over the optimistic geodesic counts);
/// or no excess (the success cost is the optimistic geodesic: only P_S and R_E count).
enum class SubgoalEstimates { learned, sure_success, no_excess };

struct SubgoalDecision {
  std::size_t action = 0;
  double cost = 0.0;  ///< the expected cost of the best ordering (metres)
  std::vector<subgoal::FrontierEstimate> estimates;  ///< per action
};
Result<SubgoalDecision> subgoal_decide(SubgoalNet& net, const PolicyInput& input,
                                       const NavState& state, PlannerInputs* planner,
                                       std::size_t max_frontiers = 8,
                                       SubgoalEstimates use = SubgoalEstimates::learned);

/// The labels of a batch as tensors [B, N] (0 off the action nodes): `reaches` (0 / 1), and
/// the two targets log(1 + R / s) (0 where the label does not apply).
struct SubgoalTargets {
  torch::Tensor reaches, success, explore;
};
/// `labels[b][i]` is the label of action i of graph b (`action_indices` order), `optimistic[b][i]`
/// its optimistic geodesic (the success cost's base; empty: 0 everywhere; a non-finite entry: 0).
/// Throws std::invalid_argument when a graph's label or base count differs from its action count.
SubgoalTargets subgoal_targets(const GraphBatch& batch,
                               const std::vector<std::vector<subgoal::FrontierLabel>>& labels,
                               const std::vector<std::vector<double>>& optimistic = {});

/// Mean over the action nodes of: binary cross-entropy of P_S, plus the absolute error of the
/// R_S output where the frontier reaches the goal and of the R_E output where it does not.
torch::Tensor subgoal_loss(const torch::Tensor& output, const GraphBatch& batch,
                           const SubgoalTargets& targets);

/// Weights files: the network config record, the format tag `pegnav-subgoal-v2` (v2: the success
/// output is the excess over the optimistic geodesic; v1 files are refused) and the
/// network's tensors; the same refusals as the actor's (missing, corrupt, another format,
/// a tensor of another shape, NaN).
inline constexpr const char* subgoal_format = "pegnav-subgoal-v2";
Result<void> save_subgoal_net(const SubgoalNet& net, const std::string& file);
Result<SubgoalNet> load_subgoal_net(const std::string& file);

}  // namespace pegnav::learned
