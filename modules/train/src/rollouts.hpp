#pragma once
// Inside the trainer (not installed): the episodes a training run rolls out, the navigators
// that run them, and the collectors that decide where they run — this process's threads, or
// the ranks of an MPI job (mpi_training.cpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "learned/planner_inputs.hpp"
#include "pegnav/core/parallel.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/train/sac.hpp"
#include "pegnav/train/trainer.hpp"

namespace pegnav::train::detail {

/// One training or evaluation episode.
struct Task {
  std::string map;       ///< as reported
  std::string map_path;  ///< empty: generated
  std::uint64_t seed = 0;
};

/// An episode's outcome and the transitions it gave.
struct Rollout {
  EpisodeResult result;
  std::vector<Transition> transitions;
  double reward = 0.0;
};

/// The policy being trained, run in-process by the navigator: asks the agent for its
/// distribution, samples (or takes the argmax when evaluating) and logs every decision.
class LearnerPolicy {
 public:
  using concept_tag = frontier_policy_tag;
  struct Params {
    static auto fields() { return std::tuple{}; }
  };
  struct Decision {
    std::shared_ptr<const PolicyInput> state;  ///< as the network read it
    std::size_t action = 0;
    double travelled = 0.0;
    Point2 robot{};
    std::vector<float> oracle_cost;  ///< per action; empty without a teacher
  };
  /// The ground-truth field from the goal the teacher's costs are read from.
  struct Teacher {
    const DistanceField* field = nullptr;
    const OccupancyGrid* grid = nullptr;
    double search = 0.0;
  };

  explicit LearnerPolicy(const Params&) {}
  LearnerPolicy(const SacAgent* agent, bool greedy, std::vector<Decision>* log,
                learned::PlannerInputs* planner, Teacher teacher)
      : agent_(agent), greedy_(greedy), log_(log), planner_(planner), teacher_(teacher) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx);
  void reset(std::uint64_t seed);

 private:
  const SacAgent* agent_ = nullptr;
  bool greedy_ = false;
  std::vector<Decision>* log_ = nullptr;
  learned::PlannerInputs* planner_ = nullptr;
  Teacher teacher_;
  std::mt19937_64 rng_;
};

/// One navigator per thread, with the learner installed as its frontier policy.
struct Worker {
  Pipeline pipeline;
  std::vector<LearnerPolicy::Decision> log;
  std::unique_ptr<learned::PlannerInputs> planner;  ///< when the network reads them
  GoalFieldCache truth;                             ///< for the geodesic shaping

  static Result<Worker> make(const NavigatorConfig& cfg, const Registry& reg);
  /// The episode of `task` with the agent's policy (sampled, or its argmax when `greedy`).
  Result<Rollout> run(const SacAgent& agent, const Task& task, bool greedy, const TrainParams& tp);

 private:
  LearnerPolicy::Teacher truth_field(const Scenario& s);
  std::vector<double> potentials(const Scenario& s, const TrainParams& tp);
};

Result<std::vector<Worker>> make_workers(const NavigatorConfig& cfg, const Registry& registry,
                                         std::int64_t n);

/// Runs `tasks` on the pool, each worker with its own `Worker`; results in task order.
Result<std::vector<Rollout>> run_parallel(ThreadPool& pool, std::vector<Worker>& workers,
                                          const SacAgent& agent, const std::vector<Task>& tasks,
                                          bool greedy, const TrainParams& tp);

/// The task of training episode `i` (0-based) of a run: its seed, and the map it draws.
using TaskOf = std::function<Task(std::int64_t)>;

/// Where a run's episodes are rolled out.
class Collector {
 public:
  virtual ~Collector() = default;
  /// The next training episodes' rollouts with the agent's sampled policy, `collected` the
  /// episodes the run has so far and `total` its budget: one batch of episodes
  /// collected..collected+k-1 in order — or, in the asynchronous MPI mode, whichever batch
  /// arrives next, collected with the weights of an earlier call.
  virtual Result<std::vector<Rollout>> collect(const SacAgent& agent, std::int64_t collected,
                                               std::int64_t total) = 0;
  /// Greedy episodes of `tasks`, in task order.
  virtual Result<std::vector<Rollout>> evaluate(const SacAgent& agent,
                                                const std::vector<Task>& tasks) = 0;
  /// The run ends: remote workers are let go.
  virtual void finish() {}
  /// What went over the wire, for the summary (empty: nothing did).
  virtual std::string traffic() const { return {}; }
};

/// This process's threads, one batch of `workers.size()` episodes at a time.
std::unique_ptr<Collector> threaded_collector(std::vector<Worker> workers, TaskOf task_of,
                                              const TrainParams& tp);

}  // namespace pegnav::train::detail
