#pragma once
/// Discrete soft actor-critic (Christodoulou 2019) over policy graphs: one actor, twin critics
/// with Polyak-averaged target critics, automatic entropy temperature. The actions of a state
/// are its `action_indices`; their number varies from state to state.
///
/// This header does not include torch.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "learned/config.hpp"
#include "pegnav/core/policy_input.hpp"

namespace pegnav::train {

struct SacParams {
  double gamma = 0.99;       ///< discount per decision
  double tau = 0.005;        ///< target critic averaging rate
  double lr_actor = 3e-4;
  double lr_critic = 3e-4;
  double lr_alpha = 3e-4;
  double initial_alpha = 0.05;
  /// Target entropy of a state = ratio * log(number of its actions).
  double target_entropy_ratio = 0.3;
  double max_grad_norm = 10.0;
  /// Weight of the privileged auxiliary actor loss (0: plain SAC), on the transitions that
  /// carry `oracle_cost` y, a teacher that knows the map (docs/learned.md). With w > 0 the
  /// actor also minimises w times
  ///   choice: cross-entropy(softmax(-(y - min y) / T), pi(.|s)), T = oracle_temperature;
  ///   cost:   the mean over the actions of (logit_a - t_a)^2, t_a = -min((y_a - min y) / T, 10)
  ///           (the logits regress the clairvoyant excess: greedy = least expected excess).
  double oracle_weight = 0.0;
  double oracle_temperature = 5.0;  ///< metres of cost per unit of logit in the teacher
  enum class OracleTarget { choice, cost };
  OracleTarget oracle_target = OracleTarget::choice;
};

/// One decision: state, chosen action (index into state->action_indices), reward collected
/// while executing it, next decision's state, and whether the episode ended at the goal.
struct Transition {
  std::shared_ptr<const PolicyInput> state;
  std::size_t action = 0;
  double reward = 0.0;
  std::shared_ptr<const PolicyInput> next;  ///< unused when `done`
  bool done = false;
  /// Per action (same order as state->action_indices): the cost a clairvoyant planner gives
  /// it, d_roadmap(robot, a) + true geodesic(a, goal), in metres (+inf: cut off). Computed by
  /// the trainer from the ground truth, never an input of the network; empty when not used.
  /// A subgoal training run (training.algorithm subgoal) keeps its labelled decisions in the
  /// same buffer with three values per action here (its labels; SAC skips such rows).
  std::vector<float> oracle_cost;
};

struct UpdateStats {
  double critic_loss = 0.0, actor_loss = 0.0, alpha = 0.0, entropy = 0.0, q_mean = 0.0;
  double oracle_loss = 0.0;  ///< the teacher's term, before its weight (0 when unused)
};

/// Counters a checkpoint carries besides the networks.
struct Progress {
  std::int64_t episodes = 0, updates = 0, transitions = 0;
  double wall_s = 0.0;
};

/// LibTorch intra-op threads for updates (process-wide).
void set_torch_threads(int n);

class SacAgent {
 public:
  SacAgent(const learned::NetworkConfig& network, const SacParams& params, std::uint64_t seed);
  SacAgent(SacAgent&&) noexcept;
  SacAgent& operator=(SacAgent&&) noexcept;
  ~SacAgent();

  /// The actor's distribution over `state.action_indices`. Safe to call from several threads
  /// at once while no update runs.
  std::vector<double> probabilities(const PolicyInput& state) const;
  /// The critics' min Q over `state.action_indices`.
  std::vector<double> q_values(const PolicyInput& state) const;

  /// One gradient step of critics, actor and temperature on `batch`, then the target update.
  UpdateStats update(std::span<const Transition* const> batch);

  double alpha() const;
  const learned::NetworkConfig& network() const;

  /// Everything needed to continue a run (networks, optimisers, temperature, counters).
  /// Written to `file`.tmp and renamed, so a crash never leaves half a checkpoint.
  Result<void> save_checkpoint(const std::string& file, const Progress& progress) const;
  /// Refuses a checkpoint made with other network sizes, naming the file.
  Result<Progress> load_checkpoint(const std::string& file);
  /// The deployable weights file (the actor only), read by the learned plugin.
  Result<void> export_actor(const std::string& file) const;
  /// The actor's weights as raw bytes (its tensors in order, each with its size), and back:
  /// how `pegnav train --mpi` gives the ranks the learner's current policy, bit for bit.
  /// Bytes of another network size are refused (Errc::invalid_input).
  std::string actor_weights() const;
  Result<void> set_actor_weights(const std::string& bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pegnav::train
