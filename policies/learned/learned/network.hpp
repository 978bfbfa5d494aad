#pragma once
/// The paper's graph policy network (section V-A, Fig. 2) in LibTorch: neighbouring
/// aggregation (GAT layers on 1-hop edges, then a node encoder of multi-head attention layers
/// restricted to each node's k-hop neighbourhood), frontier aggregation (self-attention among
/// the action nodes) and action evaluation (a pointer from the robot node to every action
/// node). The actor returns one logit per action node; the critic the same trunk with one Q
/// value per action node. Graphs of different sizes are batched with padding and masks.
///
/// This header includes torch: only the learned plugin, the trainer and their tests use it.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "learned/config.hpp"
#include "pegnav/core/policy_input.hpp"

namespace pegnav::learned {

/// The same attention pattern as a [B, N, N] mask, as the list of its true entries over the
/// batch's B·N rows (row i of graph b is b·N + i): row `query[k]` may attend to row `key[k]`
/// (int64 [P] each). Every row, padding included, has at least its self pair.
struct AttentionPairs {
  torch::Tensor query, key;
  bool defined() const { return query.defined(); }
};

/// A batch whose [B, N, N] masks would hold more entries than this keeps its attention
/// patterns as pairs instead (`GraphBatch::adjacency_pairs` ...): the layers then attend over
/// the pairs alone, the same function as over the masks (up to float rounding: the sums run in
/// another order), with memory and work in the number of pairs instead of N². Batches of whole
/// roadmaps (`full_roadmap`, hundreds of nodes) take it in training; one policy graph at a
/// decision does only beyond 2,048 nodes.
inline constexpr std::int64_t dense_attention_limit = std::int64_t{1} << 22;

/// A padded batch of policy graphs. N is the largest graph of the batch.
struct GraphBatch {
  torch::Tensor x;            ///< [B, N, F] node features (0 on padding)
  torch::Tensor node_mask;    ///< [B, N] bool, real nodes
  torch::Tensor adjacency;    ///< [B, N, N] bool, 1-hop edges and self loops
  torch::Tensor reach;        ///< [B, N, N] bool, within `hops` edges (self included)
  /// Instead of `adjacency` and `reach` when B·N² > dense_attention_limit; with them the
  /// frontier aggregation's pattern (every row reads the action nodes and itself).
  AttentionPairs adjacency_pairs, reach_pairs, frontier_pairs;
  torch::Tensor action_mask;  ///< [B, N] bool, action nodes
  torch::Tensor robot;        ///< [B] int64, robot node index
  /// Action node indices of each graph (action i of graph b is node action_nodes[b][i]).
  std::vector<std::vector<std::int64_t>> action_nodes;
  std::int64_t size() const { return x.size(0); }
};

/// Pads `graphs` into one batch; `hops` is the node encoder's receptive field.
/// Throws std::invalid_argument naming the graph when one has fewer than `features` columns,
/// no robot node or no action. With `slots` > 0 (the fixed heads of `graph_pooling` and
/// `cnn_lstm`) the actions must be among each graph's last `slots` nodes, and the edge masks
/// are not built (`adjacency` and `reach` stay undefined: nothing reads them); with `nodes` > 0
/// every graph must have exactly that many nodes. `extractor` names the graph extractor that
/// makes such graphs, for the messages.
/// A batch with B·N² above `dense_limit` gets the pairs instead of the masks.
GraphBatch make_batch(std::span<const PolicyInput* const> graphs, std::int64_t hops,
                      std::int64_t features, std::int64_t slots = 0, std::int64_t nodes = 0,
                      const std::string& extractor = {},
                      std::int64_t dense_limit = dense_attention_limit);
/// The batch `config`'s network reads.
GraphBatch make_batch(std::span<const PolicyInput* const> graphs, const NetworkConfig& config);

/// Multi-head attention with a per-graph boolean mask [B, N, N] (true = may attend), or over
/// the pairs of the same pattern, written here because torch::nn::MultiheadAttention (1.13)
/// has no per-batch 3-D masks.
struct MaskedAttentionImpl : torch::nn::Module {
  MaskedAttentionImpl(std::int64_t embedding, std::int64_t heads);
  torch::Tensor forward(const torch::Tensor& h, const torch::Tensor& mask);
  torch::Tensor forward(const torch::Tensor& h, const AttentionPairs& pairs);
  std::int64_t heads;
  torch::nn::Linear q{nullptr}, k{nullptr}, v{nullptr}, out{nullptr};
};
TORCH_MODULE(MaskedAttention);

/// Transformer encoder layer (post-norm): h = LN(h + MHA(h)); h = LN(h + FFN(h)).
struct EncoderLayerImpl : torch::nn::Module {
  EncoderLayerImpl(std::int64_t embedding, std::int64_t heads);
  torch::Tensor forward(const torch::Tensor& h, const torch::Tensor& mask);
  torch::Tensor forward(const torch::Tensor& h, const AttentionPairs& pairs);
  MaskedAttention attention{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
};
TORCH_MODULE(EncoderLayer);

/// Graph attention layer (Velickovic et al.) over the 1-hop adjacency, multi-head, concatenated
/// heads, with a residual connection and layer norm.
struct GatLayerImpl : torch::nn::Module {
  GatLayerImpl(std::int64_t embedding, std::int64_t heads);
  torch::Tensor forward(const torch::Tensor& h, const torch::Tensor& adjacency);
  torch::Tensor forward(const torch::Tensor& h, const AttentionPairs& pairs);
  std::int64_t heads;
  torch::nn::Linear w{nullptr};
  torch::Tensor a_src, a_dst;  ///< [heads, embedding / heads]
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(GatLayer);

/// Neighbouring + frontier aggregation: node embeddings [B, N, E]. With `pointnet` the
/// neighbouring aggregation is h + relu(mix([p, max_nodes p])), p = point2(relu(point1(relu h)))
/// a shared per-node MLP, then layer norm (no graph edges are read).
/// The fixed-head networks read `summary` [B, summary_width()] instead: with `graph_pooling`
/// the mean and the max over each graph's nodes of q = W₂ ReLU(W₁ ReLU(h)); with `cnn_lstm`
/// the LSTM's last output over the CNN codes of the local maps, joined to the slots' features.
struct GraphTrunkImpl : torch::nn::Module {
  explicit GraphTrunkImpl(const NetworkConfig& config);
  torch::Tensor forward(const GraphBatch& batch);
  torch::Tensor summary(const GraphBatch& batch);
  std::int64_t summary_width() const;
  NetworkConfig config;
  torch::nn::Linear embed{nullptr};
  torch::nn::ModuleList gat, encoder, frontier;
  torch::nn::Linear point1{nullptr}, point2{nullptr}, mix{nullptr};  ///< pointnet only
  torch::nn::LayerNorm point_norm{nullptr};                          ///< pointnet only
  torch::nn::Linear pool1{nullptr}, pool2{nullptr};                  ///< graph_pooling only
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};                  ///< cnn_lstm only
  torch::nn::Linear code{nullptr};                                   ///< cnn_lstm only
  torch::nn::LSTM lstm{nullptr};                                     ///< cnn_lstm only
};
TORCH_MODULE(GraphTrunk);

/// Actor: logits [B, N] over the nodes, -inf off the action nodes. With `graph_pooling` or
/// `cnn_lstm` an MLP of the trunk's summary gives the slots' logits.
struct ActorImpl : torch::nn::Module {
  explicit ActorImpl(const NetworkConfig& config);
  torch::Tensor forward(const GraphBatch& batch);
  NetworkConfig config;
  GraphTrunk trunk{nullptr};
  torch::nn::Linear query{nullptr}, key{nullptr};  ///< attention trunks
  torch::nn::Linear head1{nullptr}, head2{nullptr};  ///< fixed heads (graph_pooling, cnn_lstm)
};
TORCH_MODULE(Actor);

/// Critic: Q values [B, N], one per node (meaningful on action nodes, 0 elsewhere).
struct CriticImpl : torch::nn::Module {
  explicit CriticImpl(const NetworkConfig& config);
  torch::Tensor forward(const GraphBatch& batch);
  NetworkConfig config;
  GraphTrunk trunk{nullptr};
  torch::nn::Linear hidden{nullptr}, value{nullptr};  ///< attention trunks
  torch::nn::Linear head1{nullptr}, head2{nullptr};   ///< fixed heads: one Q per slot
};
TORCH_MODULE(Critic);

/// The entries of a per-node row [N] at `input.action_indices`, as doubles.
std::vector<double> action_values(const torch::Tensor& row, const PolicyInput& input);

/// The actor's distribution over `input.action_indices` (one forward pass, no gradient).
std::vector<double> action_probabilities(const Actor& actor, const PolicyInput& input);

/// Log-probabilities [B, N] of the actor's logits (0 off the action nodes, not -inf, so that
/// p * log p sums stay finite).
torch::Tensor masked_log_softmax(const torch::Tensor& logits, const torch::Tensor& action_mask);

/// Copies every parameter and buffer of `from` into `to` (same architecture):
/// `tau` = 1 copies, else Polyak averaging to = (1 - tau) to + tau from.
void soft_update(torch::nn::Module& to, const torch::nn::Module& from, double tau);

/// Weights files: a torch archive holding the network config, a format tag and the actor's
/// parameters (and, for training checkpoints, more modules under their own prefixes).
inline constexpr const char* weights_format = "pegnav-learned-actor-v1";

/// Writes the actor (config + parameters) to `file`.
Result<void> save_actor(const Actor& actor, const std::string& file);
/// Reads an actor: refuses a missing or corrupt file, another format, a bad config, or a
/// parameter whose shape differs from what the stored config builds, naming file and tensor.
Result<Actor> load_actor(const std::string& file);

/// Flat (de)serialisation of a module's parameters and buffers under `prefix` (checkpoints
/// hold several modules). `read_module` checks every tensor's presence and shape.
void write_module(torch::serialize::OutputArchive& archive, const std::string& prefix,
                  const torch::nn::Module& module);
Result<void> read_module(torch::serialize::InputArchive& archive, const std::string& prefix,
                         torch::nn::Module& module, const std::string& file);
void write_config(torch::serialize::OutputArchive& archive, const NetworkConfig& config);
/// Opens `file` into `archive`; refuses a missing, truncated or non-torch file, naming it as
/// `kind` ("weights file", ...).
Result<void> load_archive(torch::serialize::InputArchive& archive, const std::string& file,
                          const std::string& kind);
Result<NetworkConfig> read_config(torch::serialize::InputArchive& archive,
                                  const std::string& file);

/// Number of scalar parameters.
std::int64_t parameter_count(const torch::nn::Module& m);

}  // namespace pegnav::learned
