// The planner inputs of the learned policy: the appended columns, their agreement with the
// optimistic planner, and a learned model that reads them.
#include <filesystem>

#include "learned/learned_policy.hpp"
#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"
#include "optimistic/optimistic.hpp"
#include "temp_dir.hpp"
#include "wall_world.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::learned;
using pegnav::policies::test::WallWorld;
namespace fs = std::filesystem;

namespace {
using pegnav::testing::TempDir;

/// Writes a small untrained actor that reads the planner inputs of `level`; returns its file.
std::string planner_model(const fs::path& dir, std::uint64_t seed, std::int64_t level = 1) {
  NetworkConfig c{16, 2};
  c.planner_inputs = level;
  c.features = feature::count + planner_columns(level);
  torch::manual_seed(seed);
  const std::string file = (dir / ("planner_" + std::to_string(seed) + ".pt")).string();
  REQUIRE(save_actor(Actor(c), file).ok());
  return file;
}
}  // namespace

TEST_CASE("planner inputs append the optimistic planner's costs", "[learned][planner]") {
  WallWorld w;
  w.in.features.col(feature::goal_angle).setConstant(0.25f);
  PlannerInputs planner;
  auto out = planner.augment(w.in, w.state);
  REQUIRE(out.ok());
  const FeatureMatrix& f = out->features;
  REQUIRE(f.rows() == 3);
  REQUIRE(f.cols() == feature::count + planner_feature_count);
  CHECK((f.leftCols(feature::count).array() == w.in.features.array()).all());
  CHECK(f.minCoeff() >= -1.0f);
  CHECK(f.maxCoeff() <= 1.0f);
  CHECK(planner.field_computations() >= 1);
  const int to_node = feature::count, to_goal = feature::count + 1, excess = feature::count + 2;
  // The robot node is 0 m from the robot.
  CHECK(f(0, to_node) == Approx(-1.0f));
  // Frontier A (8 m away by road) is nearer the robot than B (sqrt(64 + 72.25) m)...
  CHECK(f(1, to_node) == Approx(2.0 * 8.0 / 160.0 - 1.0).margin(1e-4));
  CHECK(f(1, to_node) < f(2, to_node));
  // ...but behind the wall: its optimistic geodesic to the goal is longer, and B, the optimistic
  // planner's choice, is the one without excess.
  CHECK(f(1, to_goal) > f(2, to_goal));
  CHECK(f(2, excess) == Approx(-1.0f));
  CHECK(f(1, excess) > -1.0f);
  // Every route to the goal ends in the unknown right of the wall: the unknown part of the
  // optimistic path is positive and never more than the whole path.
  const int unknown = feature::count + 3;
  for (int i = 0; i < 3; ++i) {
    CHECK(f(i, unknown) > -1.0f);
    CHECK(f(i, unknown) <= f(i, to_goal) + 1e-4f);
  }
  // The robot's route leaves the known part at the wall's end (15.4, ~17.5) and runs about
  // 12 m through the unknown to the goal (25, 10).
  CHECK((f(0, unknown) + 1.0f) * 80.0f == Approx(12.2).margin(1.5));
  policies::Optimistic opt(policies::Optimistic::Params{});
  const PolicyContext ctx{&w.state, nullptr};
  auto o = opt.select(w.in, ctx);
  REQUIRE(o.ok());
  CHECK(w.in.action_indices[*o] == 2);
}

TEST_CASE("planner inputs: a known route has no unknown part", "[learned][planner]") {
  WallWorld w;
  for (Cell& c : w.belief.cells())
    if (c == Cell::unknown) c = Cell::free;
  PlannerInputs planner;
  auto out = planner.augment(w.in, w.state);
  REQUIRE(out.ok());
  CHECK((out->features.col(feature::count + 3).array() == -1.0f).all());
}

TEST_CASE("planner inputs at level 2 append the layout around each node",
          "[learned][planner]") {
  WallWorld w;
  PlannerInputs one(1), two(2);
  auto a = one.augment(w.in, w.state);
  auto b = two.augment(w.in, w.state);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  const FeatureMatrix& f = b->features;
  REQUIRE(f.cols() == feature::count + planner_feature_count + layout_feature_count);
  CHECK((f.leftCols(a->features.cols()).array() == a->features.array()).all());
  CHECK(f.minCoeff() >= -1.0f);
  CHECK(f.maxCoeff() <= 1.0f);
  const int base = feature::count + planner_feature_count;
  const int u_near = base, o_near = base + 1, u_far = base + 2, o_far = base + 3;
  // The robot (5, 10): known free all around within 2 m; within 6 m the square reaches past
  // the grid's left border (x < 0), which counts as occupied.
  CHECK(f(0, u_near) == -1.0f);
  CHECK(f(0, o_near) == -1.0f);
  CHECK(f(0, u_far) == -1.0f);
  CHECK((f(0, o_far) + 1.0f) / 2.0f == Approx(5.0 / 61.0).margin(1e-4));
  // Frontier A (13, 10): the 21 x 21 cells within 2 m take in one column of the wall.
  CHECK(f(1, u_near) == -1.0f);
  CHECK((f(1, o_near) + 1.0f) / 2.0f == Approx(1.0 / 21.0).margin(1e-4));
  // Frontier B (13, 18.5): past the wall's end, the unknown begins within 2 m; its 6 m square
  // runs 4.5 m past the grid's top (y > 20), so more of it counts as occupied than A's.
  CHECK(f(2, u_near) > -1.0f);
  CHECK(f(2, o_far) > f(1, o_far) + 0.5f);
}

