// The graph network: shapes and masks, padding invariance, gradients against finite
// differences, and weights files (round trip and every refusal).
#include <cmath>
#include <filesystem>
#include <fstream>

#include "random_graphs.hpp"
#include "small_network.hpp"
#include "learned/network.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::learned;
namespace fs = std::filesystem;

using test::small_config;
using test::temp_dir;

TEST_CASE("make_batch pads graphs and builds k-hop masks", "[learned][network]") {
  const PolicyInput a = test::random_graph(4, 2, 1), b = test::random_graph(7, 3, 2);
  const PolicyInput* graphs[] = {&a, &b};
  const auto batch = make_batch(graphs, 2, feature::count);
  CHECK(batch.x.sizes() == torch::IntArrayRef({2, 10, 3}));
  CHECK(batch.node_mask[0].sum().item<int>() == 6);
  CHECK(batch.action_mask[1].sum().item<int>() == 3);
  // Path 0-1-2-3 in graph a: node 0 reaches 1 and 2 within 2 hops, not 3.
  CHECK(batch.reach[0][0][1].item<bool>());
  CHECK(batch.reach[0][0][2].item<bool>());
  CHECK_FALSE(batch.reach[0][0][3].item<bool>());
  CHECK_FALSE(batch.adjacency[0][0][2].item<bool>());
  CHECK(batch.adjacency[0][2][2].item<bool>());
  PolicyInput bad = a;
  bad.action_indices.clear();
  const PolicyInput* bads[] = {&a, &bad};
  CHECK_THROWS_WITH(make_batch(bads, 2, 3), Catch::Contains("policy graph 1 has no action"));
}

TEST_CASE("attention over pairs computes what the masks do, values and gradients",
          "[learned][network]") {
  torch::manual_seed(3);
  NetworkConfig c = small_config();
  c.gat_layers = 2;
  Actor actor(c);
  Critic critic(c);
  const PolicyInput a = test::random_graph(6, 3, 5), b = test::random_graph(40, 12, 6),
                    d = test::random_graph(17, 5, 7);
  const PolicyInput* graphs[] = {&a, &b, &d};
  const auto dense = make_batch(graphs, c.hops, feature::count, 0, 0, {}, 1 << 30);
  const auto sparse = make_batch(graphs, c.hops, feature::count, 0, 0, {}, 0);
  REQUIRE(dense.adjacency.defined());
  REQUIRE_FALSE(dense.adjacency_pairs.defined());
  REQUIRE(sparse.adjacency_pairs.defined());
  REQUIRE_FALSE(sparse.reach.defined());
  // Each pattern's pairs are the true entries of its mask.
  CHECK(sparse.adjacency_pairs.query.size(0) == dense.adjacency.sum().item<std::int64_t>());
  CHECK(sparse.reach_pairs.query.size(0) == dense.reach.sum().item<std::int64_t>());
  const auto N = dense.x.size(1);
  CHECK(dense.reach.flatten(0, 1)
            .index({sparse.reach_pairs.query, sparse.reach_pairs.key.remainder(N)})
            .all()
            .item<bool>());
  const auto frontier = dense.action_mask.unsqueeze(1).logical_or(
      torch::eye(N, torch::kBool).unsqueeze(0));
  CHECK(sparse.frontier_pairs.query.size(0) ==
        frontier.expand({3, N, N}).sum().item<std::int64_t>());

  const auto ld = actor(dense), ls = actor(sparse);
  const auto on = dense.action_mask;
  CHECK(torch::allclose(ld.masked_select(on), ls.masked_select(on), 1e-5, 1e-5));
  CHECK(torch::equal(ld.isinf(), ls.isinf()));
  const auto qd = critic(dense), qs = critic(sparse);
  CHECK(torch::allclose(qd, qs, 1e-5, 1e-5));
  // The same gradients for every parameter.
  auto grads = [&](const GraphBatch& batch) {
    actor->zero_grad();
    (masked_log_softmax(actor(batch), batch.action_mask) * batch.action_mask).sum().backward();
    std::vector<torch::Tensor> out;
    for (const auto& p : actor->parameters())
      out.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
    return out;
  };
  const auto gd = grads(dense), gs = grads(sparse);
  REQUIRE(gd.size() == gs.size());
  for (std::size_t i = 0; i < gd.size(); ++i) CHECK(torch::allclose(gd[i], gs[i], 1e-4, 1e-5));
  // The default: a decision's one graph stays dense, a batch of big graphs goes sparse.
  CHECK(make_batch(graphs, c.hops, feature::count).adjacency.defined());
  std::vector<PolicyInput> many(40, test::random_graph(400, 20, 8));
  std::vector<const PolicyInput*> big;
  for (const auto& g : many) big.push_back(&g);
  CHECK(make_batch(big, c.hops, feature::count).adjacency_pairs.defined());
}

