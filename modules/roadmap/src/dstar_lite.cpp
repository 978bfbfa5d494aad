#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <tuple>

#include "pegnav/roadmap/planning.hpp"

// D* Lite in the optimised form of Koenig and Likhachev's paper (their Fig. 4), searching from
// the target towards the start so that the start may move. g is the kept distance to the
// target, rhs the one-step lookahead (0 at the target, else the least edge length + g over the
// neighbours); a vertex is consistent when they agree. The open list is a binary heap with
// duplicates: an entry whose vertex has become consistent, or whose key is out of date, is
// dropped or re-queued when it comes to the top, which is what the paper's UpdateVertex and
// "k_old < CalculateKey(u)" steps do with a keyed heap.

namespace pegnav {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// The last edge of the graph's edge list, (0, 0) when it has none.
std::pair<RoadmapVertex, RoadmapVertex> last_edge(const Roadmap& g) {
  auto [first, end] = boost::edges(g);
  if (first == end) return {0, 0};
  --end;
  return {boost::source(*end, g), boost::target(*end, g)};
}

}  // namespace

DStarLite::Key DStarLite::key(RoadmapVertex v) const {
  const double k2 = std::min(g_[v], rhs_[v]);
  return {k2 + distance((*graph_)[v].position, start_position_) + km_, k2};
}

void DStarLite::touch(RoadmapVertex v) {
  if (g_[v] == rhs_[v]) return;
  open_.emplace_back(key(v), v);
  std::push_heap(open_.begin(), open_.end(), std::greater<>());
}

void DStarLite::recompute(const Roadmap& g, RoadmapVertex u) {
  double best = inf;
  for (const auto e : boost::make_iterator_range(boost::out_edges(u, g)))
    best = std::min(best, g[e].length + g_[boost::target(e, g)]);
  rhs_[u] = best;
}

void DStarLite::relax_into(RoadmapVertex u, RoadmapVertex v, double length) {
  if (u == target_) return;
  const double via = length + g_[v];
  if (via < rhs_[u]) {
    rhs_[u] = via;
    touch(u);
  }
}

void DStarLite::restart(const Roadmap& g, RoadmapVertex from, RoadmapVertex to) {
  const auto n = boost::num_vertices(g);
  g_.assign(n, inf);
  rhs_.assign(n, inf);
  open_.clear();
  graph_ = &g;
  target_ = to;
  start_ = from;
  start_position_ = g[from].position;
  km_ = 0.0;
  edges_ = boost::num_edges(g);
  std::tie(last_source_, last_target_) = last_edge(g);
  valid_ = true;
  rhs_[to] = 0.0;
  touch(to);
}

bool DStarLite::follow(const Roadmap& g) {
  const auto n = boost::num_vertices(g);
  const auto m = boost::num_edges(g);
  if (!valid_ || graph_ != &g || n < g_.size() || m < edges_) return false;
  auto [first, from] = boost::edges(g);
  for (std::size_t k = m; k > edges_; --k) --from;
  if (edges_ > 0) {  // the edge before the new ones must be the last one seen
    if (from == first) return false;
    auto last = from;
    --last;
    if (boost::source(*last, g) != last_source_ || boost::target(*last, g) != last_target_)
      return false;
  }
  g_.resize(n, inf);
  rhs_.resize(n, inf);
  for (auto e = from, end = boost::edges(g).second; e != end; ++e) {
    const RoadmapVertex a = boost::source(*e, g), b = boost::target(*e, g);
    relax_into(a, b, g[*e].length);
    relax_into(b, a, g[*e].length);
  }
  edges_ = m;
  std::tie(last_source_, last_target_) = last_edge(g);
  return true;
}

void DStarLite::edge_removed(const Roadmap& g, RoadmapVertex a, RoadmapVertex b, double length) {
  if (!valid_ || graph_ != &g || a >= g_.size() || b >= g_.size()) return;
  edges_ = boost::num_edges(g);
  std::tie(last_source_, last_target_) = last_edge(g);
  for (const auto& [u, w] : {std::pair{a, b}, std::pair{b, a}}) {
    if (u == target_ || rhs_[u] != length + g_[w]) continue;  // u's lookahead was not via w
    recompute(g, u);
    touch(u);
  }
}

