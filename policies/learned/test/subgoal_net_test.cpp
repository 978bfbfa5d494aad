// The subgoal predictor: outputs on the action nodes only, estimates in range, the loss on hand
// values, one gradient step towards the labels, weights files and their refusals.
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>

#include "learned/subgoal_net.hpp"
#include "random_graphs.hpp"
#include "small_network.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::learned;
namespace fs = std::filesystem;

using test::small_config;

TEST_CASE("the subgoal predictor estimates every action node and learns its labels",
          "[learned][subgoal]") {
  torch::manual_seed(3);
  SubgoalNet net(small_config());
  const PolicyInput a = test::random_graph(6, 3, 21), b = test::random_graph(9, 2, 22);
  const PolicyInput* graphs[] = {&a, &b};
  const auto batch = make_batch(graphs, net->config);
  const auto y = net->forward(batch);
  REQUIRE(y.sizes() == torch::IntArrayRef({2, 11, 3}));
  CHECK(y[0][0].abs().sum().item<float>() == 0.0f);  // the robot node: no estimate
  const auto e = subgoal_estimates(net, a);
  REQUIRE(e.size() == 3);
  for (const auto& x : e) {
    CHECK(x.p_success > 0.0);
    CHECK(x.p_success < 1.0);
    CHECK(x.success_cost >= 0.0);
    CHECK(x.explore_cost >= 0.0);
  }
  // Labels: graph a's first action reaches the goal at 50 m, the others cost 30 and 0 m to
  // explore; graph b's two reach it.
  using L = subgoal::FrontierLabel;
  const std::vector<std::vector<L>> labels{{{true, 50.0, 0.0}, {false, 0.0, 30.0}, {false, 0.0, 0.0}},
                                           {{true, 10.0, 0.0}, {true, 200.0, 0.0}}};
  const auto t = subgoal_targets(batch, labels);
  CHECK(t.reaches[0][6].item<float>() == 1.0f);
  CHECK(t.success[0][6].item<float>() == Approx(std::log1p(0.5)));
  CHECK(t.explore[0][7].item<float>() == Approx(std::log1p(0.3)));
  CHECK(t.success[0][7].item<float>() == 0.0f);
  // With optimistic distances the success target is the excess over them (none below 0).
  const std::vector<std::vector<double>> optimistic{{30.0, 5.0, 5.0}, {20.0, 150.0}};
  const auto above = subgoal_targets(batch, labels, optimistic);
  CHECK(above.success[0][6].item<float>() == Approx(std::log1p(0.2)));
  CHECK(above.success[1][9].item<float>() == 0.0f);  // 10 m true, 20 m optimistic: excess 0
  CHECK(above.success[1][10].item<float>() == Approx(std::log1p(0.5)));
  CHECK_THROWS_WITH(subgoal_targets(batch, labels, {{30.0, 5.0, 5.0}, {20.0}}),
                    Catch::Contains("another number of optimistic distances"));
  // The loss by hand on a zero output: BCE(0) = log 2 on each of the 5 actions, plus the
  // targets' absolute values where they apply.
  const auto zero = torch::zeros({2, 11, 3});
  const double by_hand = (5 * std::log(2.0) + std::log1p(0.5) + std::log1p(0.3) +
                          std::log1p(0.1) + std::log1p(2.0)) / 5.0;
  CHECK(subgoal_loss(zero, batch, t).item<float>() == Approx(by_hand).epsilon(1e-5));
  // Training on the labels lowers the loss and moves P_S the right way.
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(0.01));
  const double before = subgoal_loss(net->forward(batch), batch, t).item<double>();
  for (int k = 0; k < 200; ++k) {
    opt.zero_grad();
    subgoal_loss(net->forward(batch), batch, t).backward();
    opt.step();
  }
  const double after = subgoal_loss(net->forward(batch), batch, t).item<double>();
  CHECK(after < 0.5 * before);
  net->eval();
  const auto trained = subgoal_estimates(net, a);
  CHECK(trained[0].p_success > 0.8);
  CHECK(trained[1].p_success < 0.2);
  CHECK(trained[0].success_cost == Approx(50.0).margin(15.0));
  CHECK(trained[1].explore_cost == Approx(30.0).margin(10.0));
  // A label list of the wrong length is refused by name.
  CHECK_THROWS_WITH(subgoal_targets(batch, {labels[0], {labels[1][0]}}),
                    Catch::Contains("graph 1 has 2 actions and 1 labels"));
}

TEST_CASE("subgoal predictor files round-trip and refuse what they are not",
          "[learned][subgoal][weights]") {
  const auto dir = test::temp_dir("subgoal");
  torch::manual_seed(4);
  SubgoalNet net(small_config());
  net->eval();
  REQUIRE(save_subgoal_net(net, (dir / "p.pt").string()).ok());
  auto back = load_subgoal_net((dir / "p.pt").string());
  REQUIRE(back.ok());
  const PolicyInput a = test::random_graph(5, 2, 9);
  const auto x = subgoal_estimates(net, a), y = subgoal_estimates(*back, a);
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(x[i].p_success == y[i].p_success);
  // An actor's weights file is not a predictor.
  Actor actor(small_config());
  REQUIRE(save_actor(actor, (dir / "actor.pt").string()).ok());
  auto wrong = load_subgoal_net((dir / "actor.pt").string());
  REQUIRE_FALSE(wrong.ok());
  CHECK_THAT(wrong.error().message, Catch::Contains("not a subgoal predictor file"));
  { std::ofstream(dir / "junk.pt") << "junk"; }
  auto junk = load_subgoal_net((dir / "junk.pt").string());
  REQUIRE_FALSE(junk.ok());
  CHECK_THAT(junk.error().message, Catch::Contains("junk.pt"));
  CHECK_FALSE(load_subgoal_net((dir / "missing.pt").string()).ok());
  fs::remove_all(dir);
}

