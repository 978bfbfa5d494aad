name: fault_extractor
kind: graph_extractor
version: 1.0.0
summary: Fault injection - the robot node joined to every frontier node, with NaN features.
