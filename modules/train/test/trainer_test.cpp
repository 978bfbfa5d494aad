// pegnav train end to end on generated maps: a short run writes its files, --resume continues
// it, and bad runs are refused with messages naming the cause.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "built_plugins.hpp"
#include "train_run.hpp"
#include "learned/network.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/train/trainer.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::train;
namespace fs = std::filesystem;

using testing::Dir;
using testing::rows;
using testing::write_config;

TEST_CASE("train: a short run writes checkpoints, model, curves, and --resume continues",
          "[train][trainer]") {
  Dir d("run");
  TrainOptions o;
  o.config = write_config(d.path, "");
  o.out = d.path / "run";
  o.episodes = 6;
  o.seed = 3;
  o.progress = false;
  auto r = run_training(o, testing::built_plugins());
  REQUIRE(r.ok());
  CHECK(r->progress.episodes == 6);
  CHECK(r->progress.transitions > 0);
  CHECK(r->progress.updates > 0);
  for (const char* f : {run_files::checkpoint, run_files::model, run_files::best,
                        run_files::curves_csv, run_files::curves_png, run_files::eval_csv,
                        run_files::config})
    CHECK(fs::exists(o.out / f));
  CHECK(rows(o.out / run_files::curves_csv) == 6);
  CHECK(rows(o.out / run_files::eval_csv) == 1);
  {
    std::ifstream in(o.out / run_files::curves_csv);
    std::string header;
    std::getline(in, header);
    CHECK(header == curves_csv_header);
  }
  // The exported model is what the learned plugin reads.
  auto actor = learned::load_actor((o.out / run_files::model).string());
  REQUIRE(actor.ok());
  CHECK((*actor)->config.embedding == 16);

  SECTION("resume continues the same run") {
    CHECK(fs::exists(o.out / run_files::replay));
    TrainOptions again = o;
    again.resume = true;
    again.episodes = 8;
    // Updates wait for as many transitions as the first part collected: only the saved replay
    // buffer has them at once.
    again.overrides = {"training.warmup_transitions=" + std::to_string(r->progress.transitions)};
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE(r2.ok());
    CHECK(r2->progress.episodes == 8);
    CHECK(r2->progress.updates > r->progress.updates);
    CHECK(rows(o.out / run_files::curves_csv) == 8);
    CHECK(rows(o.out / run_files::eval_csv) == 2);
  }
  SECTION("a kill in the middle of a checkpoint leaves the previous one to resume from") {
    // What a kill leaves: the next checkpoint's files half written beside the previous ones
    // (each is written to .tmp and renamed over the old), and a line of curves.csv cut short
    // after the checkpoint (here "1", as a kill leaves the line of an episode 1x: its first
    // column reads as an episode before the checkpoint).
    for (const char* f : {run_files::checkpoint, run_files::replay, run_files::model,
                          run_files::curves_csv, run_files::config})
      std::ofstream(o.out / (std::string(f) + ".tmp"), std::ios::trunc) << "torn";
    std::ofstream(o.out / run_files::curves_csv, std::ios::app) << "1";
    TrainOptions again = o;
    again.resume = true;
    again.episodes = 8;
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE(r2.ok());
    CHECK(r2->progress.episodes == 8);
    CHECK(rows(o.out / run_files::curves_csv) == 8);  // the torn line is gone
    std::ifstream in(o.out / run_files::curves_csv);
    for (std::string line; std::getline(in, line);)
      CHECK(std::count(line.begin(), line.end(), ',') == 11);
    CHECK(learned::load_actor((o.out / run_files::model).string()).ok());
  }
  SECTION("resume with a corrupt replay buffer is refused") {
    std::ofstream(o.out / run_files::replay, std::ios::trunc) << "garbage";
    TrainOptions again = o;
    again.resume = true;
    again.episodes = 8;
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE_FALSE(r2.ok());
    CHECK_THAT(r2.error().message, Catch::Contains("replay.bin") &&
                                       Catch::Contains("not a usable replay buffer"));
  }
  SECTION("a second run into the same folder is refused") {
    auto r2 = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r2.ok());
    CHECK_THAT(r2.error().message, Catch::Contains("already holds a training run"));
  }
  SECTION("resume with other network sizes is refused") {
    TrainOptions again = o;
    again.resume = true;
    again.overrides = {"training.embedding=32"};
    auto r2 = run_training(again, testing::built_plugins());
    REQUIRE_FALSE(r2.ok());
    CHECK_THAT(r2.error().message, Catch::Contains("checkpoint.pt") &&
                                       Catch::Contains("other network sizes"));
  }
  SECTION("mean +- std curves over runs") {
    REQUIRE(write_curves({o.out, o.out}, d.path / "curves", 2).ok());
    CHECK(rows(d.path / "curves" / run_files::curves_csv) == 3);
    CHECK(fs::exists(d.path / "curves" / run_files::curves_png));
    // Several methods in one figure: their rows one after the other, each with its name.
    REQUIRE(write_curves({CurveGroup{"A", {o.out, o.out}}, CurveGroup{"B, seeds", {o.out}}},
                         d.path / "fig3", 2)
                .ok());
    CHECK(rows(d.path / "fig3" / run_files::curves_csv) == 6);
    std::ifstream in(d.path / "fig3" / run_files::curves_csv);
    std::string header, line, last;
    std::getline(in, header);
    CHECK(header == "episode,reward_mean,reward_std,steps_mean,steps_std,success_mean,runs,method");
    std::getline(in, line);
    CHECK(line.substr(line.rfind(',') + 1) == "A");
    while (std::getline(in, line)) last = line;
    CHECK(last.ends_with(",\"B, seeds\""));
    CHECK(fs::exists(d.path / "fig3" / run_files::curves_png));
    CHECK_FALSE(write_curves({CurveGroup{"empty", {}}}, d.path / "x", 2).ok());
  }
}

