name: local_maps
kind: graph_extractor
version: 1.0.0
summary: CNN+LSTM baseline input - the last egocentric local occupancy maps (free, occupied, frontier per cell) as grid nodes, then eight weight slots, each the frontier that minimises w * travel + (1 - w) * goal distance for its weight w.
