#include "subgoal_training.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <random>

#include <fmt/format.h>

#include "learned/learned_policy.hpp"
#include "learned/subgoal_net.hpp"
#include "optimistic/optimistic.hpp"
#include "pegnav/core/parallel.hpp"
#include "pegnav/core/progress.hpp"
#include "pegnav/core/random.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/files.hpp"
#include "pegnav/subgoal/labels.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/viz/plot.hpp"

namespace pegnav::train::detail {

namespace fs = std::filesystem;
using namespace setup;

namespace {

constexpr const char* checkpoint_tag = "pegnav-subgoal-checkpoint-v1";

/// A labelled decision is kept in the replay buffer's format (train/replay.hpp), so that the
/// samples of a run survive a kill like a SAC run's experience: `state` is the policy graph as
/// the predictor reads it, `oracle_cost` four numbers per action in `action_indices` order —
/// 1 or 0 (the goal is reached through it), the success cost and the explore cost (metres), and
/// the optimistic geodesic to the goal the success cost is predicted above (0 without planner
/// columns).
constexpr std::size_t values_per_action = 4;

Transition to_sample(std::shared_ptr<const PolicyInput> graph,
                     const std::vector<subgoal::FrontierLabel>& labels,
                     const std::vector<double>& optimistic) {
  Transition t;
  t.state = std::move(graph);
  t.done = true;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& l = labels[i];
    t.oracle_cost.push_back(l.reaches_goal ? 1.0f : 0.0f);
    t.oracle_cost.push_back(static_cast<float>(l.success_cost));
    t.oracle_cost.push_back(static_cast<float>(l.explore_cost));
    t.oracle_cost.push_back(static_cast<float>(optimistic[i]));
  }
  return t;
}

std::vector<subgoal::FrontierLabel> labels_of(const Transition& t) {
  std::vector<subgoal::FrontierLabel> out(t.oracle_cost.size() / values_per_action);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float* v = &t.oracle_cost[values_per_action * i];
    out[i] = {v[0] > 0.5f, v[1], v[2]};
  }
  return out;
}

std::vector<double> optimistic_of(const Transition& t) {
  std::vector<double> out(t.oracle_cost.size() / values_per_action);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = t.oracle_cost[values_per_action * i + 3];
  return out;
}

/// A sample file's samples must each carry the four values per action.
Result<void> check_samples(const ReplayBuffer& data, const fs::path& file) {
  for (const Transition* t : data.in_order())
    if (!t->state || t->oracle_cost.size() != values_per_action * t->state->action_count())
      return make_error(Errc::invalid_input,
                        file.string() + ": not the samples of a subgoal training run (a "
                                        "sample without four values per action: three labels "
                                        "and the optimistic distance)");
  return ok();
}

/// What a labelling episode needs besides the navigation state.
struct Labelling {
  const OccupancyGrid* truth = nullptr;
  learned::PlannerInputs* planner = nullptr;  ///< when the predictor reads the planner columns
  std::vector<Transition>* samples = nullptr;
  subgoal::LabelParams params;
};

/// The graph the predictor reads at this decision, and its labels from the ground truth.
Result<Transition> labelled(const PolicyInput& in, const NavState& state, const Labelling& l) {
  if (!state.belief)
    return make_error(Errc::internal, "subgoal training: the navigation state has no belief");
  std::vector<Point2> frontiers;
  for (const auto node : in.action_indices)
    frontiers.push_back(in.positions[static_cast<std::size_t>(node)]);
  subgoal::LabelParams lp = l.params;
  lp.clearance = state.robot_radius;
  auto labels = subgoal::label_frontiers(frontiers, *l.truth, *state.belief, state.goal, lp);
  if (!labels) return std::move(labels).error();
  std::shared_ptr<const PolicyInput> g;
  std::vector<double> optimistic(in.action_count(), 0.0);
  if (l.planner) {
    auto full = l.planner->augment(in, state);
    if (!full) return std::move(full).error();
    g = std::make_shared<const PolicyInput>(std::move(*full));
    for (std::size_t i = 0; i < in.action_count(); ++i)
      optimistic[i] =
          l.planner->last_costs()[static_cast<std::size_t>(in.action_indices[i])].to_goal;
  } else {
    g = std::make_shared<const PolicyInput>(in);
  }
  return to_sample(std::move(g), *labels, optimistic);
}