TEST_CASE("actor and critic give one value per action node, independent of padding",
          "[learned][network]") {
  torch::manual_seed(0);
  Actor actor(small_config());
  Critic critic(small_config());
  const PolicyInput a = test::random_graph(5, 3, 3), big = test::random_graph(30, 9, 4);
  const PolicyInput* alone[] = {&a};
  const PolicyInput* padded[] = {&a, &big};
  torch::NoGradGuard ng;
  const auto la = actor(make_batch(alone, 7, 3))[0];
  const auto lp = actor(make_batch(padded, 7, 3))[0];
  const auto qa = critic(make_batch(alone, 7, 3))[0];
  const auto qp = critic(make_batch(padded, 7, 3))[0];
  for (int i = 0; i < 8; ++i) {
    const bool action = i >= 5;
    CHECK(std::isfinite(la[i].item<float>()) == action);
    if (action) {
      CHECK(la[i].item<float>() == Approx(lp[i].item<float>()).margin(1e-4));
      CHECK(qa[i].item<float>() == Approx(qp[i].item<float>()).margin(1e-4));
    } else {
      CHECK(qa[i].item<float>() == 0.0f);
    }
  }
  const auto logp = masked_log_softmax(lp.unsqueeze(0), make_batch(padded, 7, 3).action_mask[0]
                                                            .unsqueeze(0));
  CHECK(logp.exp().masked_select(make_batch(padded, 7, 3).action_mask[0].unsqueeze(0))
            .sum()
            .item<float>() == Approx(1.0).margin(1e-5));
  CHECK(std::isfinite(logp.sum().item<float>()));
}

TEST_CASE("the PointNet trunk (Ours-PointNet) reads the whole graph without its edges",
          "[learned][network]") {
  auto c = small_config();
  c.pointnet = 1;
  REQUIRE_FALSE(c.validate().ok());  // still has attention layers
  CHECK_THAT(c.validate().error().message, Catch::Contains("gat_layers and encoder_layers"));
  c.gat_layers = 0;
  c.encoder_layers = 0;
  REQUIRE(c.validate().ok());
  torch::manual_seed(5);
  Actor actor(c);
  PolicyInput a = test::random_graph(6, 3, 8);
  const PolicyInput big = test::random_graph(25, 7, 9);
  const PolicyInput* alone[] = {&a};
  const PolicyInput* padded[] = {&a, &big};
  torch::NoGradGuard ng;
  const auto la = actor(make_batch(alone, 7, 3))[0];
  const auto lp = actor(make_batch(padded, 7, 3))[0];
  for (const auto i : a.action_indices)  // padding changes nothing (the max skips it)
    CHECK(la[i].item<float>() == Approx(lp[i].item<float>()).margin(1e-4));
  // Edges are not read; a path node's features are (through the graph-level feature).
  PolicyInput no_edges = a;
  no_edges.edges.clear();
  const PolicyInput* ne[] = {&no_edges};
  const auto ln = actor(make_batch(ne, 7, 3))[0];
  PolicyInput moved = a;
  moved.features(1, feature::goal_distance) += 5.0f;
  const PolicyInput* mv[] = {&moved};
  const auto lm = actor(make_batch(mv, 7, 3))[0];
  bool changed = false;
  for (const auto i : a.action_indices) {
    CHECK(la[i].item<float>() == Approx(ln[i].item<float>()).margin(1e-5));
    changed = changed || std::abs(la[i].item<float>() - lm[i].item<float>()) > 1e-4;
  }
  CHECK(changed);
  // Its weights file rebuilds it.
  const auto dir = temp_dir("pointnet");
  REQUIRE(save_actor(actor, (dir / "p.pt").string()).ok());
  auto loaded = load_actor((dir / "p.pt").string());
  REQUIRE(loaded.ok());
  CHECK((*loaded)->config == c);
  const auto lb = (*loaded)(make_batch(alone, 7, 3))[0];
  for (const auto i : a.action_indices) CHECK(la[i].item<float>() == lb[i].item<float>());
  fs::remove_all(dir);
}

