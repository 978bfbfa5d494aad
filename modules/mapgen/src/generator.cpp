#include "pegnav/mapgen/generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pegnav/core/random.hpp"
#include "pegnav/world/geodesic.hpp"

namespace pegnav {

namespace {

/// Seeds of the layout and of the goal draw are decorrelated per level, so that
/// `easy:7` and `complex:7` do not share their first rooms.
constexpr std::uint64_t level_salt(Difficulty d) {
  return d == Difficulty::easy     ? 0x6561737900000000ull
         : d == Difficulty::medium ? 0x6d65646900000000ull
                                   : 0x636f6d7000000000ull;
}
constexpr std::uint64_t goal_salt = 0x676f616c5f736565ull;
constexpr std::uint64_t tunnel_salt = 0x74756e6e656c0000ull;

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;  ///< tiles; (x, y) is the lower-left tile
  double cx() const { return x + 0.5 * w; }
  double cy() const { return y + 0.5 * h; }
};

/// The layout on the tile lattice: true = free.
class TileMap {
 public:
  TileMap(int w, int h) : w_(w), h_(h), free_(static_cast<std::size_t>(w) * h, 0) {}

  int width() const { return w_; }
  int height() const { return h_; }
  bool free(int x, int y) const {
    return x >= 0 && y >= 0 && x < w_ && y < h_ && free_[idx(x, y)] != 0;
  }
  void carve(Rect r) {
    for (int y = std::max(r.y, 0); y < std::min(r.y + r.h, h_); ++y)
      for (int x = std::max(r.x, 0); x < std::min(r.x + r.w, w_); ++x) {
        if (!free_[idx(x, y)]) ++count_;
        free_[idx(x, y)] = 1;
      }
  }
  /// True when every tile of `r` lies on the map and is rock.
  bool rock(Rect r) const {
    if (r.x < 0 || r.y < 0 || r.x + r.w > w_ || r.y + r.h > h_) return false;
    for (int y = r.y; y < r.y + r.h; ++y)
      for (int x = r.x; x < r.x + r.w; ++x)
        if (free_[idx(x, y)]) return false;
    return true;
  }
  /// True when every tile of `r` lies on the map and is rock or inside `a` or `b`.
  bool rock_except(Rect r, Rect a, Rect b) const {
    if (r.x < 0 || r.y < 0 || r.x + r.w > w_ || r.y + r.h > h_) return false;
    auto in = [](const Rect& q, int x, int y) {
      return x >= q.x && y >= q.y && x < q.x + q.w && y < q.y + q.h;
    };
    for (int y = r.y; y < r.y + r.h; ++y)
      for (int x = r.x; x < r.x + r.w; ++x)
        if (free_[idx(x, y)] && !in(a, x, y) && !in(b, x, y)) return false;
    return true;
  }
  long free_count() const { return count_; }

 private:
  std::size_t idx(int x, int y) const { return static_cast<std::size_t>(y) * w_ + x; }
  int w_, h_;
  std::vector<unsigned char> free_;
  long count_ = 0;
};

Rect grow(Rect r, int by) {
  return {r.x - by, r.y - by, r.w + 2 * by, r.h + 2 * by};
}

/// Even tile offset in [0, span], so that rooms and corridors stay on the dataset's 32-px
/// lattice (its rooms start on even tiles).
int even_offset(std::mt19937_64& rng, int span) {
  return span <= 0 ? 0 : 2 * uniform_int(rng, 0, span / 2);
}

struct Layout {
  const GeneratorParams& p;
  TileMap map;
  std::vector<Rect> rooms;
  std::vector<std::vector<std::size_t>> links;  ///< rooms joined by a corridor or a merge
  int last_side = -1;          ///< side the last attached room's corridor left its room through
  int lo_x, lo_y, hi_x, hi_y;  ///< inner region [lo, hi) in tiles

  explicit Layout(const GeneratorParams& params)
      : p(params),
        map(params.width / params.tile, params.height / params.tile),
        lo_x(params.margin),
        lo_y(params.margin),
        hi_x(params.width / params.tile - params.margin),
        hi_y(params.height / params.tile - params.margin) {}