/// The data collector: the optimistic planner's choice, replaced by a uniformly random action
/// with probability `random_choice`; every decision is labelled.
class CollectingPolicy {
 public:
  using concept_tag = frontier_policy_tag;
  struct Params {
    static auto fields() { return std::tuple{}; }
  };
  explicit CollectingPolicy(const Params&) : optimistic_({}) {}
  CollectingPolicy(Labelling l, double random_choice)
      : optimistic_({}), l_(l), random_choice_(random_choice) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
    auto a = optimistic_.select(in, ctx);
    if (!a) return a;
    auto s = labelled(in, *ctx.state, l_);
    if (!s) return std::move(s).error();
    l_.samples->push_back(std::move(*s));
    if (random_choice_ > 0.0 && bernoulli(rng_, random_choice_))
      return static_cast<std::size_t>(uniform_index(rng_, in.action_count()));
    return *a;
  }
  void reset(std::uint64_t seed) {
    optimistic_.reset(seed);
    rng_.seed(derive_seed(seed, 0x5b));
    if (l_.planner) l_.planner->reset();
  }

 private:
  policies::Optimistic optimistic_;
  Labelling l_;
  double random_choice_ = 0.0;
  std::mt19937_64 rng_;
};

/// The policy being trained, as `learned_subgoal` runs it; with `labels`, its decisions are
/// labelled too (the validation loss on the policy's own states).
class PredictorPolicy {
 public:
  using concept_tag = frontier_policy_tag;
  struct Params {
    static auto fields() { return std::tuple{}; }
  };
  explicit PredictorPolicy(const Params&) {}
  PredictorPolicy(learned::SubgoalNet* net, std::size_t max_frontiers, Labelling l)
      : net_(net), max_frontiers_(max_frontiers), l_(l) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext& ctx) {
    if (l_.samples) {
      auto s = labelled(in, *ctx.state, l_);
      if (!s) return std::move(s).error();
      l_.samples->push_back(std::move(*s));
    }
    auto d = learned::subgoal_decide(*net_, in, *ctx.state, l_.planner, max_frontiers_);
    if (!d) return std::move(d).error();
    return d->action;
  }
  void reset(std::uint64_t) {
    if (l_.planner) l_.planner->reset();
  }

 private:
  learned::SubgoalNet* net_ = nullptr;
  std::size_t max_frontiers_ = 8;
  Labelling l_;
};

static_assert(FrontierPolicy<CollectingPolicy>);
static_assert(FrontierPolicy<PredictorPolicy>);

struct Episode {
  EpisodeResult result;
  std::vector<Transition> samples;
};

/// The episode of `task` on `w`'s navigator, with the policy `make(scenario, labelling)` gives.
template <class Make>
Result<Episode> run_task(Worker& w, const Task& task, bool planner_inputs, std::int64_t level,
                         Make make) {
  if (planner_inputs && !w.planner) w.planner = std::make_unique<learned::PlannerInputs>(level);
  EpisodeRequest req;
  req.seed = task.seed;
  req.map_path = task.map_path;
  auto scenario = w.pipeline.map_source->load(req);
  if (!scenario) return std::move(scenario).error();
  Episode e;
  Labelling l{&scenario->ground_truth, planner_inputs ? w.planner.get() : nullptr, &e.samples, {}};
  auto* adapter = make(l);
  w.pipeline.frontier_policy = PluginHandle<FrontierPolicyInterface>(
      adapter, [](void* q) { delete static_cast<FrontierPolicyInterface*>(q); }, nullptr);
  w.pipeline.frontier_policy_info.name = "learned_subgoal (training)";
  w.pipeline.frontier_policy_info.kind = PluginKind::frontier_policy;
  w.pipeline.frontier_policy_info.capabilities =
      capability::needs_full_roadmap | capability::needs_belief_map;
  e.result = run_episode(w.pipeline, *scenario, task.seed);
  e.result.map = task.map;
  e.result.seed = task.seed;
  if (e.result.status == EpisodeStatus::error)
    return make_error(Errc::failed, task.map + ": episode error: " + e.result.reason);
  return e;
}