void DStarLite::search(const Roadmap& g, RoadmapVertex from) {
  expanded_ = 0;
  const auto pop = [&] {
    std::pop_heap(open_.begin(), open_.end(), std::greater<>());
    open_.pop_back();
  };
  while (!open_.empty()) {
    const auto [k_old, u] = open_.front();
    if (g_[u] == rhs_[u]) {  // consistent since it was queued
      pop();
      continue;
    }
    if (!(k_old < key(from)) && rhs_[from] == g_[from]) break;
    pop();
    const Key k_new = key(u);
    if (k_old != k_new) {  // queued under an older k_m or an older distance
      open_.emplace_back(k_new, u);
      std::push_heap(open_.begin(), open_.end(), std::greater<>());
      continue;
    }
    ++expanded_;
    if (g_[u] > rhs_[u]) {  // over-consistent: its distance is final now
      g_[u] = rhs_[u];
      for (const auto e : boost::make_iterator_range(boost::out_edges(u, g)))
        relax_into(boost::target(e, g), u, g[e].length);
    } else {  // under-consistent: an edge it relied on went; everything via it is redone
      const double g_old = g_[u];
      g_[u] = inf;
      for (const auto e : boost::make_iterator_range(boost::out_edges(u, g))) {
        const RoadmapVertex p = boost::target(e, g);
        if (p != target_ && rhs_[p] == g[e].length + g_old) {
          recompute(g, p);
          touch(p);
        }
      }
      if (u != target_) recompute(g, u);
      touch(u);
    }
  }
}

std::optional<std::vector<RoadmapVertex>> DStarLite::extract(const Roadmap& g,
                                                             RoadmapVertex from) const {
  if (std::isinf(g_[from]) || g_[from] != rhs_[from]) return std::nullopt;
  std::vector<RoadmapVertex> path{from};
  const std::size_t n = boost::num_vertices(g);
  for (RoadmapVertex s = from; s != target_;) {
    double best = inf;
    RoadmapVertex next = no_vertex;
    for (const auto e : boost::make_iterator_range(boost::out_edges(s, g))) {
      const double c = g[e].length + g_[boost::target(e, g)];
      if (c < best) {
        best = c;
        next = boost::target(e, g);
      }
    }
    if (next == no_vertex || path.size() > n) return std::nullopt;
    path.push_back(next);
    s = next;
  }
  return path;
}

std::optional<std::vector<RoadmapVertex>> DStarLite::path(const Roadmap& g, RoadmapVertex from,
                                                          RoadmapVertex to) {
  const auto n = boost::num_vertices(g);
  expanded_ = 0;
  if (from >= n || to >= n) return std::nullopt;
  if (from == to) return std::vector<RoadmapVertex>{from};
  if (to != target_ || !follow(g)) {
    restart(g, from, to);
  } else if (from != start_) {
    km_ += distance(start_position_, g[from].position);
    start_ = from;
    start_position_ = g[from].position;
  }
  search(g, from);
  if (std::isinf(g_[from])) return std::nullopt;
  // The kept distance is exact once the start is consistent; a path that does not add up to
  // it means the greedy walk met a vertex the search left inconsistent: search afresh, and
  // fall back to A* if even that disagrees.
  const auto agrees = [&](const std::optional<std::vector<RoadmapVertex>>& p) {
    return p && std::abs(path_length(g, *p) - g_[from]) <= 1e-9 * std::max(1.0, g_[from]);
  };
  auto p = extract(g, from);
  if (agrees(p)) return p;
  restart(g, from, to);
  search(g, from);
  p = extract(g, from);
  if (agrees(p)) return p;
  valid_ = false;
  return astar(g, from, to);
}

}  // namespace pegnav