  double free_fraction() const {
    const double t2 = static_cast<double>(p.tile) * p.tile;
    return static_cast<double>(map.free_count()) * t2 / (static_cast<double>(p.width) * p.height);
  }

  void link(std::size_t a, std::size_t b) {
    links.resize(rooms.size());
    links[a].push_back(b);
    links[b].push_back(a);
  }

  /// Indices of the other rooms by distance between centres to room i.
  std::vector<std::size_t> nearest_to(std::size_t i) const {
    const Rect& r = rooms[i];
    std::vector<std::size_t> order;
    for (std::size_t j = 0; j < rooms.size(); ++j)
      if (j != i) order.push_back(j);
    auto d2 = [&](std::size_t j) {
      const double dx = rooms[j].cx() - r.cx(), dy = rooms[j].cy() - r.cy();
      return dx * dx + dy * dy;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return d2(a) < d2(b); });
    return order;
  }

  /// Corridor from room i to one of the `choices` nearest rooms it is not linked with yet.
  void close_loop(std::mt19937_64& rng, std::size_t i, int choices) {
    links.resize(rooms.size());
    std::vector<std::size_t> candidates;
    for (const std::size_t j : nearest_to(i)) {
      if (std::find(links[i].begin(), links[i].end(), j) != links[i].end()) continue;
      candidates.push_back(j);
      if (static_cast<int>(candidates.size()) == choices) break;
    }
    if (candidates.empty()) return;
    const std::size_t j = candidates[static_cast<std::size_t>(
        uniform_int(rng, 0, static_cast<int>(candidates.size()) - 1))];
    connect(rng, rooms[i], rooms[j]);
    link(i, j);
  }

  /// Openings of room i: runs of free tiles on the ring of tiles around it. A room with one
  /// opening is a dead end whatever the corridor graph says (two corridors may leave through
  /// the same opening).
  int openings(std::size_t i) const {
    const Rect& r = rooms[i];
    std::vector<bool> ring;
    for (int x = r.x - 1; x <= r.x + r.w; ++x) ring.push_back(map.free(x, r.y - 1));
    for (int y = r.y; y <= r.y + r.h; ++y) ring.push_back(map.free(r.x + r.w, y));
    for (int x = r.x + r.w - 1; x >= r.x - 1; --x) ring.push_back(map.free(x, r.y + r.h));
    for (int y = r.y + r.h - 1; y >= r.y; --y) ring.push_back(map.free(r.x - 1, y));
    int runs = 0;
    for (std::size_t k = 0; k < ring.size(); ++k)
      runs += (ring[k] && !ring[(k + ring.size() - 1) % ring.size()]) ? 1 : 0;
    return runs;
  }