TEST_CASE("planner inputs refuse a state without a belief", "[learned][planner]") {
  WallWorld w;
  w.state.belief = nullptr;
  PlannerInputs planner;
  auto out = planner.augment(w.in, w.state);
  REQUIRE_FALSE(out.ok());
  CHECK(out.error().code == Errc::invalid_input);
  CHECK_THAT(out.error().message, Catch::Contains("belief"));
}

TEST_CASE("network config: the planner columns must be switched on to be read",
          "[learned][planner]") {
  NetworkConfig c;
  c.features = feature::count + planner_feature_count;
  CHECK_FALSE(c.validate().ok());
  c.planner_inputs = 1;
  CHECK(c.validate().ok());
  c.features += 1;
  CHECK_FALSE(c.validate().ok());
  c.planner_inputs = 2;
  c.features = feature::count + planner_feature_count + layout_feature_count;
  CHECK(c.validate().ok());
}

TEST_CASE("a model with planner inputs appends them itself", "[learned][planner]") {
  const TempDir dir("pi");
  policies::LearnedPolicy::Params p;
  p.weights = planner_model(dir.path(), 5);
  policies::LearnedPolicy policy(p);
  CHECK(policy.reads_planner_inputs());
  WallWorld w;
  // The bare graph lacks the columns; select() adds them from the state.
  auto no_state = policy.select(w.in, PolicyContext{});
  REQUIRE_FALSE(no_state.ok());
  auto a = policy.select(w.in, PolicyContext{&w.state, nullptr});
  REQUIRE(a.ok());
  PlannerInputs planner;
  auto full = planner.augment(w.in, w.state);
  REQUIRE(full.ok());
  const auto probs = policy.probabilities(*full);
  CHECK(*a == static_cast<std::size_t>(std::max_element(probs.begin(), probs.end()) -
                                       probs.begin()));
  // A level-2 model appends the layout columns too.
  p.weights = planner_model(dir.path(), 6, 2);
  policies::LearnedPolicy layout(p);
  CHECK(layout.reads_planner_inputs());
  CHECK(layout.select(w.in, PolicyContext{&w.state, nullptr}).ok());
  // A paper-inputs model reads the graph as it comes.
  REQUIRE(save_actor(Actor(NetworkConfig{16, 2}), (dir.path() / "paper.pt").string()).ok());
  p.weights = (dir.path() / "paper.pt").string();
  CHECK_FALSE(policies::LearnedPolicy(p).reads_planner_inputs());
}

TEST_CASE("weights files without the planner_inputs entry still load", "[learned][planner]") {
  // Files written before planner_inputs existed have a 7-entry config record.
  const TempDir dir("pi7");
  const NetworkConfig c{16, 2};
  Actor actor(c);
  torch::serialize::OutputArchive old;
  old.write("format", c10::IValue(std::string(weights_format)));
  old.write("network_config", torch::tensor({c.embedding, c.heads, c.gat_layers, c.encoder_layers,
                                             c.frontier_layers, c.hops, c.features},
                                            torch::kInt64));
  write_module(old, "actor", *actor);
  old.save_to((dir.path() / "old.pt").string());
  auto loaded = load_actor((dir.path() / "old.pt").string());
  REQUIRE(loaded.ok());
  CHECK((*loaded)->config == c);
  CHECK((*loaded)->config.planner_inputs == 0);
}

TEST_CASE("decision_interval keeps the previous waypoint until that many metres are driven",
          "[learned][planner]") {
  const TempDir dir("di");
  policies::LearnedPolicy::Params p;
  p.weights = planner_model(dir.path(), 9);
  WallWorld w;
  const PolicyContext ctx{&w.state, nullptr};
  // The free choice between A and B...
  auto free = policies::LearnedPolicy(p).select(w.in, ctx);
  REQUIRE(free.ok());
  const std::size_t other = 1 - *free;
  // ...and a policy that was made to choose the other one first (the only action then).
  p.decision_interval = 5.0;
  policies::LearnedPolicy policy(p);
  policy.reset(1);
  PolicyInput only = w.in;
  only.action_indices = {w.in.action_indices[other]};
  REQUIRE(policy.select(only, ctx).ok());
  w.state.travelled = 4.0;  // within the interval: kept
  auto kept = policy.select(w.in, ctx);
  REQUIRE(kept.ok());
  CHECK(*kept == other);
  // A robot that has not moved since (it stopped at the waypoint, within the controller's
  // tolerance): the free choice, not the waypoint again at every step.
  auto standing = policy.select(w.in, ctx);
  REQUIRE(standing.ok());
  CHECK(*standing == *free);
  REQUIRE(policy.select(only, ctx).ok());  // the other one once more, at 4 m
  w.state.travelled = 4.5;
  auto moving = policy.select(w.in, ctx);
  REQUIRE(moving.ok());
  CHECK(*moving == other);
  w.state.travelled = 9.5;  // past the interval: the free choice again
  auto again = policy.select(w.in, ctx);
  REQUIRE(again.ok());
  CHECK(*again == *free);
  // reset() forgets the waypoint.
  policy.reset(1);
  REQUIRE(policy.select(only, ctx).ok());
  policy.reset(2);
  auto fresh = policy.select(w.in, ctx);
  REQUIRE(fresh.ok());
  CHECK(*fresh == *free);
}
