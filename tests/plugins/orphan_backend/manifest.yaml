name: orphan_backend
kind: frontier_policy
version: 0.0.1
summary: Broken on purpose - a split plugin whose backend was never built; creating it must fail with a message.