TEST_CASE("train: planner inputs with geodesic shaping and the teacher", "[train][trainer]") {
  Dir d("shaped");
  TrainOptions o;
  o.config =
      write_config(d.path, "  planner_inputs: 1\n  shaping: geodesic\n  oracle_weight: 1\n");
  o.out = d.path / "run";
  o.episodes = 4;
  o.seed = 5;
  o.progress = false;
  auto r = run_training(o, testing::built_plugins());
  REQUIRE(r.ok());
  CHECK(r->progress.updates > 0);
  auto actor = learned::load_actor((o.out / run_files::model).string());
  REQUIRE(actor.ok());
  CHECK((*actor)->config.planner_inputs == 1);
  CHECK((*actor)->config.features == feature::count + learned::planner_feature_count);
  // curves.csv logs the paper's reward, not the shaped one: r_arrival * success + w * metres.
  std::ifstream in(o.out / run_files::curves_csv);
  std::string line;
  std::getline(in, line);
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    REQUIRE(f.size() == 12);
    const double expected = 10.0 * std::stod(f[6]) - 0.05 * std::stod(f[7]);
    CHECK(std::stod(f[3]) == Approx(expected).margin(2e-3));
    ++n;
  }
  CHECK(n == 4);
  // Every stored transition carries the teacher's costs, one per action, in metres.
  auto replay = ReplayBuffer::load(o.out / run_files::replay, 1000);
  REQUIRE(replay.ok());
  REQUIRE(replay->size() > 0);
  for (const Transition* t : replay->in_order()) {
    REQUIRE(t->oracle_cost.size() == t->state->action_count());
    const float best = *std::min_element(t->oracle_cost.begin(), t->oracle_cost.end());
    CHECK(std::isfinite(best));
    CHECK(best > 0.0f);
  }
}

TEST_CASE("train: bad runs are refused", "[train][trainer]") {
  Dir d("bad");
  TrainOptions o;
  o.out = d.path / "run";
  o.progress = false;
  SECTION("resume without a checkpoint") {
    o.config = write_config(d.path, "");
    o.resume = true;
    auto r = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("no checkpoint.pt"));
  }
  SECTION("unknown training key names file and line") {
    o.config = write_config(d.path, "  bogus: 1\n");
    auto r = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("train.yaml:") && Catch::Contains("bogus"));
  }
  SECTION("embedding not a multiple of heads") {
    o.config = write_config(d.path, "");
    o.overrides = {"training.heads=3"};
    auto r = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("multiple of heads"));
  }
  SECTION("unknown shaping") {
    o.config = write_config(d.path, "  shaping: magic\n");
    auto r = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("shaping") && Catch::Contains("magic"));
  }
  SECTION("holdout larger than the maps folder") {
    fs::create_directories(d.path / "maps");
    std::ofstream(d.path / "maps" / "1.png") << "x";
    o.config = write_config(d.path, "");
    o.maps = d.path / "maps";
    auto r = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("nothing left to train on"));
    o.overrides = {"training.holdout=0"};
    auto r0 = run_training(o, testing::built_plugins());
    REQUIRE_FALSE(r0.ok());
    CHECK_THAT(r0.error().message, Catch::Contains("leaves no validation map"));
  }
}