  /// A room of random size at a random even position, clear of free space by room_gap.
  bool add_room(std::mt19937_64& rng, const LevelParams& lv) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      Rect r;
      r.w = uniform_int(rng, lv.room_min, lv.room_max);
      r.h = uniform_int(rng, lv.room_min, lv.room_max);
      const int sx = hi_x - lo_x - r.w, sy = hi_y - lo_y - r.h;
      if (sx < 0 || sy < 0) continue;
      r.x = lo_x + even_offset(rng, sx);
      r.y = lo_y + even_offset(rng, sy);
      Rect clear = grow(r, p.room_gap);
      clear.x = std::max(clear.x, 0);
      clear.y = std::max(clear.y, 0);
      clear.w = std::min(clear.x + clear.w, map.width()) - clear.x;
      clear.h = std::min(clear.y + clear.h, map.height()) - clear.y;
      if (!map.rock(clear)) continue;
      map.carve(r);
      rooms.push_back(r);
      return true;
    }
    return false;
  }

  /// A room joined to an existing room (the newest one with `chain_probability`) by a straight
  /// corridor of `link_min`..`link_max` tiles through a random side, or merged into it: the
  /// dataset's corridors are mostly straight and short, which keeps its start-goal paths close to
  /// straight lines (geodesic / Euclidean ~ 1.1-1.4).
  bool attach_room(std::mt19937_64& rng, const LevelParams& lv) {
    const int c = p.corridor;
    for (int attempt = 0; attempt < 300; ++attempt) {
      const bool chain = bernoulli(rng, lv.chain_probability);
      const auto from_index =
          chain ? rooms.size() - 1
                : static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(rooms.size()) - 1));
      const Rect from = rooms[from_index];
      const int side = (chain && last_side >= 0 && bernoulli(rng, lv.straight_probability))
                           ? last_side
                           : uniform_int(rng, 0, 3);
      const int len = bernoulli(rng, lv.merge_probability)
                          ? -uniform_int(rng, 0, lv.room_min / 2)
                          : uniform_int(rng, lv.link_min, lv.link_max);
      Rect r;
      r.w = uniform_int(rng, lv.room_min, lv.room_max);
      r.h = uniform_int(rng, lv.room_min, lv.room_max);
      Rect corridor;
      if (side < 2) {  // east / west: the rooms overlap in y by at least a corridor width
        r.y = from.y + uniform_int(rng, c - r.h, from.h - c);
        const int lo = std::max(from.y, r.y), hi = std::min(from.y + from.h, r.y + r.h) - c;
        const int cy = lo + uniform_int(rng, 0, hi - lo);
        if (side == 0) {
          r.x = from.x + from.w + len;
          corridor = {from.x + from.w, cy, len, c};
        } else {
          r.x = from.x - len - r.w;
          corridor = {from.x - len, cy, len, c};
        }
      } else {  // north / south
        r.x = from.x + uniform_int(rng, c - r.w, from.w - c);
        const int lo = std::max(from.x, r.x), hi = std::min(from.x + from.w, r.x + r.w) - c;
        const int cx = lo + uniform_int(rng, 0, hi - lo);
        if (side == 2) {
          r.y = from.y + from.h + len;
          corridor = {cx, from.y + from.h, c, len};
        } else {
          r.y = from.y - len - r.h;
          corridor = {cx, from.y - len, c, len};
        }
      }
      if (len <= 0) corridor = Rect{};
      if (r.x < lo_x || r.y < lo_y || r.x + r.w > hi_x || r.y + r.h > hi_y) continue;
      // Clear of all free space by room_gap, except where it meets its parent and corridor.
      if (!map.rock_except(grow(r, p.room_gap), from, corridor) ||
          !map.rock_except(corridor, from, from))
        continue;
      map.carve(r);
      map.carve(corridor);
      rooms.push_back(r);
      link(rooms.size() - 1, from_index);
      last_side = side;
      return true;
    }
    return false;
  }

  /// A point (lower-left tile of a corridor-wide square) inside room r.
  std::pair<int, int> anchor(std::mt19937_64& rng, const Rect& r) const {
    return {r.x + even_offset(rng, r.w - p.corridor), r.y + even_offset(rng, r.h - p.corridor)};
  }

  /// An L-shaped corridor between two rooms, bending at a random end.
  void connect(std::mt19937_64& rng, const Rect& a, const Rect& b) {
    const auto [ax, ay] = anchor(rng, a);
    const auto [bx, by] = anchor(rng, b);
    const int c = p.corridor;
    if (bernoulli(rng, 0.5)) {
      map.carve({std::min(ax, bx), ay, std::abs(ax - bx) + c, c});
      map.carve({bx, std::min(ay, by), c, std::abs(ay - by) + c});
    } else {
      map.carve({ax, std::min(ay, by), c, std::abs(ay - by) + c});
      map.carve({std::min(ax, bx), by, std::abs(ax - bx) + c, c});
    }
  }

  /// A straight blind corridor leaving room r through a random side, kept one tile away from
  /// other free space so that it stays a dead end.
  void add_stub(std::mt19937_64& rng, const Rect& r, const LevelParams& lv) {
    const int c = p.corridor;
    const int len = uniform_int(rng, lv.stub_min, lv.stub_max);
    const int first = uniform_int(rng, 0, 3);
    for (int k = 0; k < 4; ++k) {
      Rect s, clear;
      switch ((first + k) % 4) {
        case 0: {  // +x
          const int y = r.y + even_offset(rng, r.h - c);
          s = {r.x + r.w, y, len, c};
          clear = {s.x, y - 1, len + 1, c + 2};
        } break;
        case 1: {  // -x
          const int y = r.y + even_offset(rng, r.h - c);
          s = {r.x - len, y, len, c};
          clear = {s.x - 1, y - 1, len + 1, c + 2};
        } break;
        case 2: {  // +y
          const int x = r.x + even_offset(rng, r.w - c);
          s = {x, r.y + r.h, c, len};
          clear = {x - 1, s.y, c + 2, len + 1};
        } break;
        default: {  // -y
          const int x = r.x + even_offset(rng, r.w - c);
          s = {x, r.y - len, c, len};
          clear = {x - 1, s.y - 1, c + 2, len + 1};
        } break;
      }
      if (s.x < lo_x || s.y < lo_y || s.x + s.w > hi_x || s.y + s.h > hi_y) continue;
      if (!map.rock(clear)) continue;
      map.carve(s);
      return;
    }
  }

  OccupancyGrid render() const {
    OccupancyGrid g(p.width, p.height, p.resolution, {0.0, 0.0}, Cell::occupied);
    for (int ty = 0; ty < map.height(); ++ty)
      for (int tx = 0; tx < map.width(); ++tx) {
        if (!map.free(tx, ty)) continue;
        for (int y = ty * p.tile; y < (ty + 1) * p.tile; ++y)
          for (int x = tx * p.tile; x < (tx + 1) * p.tile; ++x) g.set({x, y}, Cell::free);
      }
    return g;
  }
};

