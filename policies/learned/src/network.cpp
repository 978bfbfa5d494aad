#include "learned/network.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

namespace pegnav::learned {

namespace {

torch::Tensor bool_tensor(std::vector<std::uint8_t>& data, torch::IntArrayRef sizes) {
  return torch::from_blob(data.data(), sizes, torch::kUInt8).to(torch::kBool);
}

}  // namespace

GraphBatch make_batch(std::span<const PolicyInput* const> graphs, const NetworkConfig& c) {
  if (c.cnn_lstm)
    return make_batch(graphs, c.hops, c.features, c.slots(),
                      c.map_frames * c.map_cells * c.map_cells + c.slots(),
                      "local_maps (frames " + std::to_string(c.map_frames) + ", cells " +
                          std::to_string(c.map_cells) + ")");
  return make_batch(graphs, c.hops, c.features, c.slots(), 0, "direction_actions");
}

GraphBatch make_batch(std::span<const PolicyInput* const> graphs, std::int64_t hops,
                      std::int64_t features, std::int64_t slots, std::int64_t nodes,
                      const std::string& extractor, std::int64_t dense_limit) {
  const auto B = static_cast<std::int64_t>(graphs.size());
  std::int64_t N = 1;
  for (std::size_t b = 0; b < graphs.size(); ++b) {
    const PolicyInput& g = *graphs[b];
    const std::string which = "policy graph " + std::to_string(b);
    if (g.features.cols() < features)
      throw std::invalid_argument(which + " has " + std::to_string(g.features.cols()) +
                                  " feature columns, the network reads " +
                                  std::to_string(features));
    if (g.robot_index < 0 || static_cast<std::size_t>(g.robot_index) >= g.node_count())
      throw std::invalid_argument(which + " has no robot node");
    if (g.action_indices.empty()) throw std::invalid_argument(which + " has no action node");
    const auto n = static_cast<std::int64_t>(g.node_count());
    const std::string hint = "; the network reads the graphs of navigator.graph_extractor " +
                             (extractor.empty() ? std::string("-") : extractor);
    if (nodes > 0 && n != nodes)
      throw std::invalid_argument(which + " has " + std::to_string(n) + " nodes, not " +
                                  std::to_string(nodes) + hint);
    if (slots > 0)
      for (const std::int32_t a : g.action_indices)
        if (a < n - slots || n <= slots)
          throw std::invalid_argument(which + ": action node " + std::to_string(a) + " of " +
                                      std::to_string(n) + " is not one of its last " +
                                      std::to_string(slots) + " nodes, the output slots" + hint);
    N = std::max<std::int64_t>(N, static_cast<std::int64_t>(g.node_count()));
  }
  std::vector<float> x(static_cast<std::size_t>(B * N * features), 0.0f);
  std::vector<std::uint8_t> node(static_cast<std::size_t>(B * N), 0);
  const bool edges = slots == 0;
  // Sparse: the patterns as (query, key) row pairs; dense: as [B, N, N] masks.
  const bool sparse = edges && B * N * N > dense_limit;
  const bool dense = edges && !sparse;
  std::vector<std::uint8_t> adj(dense ? static_cast<std::size_t>(B * N * N) : 0, 0);
  std::vector<std::uint8_t> reach(dense ? static_cast<std::size_t>(B * N * N) : 0, 0);
  std::vector<std::int64_t> pairs[3][2];  // adjacency, reach, frontier; query, key
  auto pair = [&](int which, std::int64_t query, std::int64_t key) {
    pairs[which][0].push_back(query);
    pairs[which][1].push_back(key);
  };
  std::vector<std::int32_t> keys;
  std::vector<std::uint8_t> act(static_cast<std::size_t>(B * N), 0);
  std::vector<std::int64_t> robot(static_cast<std::size_t>(B), 0);
  GraphBatch out;
  out.action_nodes.resize(graphs.size());

  std::vector<std::vector<std::int32_t>> nbrs;
  std::vector<std::int32_t> depth;
  std::deque<std::int32_t> queue;
  for (std::int64_t b = 0; b < B; ++b) {
    const PolicyInput& g = *graphs[static_cast<std::size_t>(b)];
    const auto n = static_cast<std::int64_t>(g.node_count());
    auto at = [&](std::int64_t i, std::int64_t j) {
      return static_cast<std::size_t>((b * N + i) * N + j);
    };
    for (std::int64_t i = 0; i < n; ++i) {
      node[static_cast<std::size_t>(b * N + i)] = 1;
      for (std::int64_t f = 0; f < features; ++f)
        x[static_cast<std::size_t>((b * N + i) * features + f)] =
            g.features(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(f));
    }
    for (const std::int32_t a : g.action_indices) {
      act[static_cast<std::size_t>(b * N + a)] = 1;
      out.action_nodes[static_cast<std::size_t>(b)].push_back(a);
    }
    robot[static_cast<std::size_t>(b)] = g.robot_index;
    if (!edges) continue;
    if (dense)
      for (std::int64_t i = 0; i < N; ++i) adj[at(i, i)] = reach[at(i, i)] = 1;
    nbrs.assign(static_cast<std::size_t>(n), {});
    for (const auto& e : g.edges) {
      if (dense) adj[at(e[0], e[1])] = adj[at(e[1], e[0])] = 1;
      nbrs[static_cast<std::size_t>(e[0])].push_back(e[1]);
      nbrs[static_cast<std::size_t>(e[1])].push_back(e[0]);
    }
    if (sparse) {
      const std::int64_t row0 = b * N;
      std::vector<std::int32_t> actions(g.action_indices);
      std::sort(actions.begin(), actions.end());
      actions.erase(std::unique(actions.begin(), actions.end()), actions.end());
      for (std::int64_t i = 0; i < N; ++i) {
        // Each key once, as in a mask: the row itself, its neighbours (padding: itself).
        keys.assign(1, static_cast<std::int32_t>(i));
        if (i < n)
          keys.insert(keys.end(), nbrs[static_cast<std::size_t>(i)].begin(),
                      nbrs[static_cast<std::size_t>(i)].end());
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
        for (const std::int32_t j : keys) pair(0, row0 + i, row0 + j);
        if (i >= n) pair(1, row0 + i, row0 + i);
        bool self = false;
        for (const std::int32_t a : actions) {
          pair(2, row0 + i, row0 + a);
          self = self || a == i;
        }
        if (!self) pair(2, row0 + i, row0 + i);
      }
    }
    // Breadth-first search from every node, cut at `hops` edges.
    for (std::int32_t s = 0; s < n; ++s) {
      depth.assign(static_cast<std::size_t>(n), -1);
      depth[static_cast<std::size_t>(s)] = 0;
      queue.assign(1, s);
      while (!queue.empty()) {
        const std::int32_t u = queue.front();
        queue.pop_front();
        if (dense)
          reach[at(s, u)] = 1;
        else
          pair(1, b * N + s, b * N + u);
        if (depth[static_cast<std::size_t>(u)] == hops) continue;
        for (const std::int32_t w : nbrs[static_cast<std::size_t>(u)])
          if (depth[static_cast<std::size_t>(w)] < 0) {
            depth[static_cast<std::size_t>(w)] = depth[static_cast<std::size_t>(u)] + 1;
            queue.push_back(w);
          }
      }
    }
  }
  out.x = torch::from_blob(x.data(), {B, N, features}, torch::kFloat32).clone();
  out.node_mask = bool_tensor(node, {B, N});
  if (dense) {
    out.adjacency = bool_tensor(adj, {B, N, N});
    out.reach = bool_tensor(reach, {B, N, N});
  }
  if (sparse) {
    auto to_pairs = [](std::vector<std::int64_t>(&p)[2]) {
      const auto P = static_cast<std::int64_t>(p[0].size());
      return AttentionPairs{torch::from_blob(p[0].data(), {P}, torch::kInt64).clone(),
                            torch::from_blob(p[1].data(), {P}, torch::kInt64).clone()};
    };
    out.adjacency_pairs = to_pairs(pairs[0]);
    out.reach_pairs = to_pairs(pairs[1]);
    out.frontier_pairs = to_pairs(pairs[2]);
  }
  out.action_mask = bool_tensor(act, {B, N});
  out.robot = torch::from_blob(robot.data(), {B}, torch::kInt64).clone();
  return out;
}

// ---------------------------------------------------------------------------------------------

MaskedAttentionImpl::MaskedAttentionImpl(std::int64_t embedding, std::int64_t heads_)
    : heads(heads_),
      q(register_module("q", torch::nn::Linear(embedding, embedding))),
      k(register_module("k", torch::nn::Linear(embedding, embedding))),
      v(register_module("v", torch::nn::Linear(embedding, embedding))),
      out(register_module("out", torch::nn::Linear(embedding, embedding))) {}

torch::Tensor MaskedAttentionImpl::forward(const torch::Tensor& h, const torch::Tensor& mask) {
  const auto B = h.size(0), N = h.size(1), E = h.size(2), d = E / heads;
  auto split = [&](const torch::Tensor& t) { return t.view({B, N, heads, d}).transpose(1, 2); };
  const auto qh = split(q(h)), kh = split(k(h)), vh = split(v(h));
  auto scores = torch::matmul(qh, kh.transpose(-2, -1)) / std::sqrt(static_cast<double>(d));
  scores = scores.masked_fill(mask.unsqueeze(1).logical_not(), -1e9);
  const auto o = torch::matmul(torch::softmax(scores, -1), vh);
  return out(o.transpose(1, 2).reshape({B, N, E}));
}

namespace {

/// out[index[k]] += src[k] for the rows of `src` [P, ...] (float32): [rows, ...]. A plain loop
/// over contiguous rows: LibTorch 1.13's index_add and scatter_add walk the millions of pairs
/// of a batch of roadmaps element by element, several times slower.
torch::Tensor add_rows(const torch::Tensor& src, const torch::Tensor& index, std::int64_t rows) {
  std::vector<std::int64_t> shape(src.sizes().begin(), src.sizes().end());
  shape[0] = rows;
  const auto s = src.contiguous();
  auto out = torch::zeros(shape, s.options());
  if (s.scalar_type() != torch::kFloat32) return out.index_add_(0, index, s);
  const auto idx = index.contiguous();
  const std::int64_t P = s.size(0), W = P > 0 ? s.numel() / P : 0;
  const float* from = s.data_ptr<float>();
  const std::int64_t* to = idx.data_ptr<std::int64_t>();
  float* o = out.data_ptr<float>();
  for (std::int64_t k = 0; k < P; ++k) {
    float* row = o + to[k] * W;
    const float* add = from + k * W;
    for (std::int64_t j = 0; j < W; ++j) row[j] += add[j];
  }
  return out;
}

/// Rows `index` [P] of `t` [R, ...]: [P, ...] (index_select), with add_rows as the gradient.
struct RowsAt : torch::autograd::Function<RowsAt> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& t,
                               const torch::Tensor& index) {
    ctx->saved_data["rows"] = t.size(0);
    ctx->save_for_backward({index});
    return t.index_select(0, index);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto index = ctx->get_saved_variables()[0];
    return {add_rows(grad[0], index, ctx->saved_data["rows"].toInt()), torch::Tensor()};
  }
};

