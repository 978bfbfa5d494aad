// Discrete SAC on tiny MDPs with known optimal actions: a contextual bandit (the rewarded
// frontier is the one with the smallest goal-distance feature, wherever it sits in the action
// list) and a two-step chain where only bootstrapping through the critics finds the optimum.
#include <random>

#include "pegnav/core/random.hpp"
#include "pegnav/train/replay.hpp"
#include "pegnav/train/sac.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::train;

namespace {

learned::NetworkConfig tiny() {
  learned::NetworkConfig c;
  c.embedding = 16;
  c.heads = 2;
  c.gat_layers = 1;
  c.encoder_layers = 1;
  c.frontier_layers = 1;
  c.hops = 2;
  return c;
}

/// Robot node 0 plus one frontier per value in `d`, each an edge from the robot.
std::shared_ptr<PolicyInput> star(const std::vector<float>& d, float marker = 0.0f) {
  auto in = std::make_shared<PolicyInput>();
  const int n = static_cast<int>(d.size()) + 1;
  in->features = FeatureMatrix::Zero(n, feature::count);
  in->features(0, feature::category) = 1.0f;
  in->features(0, feature::goal_distance) = marker;
  for (int i = 1; i < n; ++i) {
    in->features(i, feature::goal_distance) = d[static_cast<std::size_t>(i - 1)];
    in->features(i, feature::category) = -1.0f / 3.0f;
    in->edges.push_back({0, i});
    in->action_indices.push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    in->positions.push_back({static_cast<double>(i), 0.0});
    in->vertices.push_back(no_vertex);
  }
  in->robot_index = 0;
  return in;
}

std::size_t argmax(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

}  // namespace

TEST_CASE("SAC learns a contextual bandit over frontier features", "[train][sac]") {
  SacParams p;
  p.lr_actor = p.lr_critic = 3e-3;
  p.initial_alpha = 0.02;
  SacAgent agent(tiny(), p, 1);
  std::mt19937_64 rng(2);
  auto u = [&] { return static_cast<float>(uniform_real(rng, -1.0, 1.0)); };
  ReplayBuffer replay(4096);
  auto sample_state = [&] { return star({u(), u(), u()}); };
  auto best_of = [](const PolicyInput& s) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < 3; ++i)
      if (s.features(s.action_indices[i], 0) < s.features(s.action_indices[b], 0)) b = i;
    return b;
  };
  for (int i = 0; i < 600; ++i) {
    auto s = sample_state();
    const std::size_t a = static_cast<std::size_t>(i % 3);
    replay.push({s, a, a == best_of(*s) ? 1.0 : 0.0, nullptr, true, {}});
  }
  for (int k = 0; k < 400; ++k) agent.update(replay.sample(32, rng));
  int right = 0;
  for (int k = 0; k < 100; ++k) {
    const auto s = sample_state();
    right += argmax(agent.probabilities(*s)) == best_of(*s) ? 1 : 0;
  }
  INFO("greedy accuracy " << right << "/100");
  CHECK(right >= 85);
  // The critics agree: the best action's Q is near 1, the others near 0.
  const auto s = star({0.5f, -0.9f, 0.3f});
  const auto q = agent.q_values(*s);
  CHECK(argmax(q) == 1);
  CHECK(q[1] > 0.6);
  CHECK(q[0] < 0.4);
}

TEST_CASE("SAC bootstraps through the critics on a two-step chain", "[train][sac]") {
  // State A: action "go" (feature +0.5) gives 0 and leads to B; "stop" (feature -0.5) gives
  // 0.5 and ends. B: one action, reward 1, ends. With gamma 0.9, Q(A, go) = 0.9 > 0.5.
  SacParams p;
  p.gamma = 0.9;
  p.tau = 0.05;
  p.lr_actor = p.lr_critic = 3e-3;
  p.initial_alpha = 0.02;
  SacAgent agent(tiny(), p, 3);
  std::mt19937_64 rng(4);
  ReplayBuffer replay(4096);
  const auto b = star({0.0f}, 0.8f);
  for (int i = 0; i < 400; ++i) {
    const bool flip = i % 2 == 0;  // the order of the actions in A varies
    auto a = flip ? star({0.5f, -0.5f}, -0.8f) : star({-0.5f, 0.5f}, -0.8f);
    const std::size_t go = flip ? 0 : 1;
    const std::size_t act = static_cast<std::size_t>(i / 2 % 2);
    if (act == go)
      replay.push({a, act, 0.0, b, false, {}});
    else
      replay.push({a, act, 0.5, nullptr, true, {}});
    replay.push({b, 0, 1.0, nullptr, true, {}});
  }
  for (int k = 0; k < 600; ++k) agent.update(replay.sample(32, rng));
  const auto a1 = star({0.5f, -0.5f}, -0.8f), a2 = star({-0.5f, 0.5f}, -0.8f);
  CHECK(argmax(agent.probabilities(*a1)) == 0);
  CHECK(argmax(agent.probabilities(*a2)) == 1);
  const auto q = agent.q_values(*a1);
  CHECK(q[0] == Approx(0.9).margin(0.15));
  CHECK(q[1] == Approx(0.5).margin(0.15));
}

