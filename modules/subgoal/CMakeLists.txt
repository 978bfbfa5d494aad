# Learned subgoal planning's torch-free parts (issue 19, docs/subgoal.md): the ground-truth
# labels of frontiers and the expected-cost search over frontier orderings.
pegnav_add_module(subgoal
  SOURCES src/labels.cpp src/search.cpp
  PUBLIC_DEPS pegnav::core pegnav::world pegnav::geodesic)

pegnav_add_tests(subgoal_tests
  SOURCES test/labels_test.cpp test/search_test.cpp
  DEPS pegnav::subgoal)
