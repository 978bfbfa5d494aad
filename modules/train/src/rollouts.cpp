#include "rollouts.hpp"

#include <cmath>
#include <optional>

#include "learned/learned_policy.hpp"
#include "pegnav/core/random.hpp"
#include "pegnav/nav/reward.hpp"

namespace pegnav::train::detail {

static_assert(FrontierPolicy<LearnerPolicy>);

Result<std::size_t> LearnerPolicy::select(const PolicyInput& in, const PolicyContext& ctx) {
  if (!ctx.state) return make_error(Errc::internal, "trainer: no navigation state");
  std::shared_ptr<const PolicyInput> s;
  if (planner_) {
    auto full = planner_->augment(in, *ctx.state);
    if (!full) return std::move(full).error();
    s = std::make_shared<const PolicyInput>(std::move(*full));
  } else {
    s = std::make_shared<const PolicyInput>(in);
  }
  const std::size_t a = policies::choose_action(agent_->probabilities(*s), greedy_, rng_);
  std::vector<float> cost;
  if (teacher_.field) {
    const auto c = node_costs(in, *ctx.state, *teacher_.field, *teacher_.grid, teacher_.search);
    for (const auto node : in.action_indices)
      cost.push_back(static_cast<float>(c[static_cast<std::size_t>(node)].total()));
  }
  log_->push_back(
      {std::move(s), a, ctx.state->travelled, ctx.state->robot.position(), std::move(cost)});
  return a;
}

void LearnerPolicy::reset(std::uint64_t seed) {
  rng_.seed(derive_seed(seed));
  if (planner_) planner_->reset();
}

namespace {

/// Rewards of an episode's decisions (see trainer.hpp; the formula is nav/reward.hpp's, which
/// pegnav.Env shares). A decision's execution lasts until the next decision (or the end); the
/// last one collects r_arrival on success. When the episode did
/// not reach the goal, the last decision has no successor to bootstrap from and is dropped.
/// `potential` (empty: no shaping) holds Phi at each decision; Phi is 0 at the goal.
Rollout to_transitions(EpisodeResult result, std::vector<LearnerPolicy::Decision>& log,
                       const std::vector<double>& potential, const TrainParams& tp) {
  Rollout out;
  const RewardParams rp{tp.r_arrival, tp.w_path};
  for (std::size_t i = 0; i < log.size(); ++i) {
    const bool last = i + 1 == log.size();
    const double until = last ? result.path_length_m : log[i + 1].travelled;
    const double r = decision_reward(rp, log[i].travelled, until, last && result.success);
    out.reward += r;
    if (last && !result.success) break;
    Transition t;
    t.state = log[i].state;
    t.action = log[i].action;
    t.reward = r;
    if (!potential.empty()) t.reward += tp.gamma * (last ? 0.0 : potential[i + 1]) - potential[i];
    t.done = last && result.success;
    if (!last) t.next = log[i + 1].state;
    t.oracle_cost = std::move(log[i].oracle_cost);
    out.transitions.push_back(std::move(t));
  }
  if (log.empty() && result.success)
    out.reward = decision_reward(rp, 0.0, result.path_length_m, true);
  out.result = std::move(result);
  return out;
}

}  // namespace

Result<Worker> Worker::make(const NavigatorConfig& cfg, const Registry& reg) {
  ComposeOptions co;
  co.create_frontier_policy = false;
  auto p = compose(cfg, reg, co);
  if (!p) return std::move(p).error();
  Worker w;
  w.pipeline = std::move(*p);
  return w;
}

/// The true geodesic field from the goal, with the robot's clearance, as the episode's
/// shortest path.
LearnerPolicy::Teacher Worker::truth_field(const Scenario& s) {
  const double clearance = pipeline.params.robot_radius;
  const DistanceField& f = truth.get(s.ground_truth, s.goals.front(), clearance, false);
  return {&f, &truth.grid(), field_search_radius(clearance, s.ground_truth)};
}

/// Phi at each logged decision: w_path * true geodesic distance to the goal (0 if unknown).
std::vector<double> Worker::potentials(const Scenario& s, const TrainParams& tp) {
  if (tp.shaping != "geodesic" || s.goals.empty()) return {};
  const auto t = truth_field(s);
  std::vector<double> phi;
  for (const auto& d : log) {
    const double g = field_distance(*t.field, *t.grid, d.robot, t.search);
    phi.push_back(std::isfinite(g) ? tp.w_path * g : 0.0);
  }
  return phi;
}

Result<Rollout> Worker::run(const SacAgent& agent, const Task& task, bool greedy,
                            const TrainParams& tp) {
  log.clear();
  const bool planned = agent.network().planner_inputs != 0;
  if (planned && !planner)
    planner = std::make_unique<learned::PlannerInputs>(agent.network().planner_inputs);
  EpisodeRequest req;
  req.seed = task.seed;
  req.map_path = task.map_path;
  auto scenario = pipeline.map_source->load(req);
  if (!scenario) return std::move(scenario).error();
  // The teacher only for training rollouts (greedy ones are evaluations).
  const auto teacher = tp.oracle_weight > 0.0 && !greedy && !scenario->goals.empty()
                           ? truth_field(*scenario)
                           : LearnerPolicy::Teacher{};
  auto adapter = new FrontierPolicyAdapter<LearnerPolicy>(
      LearnerPolicy(&agent, greedy, &log, planned ? planner.get() : nullptr, teacher));
  pipeline.frontier_policy = PluginHandle<FrontierPolicyInterface>(
      adapter, [](void* q) { delete static_cast<FrontierPolicyInterface*>(q); }, nullptr);
  pipeline.frontier_policy_info.name = "learned (training)";
  pipeline.frontier_policy_info.kind = PluginKind::frontier_policy;
  pipeline.frontier_policy_info.capabilities = policies::LearnedPolicy::capabilities;
  EpisodeResult r = run_episode(pipeline, *scenario, task.seed);
  r.map = task.map;
  r.seed = task.seed;
  if (r.status == EpisodeStatus::error)
    return make_error(Errc::failed, task.map + ": episode error: " + r.reason);
  const auto phi = potentials(*scenario, tp);
  return to_transitions(std::move(r), log, phi, tp);
}

Result<std::vector<Worker>> make_workers(const NavigatorConfig& cfg, const Registry& registry,
                                         std::int64_t n) {
  std::vector<Worker> workers;
  for (std::int64_t i = 0; i < n; ++i) {
    auto w = Worker::make(cfg, registry);
    if (!w) return std::move(w).error();
    workers.push_back(std::move(*w));
  }
  return workers;
}

Result<std::vector<Rollout>> run_parallel(ThreadPool& pool, std::vector<Worker>& workers,
                                          const SacAgent& agent, const std::vector<Task>& tasks,
                                          bool greedy, const TrainParams& tp) {
  std::vector<std::optional<Rollout>> out(tasks.size());
  auto r = pool.for_each(tasks.size(), [&](std::size_t worker, std::size_t i) -> Result<void> {
    auto rollout = workers[worker].run(agent, tasks[i], greedy, tp);
    if (!rollout) return std::move(rollout).error();
    out[i] = std::move(*rollout);
    return ok();
  });
  if (!r) return std::move(r).error();
  std::vector<Rollout> res;
  for (auto& o : out) res.push_back(std::move(*o));
  return res;
}
namespace {

class ThreadedCollector final : public Collector {
 public:
  ThreadedCollector(std::vector<Worker> workers, TaskOf task_of, const TrainParams& tp)
      : workers_(std::move(workers)),
        pool_(workers_.size()),
        task_of_(std::move(task_of)),
        tp_(tp) {}

  Result<std::vector<Rollout>> collect(const SacAgent& agent, std::int64_t collected,
                                       std::int64_t total) override {
    std::vector<Task> batch;
    const auto k =
        std::min<std::int64_t>(static_cast<std::int64_t>(workers_.size()), total - collected);
    for (std::int64_t i = 0; i < k; ++i) batch.push_back(task_of_(collected + i));
    return run_parallel(pool_, workers_, agent, batch, false, tp_);
  }
  Result<std::vector<Rollout>> evaluate(const SacAgent& agent,
                                        const std::vector<Task>& tasks) override {
    return run_parallel(pool_, workers_, agent, tasks, true, tp_);
  }

 private:
  std::vector<Worker> workers_;
  ThreadPool pool_;  ///< one thread per worker
  TaskOf task_of_;
  TrainParams tp_;
};

}  // namespace

std::unique_ptr<Collector> threaded_collector(std::vector<Worker> workers, TaskOf task_of,
                                              const TrainParams& tp) {
  return std::make_unique<ThreadedCollector>(std::move(workers), std::move(task_of), tp);
}

}  // namespace pegnav::train::detail
