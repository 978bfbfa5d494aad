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
#include "pegnav/core/log.hpp"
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

#include "mpi_training.hpp"
#include "rollouts.hpp"
#include "setup.hpp"
#include "subgoal_training.hpp"

namespace pegnav::train {

namespace fs = std::filesystem;
using detail::Rollout;
using detail::Task;
using namespace detail::setup;

namespace {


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

}  // namespace

namespace {

/// One method's windowed curves: mean ± std over its runs, or with a single run the spread of
/// the episodes within each window (the paper's Fig. 3 band is over runs).
struct GroupCurves {
  viz::Series reward, steps;
  std::vector<std::string> rows;  ///< curves.csv lines without the method column
};

Result<GroupCurves> group_curves(const std::vector<fs::path>& runs, std::int64_t window,
                                 const std::string& label) {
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
  const bool single = runs.size() == 1;
  GroupCurves g;
  g.reward = viz::Series{label, {}, {}, {}};
  g.steps = g.reward;
  for (const auto& [w, unused] : per_run.front()) {
    std::vector<std::array<double, 3>> vals;
    for (const auto& r : per_run)
      if (auto it = r.find(w); it != r.end()) vals.push_back(it->second);
    const double n = static_cast<double>(vals.size());
    std::array<double, 3> mean{}, var{};
    for (const auto& v : vals)
      for (std::size_t k = 0; k < 3; ++k) mean[k] += v[k] / n;
    for (const auto& v : vals)
      for (std::size_t k = 0; k < 3; ++k) var[k] += (v[k] - mean[k]) * (v[k] - mean[k]) / n;
    if (single) {
      var[0] = within[w][0] * within[w][0];
      var[1] = within[w][1] * within[w][1];
    }
    const double episode = static_cast<double>((w + 1) * window);
    g.rows.push_back(fmt::format("{},{:.4f},{:.4f},{:.2f},{:.2f},{:.4f},{}", (w + 1) * window,
                                 mean[0], std::sqrt(var[0]), mean[1], std::sqrt(var[1]), mean[2],
                                 vals.size()));
    g.reward.x.push_back(episode);
    g.reward.mean.push_back(mean[0]);
    g.reward.std.push_back(std::sqrt(var[0]));
    g.steps.x.push_back(episode);
    g.steps.mean.push_back(mean[1]);
    g.steps.std.push_back(std::sqrt(var[1]));
  }
  return g;
}

Result<void> write_groups(const std::vector<CurveGroup>& groups, const fs::path& out,
                          std::int64_t window, bool method_column) {
  if (groups.empty()) return make_error(Errc::invalid_input, "no run directory given");
  if (window < 1) return make_error(Errc::invalid_input, "curves window must be >= 1");
  std::vector<GroupCurves> curves;
  for (const auto& g : groups) {
    if (g.runs.empty())
      return make_error(Errc::invalid_input, "curves: '" + g.label + "' names no run directory");
    auto c = group_curves(g.runs, window, g.label);
    if (!c) return std::move(c).error();
    curves.push_back(std::move(*c));
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  std::ofstream csv(out / run_files::curves_csv);
  if (!csv) return make_error(Errc::io, (out / run_files::curves_csv).string() + ": cannot be written");
  // (with one run, the std columns are the spread of the episodes within the window)
  csv << "episode,reward_mean,reward_std,steps_mean,steps_std,success_mean,runs"
      << (method_column ? ",method\n" : "\n");
  std::vector<viz::Series> reward, steps;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (const auto& row : curves[i].rows) {
      csv << row;
      if (method_column) csv << ',' << csv::field(groups[i].label);
      csv << '\n';
    }
    reward.push_back(std::move(curves[i].reward));
    steps.push_back(std::move(curves[i].steps));
  }
  const bool single = groups.size() == 1 && groups.front().runs.size() == 1;
  const std::string band = single ? "window mean ± std" : "mean ± std over runs";
  return viz::write_plot_png(
      {viz::Panel{"Episode reward (" + band + ")", "episodes", "reward", std::move(reward)},
       viz::Panel{"Steps per episode (" + band + ")", "episodes", "steps", std::move(steps)}},
      out / run_files::curves_png);
}

}  // namespace

Result<void> write_curves(const std::vector<fs::path>& runs, const fs::path& out,
                          std::int64_t window) {
  const std::string label = fmt::format("{} run{}", runs.size(), runs.size() > 1 ? "s" : "");
  return write_groups({CurveGroup{label, runs}}, out, window, false);
}

Result<void> write_curves(const std::vector<CurveGroup>& groups, const fs::path& out,
                          std::int64_t window) {
  return write_groups(groups, out, window, true);
}

namespace {

/// A run in progress: the agent, its progress, the replay buffer, the logs of the run
/// directory. `open` starts or resumes it, each `step` collects one batch of episodes (one per
/// thread), learns from it, and evaluates and checkpoints when due; `finish` writes the last
/// checkpoint.
class Training {
 public:
  Training(const TrainOptions& o, const TrainParams& tp, std::unique_ptr<detail::Collector> c,
           Tasks tasks)
      : o_(o),
        tp_(tp),
        collector_(std::move(c)),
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
    }
    const RunLog logs[] = {{run_files::curves_csv, curves_csv_header},
                           {run_files::eval_csv, eval_csv_header}};
    if (auto r = start_logs(o_.out, logs, o_.resume, prog_.episodes); !r) return r;
    if (auto r = write_run_config(o_.out, cfg, tp_.episodes); !r) return r;
    best_spl_ = best_validation_spl(o_.out);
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
    auto collected = collect();
    if (!collected) return std::move(collected).error();
    const std::int64_t k = *collected;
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
    collector_->finish();
    if (auto r = checkpoint(); !r) return std::move(r).error();
    TrainSummary s;
    s.traffic = collector_->traffic();
    s.progress = prog_;
    s.best_eval_spl = best_spl_;
    s.env_steps_per_s = rollout_s_ > 0 ? env_steps_ / rollout_s_ : 0.0;
    const double wall = seconds_since(t0_);
    s.env_steps_per_wall_s = wall > 0 ? env_steps_ / wall : 0.0;
    s.updates_per_wall_s = wall > 0 ? updates_here_ / wall : 0.0;
    s.updates_per_s = update_s_ > 0 ? updates_here_ / update_s_ : 0.0;
    s.model = o_.out / run_files::model;
    return s;
  }