TEST_CASE("the Graph Pooling network maps the pooled graph to the eight direction slots",
          "[learned][network]") {
  auto c = small_config();
  c.graph_pooling = 1;
  REQUIRE_FALSE(c.validate().ok());  // still has attention layers
  CHECK_THAT(c.validate().error().message, Catch::Contains("frontier_layers"));
  c.gat_layers = c.encoder_layers = c.frontier_layers = 0;
  REQUIRE(c.validate().ok());
  torch::manual_seed(6);
  Actor actor(c);
  Critic critic(c);
  // random_graph's actions are its last nodes: eight of them, the slots.
  PolicyInput a = test::random_graph(7, direction_count, 3);
  const PolicyInput big = test::random_graph(30, direction_count, 4);
  const PolicyInput* alone[] = {&a};
  const PolicyInput* padded[] = {&a, &big};
  torch::NoGradGuard ng;
  const auto la = actor(make_batch(alone, c))[0];
  const auto lp = actor(make_batch(padded, c))[0];
  const auto qa = critic(make_batch(alone, c))[0];
  for (std::int64_t i = 0; i < 7; ++i) {
    CHECK(std::isinf(la[i].item<float>()));
    CHECK(qa[i].item<float>() == 0.0f);
  }
  for (const auto i : a.action_indices) {  // padding changes nothing
    CHECK(std::isfinite(la[i].item<float>()));
    CHECK(la[i].item<float>() == Approx(lp[i].item<float>()).margin(1e-5));
  }
  // A masked slot is -inf (0 in the critic); the other slots keep their values: the head's
  // outputs depend on the pooled graph, not on the mask.
  PolicyInput masked = a;
  masked.action_indices.erase(masked.action_indices.begin() + 2);
  const PolicyInput* m[] = {&masked};
  const auto lm = actor(make_batch(m, c))[0];
  const auto qm = critic(make_batch(m, c))[0];
  CHECK(std::isinf(lm[a.action_indices[2]].item<float>()));
  CHECK(qm[a.action_indices[2]].item<float>() == 0.0f);
  for (const auto i : masked.action_indices) {
    CHECK(lm[i].item<float>() == la[i].item<float>());
    CHECK(qm[i].item<float>() == qa[i].item<float>());
  }
  // Any node's features reach every slot (through the pooling); edges are not read.
  PolicyInput moved = a;
  moved.features(3, feature::goal_distance) -= 1.5f;
  moved.edges.clear();
  const PolicyInput* mv[] = {&moved};
  const auto lmv = actor(make_batch(mv, c))[0];
  int changed = 0;
  for (const auto i : a.action_indices)
    changed += std::abs(lmv[i].item<float>() - la[i].item<float>()) > 1e-5;
  CHECK(changed == direction_count);
  // An action outside the slots (another extractor's graph) is refused by name.
  PolicyInput frontiers = test::random_graph(7, direction_count, 5);
  frontiers.action_indices = {1, 9};
  const PolicyInput* f[] = {&frontiers};
  CHECK_THROWS_WITH(make_batch(f, c), Catch::Contains("policy graph 0") &&
                                          Catch::Contains("direction_actions"));
  // Its weights file rebuilds it.
  const auto dir = temp_dir("pooling");
  REQUIRE(save_actor(actor, (dir / "g.pt").string()).ok());
  auto loaded = load_actor((dir / "g.pt").string());
  REQUIRE(loaded.ok());
  CHECK((*loaded)->config == c);
  const auto lb = (*loaded)(make_batch(alone, c))[0];
  for (const auto i : a.action_indices) CHECK(la[i].item<float>() == lb[i].item<float>());
  fs::remove_all(dir);
}

TEST_CASE("fixed-head gradients reach every parameter through the slots",
          "[learned][network][gradient]") {
  auto c = small_config();
  c.gat_layers = c.encoder_layers = c.frontier_layers = 0;
  const bool pooling = GENERATE(true, false);
  CAPTURE(pooling);
  (pooling ? c.graph_pooling : c.cnn_lstm) = 1;
  c.map_frames = 2;
  c.map_cells = 4;
  torch::manual_seed(2);
  Actor actor(c);
  Critic critic(c);
  // Graph Pooling takes graphs of any size; CNN+LSTM 2 maps of 4 x 4 nodes + 8 slots.
  PolicyInput a = test::random_graph(pooling ? 5 : 32, 8, 7);
  a.action_indices.resize(5);
  const PolicyInput b = test::random_graph(pooling ? 9 : 32, 8, 8);
  const PolicyInput* graphs[] = {&a, &b};
  const auto batch = make_batch(graphs, c);
  const auto w = torch::randn({2, batch.x.size(1)});
  (masked_log_softmax(actor(batch), batch.action_mask) * w).sum().backward();
  (critic(batch) * w).sum().backward();
  for (torch::nn::Module* m : {static_cast<torch::nn::Module*>(actor.ptr().get()),
                               static_cast<torch::nn::Module*>(critic.ptr().get())})
    for (const auto& p : m->named_parameters()) {
      CAPTURE(p.key());
      REQUIRE(p.value().grad().defined());
      CHECK(p.value().grad().abs().sum().item<float>() > 0.0f);
    }
}

