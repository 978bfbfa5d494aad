// pegnav train with training.algorithm: subgoal on generated maps: a short run writes its
// files, its samples carry the ground-truth labels, --resume continues it, the model loads in
// the learned_subgoal plugin, and a SAC checkpoint is not resumed as a subgoal run.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "built_plugins.hpp"
#include "train_run.hpp"
#include "learned/subgoal_net.hpp"
#include "pegnav/config/config.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/train/trainer.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::train;
namespace fs = std::filesystem;

using testing::Dir;
using testing::rows;

namespace {

/// The tests' training config with `algorithm`, the predictor reading the planner and layout
/// columns.
fs::path write_config(const fs::path& dir, const std::string& algorithm) {
  return testing::write_config(dir, "  algorithm: " + algorithm + "\n  planner_inputs: 2\n");
}

}  // namespace

TEST_CASE("train subgoal: a short run labels, learns, evaluates, and --resume continues",
          "[train][subgoal]") {
  Dir d("run");
  TrainOptions o;
  o.config = write_config(d.path, "subgoal");
  o.out = d.path / "run";
  o.episodes = 4;
  o.seed = 2;
  o.progress = false;
  auto r = run_training(o, testing::built_plugins());
  REQUIRE(r.ok());
  CHECK(r->progress.episodes == 4);
  CHECK(r->progress.transitions > 0);
  CHECK(r->progress.updates > 0);
  CHECK(r->best_eval_spl > 0.0);
  for (const char* f : {run_files::checkpoint, run_files::model, run_files::best,
                        run_files::curves_csv, run_files::curves_png, run_files::eval_csv,
                        run_files::loss_csv, run_files::loss_png, run_files::replay,
                        run_files::config})
    CHECK(fs::exists(o.out / f));
  CHECK(rows(o.out / run_files::curves_csv) == 4);
  CHECK(rows(o.out / run_files::eval_csv) == 1);
  {
    std::ifstream in(o.out / run_files::loss_csv);
    std::string line;
    std::getline(in, line);
    CHECK(line == loss_csv_header);
    std::string last;
    while (std::getline(in, line)) last = line;
    // The evaluation's row holds both losses, finite and positive.
    const auto comma = last.rfind(',');
    CHECK(std::stod(last.substr(comma + 1)) > 0.0);
  }
  // Samples: every decision of the collector, three labels per action and the optimistic
  // distance; a success cost where the goal is reached through the frontier, +inf where it is
  // not; the true success cost no shorter than the optimistic one but by the labels' and the
  // planner's search radii.
  auto data = ReplayBuffer::load(o.out / run_files::replay, 100000);
  REQUIRE(data.ok());
  CHECK(static_cast<std::int64_t>(data->size()) == r->progress.transitions);
  std::size_t reaching = 0, labels = 0;
  for (const Transition* t : data->in_order()) {
    REQUIRE(t->oracle_cost.size() == 4 * t->state->action_count());
    for (std::size_t i = 0; i < t->state->action_count(); ++i) {
      const float* v = &t->oracle_cost[4 * i];
      const bool reaches = v[0] > 0.5f;
      CHECK(std::isfinite(v[1]) == reaches);
      CHECK(v[2] >= 0.0f);
      if (reaches && std::isfinite(v[3])) CHECK(v[1] > v[3] - 2.0f);
      reaching += reaches;
      ++labels;
    }
    // The predictor reads the planner and layout columns (planner_inputs: 2).
    CHECK(t->state->features.cols() == feature::count + learned::planner_columns(2));
  }
  CHECK(reaching > 0);
  CHECK(reaching < labels);
  // The model is a predictor file the learned_subgoal plugin runs.
  auto net = learned::load_subgoal_net((o.out / run_files::model).string());
  REQUIRE(net.ok());
  CHECK((*net)->config.planner_inputs == 2);
  {
    auto cfg = parse_navigator_config(
        "navigator:\n  fidelity: waypoint\n"
        "  map_source: {plugin: dungeon_generator, difficulty: easy}\n"
        "  graph_extractor: {plugin: path_extended}\n"
        "  motion_controller: {plugin: waypoint}\n"
        "  frontier_policy: {plugin: learned_subgoal, weights: '" +
            (o.out / run_files::model).string() + "'}\n",
        "subgoal.yaml");
    REQUIRE(cfg.ok());
    auto p = compose(*cfg, testing::built_plugins());
    REQUIRE(p.ok());
    auto s = p->map_source->load(EpisodeRequest{});
    REQUIRE(s.ok());
    const auto e = run_episode(*p, *s, 1);
    CHECK(e.status != EpisodeStatus::error);
    CHECK(e.decisions > 0);
  }

  SECTION("the predictor's report on the samples") {
    auto report = subgoal_predictor_report(o.out / run_files::model, o.out / run_files::replay);
    REQUIRE(report.ok());
    CHECK_THAT(*report, Catch::Contains("reaching share: 0.") &&
                            Catch::Contains("Brier score of P_S: 0.") &&
                            Catch::Contains("excess MAE (m): "));
    auto swapped = subgoal_predictor_report(o.out / run_files::replay, o.out / run_files::replay);
    REQUIRE_FALSE(swapped.ok());
    CHECK_THAT(swapped.error().message, Catch::Contains("replay.bin"));
    auto checkpoint =
        subgoal_predictor_report(o.out / run_files::model, o.out / run_files::checkpoint);
    REQUIRE_FALSE(checkpoint.ok());
    CHECK_THAT(checkpoint.error().message, Catch::Contains("checkpoint.pt"));
  }
  SECTION("resume continues with the saved samples") {
    TrainOptions again = o;
    again.resume = true;
    again.episodes = 6;
    again.overrides = {"training.warmup_transitions=" + std::to_string(r->progress.transitions)};
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE(r2.ok());
    CHECK(r2->progress.episodes == 6);
    CHECK(r2->progress.updates > r->progress.updates);
    CHECK(rows(o.out / run_files::curves_csv) == 6);
  }
  SECTION("samples without four values per action are refused on resume") {
    // A SAC run's replay: one teacher cost per action, or none.
    auto b = ReplayBuffer::load(o.out / run_files::replay, 100000);
    REQUIRE(b.ok());
    ReplayBuffer other(16);
    Transition t = *b->in_order().front();
    t.oracle_cost.clear();
    other.push(t);
    REQUIRE(other.save(o.out / run_files::replay).ok());
    TrainOptions again = o;
    again.resume = true;
    again.episodes = 6;
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE_FALSE(r2.ok());
    CHECK_THAT(r2.error().message, Catch::Contains("replay.bin") &&
                                       Catch::Contains("four values per action"));
  }
}