/// Lower-left cell of the block centred on the cell corner nearest to p.
CellIndex block_corner(const OccupancyGrid& g, Point2 p, int block) {
  const int cx = static_cast<int>(std::lround((p.x - g.origin().x) / g.resolution()));
  const int cy = static_cast<int>(std::lround((p.y - g.origin().y) / g.resolution()));
  return {cx - block / 2, cy - block / 2};
}

/// p moved to the nearest cell corner: the centre of an even block, which is what the PNG
/// encoding can represent exactly (the start / target block's centre).
Point2 snap_to_corner(const OccupancyGrid& g, Point2 p) {
  const double r = g.resolution();
  return {g.origin().x + std::round((p.x - g.origin().x) / r) * r,
          g.origin().y + std::round((p.y - g.origin().y) / r) * r};
}

bool block_free(const OccupancyGrid& g, Point2 p, int block) {
  const CellIndex c0 = block_corner(g, p, block);
  for (int y = c0.y; y < c0.y + block; ++y)
    for (int x = c0.x; x < c0.x + block; ++x)
      if (g.at(CellIndex{x, y}) != Cell::free) return false;
  return true;
}

bool blocks_overlap(const OccupancyGrid& g, Point2 a, Point2 b, int block) {
  const CellIndex ca = block_corner(g, a, block), cb = block_corner(g, b, block);
  return std::abs(ca.x - cb.x) < block && std::abs(ca.y - cb.y) < block;
}

/// Centre of a tile: a cell corner, since tiles are even.
Point2 tile_centre(const GeneratorParams& p, int tx, int ty) {
  return {(tx * p.tile + p.tile / 2) * p.resolution, (ty * p.tile + p.tile / 2) * p.resolution};
}

/// A uniformly drawn free tile whose block is free.
Result<Point2> pick_start(const GeneratorParams& p, const TileMap& map, const OccupancyGrid& g,
                          std::mt19937_64& rng) {
  std::vector<std::pair<int, int>> candidates;
  for (int ty = 0; ty < map.height(); ++ty)
    for (int tx = 0; tx < map.width(); ++tx)
      if (map.free(tx, ty) && block_free(g, tile_centre(p, tx, ty), p.block))
        candidates.emplace_back(tx, ty);
  if (candidates.empty())
    return make_error(Errc::internal, "generator: no free tile can hold the start block");
  const auto [tx, ty] = candidates[static_cast<std::size_t>(
      uniform_int(rng, 0, static_cast<int>(candidates.size()) - 1))];
  return tile_centre(p, tx, ty);
}

