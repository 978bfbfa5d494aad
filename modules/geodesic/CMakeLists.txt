# The geodesic cost of frontier nodes that the optimistic, oracle and learned policies and the
# trainer share (docs/policies.md).
pegnav_add_module(geodesic
  SOURCES src/geodesic_cost.cpp
  PUBLIC_DEPS pegnav::core pegnav::world)

pegnav_add_tests(geodesic_tests
  SOURCES test/geodesic_cost_test.cpp
  DEPS pegnav::geodesic)
