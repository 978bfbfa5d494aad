#include "pegnav/train/trainer.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "learned/learned_policy.hpp"
#include "learned/planner_inputs.hpp"
#include "pegnav/config/config.hpp"
#include "pegnav/core/parallel.hpp"
#include "pegnav/core/progress.hpp"
#include "pegnav/core/random.hpp"
#include "pegnav/geodesic/geodesic_cost.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/nav/files.hpp"
#include "pegnav/nav/reward.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/viz/plot.hpp"

namespace pegnav::train {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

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

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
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
      const auto c = node_costs(in, *ctx.state, *teacher_.field, *teacher_.grid,
                                          teacher_.search);
      for (const auto node : in.action_indices)
        cost.push_back(static_cast<float>(c[static_cast<std::size_t>(node)].total()));
    }
    log_->push_back(
        {std::move(s), a, ctx.state->travelled, ctx.state->robot.position(), std::move(cost)});
    return a;
  }
  void reset(std::uint64_t seed) {
    rng_.seed(derive_seed(seed));
    if (planner_) planner_->reset();
  }

 private:
  const SacAgent* agent_ = nullptr;
  bool greedy_ = false;
  std::vector<Decision>* log_ = nullptr;
  learned::PlannerInputs* planner_ = nullptr;
  Teacher teacher_;
  std::mt19937_64 rng_;
};
static_assert(FrontierPolicy<LearnerPolicy>);

struct Task {
  std::string map;       ///< as reported
  std::string map_path;  ///< empty: generated
  std::uint64_t seed = 0;
};

struct Rollout {
  EpisodeResult result;
  std::vector<Transition> transitions;
  double reward = 0.0;
};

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

/// One navigator per thread, with the learner installed as its frontier policy.
struct Worker {
  Pipeline pipeline;
  std::vector<LearnerPolicy::Decision> log;
  std::unique_ptr<learned::PlannerInputs> planner;  ///< when the network reads them
  GoalFieldCache truth;                   ///< for the geodesic shaping

  static Result<Worker> make(const NavigatorConfig& cfg, const Registry& reg) {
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
  LearnerPolicy::Teacher truth_field(const Scenario& s) {
    const double clearance = pipeline.params.robot_radius;
    const DistanceField& f = truth.get(s.ground_truth, s.goals.front(), clearance, false);
    return {&f, &truth.grid(), field_search_radius(clearance, s.ground_truth)};
  }

  /// Phi at each logged decision: w_path * true geodesic distance to the goal (0 if unknown).
  std::vector<double> potentials(const Scenario& s, const TrainParams& tp) {
    if (tp.shaping != "geodesic" || s.goals.empty()) return {};
    const auto t = truth_field(s);
    std::vector<double> phi;
    for (const auto& d : log) {
      const double g = field_distance(*t.field, *t.grid, d.robot, t.search);
      phi.push_back(std::isfinite(g) ? tp.w_path * g : 0.0);
    }
    return phi;
  }

  Result<Rollout> run(const SacAgent& agent, const Task& task, bool greedy,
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
};

/// Runs `tasks` on the pool, each worker with its own `Worker`; results in task order.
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

/// The fields of one CSV line (RFC 4180 quoting, nav/csv.hpp); none when it is malformed.
/// curves.csv is read line by line, so a map path holding a line break is not supported.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::size_t pos = 0;
  if (csv::next_record(line + "\n", pos, f) != csv::Read::record) f.clear();
  return f;
}

struct CurveRow {
  std::int64_t episode = 0;
  double reward = 0.0, steps = 0.0, success = 0.0;
};

Result<std::vector<CurveRow>> read_curves(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(Errc::io, file.string() + ": cannot be read");
  std::string line;
  std::getline(in, line);
  if (line != curves_csv_header)
    return make_error(Errc::invalid_input, file.string() + ": not a curves.csv (header differs)");
  std::vector<CurveRow> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != 12)
      return make_error(Errc::invalid_input,
                        fmt::format("{}:{}: expected 12 columns, found {}", file.string(), n,
                                    f.size()));
    try {
      rows.push_back({std::stoll(f[0]), std::stod(f[3]), std::stod(f[4]), std::stod(f[6])});
    } catch (const std::exception&) {
      return make_error(Errc::invalid_input, fmt::format("{}:{}: not a number", file.string(), n));
    }
  }
  return rows;
}

