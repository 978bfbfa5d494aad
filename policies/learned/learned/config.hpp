#pragma once
/// The learned policy's network sizes (torch-free, so that configs can be parsed and checked
/// without LibTorch).

#include <cstdint>
#include <string>
#include <tuple>

#include "pegnav/core/params.hpp"
#include "pegnav/core/policy_input.hpp"

namespace pegnav::learned {

/// Columns the planner inputs append at level 1 (learned/planner_inputs.hpp).
inline constexpr std::int64_t planner_feature_count = 4;
/// Columns level 2 appends after those: the layout of the belief around each node.
inline constexpr std::int64_t layout_feature_count = 4;

/// Input columns appended for a `planner_inputs` level (0, 1 or 2).
constexpr std::int64_t planner_columns(std::int64_t level) {
  return (level >= 1 ? planner_feature_count : 0) + (level >= 2 ? layout_feature_count : 0);
}

/// Direction slots of the `graph_pooling` head: the paper's eight, as many as the
/// `direction_actions` extractor appends.
inline constexpr std::int64_t direction_count = 8;
/// Weight slots of the `cnn_lstm` head, as many as the `local_maps` extractor appends.
inline constexpr std::int64_t weight_count = 8;

/// Network sizes. Stored in every weights file, so a file rebuilds the network it was made by.
struct NetworkConfig {
  std::int64_t embedding = 64;       ///< node embedding width
  std::int64_t heads = 4;            ///< attention heads (embedding % heads == 0)
  std::int64_t gat_layers = 1;       ///< GAT layers on the 1-hop edges
  std::int64_t encoder_layers = 2;   ///< node encoder layers (k-hop masked attention)
  std::int64_t frontier_layers = 1;  ///< frontier encoder layers (self-attention among actions)
  std::int64_t hops = 7;             ///< receptive field of the node encoder (edges)
  std::int64_t features = feature::count;  ///< input feature columns used
  /// 1: the policy appends the planner columns (learned/planner_inputs.hpp) before the
  /// network reads its `features` columns; 2: also the layout columns; 0: the paper's inputs
  /// only.
  std::int64_t planner_inputs = 0;
  /// 1: a PointNet graph-level feature (a per-node MLP max-pooled over the graph) joined to
  /// each node's own embedding, in place of the GAT layers and the node encoder (the paper's
  /// Ours-PointNet, Table III; gat_layers and encoder_layers must be 0); 0: graph attention.
  std::int64_t pointnet = 0;
  /// 1: the Graph Pooling baseline (paper, Table IV): a per-node MLP pooled (mean and max)
  /// over the whole graph, then an MLP to one output per direction slot, the graph's last
  /// `direction_count` nodes (graph extractor `direction_actions`); no attention, no edges
  /// (gat_layers, encoder_layers and frontier_layers must be 0, pointnet 0).
  std::int64_t graph_pooling = 0;
  /// 1: the CNN+LSTM baseline (paper, Table IV): a CNN over each of `map_frames` local maps of
  /// `map_cells`^2 grid nodes, an LSTM over the sequence, and an MLP of its last state with the
  /// slots' features to one output per weight slot (graph extractor `local_maps`, whose
  /// `frames` and `cells` must match); the other trunk keys as for graph_pooling.
  std::int64_t cnn_lstm = 0;
  std::int64_t map_frames = 4;  ///< cnn_lstm: local maps per input
  std::int64_t map_cells = 16;  ///< cnn_lstm: grid nodes per local map side