class SubgoalTraining {
 public:
  SubgoalTraining(const TrainOptions& o, const TrainParams& tp, Tasks tasks,
                  std::vector<Worker> workers)
      : o_(o),
        tp_(tp),
        tasks_(std::move(tasks)),
        task_of_(training_tasks(tasks_.train, o.seed)),
        workers_(std::move(workers)),
        pool_(workers_.size()),
        net_((torch::manual_seed(o.seed), learned::SubgoalNet(tp.network()))),
        opt_(net_->parameters(), torch::optim::AdamOptions(tp.lr_actor)),
        data_(static_cast<std::size_t>(tp.replay_capacity)),
        bar_(tp.episodes, "episodes", o.progress) {}

  Result<void> open(const NavigatorConfig& cfg) {
    if (o_.resume) {
      if (auto r = load_checkpoint(); !r) return r;
      const fs::path samples = o_.out / run_files::replay;
      if (fs::exists(samples)) {
        auto loaded = ReplayBuffer::load(samples, static_cast<std::size_t>(tp_.replay_capacity));
        if (!loaded) return std::move(loaded).error();
        if (auto r = check_samples(*loaded, samples); !r) return r;
        data_ = std::move(*loaded);
      }
    }
    const RunLog logs[] = {{run_files::curves_csv, curves_csv_header},
                           {run_files::eval_csv, eval_csv_header},
                           {run_files::loss_csv, loss_csv_header}};
    if (auto r = start_logs(o_.out, logs, o_.resume, prog_.episodes); !r) return r;
    if (auto r = write_run_config(o_.out, cfg, tp_.episodes); !r) return r;
    best_spl_ = best_validation_spl(o_.out);
    rng_.seed(derive_seed(o_.seed, static_cast<std::uint64_t>(prog_.episodes)));
    curves_.open(o_.out / run_files::curves_csv, std::ios::app);
    evals_.open(o_.out / run_files::eval_csv, std::ios::app);
    losses_.open(o_.out / run_files::loss_csv, std::ios::app);
    t0_ = Clock::now();
    wall0_ = prog_.wall_s;
    return ok();
  }

  bool done() const { return prog_.episodes >= tp_.episodes; }

  Result<void> step() {
    const auto k = std::min<std::int64_t>(static_cast<std::int64_t>(workers_.size()),
                                          tp_.episodes - prog_.episodes);
    std::vector<Task> batch;
    for (std::int64_t i = 0; i < k; ++i) batch.push_back(task_of_(prog_.episodes + i));
    auto episodes = run_all(batch, false);
    if (!episodes) return std::move(episodes).error();
    std::size_t fresh = 0;
    for (auto& e : *episodes) {
      ++prog_.episodes;
      for (auto& s : e.samples) {
        data_.push(std::move(s));
        ++prog_.transitions;
        ++fresh;
        credit_ += tp_.updates_per_transition;
      }
      log_episode(e.result);
    }
    curves_.flush();
    const double loss = learn();
    const bool ck = prog_.episodes % tp_.checkpoint_every < k || done();
    double validation = std::numeric_limits<double>::quiet_NaN();
    if (tp_.eval_every > 0 && prog_.episodes % tp_.eval_every < k) {
      auto v = evaluate();
      if (!v) return std::move(v).error();
      validation = *v;
    }
    if (std::isfinite(loss) || std::isfinite(validation)) {
      losses_ << fmt::format("{},{},{},{},{}\n", prog_.episodes, prog_.updates, data_.size(),
                             std::isfinite(loss) ? fmt::format("{:.5f}", loss) : "",
                             std::isfinite(validation) ? fmt::format("{:.5f}", validation) : "");
      losses_.flush();
    }
    if (std::isfinite(loss)) recent_loss_ = loss;
    bar_.update(prog_.episodes,
                fmt::format("loss {:.4f}  samples {}  updates {}  (+{})", recent_loss_,
                            data_.size(), prog_.updates, fresh),
                ck);
    if (ck) return checkpoint();
    return ok();
  }

