name: learned
kind: frontier_policy
version: 1.0.0
summary: Graph-attention actor trained with discrete SAC (paper, section V); weights from pegnav train.