/// Truncates a CSV to its header plus the rows whose first column is <= `last` (a resumed run
/// drops what was logged after its checkpoint, and a line torn by a kill, which always comes
/// after it: the rows up to a checkpoint are flushed before it is written).
Result<void> truncate_csv(const fs::path& file, std::int64_t last, const char* header) {
  std::ifstream in(file);
  std::vector<std::string> keep{header};
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    try {
      if (!line.empty() && std::stoll(line.substr(0, line.find(','))) <= last &&
          split_csv(line).size() == split_csv(header).size())
        keep.push_back(line);
    } catch (const std::exception&) {
    }
  }
  in.close();
  std::string text;
  for (const auto& k : keep) text += k + "\n";
  return files::write_atomically(file, text);
}

}  // namespace

Result<void> write_curves(const std::vector<fs::path>& runs, const fs::path& out,
                          std::int64_t window) {
  if (runs.empty()) return make_error(Errc::invalid_input, "no run directory given");
  if (window < 1) return make_error(Errc::invalid_input, "curves window must be >= 1");
  // Per run: windowed means; then mean ± std over runs per window.
  std::vector<std::map<std::int64_t, std::array<double, 3>>> per_run;
  std::map<std::int64_t, std::array<double, 2>> within;  // of the last run read
  for (const auto& run : runs) {
    auto rows = read_curves(run / run_files::curves_csv);
    if (!rows) return std::move(rows).error();
    std::map<std::int64_t, std::array<double, 6>> acc;  // sums: reward, steps, success, n, reward², steps²
    for (const auto& r : *rows) {
      auto& a = acc[(r.episode - 1) / window];
      a[0] += r.reward;
      a[1] += r.steps;
      a[2] += r.success;
      a[3] += 1;
      a[4] += r.reward * r.reward;
      a[5] += r.steps * r.steps;
    }
    std::map<std::int64_t, std::array<double, 3>> means;
    for (const auto& [w, a] : acc) {
      means[w] = {a[0] / a[3], a[1] / a[3], a[2] / a[3]};
      within[w] = {std::sqrt(std::max(0.0, a[4] / a[3] - a[0] * a[0] / (a[3] * a[3]))),
                   std::sqrt(std::max(0.0, a[5] / a[3] - a[1] * a[1] / (a[3] * a[3])))};
    }
    per_run.push_back(std::move(means));
  }
  // One run: the band is the spread of the episodes within each window; several runs: the
  // spread of the runs' window means (the paper's Fig. 3).
  const bool single = runs.size() == 1;
  std::error_code ec;
  fs::create_directories(out, ec);
  std::ofstream csv(out / run_files::curves_csv);
  if (!csv) return make_error(Errc::io, (out / run_files::curves_csv).string() + ": cannot be written");
  csv << "episode,reward_mean,reward_std,steps_mean,steps_std,success_mean,runs\n";
  // (with one run, the std columns are the spread of the episodes within the window)
  viz::Series reward{fmt::format("{} run{}", runs.size(), runs.size() > 1 ? "s" : ""), {}, {}, {}};
  viz::Series steps = reward;
  for (const auto& [w, unused] : per_run.front()) {
    std::vector<std::array<double, 3>> vals;
    for (const auto& r : per_run)
      if (auto it = r.find(w); it != r.end()) vals.push_back(it->second);
    const double n = static_cast<double>(vals.size());
    std::array<double, 3> mean{}, var{};
    for (const auto& v : vals)
      for (int k = 0; k < 3; ++k) mean[static_cast<std::size_t>(k)] += v[static_cast<std::size_t>(k)] / n;
    for (const auto& v : vals)
      for (std::size_t k = 0; k < 3; ++k) var[k] += (v[k] - mean[k]) * (v[k] - mean[k]) / n;
    if (single) {
      var[0] = within[w][0] * within[w][0];
      var[1] = within[w][1] * within[w][1];
    }
    const double episode = static_cast<double>((w + 1) * window);
    csv << fmt::format("{},{:.4f},{:.4f},{:.2f},{:.2f},{:.4f},{}\n", (w + 1) * window, mean[0],
                       std::sqrt(var[0]), mean[1], std::sqrt(var[1]), mean[2], vals.size());
    reward.x.push_back(episode);
    reward.mean.push_back(mean[0]);
    reward.std.push_back(std::sqrt(var[0]));
    steps.x.push_back(episode);
    steps.mean.push_back(mean[1]);
    steps.std.push_back(std::sqrt(var[1]));
  }
  const std::string band = single ? "window mean ± std" : "mean ± std over runs";
  return viz::write_plot_png(
      {viz::Panel{"Episode reward (" + band + ")", "episodes", "reward", {reward}},
       viz::Panel{"Steps per episode (" + band + ")", "episodes", "steps", {steps}}},
      out / run_files::curves_png);
}