/// The goal by world's 60 % geodesic rule, redrawn (with derived seeds) until its block is
/// free and apart from the start block.
Result<Point2> place_goal(const GeneratorParams& p, const OccupancyGrid& g, Point2 start,
                          std::uint64_t seed) {
  constexpr int tries = 64;
  for (int k = 0; k < tries; ++k) {
    auto goal = sample_goal(g, start, derive_seed(seed ^ goal_salt) + static_cast<std::uint64_t>(k),
                            p.goal_fraction, 0.0);
    if (!goal) return std::move(goal).error().with_context("generator: goal");
    const Point2 q = snap_to_corner(g, *goal);
    if (block_free(g, q, p.block) && !blocks_overlap(g, q, start, p.block)) return q;
  }
  return make_error(Errc::internal, "generator: no goal with a free " + std::to_string(p.block) +
                                        "-cell block after " + std::to_string(tries) + " draws");
}

Result<void> check_level(const LevelParams& lv, std::string_view name, const GeneratorParams& p) {
  const std::string f = "GeneratorParams." + std::string(name) + ".";
  auto bad = [&](const std::string& field, const std::string& why) -> Result<void> {
    return make_error(Errc::invalid_input, f + field + ": " + why);
  };
  if (!(lv.free_target > 0.0 && lv.free_target < 0.9)) return bad("free_target", "not in (0, 0.9)");
  if (!(lv.free_spread >= 0.0 && lv.free_spread < lv.free_target))
    return bad("free_spread", "not in [0, free_target)");
  if (lv.room_min < p.corridor) return bad("room_min", "smaller than the corridor width");
  if (lv.room_max < lv.room_min) return bad("room_max", "smaller than room_min");
  if (!(lv.loop_probability >= 0.0 && lv.loop_probability <= 1.0))
    return bad("loop_probability", "not in [0, 1]");
  if (!(lv.stub_probability >= 0.0 && lv.stub_probability <= 1.0))
    return bad("stub_probability", "not in [0, 1]");
  if (!(lv.leaf_link_probability >= 0.0 && lv.leaf_link_probability <= 1.0))
    return bad("leaf_link_probability", "not in [0, 1]");
  if (!(lv.scatter_probability >= 0.0 && lv.scatter_probability <= 1.0))
    return bad("scatter_probability", "not in [0, 1]");
  if (!(lv.ring_probability >= 0.0 && lv.ring_probability <= 1.0))
    return bad("ring_probability", "not in [0, 1]");
  if (lv.loop_choices < 1 || lv.loop_choices > 8) return bad("loop_choices", "not in [1, 8]");
  if (lv.stub_min < 1) return bad("stub_min", "must be >= 1");
  if (lv.stub_max < lv.stub_min) return bad("stub_max", "smaller than stub_min");
  if (lv.link_min < 1) return bad("link_min", "must be >= 1");
  if (!(lv.merge_probability >= 0.0 && lv.merge_probability <= 1.0))
    return bad("merge_probability", "not in [0, 1]");
  if (lv.link_max < lv.link_min) return bad("link_max", "smaller than link_min");
  if (!(lv.chain_probability >= 0.0 && lv.chain_probability <= 1.0))
    return bad("chain_probability", "not in [0, 1]");
  if (!(lv.straight_probability >= 0.0 && lv.straight_probability <= 1.0))
    return bad("straight_probability", "not in [0, 1]");
  return ok();
}

}  // namespace

Result<Difficulty> parse_difficulty(std::string_view text) {
  for (auto d : {Difficulty::easy, Difficulty::medium, Difficulty::complex})
    if (text == to_string(d)) return d;
  return make_error(Errc::invalid_input,
                    "difficulty '" + std::string(text) + "' is not one of: easy, medium, complex");
}

