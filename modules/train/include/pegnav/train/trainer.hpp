#pragma once
/// `pegnav train`: discrete SAC on rollouts of the navigator (usually in the fast `waypoint`
/// fidelity) in parallel threads, periodic greedy evaluation on a held-back split,
/// checkpoints that `--resume` continues, and training curves (CSV + PNG).
///
/// Reward of a decision (paper, section V-A): R = R_g + R_p with R_g = r_arrival when the goal
/// is reached while the decision is executed, R_p = w_path * (metres driven meanwhile), w < 0.
/// Optional shaping (`training.shaping: geodesic`): the potential-based term
/// gamma * Phi(s') - Phi(s) with Phi(s) = w_path * (true geodesic distance from the robot to
/// the goal), computed by the trainer from the simulator's ground truth (the policy never sees
/// it). Potential-based shaping leaves the optimal policy unchanged (Ng et al., 1999); the
/// logged episode reward (curves.csv) is always the unshaped R.
/// Optional teacher (`training.oracle_weight` > 0): every decision also records each action's
/// clairvoyant cost d_roadmap(robot, a) + true geodesic(a, goal), and the actor update adds a
/// term towards it (`oracle_target`: a cross-entropy to the teacher's distribution, or a
/// regression of the logits; SacParams). Again from the ground truth, and again only a
/// training signal: the network's inputs do not change.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "learned/config.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/plugin/registry.hpp"
#include "pegnav/train/sac.hpp"

namespace pegnav::train {

/// The `training:` block of a training config (flat keys).
struct TrainParams {
  /// sac: the paper's discrete SAC; subgoal: the supervised training of the learned subgoal
  /// planner's predictor (docs/subgoal.md).
  std::string algorithm = "sac";
  double random_choice = 0.2;       ///< subgoal: share of the collector's random choices
  std::int64_t max_frontiers = 8;   ///< subgoal: frontiers of the evaluation's ordering search
  // Schedule.
  std::int64_t episodes = 3000;        ///< total training episodes (--episodes overrides)
  std::int64_t threads = 2;            ///< parallel rollout threads
  std::int64_t torch_threads = 2;      ///< LibTorch threads for the updates
  std::int64_t batch_size = 64;
  std::int64_t replay_capacity = 100000;
  std::int64_t warmup_transitions = 1000;  ///< no update before the buffer holds this many
  double updates_per_transition = 0.5;
  std::int64_t eval_every = 200;       ///< episodes between held-back evaluations (0: never)
  std::int64_t eval_episodes = 20;     ///< held-back episodes per evaluation
  std::int64_t checkpoint_every = 100; ///< episodes between checkpoints
  std::string mpi_mode = "sync";       ///< with --mpi: sync or async (TrainOptions::mpi)
  // Data.
  std::string maps;                    ///< training maps folder (--maps overrides; empty: generator)
  std::int64_t holdout = 500;          ///< last N maps of the folder are never trained on
  // Reward.
  double r_arrival = 10.0;
  double w_path = -0.05;
  std::string shaping = "none";
  // SAC.
  double gamma = 0.99, tau = 0.005, lr_actor = 3e-4, lr_critic = 3e-4, lr_alpha = 3e-4;
  double initial_alpha = 0.05, target_entropy_ratio = 0.3;
  double oracle_weight = 0.0, oracle_temperature = 5.0;
  std::string oracle_target = "choice";
  // Network.
  std::int64_t embedding = 64, heads = 4, gat_layers = 1, encoder_layers = 2,
               frontier_layers = 1, hops = 7, planner_inputs = 0, pointnet = 0,
               graph_pooling = 0, cnn_lstm = 0, map_frames = 4, map_cells = 16;

