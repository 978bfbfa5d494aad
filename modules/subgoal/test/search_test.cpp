// The expected-cost planner over frontier orderings: the dynamic programme against every
// permutation, hand cases, unreachable frontiers and refusals.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include "pegnav/subgoal/search.hpp"

using namespace pegnav;
using namespace pegnav::subgoal;

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

TEST_CASE("best_ordering finds the cheapest ordering of every permutation", "[subgoal][search]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> dist(1.0, 30.0), p(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 6);
    std::vector<double> to(n), between(n * n, 0.0);
    std::vector<FrontierEstimate> e(n);
    for (std::size_t i = 0; i < n; ++i) {
      to[i] = dist(rng);
      e[i] = {trial % 5 == 0 ? std::round(p(rng)) : p(rng), dist(rng), 2.0 * dist(rng)};
      for (std::size_t j = 0; j < i; ++j) between[i * n + j] = between[j * n + i] = dist(rng);
    }
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    double best = inf;
    std::vector<double> first_best(n, inf);
    do {
      const double c = ordering_cost(order, to, between, e);
      best = std::min(best, c);
      first_best[order[0]] = std::min(first_best[order[0]], c);
    } while (std::next_permutation(order.begin(), order.end()));
    auto r = best_ordering(to, between, e, n);
    REQUIRE(r);
    CAPTURE(trial, n);
    CHECK(r->cost == Approx(best).epsilon(1e-12));
    CHECK(first_best[r->first] == Approx(best).epsilon(1e-12));
  }
}

TEST_CASE("best_ordering weighs a likely far frontier against an unlikely near one",
          "[subgoal][search]") {
  // A: 2 m away, 10 % likely, 40 m to explore and come back. B: 10 m away, 90 % likely.
  const std::vector<double> to{2.0, 10.0}, between{0.0, 11.0, 11.0, 0.0};
  std::vector<FrontierEstimate> e{{0.1, 5.0, 40.0}, {0.9, 5.0, 40.0}};
  auto r = best_ordering(to, between, e);
  REQUIRE(r);
  CHECK(r->first == 1);  // B first: 10 + 4.5 + 0.1 (40 + 11 + ...) beats 2 + 0.5 + 0.9 (40 + ...)
  const std::size_t ab[] = {0, 1}, ba[] = {1, 0};
  CHECK(r->cost == Approx(std::min(ordering_cost(ab, to, between, e),
                                   ordering_cost(ba, to, between, e))));
  // A sure thing nearby is taken at once, whatever comes after (0 * inf counts 0).
  e[0] = {1.0, 5.0, inf};
  auto sure = best_ordering(to, between, e);
  REQUIRE(sure);
  CHECK(sure->first == 0);
  CHECK(sure->cost == Approx(7.0));
}

TEST_CASE("best_ordering leaves out unreachable frontiers and keeps the cheapest few",
          "[subgoal][search]") {
  const std::vector<double> to{inf, 4.0, 6.0, 50.0};
  std::vector<double> between(16, 3.0);
  for (std::size_t i = 0; i < 4; ++i) between[i * 4 + i] = 0.0;
  const std::vector<FrontierEstimate> e(4, FrontierEstimate{0.5, 10.0, 20.0});
  auto r = best_ordering(to, between, e, 2);
  REQUIRE(r);
  CHECK(r->first == 1);
  CHECK(std::isfinite(r->cost));
  const std::vector<double> none{inf, inf};
  const std::vector<double> b2{0.0, 1.0, 1.0, 0.0};
  const std::vector<FrontierEstimate> e2(2, FrontierEstimate{0.5, 1.0, 1.0});
  auto all = best_ordering(none, b2, e2);
  REQUIRE(all);
  CHECK(all->first == 0);
  CHECK(std::isinf(all->cost));
}

TEST_CASE("best_ordering refuses inputs it cannot plan with", "[subgoal][search]") {
  const std::vector<double> to{1.0, 2.0}, between{0.0, 1.0, 1.0, 0.0};
  const std::vector<FrontierEstimate> ok{{0.5, 1.0, 1.0}, {0.5, 1.0, 1.0}};
  CHECK_FALSE(best_ordering({}, {}, {}));
  CHECK_FALSE(best_ordering(to, std::vector<double>{0.0}, ok));
  CHECK_FALSE(best_ordering(to, between, std::vector<FrontierEstimate>(1)));
  CHECK_FALSE(best_ordering(to, between, ok, 0));
  CHECK_FALSE(best_ordering(to, between, ok, 17));
  for (const FrontierEstimate bad : {FrontierEstimate{1.5, 1.0, 1.0}, FrontierEstimate{0.5, -1.0, 1.0},
                                     FrontierEstimate{0.5, 1.0, std::nan("")}}) {
    const std::vector<FrontierEstimate> e{ok[0], bad};
    auto r = best_ordering(to, between, e);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains("frontier 1"));
  }
}