Result<void> GeneratorParams::validate() const {
  auto bad = [](const std::string& field, const std::string& why) -> Result<void> {
    return make_error(Errc::invalid_input, "GeneratorParams." + field + ": " + why);
  };
  if (!(resolution > 0.0 && resolution <= 10.0)) return bad("resolution", "not in (0, 10] m");
  if (tile < 2 || tile % 2 != 0 || tile > 256) return bad("tile", "must be even, in [2, 256]");
  if (block < 2 || block % 2 != 0 || block > 4 * tile)
    return bad("block", "must be even, in [2, 4 * tile]");
  if (corridor < 1 || corridor > 16) return bad("corridor", "not in [1, 16] tiles");
  if (margin < 1 || margin > 64) return bad("margin", "not in [1, 64] tiles");
  if (room_gap < 1 || room_gap > 16) return bad("room_gap", "not in [1, 16] tiles");
  if (!(goal_fraction >= 0.0 && goal_fraction <= 1.0)) return bad("goal_fraction", "not in [0, 1]");
  if (width > 8192 || height > 8192) return bad("width/height", "larger than 8192 cells");
  for (auto d : {Difficulty::easy, Difficulty::medium, Difficulty::complex})
    if (auto r = check_level(level(d), to_string(d), *this); !r) return r;
  const int room_max = std::max({easy.room_max, medium.room_max, complex.room_max});
  const int need = 2 * margin + room_max;
  for (auto [name, cells] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (cells / tile < need)
      return bad(name, std::to_string(cells) + " cells hold " + std::to_string(cells / tile) +
                           " tiles of " + std::to_string(tile) + "; need at least " +
                           std::to_string(need) +
                           " (2 * margin + room_max) = " + std::to_string(need * tile) + " cells");
  }
  return ok();
}

Result<Scenario> generate_dungeon(Difficulty difficulty, std::uint64_t seed,
                                  const GeneratorParams& p) {
  if (auto v = p.validate(); !v) return std::move(v).error();
  const LevelParams& lv = p.level(difficulty);
  std::mt19937_64 rng(derive_seed(seed ^ level_salt(difficulty)));
  Layout layout(p);
  const double target = lv.free_target + (2.0 * uniform01(rng) - 1.0) * lv.free_spread;
  if (!layout.add_room(rng, lv))
    return make_error(Errc::internal, "generator: the first room does not fit");
  // Rooms grow the dungeon as a tree (each joined to its nearest room); extra corridors to the
  // second-nearest room close loops, blind corridors add dead ends that are not rooms.
  while (layout.free_fraction() < target) {
    if (bernoulli(rng, lv.scatter_probability)) {
      if (!layout.add_room(rng, lv)) break;  // no room fits any more: the map is full
      const std::size_t n = layout.rooms.size();
      layout.connect(rng, layout.rooms[n - 1], layout.rooms[n - 2]);
      layout.link(n - 1, n - 2);
      layout.last_side = -1;
    } else if (!layout.attach_room(rng, lv)) {
      break;
    }
    const Rect r = layout.rooms.back();
    if (bernoulli(rng, lv.loop_probability))
      layout.close_loop(rng, layout.rooms.size() - 1, lv.loop_choices);
    if (bernoulli(rng, lv.stub_probability)) layout.add_stub(rng, r, lv);
  }
  const std::size_t placed = layout.rooms.size();
  layout.links.resize(placed);
  if (placed >= 3 && bernoulli(rng, lv.ring_probability)) {
    layout.connect(rng, layout.rooms[placed - 1], layout.rooms[0]);
    layout.link(placed - 1, 0);
  }
  for (std::size_t i = 0; i < placed && placed >= 3; ++i)
    if (layout.openings(i) == 1 && bernoulli(rng, lv.leaf_link_probability))
      layout.close_loop(rng, i, lv.loop_choices);
  Scenario s;
  s.map_id = "generated:" + std::string(to_string(difficulty)) + ":" + std::to_string(seed);
  s.ground_truth = layout.render();
  auto start = pick_start(p, layout.map, s.ground_truth, rng);
  if (!start) return std::move(start).error();
  s.start = Pose2{start->x, start->y, 0.0};
  auto goal = place_goal(p, s.ground_truth, *start, seed ^ level_salt(difficulty));
  if (!goal) return std::move(goal).error();
  s.goals = {*goal};
  return s;
}