/// add_rows, with index_select as the gradient.
struct SumRows : torch::autograd::Function<SumRows> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& src,
                               const torch::Tensor& index, std::int64_t rows) {
    ctx->save_for_backward({index});
    return add_rows(src, index, rows);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto index = ctx->get_saved_variables()[0];
    return {grad[0].index_select(0, index), torch::Tensor(), torch::Tensor()};
  }
};

torch::Tensor rows_at(const torch::Tensor& t, const torch::Tensor& index) {
  return RowsAt::apply(t, index);
}
torch::Tensor sum_rows(const torch::Tensor& src, const torch::Tensor& index, std::int64_t rows) {
  return SumRows::apply(src, index, rows);
}

/// Softmax of `scores` [P, H] over each query row's pairs, then each query row's sum of its
/// pairs' `values` [P, H, d] so weighted: [rows, H, d]. What softmax over a masked row and the
/// product with the values compute, over the pairs alone.
torch::Tensor attend(const torch::Tensor& scores, const torch::Tensor& values,
                     const torch::Tensor& query, std::int64_t rows) {
  const auto H = scores.size(1), P = scores.size(0);
  // Each row's largest score, a shift that keeps exp in range (softmax does not depend on it,
  // so it needs no gradient); a plain loop, as torch's scatter_reduce is still a beta API.
  const auto values_of = scores.detach().to(torch::kFloat32).contiguous();
  const auto query_of = query.contiguous();
  auto top = torch::full({rows, H}, -std::numeric_limits<float>::infinity(),
                         torch::TensorOptions().dtype(torch::kFloat32));
  {
    const float* v = values_of.data_ptr<float>();
    const std::int64_t* q = query_of.data_ptr<std::int64_t>();
    float* t = top.data_ptr<float>();
    for (std::int64_t k = 0; k < P; ++k)
      for (std::int64_t h = 0; h < H; ++h)
        t[q[k] * H + h] = std::max(t[q[k] * H + h], v[k * H + h]);
  }
  top = top.to(scores.scalar_type());
  const auto ex = (scores - rows_at(top, query)).exp();
  const auto weight = ex / rows_at(sum_rows(ex, query, rows), query);
  return sum_rows(weight.unsqueeze(-1) * values, query, rows);
}

}  // namespace