TEST_CASE("SAC with a teacher learns the teacher's choice where rewards do not tell",
          "[train][sac]") {
  // Every reward is 0; the teacher's cost of a frontier is +10 m, or -10 m, times its
  // goal-distance feature. The same agent (same seed) learns to pick the smallest feature
  // from the first teacher and the largest from the second, with either form of the loss:
  // the choice comes from the teacher.
  std::mt19937_64 rng(5);
  auto u = [&] { return static_cast<float>(uniform_real(rng, -1.0, 1.0)); };
  auto sample_state = [&] { return star({u(), u(), u()}); };
  auto cheapest = [](const PolicyInput& s, float sign) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < 3; ++i)
      if (sign * s.features(s.action_indices[i], 0) < sign * s.features(s.action_indices[b], 0))
        b = i;
    return b;
  };
  auto accuracy = [&](float sign, SacParams::OracleTarget target) {
    SacParams p;
    p.oracle_target = target;
    p.lr_actor = p.lr_critic = 3e-3;
    p.initial_alpha = 0.02;
    p.oracle_weight = 1.0;
    p.oracle_temperature = 1.0;
    SacAgent agent(tiny(), p, 6);
    ReplayBuffer replay(4096);
    for (int i = 0; i < 600; ++i) {
      Transition t{sample_state(), static_cast<std::size_t>(i % 3), 0.0, nullptr, true, {}};
      for (const auto node : t.state->action_indices)
        t.oracle_cost.push_back(sign * 10.0f * t.state->features(node, 0));
      replay.push(std::move(t));
    }
    UpdateStats st;
    for (int k = 0; k < 300; ++k) st = agent.update(replay.sample(32, rng));
    CHECK(st.oracle_loss > 0.0);
    int right = 0;
    for (int k = 0; k < 100; ++k) {
      const auto s = sample_state();
      right += argmax(agent.probabilities(*s)) == cheapest(*s, sign) ? 1 : 0;
    }
    return right;
  };
  for (const auto target : {SacParams::OracleTarget::choice, SacParams::OracleTarget::cost}) {
    const int low = accuracy(1.0f, target), high = accuracy(-1.0f, target);
    INFO((target == SacParams::OracleTarget::cost ? "cost" : "choice")
         << ": greedy accuracy, smallest feature " << low << "/100, largest " << high << "/100");
    CHECK(low >= 85);
    CHECK(high >= 85);
  }
}

TEST_CASE("actor weights move between agents bit for bit, and only between equal networks",
          "[train][sac]") {
  SacAgent a(tiny(), SacParams{}, 1), b(tiny(), SacParams{}, 2);
  const auto state = star({3.0f, 1.0f, 2.0f});
  REQUIRE(a.probabilities(*state) != b.probabilities(*state));
  REQUIRE(b.set_actor_weights(a.actor_weights()).ok());
  CHECK(a.probabilities(*state) == b.probabilities(*state));
  CHECK(a.actor_weights() == b.actor_weights());

  auto wide = tiny();
  wide.embedding = 32;
  SacAgent c(wide, SacParams{}, 1);
  auto r = c.set_actor_weights(a.actor_weights());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("other network sizes"));
  const auto w = a.actor_weights();
  CHECK_FALSE(b.set_actor_weights(w.substr(0, w.size() - 4)).ok());
  CHECK_FALSE(b.set_actor_weights(w + "more").ok());
  CHECK_FALSE(b.set_actor_weights({}).ok());
}

TEST_CASE("replay buffer overwrites the oldest transitions", "[train][replay]") {
  ReplayBuffer r(3);
  for (int i = 0; i < 5; ++i)
    r.push({nullptr, static_cast<std::size_t>(i), 0.0, nullptr, true, {}});
  CHECK(r.size() == 3);
  std::mt19937_64 rng(0);
  std::set<std::size_t> seen;
  for (const auto* t : r.sample(100, rng)) seen.insert(t->action);
  CHECK(seen == std::set<std::size_t>{2, 3, 4});
}