namespace {

/// The tunnel network's lattice: nodes are corridor squares `corridor` tiles wide, `pitch` =
/// 2 * corridor tiles apart (so rock between parallel tunnels is as thick as a tunnel), joined
/// by the edges of a spanning tree.
struct TunnelLattice {
  int nx = 0, ny = 0, pitch = 0, c = 0, x0 = 0, y0 = 0;
  int id(int i, int j) const { return j * nx + i; }
  int size() const { return nx * ny; }
  int tile_x(int n) const { return x0 + pitch * (n % nx); }
  int tile_y(int n) const { return y0 + pitch * (n / nx); }
};

/// Tree distances (edges) from `from`; -1 where unreachable.
std::vector<int> tree_distances(const std::vector<std::vector<int>>& tree, int from) {
  std::vector<int> d(tree.size(), -1);
  std::vector<int> queue{from};
  d[static_cast<std::size_t>(from)] = 0;
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (const int m : tree[static_cast<std::size_t>(queue[k])])
      if (d[static_cast<std::size_t>(m)] < 0) {
        d[static_cast<std::size_t>(m)] = d[static_cast<std::size_t>(queue[k])] + 1;
        queue.push_back(m);
      }
  return d;
}

}  // namespace

Result<Scenario> generate_tunnel(std::uint64_t seed, const GeneratorParams& p, int goal_count) {
  if (auto v = p.validate(); !v) return std::move(v).error();
  if (goal_count < 2 || goal_count > 16)
    return make_error(Errc::invalid_input, "generate_tunnel: goal_count " +
                                               std::to_string(goal_count) + " not in [2, 16]");
  std::mt19937_64 rng(derive_seed(seed ^ tunnel_salt));
  Layout layout(p);
  TunnelLattice L;
  L.c = p.corridor;
  L.pitch = 2 * p.corridor;
  L.x0 = layout.lo_x;
  L.y0 = layout.lo_y;
  L.nx = (layout.hi_x - layout.lo_x - L.c) / L.pitch + 1;
  L.ny = (layout.hi_y - layout.lo_y - L.c) / L.pitch + 1;
  if (L.nx < 3 || L.ny < 3)
    return make_error(Errc::invalid_input, "generate_tunnel: the map holds a lattice of " +
                                               std::to_string(L.nx) + " x " +
                                               std::to_string(L.ny) +
                                               " tunnel nodes; at least 3 x 3 are needed");
  // A spanning tree by randomised depth-first search: long winding tunnels with junctions.
  std::vector<std::vector<int>> tree(static_cast<std::size_t>(L.size()));
  {
    std::vector<char> seen(static_cast<std::size_t>(L.size()), 0);
    std::vector<int> stack{static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(L.size())))};
    seen[static_cast<std::size_t>(stack.back())] = 1;
    while (!stack.empty()) {
      const int n = stack.back(), i = n % L.nx, j = n / L.nx;
      std::vector<int> next;
      for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < L.nx && b < L.ny && !seen[static_cast<std::size_t>(L.id(a, b))])
          next.push_back(L.id(a, b));
      }
      if (next.empty()) {
        stack.pop_back();
        continue;
      }
      const int m = next[uniform_index(rng, next.size())];
      seen[static_cast<std::size_t>(m)] = 1;
      tree[static_cast<std::size_t>(n)].push_back(m);
      tree[static_cast<std::size_t>(m)].push_back(n);
      stack.push_back(m);
    }
  }
  // The targets: each a draw among the nodes 7 to 23 edges (about 90 to 300 m at the default
  // sizes) from the previous one and at least 7 from every other; the farthest when none is.
  std::vector<int> targets{static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(L.size())))};
  while (static_cast<int>(targets.size()) < goal_count) {
    const auto from_last = tree_distances(tree, targets.back());
    std::vector<int> nearest(static_cast<std::size_t>(L.size()), L.size());
    for (const int t : targets) {
      const auto d = tree_distances(tree, t);
      for (std::size_t k = 0; k < d.size(); ++k) nearest[k] = std::min(nearest[k], d[k]);
    }
    std::vector<int> good;
    int best = -1;
    for (int n = 0; n < L.size(); ++n) {
      const int d = from_last[static_cast<std::size_t>(n)], e = nearest[static_cast<std::size_t>(n)];
      if (d >= 7 && d <= 23 && e >= 7) good.push_back(n);
      if (e > 0 && (best < 0 || e > nearest[static_cast<std::size_t>(best)])) best = n;
    }
    if (best < 0) return make_error(Errc::internal, "generate_tunnel: no node for a target");
    targets.push_back(good.empty() ? best : good[uniform_index(rng, good.size())]);
  }
  // The main tunnel: the tree paths joining the targets (a tree's paths 1-2, 2-3, ..., N-1);
  // off it, side galleries: most branches of the tree, kept to a random depth of 1-5 nodes.
  std::vector<char> keep(static_cast<std::size_t>(L.size()), 0);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const int a = targets[k], b = targets[(k + 1) % targets.size()];
    const auto d = tree_distances(tree, b);
    for (int n = a; n != b;) {  // down the distances to b
      keep[static_cast<std::size_t>(n)] = 1;
      for (const int m : tree[static_cast<std::size_t>(n)])
        if (d[static_cast<std::size_t>(m)] == d[static_cast<std::size_t>(n)] - 1) {
          n = m;
          break;
        }
    }
    keep[static_cast<std::size_t>(b)] = 1;
  }
  std::vector<char> main = keep;
  for (int n = 0; n < L.size(); ++n) {
    if (!main[static_cast<std::size_t>(n)]) continue;
    for (const int m : tree[static_cast<std::size_t>(n)]) {
      if (main[static_cast<std::size_t>(m)] || !bernoulli(rng, 0.85)) continue;
      // Depth-limited walk into the branch, one child per node: a gallery, not a bush.
      int prev = n, cur = m;
      for (int depth = uniform_int(rng, 1, 5); depth > 0; --depth) {
        keep[static_cast<std::size_t>(cur)] = 1;
        std::vector<int> onward;
        for (const int q : tree[static_cast<std::size_t>(cur)])
          if (q != prev && !main[static_cast<std::size_t>(q)]) onward.push_back(q);
        if (onward.empty()) break;
        prev = cur;
        cur = onward[uniform_index(rng, onward.size())];
      }
    }
  }
  for (int n = 0; n < L.size(); ++n) {
    if (!keep[static_cast<std::size_t>(n)]) continue;
    layout.map.carve({L.tile_x(n), L.tile_y(n), L.c, L.c});
    for (const int m : tree[static_cast<std::size_t>(n)])
      if (m > n && keep[static_cast<std::size_t>(m)])
        layout.map.carve({std::min(L.tile_x(n), L.tile_x(m)), std::min(L.tile_y(n), L.tile_y(m)),
                          std::abs(L.tile_x(n) - L.tile_x(m)) + L.c,
                          std::abs(L.tile_y(n) - L.tile_y(m)) + L.c});
  }
  Scenario s;
  s.map_id = "generated:tunnel:" + std::to_string(seed);
  s.ground_truth = layout.render();
  // A target is the centre of its corridor square (the corner between its tiles).
  auto centre = [&](int n) {
    return Point2{(L.tile_x(n) * p.tile + L.c * p.tile / 2) * p.resolution,
                  (L.tile_y(n) * p.tile + L.c * p.tile / 2) * p.resolution};
  };
  const Point2 start = centre(targets.front());
  if (!block_free(s.ground_truth, start, p.block))
    return make_error(Errc::internal, "generate_tunnel: the start block is not free");
  s.start = Pose2{start.x, start.y, 0.0};
  // Visited in turn, ending where the robot started: 1 -> 2, ..., N-1 -> N, N -> 1.
  for (std::size_t k = 1; k < targets.size(); ++k) s.goals.push_back(centre(targets[k]));
  s.goals.push_back(start);
  return s;
}

}  // namespace pegnav