torch::Tensor MaskedAttentionImpl::forward(const torch::Tensor& h, const AttentionPairs& pairs) {
  const auto B = h.size(0), N = h.size(1), E = h.size(2), d = E / heads, R = B * N;
  auto rows = [&](const torch::Tensor& t) { return t.reshape({R, heads, d}); };
  const auto qh = rows(q(h)), kh = rows(k(h)), vh = rows(v(h));
  const auto scores = (rows_at(qh, pairs.query) * rows_at(kh, pairs.key)).sum(-1) /
                      std::sqrt(static_cast<double>(d));
  const auto o = attend(scores, rows_at(vh, pairs.key), pairs.query, R);
  return out(o.reshape({B, N, E}));
}

EncoderLayerImpl::EncoderLayerImpl(std::int64_t embedding, std::int64_t heads)
    : attention(register_module("attention", MaskedAttention(embedding, heads))),
      ff1(register_module("ff1", torch::nn::Linear(embedding, 2 * embedding))),
      ff2(register_module("ff2", torch::nn::Linear(2 * embedding, embedding))),
      norm1(register_module("norm1",
                            torch::nn::LayerNorm(torch::nn::LayerNormOptions({embedding})))),
      norm2(register_module("norm2",
                            torch::nn::LayerNorm(torch::nn::LayerNormOptions({embedding})))) {}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& h, const torch::Tensor& mask) {
  auto y = norm1(h + attention->forward(h, mask));
  return norm2(y + ff2(torch::relu(ff1(y))));
}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& h, const AttentionPairs& pairs) {
  auto y = norm1(h + attention->forward(h, pairs));
  return norm2(y + ff2(torch::relu(ff1(y))));
}