  Result<TrainSummary> finish() {
    bar_.finish();
    if (auto r = checkpoint(); !r) return std::move(r).error();
    TrainSummary s;
    s.progress = prog_;
    s.best_eval_spl = best_spl_;
    const double wall = seconds_since(t0_);
    s.env_steps_per_s = rollout_s_ > 0 ? env_steps_ / rollout_s_ : 0.0;
    s.env_steps_per_wall_s = wall > 0 ? env_steps_ / wall : 0.0;
    s.updates_per_s = update_s_ > 0 ? updates_here_ / update_s_ : 0.0;
    s.updates_per_wall_s = wall > 0 ? updates_here_ / wall : 0.0;
    s.model = o_.out / run_files::model;
    return s;
  }

 private:
  /// The episodes of `tasks` on the workers, in task order: collecting (optimistic + random
  /// choices) or evaluating (the predictor's policy, its decisions labelled).
  Result<std::vector<Episode>> run_all(const std::vector<Task>& tasks, bool evaluating) {
    const auto r0 = Clock::now();
    const bool pi = net_->config.planner_inputs != 0;
    const auto level = net_->config.planner_inputs;
    std::vector<std::optional<Episode>> out(tasks.size());
    auto r = pool_.for_each(tasks.size(), [&](std::size_t w, std::size_t i) -> Result<void> {
      auto e = run_task(workers_[w], tasks[i], pi, level,
                        [&](const Labelling& l) -> FrontierPolicyInterface* {
                          if (evaluating)
                            return new FrontierPolicyAdapter<PredictorPolicy>(PredictorPolicy(
                                &net_, static_cast<std::size_t>(tp_.max_frontiers), l));
                          return new FrontierPolicyAdapter<CollectingPolicy>(
                              CollectingPolicy(l, tp_.random_choice));
                        });
      if (!e) return std::move(e).error();
      out[i] = std::move(*e);
      return ok();
    });
    if (!r) return std::move(r).error();
    std::vector<Episode> res;
    for (auto& e : out) {
      env_steps_ += static_cast<double>(e->result.steps);
      res.push_back(std::move(*e));
    }
    if (!evaluating) rollout_s_ += seconds_since(r0);
    return res;
  }

  void log_episode(const EpisodeResult& r) {
    const double reward = tp_.w_path * r.path_length_m + (r.success ? tp_.r_arrival : 0.0);
    curves_ << fmt::format("{},{},{},{:.4f},{},{},{},{:.3f},{:.4f},{:.5f},{},{:.1f}\n",
                           prog_.episodes, r.seed, csv::field(r.map), reward, r.steps, r.decisions,
                           r.success ? 1 : 0, r.path_length_m, r.spl, 0.0, prog_.updates,
                           wall0_ + seconds_since(t0_));
  }