  static auto fields() {
    using C = NetworkConfig;
    return std::tuple{
        param("embedding", &C::embedding, "node embedding width").in(4, 1024),
        param("heads", &C::heads, "attention heads (divides embedding)").in(1, 64),
        param("gat_layers", &C::gat_layers, "graph-attention layers on 1-hop edges").in(0, 16),
        param("encoder_layers", &C::encoder_layers,
              "node encoder layers (attention within `hops` edges)")
            .in(0, 16),
        param("frontier_layers", &C::frontier_layers,
              "frontier encoder layers (self-attention among the action nodes)")
            .in(0, 16),
        param("hops", &C::hops, "receptive field of the node encoder (edges)").in(1, 64),
        param("features", &C::features, "input feature columns used").in(1, 64),
        param("planner_inputs", &C::planner_inputs,
              "1: append the planner columns (roadmap distance, optimistic geodesic, "
              "excess, unknown part); 2: also the layout columns (unknown and occupied "
              "fractions around the node)")
            .in(0, 2),
        param("pointnet", &C::pointnet,
              "1: a PointNet graph-level feature joined to the node embeddings in place of "
              "graph attention (gat_layers and encoder_layers 0)")
            .in(0, 1),
        param("graph_pooling", &C::graph_pooling,
              "1: the Graph Pooling baseline: the graph pooled into one vector, mapped to "
              "the eight direction slots of the direction_actions extractor (gat_layers, "
              "encoder_layers, frontier_layers and pointnet 0)")
            .in(0, 1),
        param("cnn_lstm", &C::cnn_lstm,
              "1: the CNN+LSTM baseline: a CNN per local map, an LSTM over the sequence, mapped "
              "to the eight weight slots of the local_maps extractor (gat_layers, "
              "encoder_layers, frontier_layers, pointnet and graph_pooling 0)")
            .in(0, 1),
        param("map_frames", &C::map_frames, "cnn_lstm: local maps per input").in(1, 16),
        param("map_cells", &C::map_cells,
              "cnn_lstm: grid nodes per local map side (a multiple of 4)")
            .in(4, 64)};
  }
  Result<void> validate() const {
    const std::int64_t available = feature::count + planner_columns(planner_inputs);
    if (features > available)
      return make_error(Errc::invalid_input,
                        "features (" + std::to_string(features) + ") exceeds the " +
                            std::to_string(available) + " input columns" +
                            (planner_inputs ? "" : " (planner_inputs is 0)"));
    if (pointnet == 1 && (gat_layers != 0 || encoder_layers != 0))
      return make_error(Errc::invalid_input,
                        "pointnet 1 replaces the graph attention: gat_layers and encoder_layers "
                        "must be 0 (they are " +
                            std::to_string(gat_layers) + " and " + std::to_string(encoder_layers) +
                            ")");
    if ((graph_pooling == 1 || cnn_lstm == 1) &&
        (gat_layers != 0 || encoder_layers != 0 || frontier_layers != 0 || pointnet != 0 ||
         graph_pooling + cnn_lstm > 1))
      return make_error(Errc::invalid_input,
                        std::string(graph_pooling ? "graph_pooling" : "cnn_lstm") +
                            " 1 replaces the graph network: gat_layers, encoder_layers, "
                            "frontier_layers and pointnet must be 0, and only one of "
                            "graph_pooling and cnn_lstm 1 (they are " +
                            std::to_string(gat_layers) + ", " + std::to_string(encoder_layers) +
                            ", " + std::to_string(frontier_layers) + ", " +
                            std::to_string(pointnet) + ", " + std::to_string(graph_pooling) +
                            " and " + std::to_string(cnn_lstm) + ")");
    if (map_cells % 4 != 0)
      return make_error(Errc::invalid_input,
                        "map_cells (" + std::to_string(map_cells) + ") must be a multiple of 4");
    if (embedding % heads != 0)
      return make_error(Errc::invalid_input,
                        "embedding (" + std::to_string(embedding) +
                            ") must be a multiple of heads (" + std::to_string(heads) + ")");
    return ok();
  }
  /// Output slots of a fixed-head network (graph_pooling, cnn_lstm); 0 for the others.
  std::int64_t slots() const {
    return graph_pooling ? direction_count : cnn_lstm ? weight_count : 0;
  }
  bool operator==(const NetworkConfig&) const = default;
};

}  // namespace pegnav::learned
