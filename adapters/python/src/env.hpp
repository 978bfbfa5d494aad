#pragma once
/// The C++ side of `pegnav.Env` and `pegnav.VectorEnv`, free of Python: the training
/// environment in the Gymnasium style, one step per decision of the frontier policy.
///
/// Inversion of control: the simulator's episode (`run_episode`, the one loop of the simulator
/// and the Navigator that `pegnav eval` and `pegnav train` run) runs unchanged on a thread of
/// its own, with an "external" frontier policy installed in the pipeline. When the navigator
/// asks that policy for a decision, the policy hands the policy graph to the caller and blocks
/// until the caller's action comes back (`step`). So the Python side chooses, the C++ loop asks,
/// and nothing of the loop is duplicated. The configured frontier policy stays inside the
/// external one and can be asked for its own choice at the current decision (`policy_action`).

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/reward.hpp"

namespace pegnav::python {

struct EnvOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;
  /// Map files and folders (a folder: its .png/.pgm images in natural order). Empty: generated
  /// maps when `difficulty` is set, else the config's own map source.
  std::vector<std::filesystem::path> maps;
  std::string difficulty;
  /// The first episode's seed; episode k of this environment has seed `seed + k * seed_stride`
  /// (a VectorEnv interleaves its environments' seeds so that they never repeat).
  std::uint64_t seed = 0;
  std::uint64_t seed_stride = 1;
};

/// Where the environment stands after `reset` or `step`.
struct EnvState {
  PolicyInput input;        ///< the policy graph of the current (or, at the end, last) decision
  Point2 goal{};            ///< the goal being driven to
  Pose2 robot{};
  double travelled = 0.0;   ///< metres driven at the current decision
  std::uint64_t decision = 0;   ///< policy decisions asked so far in this episode
  double reward = 0.0;      ///< of the last step
  bool terminated = false;  ///< the goal was reached (the trainer's "done")
  bool truncated = false;   ///< the episode ended otherwise (step limit, stuck, error)
  std::uint64_t seed = 0;   ///< of the current episode
  std::string map;          ///< its map id
  std::uint64_t skipped = 0;  ///< episodes skipped by the last reset (no decision in them)
  std::optional<EpisodeResult> result;  ///< once the episode has ended
};

class Env {
 public:
  /// Loads the config and composes its plugins; errors name the config key, file or folder.
  static Result<std::unique_ptr<Env>> create(const EnvOptions& options, const Registry& registry);
  ~Env();
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  /// Starts the next episode (or the one of `seed`, from which the sequence then continues)
  /// and runs it up to its first decision. An episode that ends before the policy is asked
  /// anything (the goal in sight from the start, an unreachable goal) is skipped and counted in
  /// `state().skipped`; a map that does not load is an error.
  Result<void> reset(std::optional<std::uint64_t> seed);
  /// Hands `action` (an index into the current frontier list) to the waiting navigator and
  /// runs the episode up to the next decision or its end.
  Result<void> step(std::size_t action);

  /// The two halves of `reset` and `step`, for VectorEnv (all begins, then all waits).
  Result<void> begin_reset(std::optional<std::uint64_t> seed);
  Result<void> finish_reset();
  Result<void> begin_step(std::size_t action);
  Result<void> finish_step();

  /// What the configured frontier policy would choose at the current decision (it is not
  /// executed; call `step` with it to let the policy act). Stateful policies (random, learned)
  /// advance their state as when they are asked in an episode.
  Result<std::size_t> policy_action();

  /// A whole episode (the next one, or the one of `seed`) with the configured frontier policy
  /// deciding, in the calling thread and without any handoff: `pegnav eval`'s episode. For
  /// comparisons and as the baseline of the Env's own cost.
  struct PolicyRun {
    EpisodeResult result;
    std::uint64_t policy_decisions = 0;  ///< times the policy was asked (Env steps)
  };
  Result<PolicyRun> run_policy(std::optional<std::uint64_t> seed);

  /// Ends the running episode (if any) and its thread.
  void close() noexcept;

  const EnvState& state() const noexcept { return state_; }
  bool awaiting_action() const noexcept;
  const NavigatorParams& navigator_params() const noexcept { return pipeline_.params; }
  const RewardParams& reward_params() const noexcept { return reward_; }
  const std::string& policy_name() const noexcept { return policy_name_; }

  class ExternalPolicy;  // the frontier policy installed in the pipeline (env.cpp)

 private:
  Env() = default;
  Result<std::uint64_t> load_next();  ///< the next episode's scenario; returns its seed
  Result<void> start_episode();
  void wait_locked(std::unique_lock<std::mutex>& lock);
  void capture_decision();

  EnvOptions options_;
  std::vector<std::filesystem::path> map_files_;
  Pipeline pipeline_;
  RewardParams reward_;
  std::string policy_name_;
  ExternalPolicy* external_ = nullptr;  ///< owned by pipeline_.frontier_policy

  std::uint64_t next_seed_ = 0;
  Scenario scenario_;
  std::thread thread_;
  EnvState state_;
  bool began_reset_ = false, began_step_ = false;

  // The handoff between the caller and the episode thread (guarded by mutex_).
  std::mutex mutex_;
  std::condition_variable cv_;
  enum class Phase { idle, running, deciding, finished } phase_ = Phase::idle;
  const PolicyInput* pending_input_ = nullptr;
  const PolicyContext* pending_context_ = nullptr;
  std::optional<std::size_t> action_;
  bool abort_ = false;
  std::optional<EpisodeResult> finished_;
};

/// n environments stepped together, each on its own episode thread; the caller's thread only
/// hands out the actions and waits. A finished environment is reset at once (its next
/// episode's first decision is what `state(i)` then shows; `last_result(i)` keeps the ended
/// one's figures until the next step).
class VectorEnv {
 public:
  static Result<std::unique_ptr<VectorEnv>> create(std::size_t n, const EnvOptions& options,
                                                   const Registry& registry);
  Result<void> reset(std::optional<std::uint64_t> seed);
  Result<void> step(const std::vector<std::size_t>& actions);
  std::size_t size() const noexcept { return envs_.size(); }
  Env& env(std::size_t i) { return *envs_[i]; }
  /// Of the last step: env i's reward, its flags and its ended episode (null if it goes on).
  struct Outcome {
    double reward = 0.0;
    bool terminated = false, truncated = false;
    std::optional<EpisodeResult> result;
    PolicyInput final_input;  ///< the ended episode's last policy graph
  };
  const Outcome& outcome(std::size_t i) const { return outcomes_[i]; }
  void close() noexcept;

 private:
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Outcome> outcomes_;
};

}  // namespace pegnav::python