  /// The loss of `samples` under the predictor (with `train`, one Adam step on it).
  double loss_of(std::span<const Transition* const> samples, bool train) {
    std::vector<const PolicyInput*> graphs;
    std::vector<std::vector<subgoal::FrontierLabel>> labels;
    std::vector<std::vector<double>> optimistic;
    for (const Transition* t : samples) {
      graphs.push_back(t->state.get());
      labels.push_back(labels_of(*t));
      optimistic.push_back(optimistic_of(*t));
    }
    const auto batch = learned::make_batch(graphs, net_->config);
    const auto targets = learned::subgoal_targets(batch, labels, optimistic);
    if (!train) {
      torch::NoGradGuard ng;
      return learned::subgoal_loss(net_->forward(batch), batch, targets).item<double>();
    }
    auto loss = learned::subgoal_loss(net_->forward(batch), batch, targets);
    opt_.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net_->parameters(), 10.0);
    opt_.step();
    return loss.item<double>();
  }

  /// The updates the new samples paid for, once the buffer holds the warm-up: the mean loss
  /// (NaN when none ran).
  double learn() {
    if (static_cast<std::int64_t>(data_.size()) < tp_.warmup_transitions) {
      credit_ = 0.0;
      return std::numeric_limits<double>::quiet_NaN();
    }
    const auto u0 = Clock::now();
    double sum = 0.0;
    int n = 0;
    for (; credit_ >= 1.0; credit_ -= 1.0) {
      const auto b = data_.sample(static_cast<std::size_t>(tp_.batch_size), rng_);
      sum += loss_of(b, true);
      ++n;
      ++prog_.updates;
      ++updates_here_;
    }
    update_s_ += seconds_since(u0);
    return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
  }

  /// The predictor's policy on the validation tasks: one eval.csv row, best.pt on a new best
  /// SPL; returns the loss on the labelled decisions of those episodes.
  Result<double> evaluate() {
    auto res = run_all(tasks_.validation, true);
    if (!res) return std::move(res).error();
    double sr = 0, spl = 0, reward = 0, steps = 0, loss = 0, weight = 0;
    for (const auto& e : *res) {
      sr += e.result.success ? 1 : 0;
      spl += e.result.spl;
      reward += tp_.w_path * e.result.path_length_m + (e.result.success ? tp_.r_arrival : 0.0);
      steps += static_cast<double>(e.result.steps);
      for (std::size_t i = 0; i < e.samples.size(); i += 64) {
        std::vector<const Transition*> b;
        for (std::size_t j = i; j < std::min(e.samples.size(), i + 64); ++j)
          b.push_back(&e.samples[j]);
        loss += loss_of(b, false) * static_cast<double>(b.size());
        weight += static_cast<double>(b.size());
      }
    }
    const double n = static_cast<double>(res->size());
    evals_ << fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:.1f}\n", prog_.episodes, prog_.updates,
                          res->size(), sr / n, spl / n, reward / n, steps / n);
    evals_.flush();
    if (spl / n > best_spl_) {
      best_spl_ = spl / n;
      if (auto r = export_net(o_.out / run_files::best); !r) return std::move(r).error();
    }
    bar_.message(fmt::format("held-back evaluation after {} episodes: SR {:.3f}  SPL {:.3f}  "
                             "loss {:.4f}",
                             prog_.episodes, sr / n, spl / n, weight > 0 ? loss / weight : 0.0));
    return weight > 0 ? loss / weight : std::numeric_limits<double>::quiet_NaN();
  }

  Result<void> export_net(const fs::path& file) {
    const std::string tmp = file.string() + ".tmp";
    if (auto r = learned::save_subgoal_net(net_, tmp); !r) return r;
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) return make_error(Errc::io, file.string() + ": " + ec.message());
    return ok();
  }

  Result<void> save_checkpoint() {
    const fs::path file = o_.out / run_files::checkpoint;
    const std::string tmp = file.string() + ".tmp";
    try {
      torch::serialize::OutputArchive ar;
      learned::write_config(ar, net_->config);
      ar.write("checkpoint", c10::IValue(std::string(checkpoint_tag)));
      learned::write_module(ar, "subgoal", *net_);
      ar.write("progress", torch::tensor({prog_.episodes, prog_.updates, prog_.transitions},
                                         torch::kInt64));
      ar.write("wall_s", torch::tensor({prog_.wall_s}, torch::kDouble));
      torch::serialize::OutputArchive sub;
      opt_.save(sub);
      ar.write("opt", sub);
      ar.save_to(tmp);
      fs::rename(tmp, file);
      return ok();
    } catch (const std::exception& e) {
      return make_error(Errc::io, file.string() + ": cannot write the checkpoint: " + e.what());
    }
  }

  Result<void> load_checkpoint() {
    const std::string file = (o_.out / run_files::checkpoint).string();
    torch::serialize::InputArchive ar;
    if (auto r = learned::load_archive(ar, file, "checkpoint"); !r) return r;
    try {
      c10::IValue tag;
      if (!ar.try_read("checkpoint", tag) || !tag.isString() ||
          tag.toStringRef() != checkpoint_tag)
        return make_error(Errc::invalid_input,
                          file + ": not the checkpoint of a subgoal training run (another "
                                 "training.algorithm?)");
      auto config = learned::read_config(ar, file);
      if (!config) return std::move(config).error();
      if (!(*config == net_->config))
        return make_error(Errc::invalid_input,
                          file + ": the checkpoint was made with other network sizes than the "
                                 "training config");
      if (auto r = learned::read_module(ar, "subgoal", *net_, file); !r) return r;
      torch::Tensor prog, wall;
      if (!ar.try_read("progress", prog) || !ar.try_read("wall_s", wall) || prog.numel() != 3)
        return make_error(Errc::invalid_input, file + ": the checkpoint misses its counters");
      torch::serialize::InputArchive sub;
      ar.read("opt", sub);
      opt_.load(sub);
      const auto v = prog.accessor<std::int64_t, 1>();
      prog_ = Progress{v[0], v[1], v[2], wall.item<double>()};
      return ok();
    } catch (const std::exception& e) {
      std::string what = e.what();
      return make_error(Errc::invalid_input,
                        file + ": corrupt checkpoint: " + what.substr(0, what.find('\n')));
    }
  }

  /// loss.png: the training loss per step and the validation loss per evaluation.
  Result<void> plot_losses() {
    std::ifstream in(o_.out / run_files::loss_csv);
    std::string line;
    std::getline(in, line);
    viz::Series train{"training", {}, {}, {}};
    viz::Series valid{"validation", {}, {}, {}};
    while (std::getline(in, line)) {
      const auto f = split_csv(line);
      if (f.size() != 5) continue;
      const double x = std::stod(f[0]);
      if (!f[3].empty()) train.x.push_back(x), train.mean.push_back(std::stod(f[3]));
      if (!f[4].empty()) valid.x.push_back(x), valid.mean.push_back(std::stod(f[4]));
    }
    std::vector<viz::Series> s;
    if (!train.x.empty()) s.push_back(std::move(train));
    if (!valid.x.empty()) s.push_back(std::move(valid));
    if (s.empty()) return ok();
    return viz::write_plot_png({viz::Panel{"Predictor loss", "episodes", "loss", std::move(s)}},
                               o_.out / run_files::loss_png);
  }

  /// checkpoint.pt, the samples, model.pt, curves.png and loss.png.
  Result<void> checkpoint() {
    prog_.wall_s = wall0_ + seconds_since(t0_);
    curves_.flush();
    evals_.flush();
    losses_.flush();
    if (auto r = save_checkpoint(); !r) return r;
    if (auto r = data_.save(o_.out / run_files::replay); !r) return r;
    if (auto r = export_net(o_.out / run_files::model); !r) return r;
    plot_run_curves(o_.out, prog_.episodes);
    return plot_losses();
  }

  const TrainOptions& o_;
  const TrainParams tp_;
  const Tasks tasks_;
  TaskOf task_of_;
  std::vector<Worker> workers_;
  ThreadPool pool_;
  learned::SubgoalNet net_;
  torch::optim::Adam opt_;
  ReplayBuffer data_;
  Progress prog_;
  std::mt19937_64 rng_;  ///< draws the update batches
  ProgressBar bar_;
  std::ofstream curves_, evals_, losses_;
  Clock::time_point t0_;
  double wall0_ = 0.0, best_spl_ = -1.0, credit_ = 0.0, recent_loss_ = 0.0;
  double rollout_s_ = 0.0, update_s_ = 0.0, env_steps_ = 0.0, updates_here_ = 0.0;
};

}  // namespace

