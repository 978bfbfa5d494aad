name: fault_policy
kind: frontier_policy
version: 1.0.0
summary: Fault injection - nearest to the goal, except on one episode seed where it throws, returns an out-of-range action or sleeps.