GatLayerImpl::GatLayerImpl(std::int64_t embedding, std::int64_t heads_)
    : heads(heads_),
      w(register_module("w", torch::nn::Linear(torch::nn::LinearOptions(embedding, embedding)
                                                   .bias(false)))),
      norm(register_module("norm",
                           torch::nn::LayerNorm(torch::nn::LayerNormOptions({embedding})))) {
  const auto d = embedding / heads;
  const double bound = std::sqrt(6.0 / static_cast<double>(d + 1));  // Glorot, as in GAT
  a_src = register_parameter("a_src", torch::empty({heads, d}).uniform_(-bound, bound));
  a_dst = register_parameter("a_dst", torch::empty({heads, d}).uniform_(-bound, bound));
}

torch::Tensor GatLayerImpl::forward(const torch::Tensor& h, const torch::Tensor& adjacency) {
  const auto B = h.size(0), N = h.size(1), E = h.size(2), d = E / heads;
  const auto wh = w(h).view({B, N, heads, d});
  const auto s = (wh * a_src).sum(-1).permute({0, 2, 1});  // [B, H, N]
  const auto t = (wh * a_dst).sum(-1).permute({0, 2, 1});
  auto e = torch::leaky_relu(s.unsqueeze(-1) + t.unsqueeze(-2), 0.2);  // [B, H, N, N]
  e = e.masked_fill(adjacency.unsqueeze(1).logical_not(), -1e9);
  const auto o = torch::matmul(torch::softmax(e, -1), wh.transpose(1, 2));  // [B, H, N, d]
  return norm(h + torch::elu(o.transpose(1, 2).reshape({B, N, E})));
}