Result<TrainSummary> run_subgoal_training(const TrainOptions& o, const Setup& setup, Tasks tasks,
                                          std::vector<Worker> workers) {
  SubgoalTraining run(o, setup.tp, std::move(tasks), std::move(workers));
  if (auto r = run.open(setup.cfg); !r) return std::move(r).error();
  while (!run.done())
    if (auto r = run.step(); !r) return std::move(r).error();
  return run.finish();
}

}  // namespace pegnav::train::detail

namespace pegnav::train {

Result<std::string> subgoal_predictor_report(const std::filesystem::path& model,
                                             const std::filesystem::path& samples) {
  using namespace detail;
  auto net = learned::load_subgoal_net(model.string());
  if (!net) return std::move(net).error();
  auto data = ReplayBuffer::load(samples, 1000000);  // a run keeps replay_capacity of them
  if (!data) return std::move(data).error();
  if (auto r = check_samples(*data, samples); !r) return std::move(r).error();
  const auto features = (*net)->config.features;
  double actions = 0, reach = 0, p_reach = 0, p_miss = 0, brier = 0, excess = 0, excess_err = 0,
         explore = 0, explore_err = 0;
  for (const Transition* t : data->in_order()) {
    if (t->state->features.cols() < features)
      return make_error(Errc::invalid_input,
                        samples.string() + ": the samples have " +
                            std::to_string(t->state->features.cols()) +
                            " feature columns, the predictor reads " + std::to_string(features));
    const auto labels = labels_of(*t);
    const auto optimistic = optimistic_of(*t);
    const auto e = learned::subgoal_estimates(*net, *t->state, optimistic);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const double r = labels[i].reaches_goal ? 1.0 : 0.0;
      ++actions;
      brier += (e[i].p_success - r) * (e[i].p_success - r);
      if (labels[i].reaches_goal) {
        const double o = std::isfinite(optimistic[i]) ? optimistic[i] : 0.0;
        const double truth = std::max(0.0, labels[i].success_cost - o);
        ++reach;
        p_reach += e[i].p_success;
        excess += truth;
        excess_err += std::abs((e[i].success_cost - o) - truth);
      } else {
        p_miss += e[i].p_success;
        explore += labels[i].explore_cost;
        explore_err += std::abs(e[i].explore_cost - labels[i].explore_cost);
      }
    }
  }
  if (actions == 0) return make_error(Errc::invalid_input, samples.string() + ": no sample");
  const double miss = actions - reach;
  auto mean = [](double sum, double n) { return n > 0 ? sum / n : 0.0; };
  return fmt::format(
      "samples: {}\nactions: {:.0f}\nreaching share: {:.3f}\nmean P_S where it reaches: "
      "{:.3f}\nmean P_S where it does not: {:.3f}\nBrier score of P_S: {:.4f}\n"
      "mean true excess over the optimistic geodesic (m): {:.2f}\nexcess MAE (m): {:.2f}\n"
      "mean true explore cost (m): {:.2f}\nexplore cost MAE (m): {:.2f}\n",
      data->size(), actions, reach / actions, mean(p_reach, reach), mean(p_miss, miss),
      brier / actions, mean(excess, reach), mean(excess_err, reach), mean(explore, miss),
      mean(explore_err, miss));
}

}  // namespace pegnav::train