TEST_CASE("the CNN+LSTM network reads the map sequence and the eight weight slots",
          "[learned][network]") {
  auto c = small_config();
  c.cnn_lstm = 1;
  c.map_frames = 2;
  c.map_cells = 8;
  REQUIRE_FALSE(c.validate().ok());  // still has attention layers
  c.gat_layers = c.encoder_layers = c.frontier_layers = 0;
  REQUIRE(c.validate().ok());
  c.map_cells = 6;
  CHECK_THAT(c.validate().error().message, Catch::Contains("multiple of 4"));
  c.map_cells = 8;
  torch::manual_seed(7);
  Actor actor(c);
  Critic critic(c);
  // 2 maps of 8 x 8 grid nodes, then the 8 slots (random_graph's last nodes are its actions).
  const PolicyInput a = test::random_graph(128, weight_count, 11);
  const PolicyInput b = test::random_graph(128, weight_count, 12);
  const PolicyInput* alone[] = {&a};
  const PolicyInput* both[] = {&a, &b};
  torch::NoGradGuard ng;
  const auto la = actor(make_batch(alone, c))[0];
  const auto lb = actor(make_batch(both, c))[0];
  const auto qa = critic(make_batch(alone, c))[0];
  CHECK(std::isinf(la[5].item<float>()));
  CHECK(qa[5].item<float>() == 0.0f);
  for (const auto i : a.action_indices) {  // batching changes nothing
    CHECK(std::isfinite(la[i].item<float>()));
    CHECK(la[i].item<float>() == Approx(lb[i].item<float>()).margin(1e-5));
  }
  // The oldest map, the newest map and a slot's features all reach the outputs.
  auto changes = [&](Eigen::Index row) {
    PolicyInput m = a;
    m.features(row, 0) = -m.features(row, 0);
    m.features(row, 1) = -m.features(row, 1);
    const PolicyInput* one[] = {&m};
    const auto lm = actor(make_batch(one, c))[0];
    int changed = 0;
    for (const auto i : a.action_indices)
      changed += std::abs(lm[i].item<float>() - la[i].item<float>()) > 1e-6;
    return changed;
  };
  CHECK(changes(10) > 0);       // map 0
  CHECK(changes(64 + 27) > 0);  // map 1
  CHECK(changes(130) > 0);      // slot 2
  // A masked slot is -inf; the others keep their values.
  PolicyInput masked = a;
  masked.action_indices.erase(masked.action_indices.begin());
  const PolicyInput* m[] = {&masked};
  const auto lm = actor(make_batch(m, c))[0];
  CHECK(std::isinf(lm[a.action_indices[0]].item<float>()));
  for (const auto i : masked.action_indices) CHECK(lm[i].item<float>() == la[i].item<float>());
  // Another layout (other frames or cells, or another extractor) is refused by name.
  const PolicyInput other = test::random_graph(100, weight_count, 13);
  const PolicyInput* o[] = {&other};
  CHECK_THROWS_WITH(make_batch(o, c), Catch::Contains("108 nodes, not 136") &&
                                          Catch::Contains("local_maps (frames 2, cells 8)"));
  // Its weights file rebuilds it.
  const auto dir = temp_dir("cnn_lstm");
  REQUIRE(save_actor(actor, (dir / "c.pt").string()).ok());
  auto loaded = load_actor((dir / "c.pt").string());
  REQUIRE(loaded.ok());
  CHECK((*loaded)->config == c);
  const auto lr = (*loaded)(make_batch(alone, c))[0];
  for (const auto i : a.action_indices) CHECK(la[i].item<float>() == lr[i].item<float>());
  fs::remove_all(dir);
}