 private:
  /// Collects the next batch, stores its transitions and logs one curves.csv row per
  /// episode; the number of episodes.
  Result<std::int64_t> collect() {
    const auto r0 = Clock::now();
    auto rollouts = collector_->collect(agent_, prog_.episodes, tp_.episodes);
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
    return static_cast<std::int64_t>(rollouts->size());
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
    auto res = collector_->evaluate(agent_, tasks_.validation);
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
    plot_run_curves(o_.out, prog_.episodes);
    return ok();
  }

  const TrainOptions& o_;
  const TrainParams tp_;
  std::unique_ptr<detail::Collector> collector_;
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

/// What a rank needs before it trains: the setup, the tasks and its navigators.
struct Prepared {
  Setup setup;
  Tasks tasks;
  std::vector<detail::Worker> workers;
};

Result<Prepared> prepare(const TrainOptions& o, const Registry& registry, bool writes) {
  auto setup = load_setup(o);
  if (!setup) return std::move(setup).error();
  auto tasks = make_tasks(o, setup->tp, setup->cfg);
  if (!tasks) return std::move(tasks).error();
  if (writes)
    if (auto r = prepare_run_dir(o); !r) return std::move(r).error();
  auto workers = detail::make_workers(setup->cfg, registry, setup->tp.threads);
  if (!workers) return std::move(workers).error();
  set_torch_threads(static_cast<int>(setup->tp.torch_threads));
  return Prepared{std::move(*setup), std::move(*tasks), std::move(*workers)};
}

Result<void> status_of(const Result<Prepared>& p) {
  if (!p) return p.error();
  return ok();
}

}  // namespace

Result<TrainSummary> run_training(const TrainOptions& o, const Registry& registry) {
  policies::tune_allocator_for_torch();
  std::optional<detail::MpiJob> job;
  if (o.mpi) {
    if (!detail::mpi_built()) {
      log::note("--mpi: this pegnav was built without MPI (apt-get install libopenmpi-dev "
                "openmpi-bin, then configure again): running as one rank");
    } else if (!detail::mpi_launched()) {
      log::note("--mpi: not started by an MPI launcher (mpirun, mpiexec, srun): running as one "
                "rank");
    } else {
      auto j = detail::MpiJob::start();
      if (!j) return std::move(j).error();
      job.emplace(std::move(*j));
    }
  }
  const bool writes = !job || job->rank() == 0;
  auto prepared = prepare(o, registry, writes);
  if (!writes) {
    // A rollout worker of rank 0's learner.
    std::optional<SacAgent> agent;
    if (prepared) agent.emplace(prepared->setup.tp.network(), prepared->setup.tp.sac(), o.seed);
    const TrainParams tp = prepared ? prepared->setup.tp : TrainParams{};
    auto served = job->serve(status_of(prepared),
                             prepared ? std::move(prepared->workers) : std::vector<detail::Worker>{},
                             agent ? &*agent : nullptr, tp);
    if (!served) return std::move(served).error();
    TrainSummary s;
    s.writes = false;
    return s;
  }
  if (job) {
    if (auto r = job->gather_ready(status_of(prepared)); !r) return std::move(r).error();
  } else if (!prepared) {
    return std::move(prepared).error();
  }
  auto& p = *prepared;
  if (p.setup.tp.algorithm == "subgoal") {
    if (job && job->ranks() > 1) {
      // The other ranks wait for orders: the message, then the job ends.
      log::error("train: --mpi: training.algorithm subgoal runs in one process (its threads: "
                 "training.threads)");
      std::fflush(stderr);
      detail::abort_mpi_job(2);
    }
    return detail::run_subgoal_training(o, p.setup, std::move(p.tasks), std::move(p.workers));
  }
  auto task_of = training_tasks(p.tasks.train, o.seed);
  auto collector = job ? job->collector(std::move(p.workers), std::move(task_of), p.setup.tp)
                       : detail::threaded_collector(std::move(p.workers), std::move(task_of),
                                                    p.setup.tp);
  Training run(o, p.setup.tp, std::move(collector), std::move(p.tasks));
  auto result = [&]() -> Result<TrainSummary> {
    if (auto r = run.open(p.setup.cfg); !r) return std::move(r).error();
    while (!run.done())
      if (auto r = run.step(); !r) return std::move(r).error();
    return run.finish();
  }();
  if (!result && job && job->ranks() > 1) {
    // The other ranks may be rolling out or waiting for orders: rank 0's message, then the job
    // ends.
    log::error("train: " + result.error().message);
    std::fflush(stderr);
    detail::abort_mpi_job(2);
  }
  return result;
}

}  // namespace pegnav::train