namespace {

/// A predictor whose estimates are the same for every frontier: P = sigmoid(logit), and both
/// costs 100 (e^0.1 - 1) m = 10.5 m.
SubgoalNet constant_predictor(float logit) {
  SubgoalNet net(small_config());
  torch::NoGradGuard ng;
  net->out->weight.zero_();
  net->out->bias.copy_(torch::tensor({logit, 0.1f, 0.1f}));
  net->eval();
  return net;
}

}  // namespace

TEST_CASE("the subgoal decision travels on the roadmap and orders the frontiers",
          "[learned][subgoal]") {
  // Robot at the origin; frontier A 3 m away in a straight line but 23 m on the roadmap (round
  // a wall), frontier B 8 m away on a direct edge.
  Roadmap g;
  const auto r = add_node(g, {0, 0}), up = add_node(g, {0, 10}), over = add_node(g, {3, 10});
  const auto a = add_node(g, {3, 0}, NodeCategory::frontier);
  const auto b = add_node(g, {8, 0}, NodeCategory::frontier);
  connect(g, r, up);
  connect(g, up, over);
  connect(g, over, a);
  connect(g, r, b);
  PolicyInput in;
  in.features = FeatureMatrix::Zero(3, feature::count);
  in.positions = {{0, 0}, {3, 0}, {8, 0}};
  in.vertices = {r, a, b};
  in.edges = {{0, 1}, {0, 2}};
  in.robot_index = 0;
  in.action_indices = {1, 2};
  NavState state;
  state.roadmap = &g;
  state.robot_vertex = r;
  state.robot = Pose2{0, 0, 0};
  for (const float logit : {10.0f, -10.0f}) {
    // Sure success (cost D + R_S) or sure failure (D(r, f1) + R_E + D(f1, f2) + R_E, where
    // D(B, A) = 31 m): B first either way, since B is nearer on the roadmap.
    auto net = constant_predictor(logit);
    auto d = subgoal_decide(net, in, state, nullptr);
    REQUIRE(d.ok());
    CHECK(d->action == 1);
    REQUIRE(d->estimates.size() == 2);
    const double cost = 100.0 * std::expm1(0.1);
    CHECK(d->estimates[0].success_cost == Approx(cost).epsilon(1e-4));
    // The success cost is predicted above the optimistic geodesic when one is given.
    const double base[] = {40.0, std::numeric_limits<double>::infinity()};
    const auto above = subgoal_estimates(net, in, base);
    CHECK(above[0].success_cost == Approx(40.0 + cost).epsilon(1e-4));
    CHECK(above[1].success_cost == Approx(cost).epsilon(1e-4));  // no finite base: 0
    if (logit > 0) CHECK(d->cost == Approx(8.0 + cost).epsilon(1e-3));
    else CHECK(d->cost == Approx(8.0 + cost + 31.0 + cost).epsilon(1e-3));
    // The ablation switches: sure success prices every frontier at D + R_S; no excess puts the
    // success cost at the optimistic geodesic (0 here: no planner columns).
    auto sure = subgoal_decide(net, in, state, nullptr, 8, SubgoalEstimates::sure_success);
    REQUIRE(sure.ok());
    CHECK(sure->cost == Approx(8.0 + cost).epsilon(1e-3));
    CHECK(sure->estimates[1].p_success == 1.0);
    auto flat = subgoal_decide(net, in, state, nullptr, 8, SubgoalEstimates::no_excess);
    REQUIRE(flat.ok());
    CHECK(flat->estimates[0].success_cost == 0.0);
    CHECK(flat->estimates[0].explore_cost == Approx(cost).epsilon(1e-4));
    // One frontier in the search: the one of lowest one-step cost, B.
    auto one = subgoal_decide(net, in, state, nullptr, 1);
    REQUIRE(one.ok());
    CHECK(one->action == 1);
  }
  SECTION("off the roadmap, straight distances: A is nearer") {
    state.robot_vertex = no_vertex;
    auto net = constant_predictor(10.0f);
    auto d = subgoal_decide(net, in, state, nullptr);
    REQUIRE(d.ok());
    CHECK(d->action == 0);
  }
  SECTION("refusals") {
    auto net = constant_predictor(0.0f);
    NavState none = state;
    none.roadmap = nullptr;
    auto d = subgoal_decide(net, in, none, nullptr);
    REQUIRE_FALSE(d.ok());
    CHECK_THAT(d.error().message, Catch::Contains("no roadmap"));
    PlannerInputs planner(1);
    auto p = subgoal_decide(net, in, state, &planner);  // no belief for the planner columns
    REQUIRE_FALSE(p.ok());
  }
}