torch::Tensor GatLayerImpl::forward(const torch::Tensor& h, const AttentionPairs& pairs) {
  const auto B = h.size(0), N = h.size(1), E = h.size(2), d = E / heads, R = B * N;
  const auto wh = w(h).reshape({R, heads, d});
  const auto s = (wh * a_src).sum(-1), t = (wh * a_dst).sum(-1);  // [R, H]
  const auto e = torch::leaky_relu(rows_at(s, pairs.query) + rows_at(t, pairs.key), 0.2);
  const auto o = attend(e, rows_at(wh, pairs.key), pairs.query, R);
  return norm(h + torch::elu(o.reshape({B, N, E})));
}

GraphTrunkImpl::GraphTrunkImpl(const NetworkConfig& c) : config(c) {
  // Registered in this order (parameter order is what soft_update and the weights messages
  // between MPI ranks go by); the CNN+LSTM trunk has no node embedding.
  if (c.cnn_lstm == 0)
    embed = register_module("embed", torch::nn::Linear(c.features, c.embedding));
  gat = register_module("gat", torch::nn::ModuleList());
  encoder = register_module("encoder", torch::nn::ModuleList());
  frontier = register_module("frontier", torch::nn::ModuleList());
  for (std::int64_t i = 0; i < c.gat_layers; ++i) gat->push_back(GatLayer(c.embedding, c.heads));
  for (std::int64_t i = 0; i < c.encoder_layers; ++i)
    encoder->push_back(EncoderLayer(c.embedding, c.heads));
  for (std::int64_t i = 0; i < c.frontier_layers; ++i)
    frontier->push_back(EncoderLayer(c.embedding, c.heads));
  if (c.pointnet == 1) {
    point1 = register_module("point1", torch::nn::Linear(c.embedding, c.embedding));
    point2 = register_module("point2", torch::nn::Linear(c.embedding, c.embedding));
    mix = register_module("mix", torch::nn::Linear(2 * c.embedding, c.embedding));
    point_norm = register_module(
        "point_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.embedding})));
  }
  if (c.graph_pooling == 1) {
    pool1 = register_module("pool1", torch::nn::Linear(c.embedding, c.embedding));
    pool2 = register_module("pool2", torch::nn::Linear(c.embedding, c.embedding));
  }
  if (c.cnn_lstm == 1) {
    using torch::nn::Conv2dOptions;
    conv1 = register_module("conv1", torch::nn::Conv2d(Conv2dOptions(c.features, 16, 3).padding(1)));
    conv2 = register_module("conv2", torch::nn::Conv2d(Conv2dOptions(16, 32, 3).padding(1)));
    const auto side = c.map_cells / 4;
    code = register_module("code", torch::nn::Linear(32 * side * side, c.embedding));
    lstm = register_module(
        "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(c.embedding, c.embedding).batch_first(true)));
  }
}

std::int64_t GraphTrunkImpl::summary_width() const {
  return config.cnn_lstm ? config.embedding + config.slots() * config.features
                         : 2 * config.embedding;
}

torch::Tensor GraphTrunkImpl::summary(const GraphBatch& batch) {
  if (lstm) {
    // Grid nodes f * C^2 + j * C + i, 3 columns each -> [B * T, F, C, C] images (row j, column i).
    const auto B = batch.x.size(0), T = config.map_frames, C = config.map_cells;
    const auto F = batch.x.size(2), S = config.slots();
    const auto grid = batch.x.narrow(1, 0, T * C * C).reshape({B * T, C, C, F}).permute({0, 3, 1, 2});
    auto y = torch::max_pool2d(torch::relu(conv1(grid)), 2);
    y = torch::max_pool2d(torch::relu(conv2(y)), 2);
    const auto codes = torch::relu(code(y.flatten(1))).view({B, T, -1});  // [B, T, E]
    const auto out = std::get<0>(lstm(codes));                            // [B, T, E]
    const auto last = out.select(1, T - 1);
    const auto slots = batch.x.narrow(1, batch.x.size(1) - S, S).flatten(1);  // [B, S * F]
    return torch::cat({last, slots}, -1);
  }
  const auto q = pool2(torch::relu(pool1(torch::relu(embed(batch.x)))));  // [B, N, E]
  const auto real = batch.node_mask.unsqueeze(-1);                        // [B, N, 1]
  const auto count = real.sum(1).clamp_min(1).to(q.scalar_type());       // [B, 1]
  const auto mean = q.masked_fill(real.logical_not(), 0.0).sum(1) / count;
  const auto max = std::get<0>(q.masked_fill(real.logical_not(), -1e9).max(1));
  return torch::cat({mean, max}, -1);  // [B, 2E]
}

torch::Tensor GraphTrunkImpl::forward(const GraphBatch& batch) {
  auto h = embed(batch.x);
  if (point1) {
    const auto p = point2(torch::relu(point1(torch::relu(h))));  // [B, N, E]
    const auto g = std::get<0>(
        p.masked_fill(batch.node_mask.unsqueeze(-1).logical_not(), -1e9).max(1));  // [B, E]
    h = point_norm(h + torch::relu(mix(torch::cat({p, g.unsqueeze(1).expand_as(p)}, -1))));
  }
  if (batch.adjacency_pairs.defined()) {
    for (const auto& m : *gat) h = m->as<GatLayer>()->forward(h, batch.adjacency_pairs);
    for (const auto& m : *encoder) h = m->as<EncoderLayer>()->forward(h, batch.reach_pairs);
    for (const auto& m : *frontier) h = m->as<EncoderLayer>()->forward(h, batch.frontier_pairs);
    return h;
  }
  for (const auto& m : *gat) h = m->as<GatLayer>()->forward(h, batch.adjacency);
  for (const auto& m : *encoder) h = m->as<EncoderLayer>()->forward(h, batch.reach);
  if (!frontier->is_empty()) {
    // Every node may read the action nodes (and itself); the robot row collects them all.
    const auto N = batch.x.size(1);
    const auto eye = torch::eye(N, torch::kBool).unsqueeze(0);
    const auto mask = batch.action_mask.unsqueeze(1).logical_or(eye);
    for (const auto& m : *frontier) h = m->as<EncoderLayer>()->forward(h, mask);
  }
  return h;
}

namespace {
torch::Tensor robot_rows(const torch::Tensor& h, const torch::Tensor& robot) {
  return h.index({torch::arange(h.size(0)), robot});  // [B, E]
}

/// Per-slot values [B, S] placed on each graph's last S nodes of a [B, N] row filled with
/// `fill` elsewhere.
torch::Tensor on_slots(const torch::Tensor& values, const GraphBatch& batch, double fill) {
  const auto S = values.size(1);
  const auto n = batch.node_mask.sum(1, /*keepdim=*/true);                 // [B, 1]
  const auto index = n - S + torch::arange(S, torch::kInt64).unsqueeze(0);  // [B, S]
  return torch::full({values.size(0), batch.x.size(1)}, fill, values.options())
      .scatter(1, index, values);
}
}  // namespace

ActorImpl::ActorImpl(const NetworkConfig& c)
    : config(c), trunk(register_module("trunk", GraphTrunk(c))) {
  if (c.slots() > 0) {
    head1 = register_module("head1", torch::nn::Linear(trunk->summary_width(), c.embedding));
    head2 = register_module("head2", torch::nn::Linear(c.embedding, c.slots()));
  } else {
    query = register_module("query", torch::nn::Linear(c.embedding, c.embedding));
    key = register_module("key", torch::nn::Linear(c.embedding, c.embedding));
  }
}

torch::Tensor ActorImpl::forward(const GraphBatch& batch) {
  const auto off = -std::numeric_limits<float>::infinity();
  if (head1) {
    const auto logits = 10.0 * torch::tanh(head2(torch::relu(head1(trunk->summary(batch)))));
    return on_slots(logits, batch, off).masked_fill(batch.action_mask.logical_not(), off);
  }
  const auto h = trunk(batch);
  const auto q = query(robot_rows(h, batch.robot));                        // [B, E]
  const auto u = torch::bmm(key(h), q.unsqueeze(-1)).squeeze(-1) /         // [B, N]
                 std::sqrt(static_cast<double>(config.embedding));
  // Pointer layer with tanh clipping (Bello et al.), C = 10.
  return (10.0 * torch::tanh(u)).masked_fill(batch.action_mask.logical_not(), off);
}

CriticImpl::CriticImpl(const NetworkConfig& c)
    : config(c), trunk(register_module("trunk", GraphTrunk(c))) {
  if (c.slots() > 0) {
    head1 = register_module("head1", torch::nn::Linear(trunk->summary_width(), c.embedding));
    head2 = register_module("head2", torch::nn::Linear(c.embedding, c.slots()));
  } else {
    hidden = register_module("hidden", torch::nn::Linear(2 * c.embedding, c.embedding));
    value = register_module("value", torch::nn::Linear(c.embedding, 1));
  }
}

torch::Tensor CriticImpl::forward(const GraphBatch& batch) {
  if (head1) {
    const auto q = head2(torch::relu(head1(trunk->summary(batch))));
    return on_slots(q, batch, 0.0).masked_fill(batch.action_mask.logical_not(), 0.0);
  }
  const auto h = trunk(batch);
  const auto r = robot_rows(h, batch.robot).unsqueeze(1).expand_as(h);
  const auto q = value(torch::relu(hidden(torch::cat({h, r}, -1)))).squeeze(-1);
  return q.masked_fill(batch.action_mask.logical_not(), 0.0);
}

std::vector<double> action_values(const torch::Tensor& row, const PolicyInput& input) {
  const auto acc = row.accessor<float, 1>();
  std::vector<double> out;
  out.reserve(input.action_indices.size());
  for (const auto a : input.action_indices) out.push_back(acc[a]);
  return out;
}

std::vector<double> action_probabilities(const Actor& actor, const PolicyInput& input) {
  c10::InferenceMode guard;
  const PolicyInput* graphs[] = {&input};
  const auto& c = actor->config;
  const auto batch = make_batch(graphs, c);
  return action_values(torch::softmax(actor.ptr()->forward(batch), -1)[0], input);
}

torch::Tensor masked_log_softmax(const torch::Tensor& logits, const torch::Tensor& action_mask) {
  return torch::log_softmax(logits, -1).masked_fill(action_mask.logical_not(), 0.0);
}

void soft_update(torch::nn::Module& to, const torch::nn::Module& from, double tau) {
  torch::NoGradGuard no_grad;
  const auto src = from.parameters();
  auto dst = to.parameters();
  for (std::size_t i = 0; i < dst.size(); ++i) {
    if (tau >= 1.0)
      dst[i].copy_(src[i]);
    else
      dst[i].mul_(1.0 - tau).add_(src[i], tau);
  }
}

std::int64_t parameter_count(const torch::nn::Module& m) {
  std::int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

// --- weights files ---------------------------------------------------------------------------

namespace {

std::string flat_key(const std::string& prefix, std::string name) {
  for (std::size_t i = 0; (i = name.find('.', i)) != std::string::npos;) name.replace(i, 1, "__");
  return prefix + "__" + name;
}

std::string shape_string(torch::IntArrayRef s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i) out += ',';
    out += std::to_string(s[i]);
  }
  return out + "]";
}

constexpr const char* config_key = "network_config";
constexpr const char* format_key = "format";

}  // namespace

void write_module(torch::serialize::OutputArchive& archive, const std::string& prefix,
                  const torch::nn::Module& module) {
  for (const auto& p : module.named_parameters(true))
    archive.write(flat_key(prefix, p.key()), p.value());
  for (const auto& b : module.named_buffers(true))
    archive.write(flat_key(prefix, b.key()), b.value(), /*is_buffer=*/true);
}

Result<void> read_module(torch::serialize::InputArchive& archive, const std::string& prefix,
                         torch::nn::Module& module, const std::string& file) {
  torch::NoGradGuard no_grad;
  auto read_all = [&](auto items, bool buffer) -> Result<void> {
    for (auto& p : items) {
      torch::Tensor t;
      const std::string key = flat_key(prefix, p.key());
      if (!archive.try_read(key, t, buffer))
        return make_error(Errc::invalid_input, file + ": tensor '" + prefix + "." + p.key() +
                                                   "' is missing (not a weights file of this "
                                                   "network?)");
      if (t.sizes() != p.value().sizes())
        return make_error(Errc::invalid_input,
                          file + ": tensor '" + prefix + "." + p.key() + "' has shape " +
                              shape_string(t.sizes()) + ", the network expects " +
                              shape_string(p.value().sizes()));
      if (!torch::isfinite(t).all().item<bool>())
        return make_error(Errc::invalid_input,
                          file + ": tensor '" + prefix + "." + p.key() + "' holds NaN or inf");
      p.value().copy_(t);
    }
    return ok();
  };
  if (auto r = read_all(module.named_parameters(true), false); !r) return r;
  return read_all(module.named_buffers(true), true);
}

void write_config(torch::serialize::OutputArchive& archive, const NetworkConfig& c) {
  archive.write(format_key, c10::IValue(std::string(weights_format)));
  archive.write(config_key, torch::tensor({c.embedding, c.heads, c.gat_layers, c.encoder_layers,
                                           c.frontier_layers, c.hops, c.features,
                                           c.planner_inputs, c.pointnet, c.graph_pooling,
                                           c.cnn_lstm, c.map_frames, c.map_cells},
                                          torch::kInt64));
}

Result<NetworkConfig> read_config(torch::serialize::InputArchive& archive,
                                  const std::string& file) {
  c10::IValue format;
  if (!archive.try_read(format_key, format) || !format.isString() ||
      format.toStringRef() != weights_format)
    return make_error(Errc::invalid_input, file + ": not a pegnav learned-policy weights file "
                                                  "(format tag '" +
                                                  std::string(weights_format) + "' missing)");
  torch::Tensor t;
  // 7 entries: files written before planner_inputs existed (planner_inputs 0); 8: before
  // pointnet (0); 9: before graph_pooling (0); 10: before cnn_lstm, map_frames and map_cells
  // (0 and the defaults).
  if (!archive.try_read(config_key, t) || t.dim() != 1 || t.size(0) < 7 || t.size(0) > 13 ||
      t.scalar_type() != torch::kInt64)
    return make_error(Errc::invalid_input, file + ": the network config record is missing or "
                                                  "malformed");
  // The record is checked like a config block: the ranges of NetworkConfig::fields and its
  // validate().
  static constexpr const char* names[] = {"embedding",       "heads", "gat_layers",
                                          "encoder_layers",  "frontier_layers", "hops",
                                          "features",        "planner_inputs",
                                          "pointnet",        "graph_pooling",
                                          "cnn_lstm",        "map_frames",      "map_cells"};
  const auto v = t.accessor<std::int64_t, 1>();
  ParamBlock block;
  block.path = "network_config";
  block.file = file;
  for (std::int64_t i = 0; i < t.size(0); ++i)
    block.values[names[i]] = ParamValue{std::to_string(v[i]), file, 0};
  auto c = parse_params<NetworkConfig>(block);
  if (!c)
    return make_error(Errc::invalid_input,
                      file + ": the network config record is invalid: " + c.error().message);
  return *c;
}

Result<void> save_actor(const Actor& actor, const std::string& file) {
  try {
    torch::serialize::OutputArchive archive;
    write_config(archive, actor->config);
    write_module(archive, "actor", *actor);
    archive.save_to(file);
    return ok();
  } catch (const std::exception& e) {
    return make_error(Errc::io, file + ": cannot write the weights: " + e.what());
  }
}

Result<void> load_archive(torch::serialize::InputArchive& archive, const std::string& file,
                          const std::string& kind) {
  try {
    archive.load_from(file);
    return ok();
  } catch (const std::exception& e) {
    std::string what = e.what();
    return make_error(Errc::invalid_input,
                      file + ": cannot read the " + kind +
                          " (missing, truncated or not a torch archive): " +
                          what.substr(0, what.find('\n')));
  }
}

Result<Actor> load_actor(const std::string& file) {
  torch::serialize::InputArchive archive;
  if (auto r = load_archive(archive, file, "weights file"); !r) return std::move(r).error();
  try {
    auto config = read_config(archive, file);
    if (!config) return std::move(config).error();
    Actor actor(*config);
    if (auto r = read_module(archive, "actor", *actor, file); !r) return std::move(r).error();
    actor->eval();
    return actor;
  } catch (const std::exception& e) {
    std::string what = e.what();
    return make_error(Errc::invalid_input, file + ": corrupt weights file: " +
                                               what.substr(0, what.find('\n')));
  }
}

}  // namespace pegnav::learned
