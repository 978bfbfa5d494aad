#pragma once
// Inside the trainer (not installed): `pegnav train` with `training.algorithm: subgoal`, the
// supervised training of the learned subgoal planner's predictor (docs/subgoal.md). Episodes
// of the optimistic planner, with a share of uniformly random choices so that states off its
// own path occur, give at each decision the policy graph as the robot sees it and each
// frontier's labels read from the ground truth (`subgoal::label_frontiers`); the predictor
// learns them from a buffer of recent samples; the periodic evaluation runs the
// `learned_subgoal` policy itself (greedy, deterministic) on the held-back maps.

#include <vector>

#include "pegnav/plugin/registry.hpp"
#include "pegnav/train/trainer.hpp"
#include "rollouts.hpp"
#include "setup.hpp"

namespace pegnav::train::detail {

/// The run of `options` with its loaded setup and tasks, on `workers` (one per thread).
Result<TrainSummary> run_subgoal_training(const TrainOptions& options, const setup::Setup& setup,
                                          setup::Tasks tasks, std::vector<Worker> workers);

}  // namespace pegnav::train::detail