namespace {

/// The navigator config and the training parameters of a run (`--episodes` wins).
struct Setup {
  NavigatorConfig cfg;
  TrainParams tp;
};

Result<Setup> load_setup(const TrainOptions& o) {
  auto cfg = load_navigator_config(o.config, o.overrides);
  if (!cfg) return std::move(cfg).error();
  auto tp = parse_params<TrainParams>(cfg->training);
  if (!tp) return std::move(tp).error();
  if (o.episodes > 0) tp->episodes = o.episodes;
  return Setup{std::move(*cfg), *tp};
}

struct Tasks {
  std::vector<Task> train, validation;
};

/// Maps (the training split and the first half of the held-back maps, which also makes the
/// map source dungeon_png) or generated seeds (no training tasks; a fixed validation set of
/// seeds no training episode uses).
Result<Tasks> make_tasks(const TrainOptions& o, const TrainParams& tp, NavigatorConfig& cfg) {
  const fs::path maps = !o.maps.empty() ? o.maps : fs::path(tp.maps);
  Tasks t;
  if (!maps.empty()) {
    EvalOptions eo;
    eo.maps_dir = maps;
    auto files = eval_tasks(eo);
    if (!files) return std::move(files).error();
    const auto n = static_cast<std::int64_t>(files->size());
    if (n - tp.holdout < 1)
      return make_error(Errc::invalid_input,
                        fmt::format("{}: {} maps, but training.holdout holds back {}: nothing "
                                    "left to train on",
                                    maps.string(), n, tp.holdout));
    const std::int64_t val_end = n - tp.holdout + (tp.holdout + 1) / 2;
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& f = (*files)[static_cast<std::size_t>(i)];
      Task task{f.map, f.map_path, 0};
      if (i < n - tp.holdout)
        t.train.push_back(task);
      else if (i < val_end)
        t.validation.push_back(task);
    }
    if (t.validation.empty() && tp.eval_every > 0)
      return make_error(Errc::invalid_input,
                        fmt::format("{}: training.holdout {} leaves no validation map for the "
                                    "periodic evaluation (hold back at least 2, or set "
                                    "training.eval_every: 0)",
                                    maps.string(), tp.holdout));
    auto& ms = cfg.map_source;
    if (ms.plugin != "dungeon_png") ms.values.clear();
    ms.plugin = "dungeon_png";
  } else if (cfg.map_source.plugin.empty()) {
    return make_error(Errc::invalid_input,
                      o.config.string() + ": no training maps (give --maps DIR, training.maps, "
                                          "or a navigator.map_source)");
  }
  if (t.validation.empty())
    for (std::int64_t i = 0; i < tp.eval_episodes; ++i)
      t.validation.push_back(
          {fmt::format("validation:{}", i), "", (1ULL << 62) + static_cast<std::uint64_t>(i)});
  if (static_cast<std::int64_t>(t.validation.size()) > tp.eval_episodes)
    t.validation.resize(static_cast<std::size_t>(tp.eval_episodes));
  return t;
}

