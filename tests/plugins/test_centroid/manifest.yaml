name: test_centroid
kind: graph_extractor
version: 1.0.0
summary: Tests only - one synthetic action node at the centroid of the frontier nodes (not a roadmap vertex).
