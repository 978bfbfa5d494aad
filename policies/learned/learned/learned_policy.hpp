#pragma once
/// The learned frontier policy (paper, section V): the graph-attention actor trained by
/// `pegnav train`, run on the policy graph. Greedy (argmax) or stochastic (sampled from the
/// actor's distribution, seeded by the episode seed) selection. The weights file describes the
/// network it was made by, including whether it reads the planner inputs (then select() appends
/// them from the navigation state's belief, learned/planner_inputs.hpp); missing, corrupt or
/// shape-mismatched files are refused at creation.
///
/// This header does not include torch (the network lives behind a pointer).

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav::policies {

class LearnedPolicy {
 public:
  using concept_tag = frontier_policy_tag;
  static constexpr std::uint64_t capabilities =
      capability::needs_full_roadmap | capability::needs_belief_map;

  struct Params {
    /// Weights file; empty: the shipped model `model` (lib/pegnav/models/<model>.pt next to
    /// the plugin folder).
    std::string weights;
    std::string model = "learned";
    std::string selection = "greedy";
    std::int64_t threads = 1;
    double decision_interval = 0.0;
    static auto fields() {
      return std::tuple{
          param("weights", &Params::weights,
                "weights file written by pegnav train (empty: the shipped model `model`)"),
          param("model", &Params::model,
                "shipped model used when weights is empty: lib/pegnav/models/<model>.pt "
                "(learned, learned_paper_inputs, ...; pegnav plugins lists the folder)"),
          param("selection", &Params::selection,
                "greedy: the most probable frontier; stochastic: sample the actor's distribution")
              .one_of({"greedy", "stochastic"}),
          param("threads", &Params::threads, "LibTorch intra-op threads for inference")
              .in(1, 64),
          param("decision_interval", &Params::decision_interval,
                "metres driven before a new choice replaces the previous waypoint while that "
                "is still a frontier and the robot moves (0: choose anew at every call)")
              .in(0.0, 1e4)};
    }
  };

  /// Loads the weights; throws ErrorException (invalid_input) naming the file and the reason.
  explicit LearnedPolicy(const Params& params);
  LearnedPolicy(LearnedPolicy&&) noexcept;
  LearnedPolicy& operator=(LearnedPolicy&&) noexcept;
  ~LearnedPolicy();

  Result<std::size_t> select(const PolicyInput& input, const PolicyContext& context);
  void reset(std::uint64_t seed);

  /// The actor's probabilities over `input.action_indices` (for tests and tools). `input`
  /// must carry the columns the network reads (with planner inputs: already appended).
  std::vector<double> probabilities(const PolicyInput& input) const;
  /// Whether the model reads the planner inputs (select() appends them).
  bool reads_planner_inputs() const;
  /// The weights file in use.
  const std::string& weights_file() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The decision cadence a policy was trained at (`decision_interval`): the previous waypoint is
/// kept until `interval` metres are driven, as long as it is still an action node and the robot
/// moved since the last call. A robot that stands still is at the waypoint (a controller stops
/// within its tolerance of it, where the node can still be offered) or cannot go on, and keeping
/// the waypoint then would ask again at every step without moving. `interval` 0: never kept.
class DecisionHold {
 public:
  explicit DecisionHold(double interval = 0.0) : interval_(interval) {}
  /// The index of the kept waypoint in `input.action_indices`, or none: choose anew. Call once
  /// per select().
  std::optional<std::size_t> kept(const PolicyInput& input, const NavState* state);
  /// Records the choice just made.
  void chose(const PolicyInput& input, std::size_t action, const NavState* state);
  void reset();

 private:
  double interval_ = 0.0;
  RoadmapVertex target_ = no_vertex;  ///< the waypoint chosen last
  double chosen_at_ = 0.0;            ///< odometry when it was chosen
  double asked_at_ = -1.0;            ///< odometry at the last call
};

/// Greedy: the index of the largest probability (the first on ties); else a sample of `p`.
std::size_t choose_action(const std::vector<double>& p, bool greedy, std::mt19937_64& rng);

/// The shipped model's path for the library at `library_file`: a plugin or backend
/// (lib/pegnav/plugins/x.so, lib/pegnav/backends/x.so) or the learned library itself
/// (lib/libpegnav_learned.so) -> lib/pegnav/models/<model>.pt.
std::string shipped_weights_path(const std::string& library_file,
                                 const std::string& model = "learned");

/// The weights file a policy loads: `weights` when given, else the shipped model `model`
/// (`shipped_weights_path` of the loaded plugin). Refuses (invalid_input, naming `policy`) a
/// model name that is not letters, digits, '_' and '-', and a file that does not exist.
Result<std::string> resolve_weights(const std::string& weights, const std::string& model,
                                    const std::string& policy);

/// Tunes glibc so that LibTorch's large temporary buffers are reused instead of returned to
/// the OS and mapped again on every call (the VM pays heavily for fresh pages). Idempotent.
void tune_allocator_for_torch();

}  // namespace pegnav::policies