  static auto fields() {
    using P = TrainParams;
    return std::tuple{
        param("algorithm", &P::algorithm,
              "sac: discrete SAC (the paper); subgoal: supervised training of the learned "
              "subgoal planner's predictor on labels from the ground truth (docs/subgoal.md; "
              "lr_actor is its learning rate, replay_capacity the samples kept, "
              "updates_per_transition the updates per labelled decision)")
            .one_of({"sac", "subgoal"}),
        param("random_choice", &P::random_choice,
              "subgoal: probability that the data collector (the optimistic planner) takes a "
              "uniformly random frontier instead")
            .in(0.0, 1.0),
        param("max_frontiers", &P::max_frontiers,
              "subgoal: frontiers the ordering search of the evaluation spans (learned_subgoal's "
              "max_frontiers)")
            .in(1, 16),
        param("episodes", &P::episodes, "training episodes").in(1, 1e9),
        param("threads", &P::threads, "parallel rollout threads").in(1, 256),
        param("torch_threads", &P::torch_threads, "LibTorch threads for updates").in(1, 256),
        param("batch_size", &P::batch_size, "transitions per update").in(1, 4096),
        param("replay_capacity", &P::replay_capacity, "replay buffer size").in(16, 1e8),
        param("warmup_transitions", &P::warmup_transitions, "transitions before updates start")
            .in(1, 1e8),
        param("updates_per_transition", &P::updates_per_transition,
              "gradient updates per collected transition")
            .in(0.0, 100.0),
        param("eval_every", &P::eval_every, "episodes between held-back evaluations (0: never)")
            .in(0, 1e9),
        param("eval_episodes", &P::eval_episodes, "episodes per held-back evaluation")
            .in(1, 100000),
        param("checkpoint_every", &P::checkpoint_every, "episodes between checkpoints")
            .in(1, 1e9),
        param("mpi_mode", &P::mpi_mode,
              "with --mpi, sync: every batch spans all ranks (the threaded trainer's curves); "
              "async: each rank gets new work and weights as soon as it returns a batch")
            .one_of({"sync", "async"}),
        param("maps", &P::maps, "training maps folder (empty: the config's map source)"),
        param("holdout", &P::holdout,
              "the last N maps (natural order) are held back: the first half for the periodic "
              "evaluation, the second half never used")
            .in(0, 1e9),
        param("r_arrival", &P::r_arrival, "reward for reaching the goal").in(0.0, 1e6),
        param("w_path", &P::w_path, "reward per metre driven (negative)").in(-1e3, 0.0),
        param("shaping", &P::shaping,
              "none: the paper's reward; geodesic: plus potential-based shaping with the true "
              "geodesic distance to the goal")
            .one_of({"none", "geodesic"}),
        param("gamma", &P::gamma, "discount per decision").in(0.0, 1.0),
        param("tau", &P::tau, "target critic averaging rate").in(0.0, 1.0),
        param("lr_actor", &P::lr_actor, "actor learning rate").in(0.0, 1.0),
        param("lr_critic", &P::lr_critic, "critic learning rate").in(0.0, 1.0),
        param("lr_alpha", &P::lr_alpha, "temperature learning rate").in(0.0, 1.0),
        param("initial_alpha", &P::initial_alpha, "initial entropy temperature").in(1e-6, 100.0),
        param("target_entropy_ratio", &P::target_entropy_ratio,
              "target entropy = ratio * log(number of actions)")
            .in(0.0, 1.0),
        param("oracle_weight", &P::oracle_weight,
              "weight of the auxiliary actor loss towards a teacher that knows the map (0: "
              "plain SAC; docs/learned.md)")
            .in(0.0, 1e3),
        param("oracle_temperature", &P::oracle_temperature,
              "metres of the teacher's cost per unit of its logits")
            .in(1e-3, 1e4),
        param("oracle_target", &P::oracle_target,
              "choice: cross-entropy to the teacher's distribution; cost: the logits regress "
              "the teacher's excess cost (docs/learned.md)")
            .one_of({"choice", "cost"}),
        param("embedding", &P::embedding, "node embedding width").in(4, 1024),
        param("heads", &P::heads, "attention heads").in(1, 64),
        param("gat_layers", &P::gat_layers, "GAT layers").in(0, 16),
        param("encoder_layers", &P::encoder_layers, "node encoder layers").in(0, 16),
        param("frontier_layers", &P::frontier_layers, "frontier encoder layers").in(0, 16),
        param("hops", &P::hops, "node encoder receptive field (edges)").in(1, 64),
        param("planner_inputs", &P::planner_inputs,
              "1: the network also reads the planner columns, 2: and the layout columns "
              "(learned/planner_inputs.hpp)")
            .in(0, 2),
        param("pointnet", &P::pointnet,
              "1: PointNet graph-level features in place of graph attention (Table III's "
              "Ours-PointNet; gat_layers and encoder_layers 0)")
            .in(0, 1),
        param("graph_pooling", &P::graph_pooling,
              "1: the Graph Pooling baseline's network (Table IV; with the direction_actions "
              "extractor; gat_layers, encoder_layers and frontier_layers 0)")
            .in(0, 1),
        param("cnn_lstm", &P::cnn_lstm,
              "1: the CNN+LSTM baseline's network (Table IV; with the local_maps extractor; "
              "gat_layers, encoder_layers and frontier_layers 0)")
            .in(0, 1),
        param("map_frames", &P::map_frames, "cnn_lstm: local maps per input (local_maps frames)")
            .in(1, 16),
        param("map_cells", &P::map_cells, "cnn_lstm: grid nodes per map side (local_maps cells)")
            .in(4, 64)};
  }
  Result<void> validate() const { return network().validate(); }
  learned::NetworkConfig network() const {
    learned::NetworkConfig c;
    c.embedding = embedding;
    c.heads = heads;
    c.gat_layers = gat_layers;
    c.encoder_layers = encoder_layers;
    c.frontier_layers = frontier_layers;
    c.hops = hops;
    c.planner_inputs = planner_inputs;
    c.pointnet = pointnet;
    c.graph_pooling = graph_pooling;
    c.cnn_lstm = cnn_lstm;
    c.map_frames = map_frames;
    c.map_cells = map_cells;
    c.features = feature::count + learned::planner_columns(planner_inputs);
    return c;
  }
  SacParams sac() const {
    SacParams p{gamma, tau, lr_actor, lr_critic, lr_alpha, initial_alpha, target_entropy_ratio};
    p.oracle_weight = oracle_weight;
    p.oracle_temperature = oracle_temperature;
    p.oracle_target =
        oracle_target == "cost" ? SacParams::OracleTarget::cost : SacParams::OracleTarget::choice;
    return p;
  }
};

struct TrainOptions {
  std::filesystem::path config;
  std::filesystem::path out;
  std::int64_t episodes = 0;      ///< 0: the config's
  std::filesystem::path maps;     ///< empty: the config's
  bool resume = false;
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;  ///< --set
  bool progress = true;
  /// --mpi: rollouts on every rank of an MPI job, the learner on rank 0 (which alone writes
  /// --out). `training.mpi_mode` sync gives the curves of the threaded trainer with ranks x
  /// `training.threads` threads; async overlaps rollouts and learning. Without a launcher (or
  /// without MPI in this build) the run is a single process, and says so.
  bool mpi = false;
};

struct TrainSummary {
  Progress progress;
  /// This invocation's throughput: environment steps per second of rollout time, gradient
  /// updates per second of update time.
  double env_steps_per_s = 0.0, updates_per_s = 0.0;
  /// Environment steps and updates per second of this invocation's wall time (rollouts,
  /// learning, evaluations and checkpoints together): the throughput that scales with ranks.
  double env_steps_per_wall_s = 0.0, updates_per_wall_s = 0.0;
  double best_eval_spl = -1.0;
  std::filesystem::path model;  ///< out/model.pt
  /// False on the ranks of an MPI job other than 0: they wrote nothing and have no figures.
  bool writes = true;
  std::string traffic;  ///< with MPI: the bytes sent and received (a line), else empty
};

/// Runs (or resumes) a training run. Errors name the file or key at fault.
Result<TrainSummary> run_training(const TrainOptions& options, const Registry& registry);

/// How well a subgoal predictor (`learned_subgoal`'s weights file) estimates the labels of a
/// subgoal training run's samples (its `replay.bin`, e.g. of a run on other layouts): per action,
/// the share that reaches the goal, the mean P_S where it does and where it does not, the Brier
/// score of P_S, and the mean absolute errors of the success cost's excess over the optimistic
/// geodesic (where the goal is reached) and of the explore cost (where not), in metres. As text,
/// one figure per line. Errors name the file.
Result<std::string> subgoal_predictor_report(const std::filesystem::path& model,
                                             const std::filesystem::path& samples);

/// The files of a run directory.
namespace run_files {
inline constexpr const char* checkpoint = "checkpoint.pt";
inline constexpr const char* replay = "replay.bin";  ///< the replay buffer of the checkpoint
inline constexpr const char* model = "model.pt";       ///< latest actor (deployable)
inline constexpr const char* best = "best.pt";         ///< best held-back SPL (deployable)
inline constexpr const char* curves_csv = "curves.csv";
inline constexpr const char* curves_png = "curves.png";
inline constexpr const char* eval_csv = "eval.csv";
inline constexpr const char* config = "config.yaml";
inline constexpr const char* loss_csv = "loss.csv";  ///< training.algorithm subgoal
inline constexpr const char* loss_png = "loss.png";  ///< training.algorithm subgoal
}  // namespace run_files

/// The columns of curves.csv (one row per training episode).
inline constexpr const char* curves_csv_header =
    "episode,seed,map,reward,steps,decisions,success,path_length_m,spl,alpha,updates,wall_s";
/// The columns of eval.csv (one row per held-back evaluation).
inline constexpr const char* eval_csv_header = "episode,updates,episodes,sr,spl,reward,steps";

/// The columns of loss.csv (training.algorithm subgoal; one row per collection step that
/// updated or evaluated): the mean training loss of the step's updates, and the loss on the
/// labelled decisions of the held-back evaluation (empty when none ran).
inline constexpr const char* loss_csv_header = "episode,updates,samples,loss,validation_loss";

/// Mean ± std over runs (seeds) of episode reward and steps, in windows of `window` episodes:
/// reads each run's curves.csv, writes DIR/curves.csv (episode,reward_mean,reward_std,
/// steps_mean,steps_std,success_mean,runs) and DIR/curves.png. With a single run the std is the
/// spread of the episodes within each window.
Result<void> write_curves(const std::vector<std::filesystem::path>& runs,
                          const std::filesystem::path& out, std::int64_t window = 50);

/// The runs (seeds) of one method, and its name in a figure.
struct CurveGroup {
  std::string label;
  std::vector<std::filesystem::path> runs;
};
/// Several methods in one figure (the paper's Fig. 3): each group's mean ± std over its runs as
/// one series of both panels; DIR/curves.csv has the columns above plus `method`.
Result<void> write_curves(const std::vector<CurveGroup>& groups, const std::filesystem::path& out,
                          std::int64_t window = 50);

}  // namespace pegnav::train