/// `--resume` needs a checkpoint in `--out`, a new run an `--out` without one.
Result<void> prepare_run_dir(const TrainOptions& o) {
  const fs::path ckpt = o.out / run_files::checkpoint;
  if (o.resume && !fs::exists(ckpt))
    return make_error(Errc::invalid_input,
                      (o.out).string() + ": --resume, but there is no " +
                          std::string(run_files::checkpoint) + " to continue from");
  if (!o.resume && fs::exists(ckpt))
    return make_error(Errc::invalid_input,
                      o.out.string() + ": already holds a training run (use --resume to continue "
                                       "it, or another --out)");
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return make_error(Errc::io, o.out.string() + ": " + ec.message());
  return ok();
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

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A run in progress: the agent, its progress, the replay buffer, the logs of the run
/// directory. `open` starts or resumes it, each `step` collects one batch of episodes (one per
/// thread), learns from it, and evaluates and checkpoints when due; `finish` writes the last
/// checkpoint.
class Training {
 public:
  Training(const TrainOptions& o, const TrainParams& tp, std::vector<Worker> workers, Tasks tasks)
      : o_(o),
        tp_(tp),
        workers_(std::move(workers)),
        pool_(workers_.size()),
        tasks_(std::move(tasks)),
        agent_(tp.network(), tp.sac(), o.seed),
        ckpt_(o.out / run_files::checkpoint),
        replay_file_(o.out / run_files::replay),
        replay_(static_cast<std::size_t>(tp.replay_capacity)),
        bar_(tp.episodes, "episodes", o.progress) {}

  /// Resumes from the checkpoint (dropping what was logged after it) or starts the logs;
  /// writes the resolved config, reads the best validation SPL so far, reloads the replay.
  Result<void> open(const NavigatorConfig& cfg) {
    if (o_.resume) {
      auto p = agent_.load_checkpoint(ckpt_.string());
      if (!p) return std::move(p).error();
      prog_ = *p;
      for (auto [file, header] : {std::pair{run_files::curves_csv, curves_csv_header},
                                  std::pair{run_files::eval_csv, eval_csv_header}})
        if (auto r = truncate_csv(o_.out / file, prog_.episodes, header); !r)
          return std::move(r).error();
    } else {
      for (auto [file, header] : {std::pair{run_files::curves_csv, curves_csv_header},
                                  std::pair{run_files::eval_csv, eval_csv_header}})
        if (auto r = files::write_atomically(o_.out / file, std::string(header) + "\n"); !r)
          return std::move(r).error();
    }
    if (auto r = files::write_atomically(o_.out / run_files::config,
                              "# Resolved training configuration of this run (pegnav train)\n" +
                                  to_yaml(cfg) + "# effective training parameters\n# episodes: " +
                                  std::to_string(tp_.episodes) + "\n");
        !r)
      return std::move(r).error();
    {
      std::ifstream ev(o_.out / run_files::eval_csv);
      std::string line;
      std::getline(ev, line);
      while (std::getline(ev, line)) {
        const auto f = split_csv(line);
        if (f.size() == 7) best_spl_ = std::max(best_spl_, std::stod(f[4]));
      }
    }
    // The experience of a resumed run (runs checkpointed before the buffer was saved refill it).
    if (o_.resume && fs::exists(replay_file_)) {
      auto loaded = ReplayBuffer::load(replay_file_, static_cast<std::size_t>(tp_.replay_capacity));
      if (!loaded) return std::move(loaded).error();
      replay_ = std::move(*loaded);
    }
    rng_.seed(derive_seed(o_.seed, static_cast<std::uint64_t>(prog_.episodes)));
    curves_.open(o_.out / run_files::curves_csv, std::ios::app);
    evals_.open(o_.out / run_files::eval_csv, std::ios::app);
    t0_ = Clock::now();
    wall0_ = prog_.wall_s;
    return ok();
  }

  bool done() const { return prog_.episodes >= tp_.episodes; }

  Result<void> step() {
    const auto batch = next_batch();
    const auto k = static_cast<std::int64_t>(batch.size());
    if (auto r = collect(batch); !r) return r;
    learn();
    const bool ck = prog_.episodes % tp_.checkpoint_every < k || prog_.episodes >= tp_.episodes;
    bar_.update(prog_.episodes,
                fmt::format("reward {:.2f}  success {:.2f}  alpha {:.3f}  updates {}  {:.1f} ep/s",
                            recent_reward_, recent_success_, agent_.alpha(), prog_.updates,
                            static_cast<double>(prog_.episodes) /
                                std::max(seconds_since(t0_), 1e-9)),
                ck);
    if (tp_.eval_every > 0 && prog_.episodes % tp_.eval_every < k)
      if (auto r = evaluate(); !r) return r;
    if (ck) return checkpoint();
    return ok();
  }

  Result<TrainSummary> finish() {
    bar_.finish();
    if (auto r = checkpoint(); !r) return std::move(r).error();
    TrainSummary s;
    s.progress = prog_;
    s.best_eval_spl = best_spl_;
    s.env_steps_per_s = rollout_s_ > 0 ? env_steps_ / rollout_s_ : 0.0;
    s.updates_per_s = update_s_ > 0 ? updates_here_ / update_s_ : 0.0;
    s.model = o_.out / run_files::model;
    return s;
  }

 private:
  /// One task per thread (fewer at the end); its seed decides the map drawn from the split.
  std::vector<Task> next_batch() const {
    std::vector<Task> batch;
    const auto k = std::min<std::int64_t>(tp_.threads, tp_.episodes - prog_.episodes);
    for (std::int64_t i = 0; i < k; ++i) {
      const std::uint64_t seed =
          derive_seed(o_.seed, static_cast<std::uint64_t>(prog_.episodes + i));
      if (!tasks_.train.empty()) {
        Task t = tasks_.train[seed % tasks_.train.size()];
        t.seed = seed;
        batch.push_back(t);
      } else {
        batch.push_back(
            {fmt::format("generated:{}", seed % (1ULL << 40)), "", seed % (1ULL << 40)});
      }
    }
    return batch;
  }

  /// Runs the batch, stores its transitions and logs one curves.csv row per episode.
  Result<void> collect(const std::vector<Task>& batch) {
    const auto r0 = Clock::now();
    auto rollouts = run_parallel(pool_, workers_, agent_, batch, false, tp_);
    if (!rollouts) return std::move(rollouts).error();
    rollout_s_ += seconds_since(r0);
    for (const auto& r : *rollouts) env_steps_ += static_cast<double>(r.result.steps);
    for (auto& r : *rollouts) {
      ++prog_.episodes;
      for (auto& t : r.transitions) {
        replay_.push(std::move(t));
        ++prog_.transitions;
        update_credit_ += tp_.updates_per_transition;
      }
      recent_reward_ = prog_.episodes == 1 ? r.reward : 0.95 * recent_reward_ + 0.05 * r.reward;
      recent_success_ = prog_.episodes == 1 ? (r.result.success ? 1.0 : 0.0)
                                            : 0.95 * recent_success_ + 0.05 * r.result.success;
      curves_ << fmt::format("{},{},{},{:.4f},{},{},{},{:.3f},{:.4f},{:.5f},{},{:.1f}\n",
                             prog_.episodes, r.result.seed, csv::field(r.result.map), r.reward,
                             r.result.steps, r.result.decisions, r.result.success ? 1 : 0,
                             r.result.path_length_m, r.result.spl, agent_.alpha(), prog_.updates,
                             wall0_ + seconds_since(t0_));
    }
    curves_.flush();
    return ok();
  }

  /// The SAC updates the collected transitions paid for, once the buffer holds the warm-up.
  void learn() {
    if (static_cast<std::int64_t>(replay_.size()) < tp_.warmup_transitions) {
      update_credit_ = 0.0;
      return;
    }
    const auto u0 = Clock::now();
    for (; update_credit_ >= 1.0; update_credit_ -= 1.0) {
      const auto b = replay_.sample(static_cast<std::size_t>(tp_.batch_size), rng_);
      agent_.update(b);
      ++prog_.updates;
      ++updates_here_;
    }
    update_s_ += seconds_since(u0);
  }

  /// Greedy episodes on the validation tasks: one eval.csv row; best.pt on a new best SPL.
  Result<void> evaluate() {
    auto res = run_parallel(pool_, workers_, agent_, tasks_.validation, true, tp_);
    if (!res) return std::move(res).error();
    double sr = 0, spl_sum = 0, rew = 0, steps = 0;
    for (const auto& r : *res) {
      sr += r.result.success ? 1 : 0;
      spl_sum += r.result.spl;
      rew += r.reward;
      steps += static_cast<double>(r.result.steps);
    }
    const double n = static_cast<double>(res->size());
    evals_ << fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:.1f}\n", prog_.episodes, prog_.updates,
                          res->size(), sr / n, spl_sum / n, rew / n, steps / n);
    evals_.flush();
    if (spl_sum / n > best_spl_) {
      best_spl_ = spl_sum / n;
      if (auto r = agent_.export_actor((o_.out / run_files::best).string()); !r) return r;
    }
    bar_.message(fmt::format("held-back evaluation after {} episodes: SR {:.3f}  SPL {:.3f}",
                             prog_.episodes, sr / n, spl_sum / n));
    return ok();
  }

  /// checkpoint.pt, replay, model.pt and curves.png.
  Result<void> checkpoint() {
    prog_.wall_s = wall0_ + seconds_since(t0_);
    curves_.flush();
    evals_.flush();
    if (auto r = agent_.save_checkpoint(ckpt_.string(), prog_); !r) return r;
    if (auto r = replay_.save(replay_file_); !r) return r;
    if (auto r = agent_.export_actor((o_.out / run_files::model).string()); !r) return r;
    if (prog_.episodes >= 1) {
      auto r =
          write_curves({o_.out}, o_.out / "plot", std::max<std::int64_t>(1, prog_.episodes / 60));
      if (r) {
        std::error_code ec;
        fs::rename(o_.out / "plot" / run_files::curves_png, o_.out / run_files::curves_png, ec);
        fs::remove_all(o_.out / "plot", ec);
      }
    }
    return ok();
  }

  const TrainOptions& o_;
  const TrainParams tp_;
  std::vector<Worker> workers_;
  ThreadPool pool_;  ///< one thread per worker
  const Tasks tasks_;
  SacAgent agent_;
  Progress prog_;
  const fs::path ckpt_, replay_file_;
  ReplayBuffer replay_;
  std::mt19937_64 rng_;  ///< draws the update batches
  ProgressBar bar_;
  std::ofstream curves_, evals_;
  Clock::time_point t0_;
  double wall0_ = 0.0;
  double best_spl_ = -1.0;
  double update_credit_ = 0.0;
  double recent_reward_ = 0.0, recent_success_ = 0.0;
  double rollout_s_ = 0.0, update_s_ = 0.0, env_steps_ = 0.0, updates_here_ = 0.0;
};

}  // namespace

Result<TrainSummary> run_training(const TrainOptions& o, const Registry& registry) {
  policies::tune_allocator_for_torch();
  auto setup = load_setup(o);
  if (!setup) return std::move(setup).error();
  auto tasks = make_tasks(o, setup->tp, setup->cfg);
  if (!tasks) return std::move(tasks).error();
  if (auto r = prepare_run_dir(o); !r) return std::move(r).error();
  auto workers = make_workers(setup->cfg, registry, setup->tp.threads);
  if (!workers) return std::move(workers).error();
  set_torch_threads(static_cast<int>(setup->tp.torch_threads));
  Training run(o, setup->tp, std::move(*workers), std::move(*tasks));
  if (auto r = run.open(setup->cfg); !r) return std::move(r).error();
  while (!run.done())
    if (auto r = run.step(); !r) return std::move(r).error();
  return run.finish();
}

}  // namespace pegnav::train
