# Baseline CNN+LSTM (PAPER.md, Table IV, after its reference [4]): a CNN over each of the last
# four egocentric local occupancy maps (taken 5 m of driving apart; free, occupied and frontier
# cells), an LSTM over the sequence, and a choice among eight weights w of the frontier score
# w * travel distance + (1 - w) * goal distance — graph extractor `local_maps`, network
# `cnn_lstm: 1` (docs/learned.md). Trained by scripts/train-paper (row cnn_lstm: train.yaml with
# the extractor, the network keys and no planner inputs, the shipped model's budget) — the
# shipped model lib/pegnav/models/learned_cnn_lstm.pt (results/training/paper/cnn_lstm/).
extends: learned.yaml
navigator:
  graph_extractor: {plugin: local_maps}
  frontier_policy: {plugin: learned, model: learned_cnn_lstm}