TEST_CASE("network gradients match finite differences", "[learned][network][gradient]") {
  torch::manual_seed(1);
  Actor actor(small_config());
  Critic critic(small_config());
  actor->to(torch::kDouble);
  critic->to(torch::kDouble);
  const PolicyInput a = test::random_graph(6, 3, 5), b = test::random_graph(4, 2, 6);
  const PolicyInput* graphs[] = {&a, &b};
  auto batch = make_batch(graphs, 3, 3);
  batch.x = batch.x.to(torch::kDouble);
  const auto weights = torch::randn({2, 9}, torch::kDouble);
  auto loss_of = [&](bool is_actor) {
    if (is_actor) {
      const auto logp = masked_log_softmax(actor(batch), batch.action_mask);
      return (logp * weights).sum();
    }
    return (critic(batch) * weights).sum();
  };
  for (bool is_actor : {true, false}) {
    torch::nn::Module& m = is_actor ? static_cast<torch::nn::Module&>(*actor)
                                    : static_cast<torch::nn::Module&>(*critic);
    m.zero_grad();
    loss_of(is_actor).backward();
    int checked = 0;
    for (auto& p : m.named_parameters()) {
      auto flat = p.value().view(-1);
      const auto g = p.value().grad().view(-1);
      for (std::int64_t k = 0; k < std::min<std::int64_t>(flat.numel(), 2); ++k) {
        const double eps = 1e-6;
        double up, down;
        {
          torch::NoGradGuard ng;
          const double v = flat[k].item<double>();
          flat[k] = v + eps;
          up = loss_of(is_actor).item<double>();
          flat[k] = v - eps;
          down = loss_of(is_actor).item<double>();
          flat[k] = v;
        }
        const double numeric = (up - down) / (2 * eps);
        INFO((is_actor ? "actor " : "critic ") << p.key() << "[" << k << "]");
        CHECK(g[k].item<double>() == Approx(numeric).margin(1e-6).epsilon(1e-4));
        ++checked;
      }
    }
    CHECK(checked > 20);
  }
}

TEST_CASE("weights files round-trip and refuse bad files", "[learned][weights]") {
  const auto dir = temp_dir("weights");
  torch::manual_seed(2);
  Actor actor(small_config());
  const std::string file = (dir / "a.pt").string();
  REQUIRE(save_actor(actor, file).ok());
  auto loaded = load_actor(file);
  REQUIRE(loaded.ok());
  CHECK((*loaded)->config == small_config());
  const PolicyInput g = test::random_graph(5, 4, 7);
  const PolicyInput* graphs[] = {&g};
  {
    torch::NoGradGuard ng;
    const auto b = make_batch(graphs, 3, 3);
    CHECK(torch::allclose(actor(b).masked_fill(b.action_mask.logical_not(), 0),
                          (*loaded)(b).masked_fill(b.action_mask.logical_not(), 0)));
  }

  SECTION("missing") {
    auto r = load_actor((dir / "none.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == Errc::invalid_input);
    CHECK_THAT(r.error().message, Catch::Contains("none.pt"));
  }
  SECTION("truncated") {
    const auto bytes = fs::file_size(file);
    fs::copy_file(file, dir / "t.pt", fs::copy_options::overwrite_existing);
    fs::resize_file(dir / "t.pt", bytes / 2);
    auto r = load_actor((dir / "t.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("t.pt") && Catch::Contains("cannot read"));
  }
  SECTION("not a torch archive") {
    std::ofstream(dir / "text.pt") << "hello\n";
    auto r = load_actor((dir / "text.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("text.pt"));
  }
  SECTION("another archive") {
    torch::serialize::OutputArchive other;
    other.write("something", torch::ones({3}));
    other.save_to((dir / "other.pt").string());
    auto r = load_actor((dir / "other.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("not a pegnav learned-policy weights file"));
  }
  SECTION("shape mismatch") {
    // The config record says embedding 32, the tensors were made with 16.
    torch::serialize::OutputArchive skew;
    NetworkConfig c = small_config();
    c.embedding = 32;
    write_config(skew, c);
    write_module(skew, "actor", *actor);
    skew.save_to((dir / "skew.pt").string());
    auto r = load_actor((dir / "skew.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("skew.pt") && Catch::Contains("has shape") &&
                                      Catch::Contains("expects"));
  }
  SECTION("NaN weights") {
    Actor broken(small_config());
    {
      torch::NoGradGuard ng;
      broken->query->weight[0][0] = std::numeric_limits<float>::quiet_NaN();
    }
    REQUIRE(save_actor(broken, (dir / "nan.pt").string()).ok());
    auto r = load_actor((dir / "nan.pt").string());
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("NaN"));
  }
  fs::remove_all(dir);
}

TEST_CASE("soft_update copies and averages parameters", "[learned][network]") {
  torch::manual_seed(3);
  Critic a(small_config()), b(small_config());
  soft_update(*b, *a, 1.0);
  for (std::size_t i = 0; i < a->parameters().size(); ++i)
    CHECK(torch::equal(a->parameters()[i], b->parameters()[i]));
  Critic c(small_config());
  const auto before = b->parameters()[0].clone();
  soft_update(*b, *c, 0.25);
  CHECK(torch::allclose(b->parameters()[0], 0.75 * before + 0.25 * c->parameters()[0]));
}