TEST_CASE("train subgoal: a SAC run is not resumed as a subgoal run", "[train][subgoal]") {
  Dir d("mixed");
  TrainOptions o;
  o.config = write_config(d.path, "sac");
  o.out = d.path / "run";
  o.episodes = 2;
  o.progress = false;
  REQUIRE(run_training(o, testing::built_plugins()).ok());
  TrainOptions again = o;
  again.config = write_config(d.path, "subgoal");
  again.resume = true;
  again.episodes = 4;
  auto r = run_training(again, testing::built_plugins());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("checkpoint.pt") &&
                                    Catch::Contains("not the checkpoint of a subgoal"));
  // And the other way round: SAC refuses the subgoal run's checkpoint.
  Dir e("mixed2");
  o.config = write_config(e.path, "subgoal");
  o.out = e.path / "run";
  REQUIRE(run_training(o, testing::built_plugins()).ok());
  again.config = write_config(e.path, "sac");
  again.out = o.out;
  auto r2 = run_training(again, testing::built_plugins());
  REQUIRE_FALSE(r2.ok());
  CHECK_THAT(r2.error().message, Catch::Contains("not a pegnav training checkpoint"));
}

TEST_CASE("learned_subgoal with a predictor of sure success and no excess drives as optimistic",
          "[train][subgoal]") {
  // The success cost is predicted above the optimistic geodesic: P_S = 1 and no excess make the
  // expected cost of an ordering D(robot, f1) + o(f1), the optimistic planner's choice.
  Dir d("optlike");
  learned::NetworkConfig c;
  c.embedding = 16;
  c.heads = 2;
  c.planner_inputs = 2;
  c.features = feature::count + learned::planner_columns(2);
  learned::SubgoalNet net(c);
  {
    torch::NoGradGuard ng;
    net->out->weight.zero_();
    net->out->bias.copy_(torch::tensor({20.0f, -20.0f, 0.0f}));
  }
  const auto file = d.path / "optlike.pt";
  REQUIRE(learned::save_subgoal_net(net, file.string()).ok());
  const std::string nav =
      "navigator:\n  fidelity: waypoint\n"
      "  map_source: {plugin: dungeon_generator, difficulty: medium}\n"
      "  graph_extractor: {plugin: path_extended}\n"
      "  motion_controller: {plugin: waypoint}\n";
  auto sub = parse_navigator_config(
      nav + "  frontier_policy: {plugin: learned_subgoal, weights: '" + file.string() + "'}\n",
      "subgoal.yaml");
  auto opt = parse_navigator_config(nav + "  frontier_policy: {plugin: optimistic}\n", "opt.yaml");
  REQUIRE(sub.ok());
  REQUIRE(opt.ok());
  auto ps = compose(*sub, testing::built_plugins());
  auto po = compose(*opt, testing::built_plugins());
  REQUIRE(ps.ok());
  REQUIRE(po.ok());
  for (std::uint64_t seed : {1, 2, 3}) {
    EpisodeRequest req;
    req.seed = seed;
    auto s = ps->map_source->load(req);
    REQUIRE(s.ok());
    const auto a = run_episode(*ps, *s, seed);
    const auto b = run_episode(*po, *s, seed);
    CHECK(a.status == b.status);
    CHECK(a.decisions == b.decisions);
    CHECK(a.path_length_m == b.path_length_m);
  }
}
