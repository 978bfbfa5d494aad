#include "pegnav/world/geodesic.hpp"

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "pegnav/core/random.hpp"

namespace pegnav {

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();
/// Border of blocked cells around the padded grid: the knight moves reach two cells away, so
/// the inner loop needs no bounds checks.
constexpr int pad = 2;

/// A move between cell centres and the cells its segment crosses besides its two ends.
struct Move {
  int dx, dy;
  float cost;  ///< cells
  int nvia;
  int via[2][2];
};

/// Buffers up to this many cells (a 1024 x 1024 grid, ~7 MB) stay allocated between calls.
constexpr std::size_t keep_cells = std::size_t{1} << 20;

constexpr float s2 = 1.41421356f;
constexpr float s5 = 2.23606798f;

/// The 16-neighbourhood. The diagonal needs both side cells (no squeezing between two wall
/// cells that touch at a corner); a knight move's segment crosses the two cells listed.
constexpr std::array<Move, 16> moves = {{
    {1, 0, 1.f, 0, {}},           {-1, 0, 1.f, 0, {}},
    {0, 1, 1.f, 0, {}},           {0, -1, 1.f, 0, {}},
    {1, 1, s2, 2, {{1, 0}, {0, 1}}},     {1, -1, s2, 2, {{1, 0}, {0, -1}}},
    {-1, 1, s2, 2, {{-1, 0}, {0, 1}}},   {-1, -1, s2, 2, {{-1, 0}, {0, -1}}},
    {2, 1, s5, 2, {{1, 0}, {1, 1}}},     {2, -1, s5, 2, {{1, 0}, {1, -1}}},
    {-2, 1, s5, 2, {{-1, 0}, {-1, 1}}},  {-2, -1, s5, 2, {{-1, 0}, {-1, -1}}},
    {1, 2, s5, 2, {{0, 1}, {1, 1}}},     {-1, 2, s5, 2, {{0, 1}, {-1, 1}}},
    {1, -2, s5, 2, {{0, -1}, {1, -1}}},  {-1, -2, s5, 2, {{0, -1}, {-1, -1}}},
}};

/// Offsets (i, j) of the cells whose square lies closer than `r` cells to a cell centre: a
/// non-free cell at such an offset blocks the cell (the disc is symmetric).
std::vector<std::array<int, 2>> clearance_disc(double r) {
  const double r2 = r * r;
  const int reach = static_cast<int>(std::ceil(r + 0.5));
  std::vector<std::array<int, 2>> disc;
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      const double ex = std::max(std::abs(i) - 0.5, 0.0), ey = std::max(std::abs(j) - 0.5, 0.0);
      if (ex * ex + ey * ey < r2) disc.push_back({i, j});
    }
  return disc;
}

/// Whether a disc of `r` cells centred on cell (x, y) fits: the cell is free, the grid's border
/// is at least r away and no non-free cell lies in the disc. What compute_passable computes
/// for every cell at once, for one cell.
bool passable_at(const OccupancyGrid& grid, double r, const std::vector<std::array<int, 2>>& disc,
                 int x, int y) {
  const int w = grid.width(), h = grid.height();
  const auto free_at = [&](int cx, int cy) {
    return grid.cells()[static_cast<std::size_t>(cy) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(cx)] == Cell::free;
  };
  if (!free_at(x, y)) return false;
  if (!(r > 0.0)) return true;
  const double edge = std::min(std::min(x + 0.5, w - x - 0.5), std::min(y + 0.5, h - y - 0.5));
  if (edge < r) return false;
  for (const auto& d : disc) {
    const int nx = x + d[0], ny = y + d[1];
    if (nx >= 0 && ny >= 0 && nx < w && ny < h && !free_at(nx, ny)) return false;
  }
  return true;
}

/// passable_cells() into `out`, laid out with a border of `border` blocked cells.
void compute_passable(const OccupancyGrid& grid, double clearance, int border,
                      std::vector<std::uint8_t>& out) {
  const int w = grid.width(), h = grid.height();
  const int ow = w + 2 * border;
  const auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y + border) * static_cast<std::size_t>(ow) +
           static_cast<std::size_t>(x + border);
  };
  out.assign(static_cast<std::size_t>(ow) * static_cast<std::size_t>(h + 2 * border), 0);
  const auto& cells = grid.cells();
  for (int y = 0; y < h; ++y) {
    const Cell* row = cells.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    std::uint8_t* dst = out.data() + at(0, y);
    for (int x = 0; x < w; ++x) dst[x] = row[x] == Cell::free;
  }
  if (!(clearance > 0.0) || w == 0 || h == 0) return;
  const double r = clearance / grid.resolution();  // cells
  const std::vector<std::array<int, 2>> disc = clearance_disc(r);
  const std::vector<std::uint8_t> free_cells = out;
  auto free_at = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && free_cells[at(x, y)];
  };
  // Only non-free cells with a free 4-neighbour can be the nearest wall of a free cell.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (free_at(x, y)) continue;
      if (!free_at(x + 1, y) && !free_at(x - 1, y) && !free_at(x, y + 1) && !free_at(x, y - 1))
        continue;
      for (const auto& d : disc) {
        const int nx = x + d[0], ny = y + d[1];
        if (nx >= 0 && ny >= 0 && nx < w && ny < h) out[at(nx, ny)] = 0;
      }
    }
  // Outside the grid is occupied: its distance from a centre is the distance to the border.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double edge = std::min(std::min(x + 0.5, w - x - 0.5), std::min(y + 0.5, h - y - 0.5));
      if (edge < r) out[at(x, y)] = 0;
    }
}

/// The cell of `p`, or nullopt when `p` is not finite or off the grid (checked before the
/// integer conversion, which would be undefined for such values).
std::optional<CellIndex> cell_of(const OccupancyGrid& grid, Point2 p) {
  const double u = (p.x - grid.origin().x) / grid.resolution();
  const double v = (p.y - grid.origin().y) / grid.resolution();
  if (!(u >= 0.0 && v >= 0.0 && u < grid.width() && v < grid.height())) return std::nullopt;
  return grid.to_cell(p);
}

}  // namespace

/// The arrays of a search on the padded grid: a thread's scratch space, or the lasting state of
/// a `GeodesicField`.
struct SearchBuffers {
  std::vector<std::uint8_t> pass, state, parent;
  std::vector<float> dist;
  std::vector<std::vector<std::uint32_t>> buckets;  ///< GeodesicField::update's queue
};

namespace {

/// The search state on the padded grid.
class Search {
 public:
  /// A search on the thread's scratch buffers.
  Search(const OccupancyGrid& grid, double clearance) : Search(grid, clearance, buffers(), true) {
    scratch_ = true;
  }
  /// A search on `b`; with `fresh` the passable cells are computed and the labels cleared,
  /// else `b` holds them from an earlier search on this grid's geometry.
  Search(const OccupancyGrid& grid, double clearance, SearchBuffers& b, bool fresh)
      : grid_(grid),
        w_(grid.width()),
        h_(grid.height()),
        pw_(w_ + 2 * pad),
        pass_(b.pass),
        state_(b.state),
        parent_(b.parent),
        dist_(b.dist),
        buckets_(b.buckets) {
    if (fresh) {
      compute_passable(grid, clearance, pad, pass_);
      dist_.clear();
      state_.clear();
    }
    for (std::size_t m = 0; m < moves.size(); ++m) {
      off_[m] = moves[m].dy * pw_ + moves[m].dx;
      for (int k = 0; k < moves[m].nvia; ++k)
        via_[m][k] = moves[m].via[k][1] * pw_ + moves[m].via[k][0];
    }
  }
  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;
  /// Keeps the buffers of dataset-sized maps only: a 4000 x 3000 ROS map would otherwise pin
  /// ~80 MB per thread for the rest of the process.
  ~Search() {
    if (scratch_ && pass_.size() > keep_cells) {
      for (auto* v : {&pass_, &state_, &parent_}) std::vector<std::uint8_t>().swap(*v);
      std::vector<float>().swap(dist_);
    }
  }

  std::size_t padded(int x, int y) const {
    return static_cast<std::size_t>(y + pad) * static_cast<std::size_t>(pw_) +
           static_cast<std::size_t>(x + pad);
  }
  bool passable(int x, int y) const {
    return x >= 0 && y >= 0 && x < w_ && y < h_ && pass_[padded(x, y)];
  }

  /// Dijkstra from `source`, stopping once `target` (a padded index, or npos) is settled.
  /// Returns false when the source cell is not passable.
  bool run(Point2 source, std::size_t target, bool parents) {
    dist_.assign(pass_.size(), inf);
    if (parents) parent_.assign(pass_.size(), 255);
    const auto cell = cell_of(grid_, source);
    if (!cell || !passable(cell->x, cell->y)) return false;
    const CellIndex s = *cell;
    source_ = padded(s.x, s.y);
    state_ = pass_;  // 0 blocked, 1 open, 2 settled
    const float sd = static_cast<float>(distance(source, grid_.center(s)) / grid_.resolution());
    dist_[source_] = sd;
    // Bucket k holds labels in [k, k + 1): every edge is at least one cell long, so labels in
    // the current bucket cannot improve each other and are final when reached (exact Dijkstra,
    // O(1) per operation). The longest edge (sqrt 5) spans at most 4 buckets.
    std::array<std::vector<std::uint32_t>, 4> buckets;
    for (auto& b : buckets) b.reserve(1024);
    auto bucket = [&](float d) -> std::vector<std::uint32_t>& {
      return buckets[static_cast<std::size_t>(static_cast<long>(d) & 3)];
    };
    bucket(sd).push_back(static_cast<std::uint32_t>(source_));
    std::size_t pending = 1;
    for (long k = static_cast<long>(sd); pending > 0; ++k) {
      auto& current = buckets[static_cast<std::size_t>(k & 3)];
      for (std::size_t j = 0; j < current.size(); ++j) {
        const std::uint32_t u = current[j];
        if (state_[u] != 1) continue;
        const float du = dist_[u];
        if (static_cast<long>(du) != k) continue;  // stale copy of an improved label
        state_[u] = 2;
        if (u == target) return true;
        for (std::size_t m = 0; m < moves.size(); ++m) {
          const std::uint32_t v = static_cast<std::uint32_t>(static_cast<long>(u) + off_[m]);
          if (state_[v] != 1) continue;
          if (moves[m].nvia && (!pass_[static_cast<std::size_t>(u + via_[m][0])] ||
                                !pass_[static_cast<std::size_t>(u + via_[m][1])]))
            continue;
          const float nd = du + moves[m].cost;
          if (nd < dist_[v]) {
            dist_[v] = nd;
            if (parents) parent_[v] = static_cast<std::uint8_t>(m);
            bucket(nd).push_back(v);
            ++pending;
          }
        }
      }
      pending -= current.size();
      current.clear();
    }
    return true;
  }

  /// After a `run(..., parents = true)` on the previous grid, with `pass_` now the new grid's
  /// and `blocked` / `opened` the padded cells whose passability changed: relabels what the
  /// change affects so that `dist_` is again the fixed point d(v) = min over legal moves
  /// u -> v of d(u) + cost (d(source) unchanged), which is what `run` computes and is unique
  /// for positive costs, hence the same floats a new run gives. The labels that depended on a
  /// blocked cell or move (its descendants in the parent tree) are cleared and reseeded from
  /// their neighbours; then a Dijkstra from those seeds and the cells around the opened ones
  /// lowers every label that can be. Appends every relabelled cell to `changed` (a cell may be
  /// listed more than once). The source's cell must not be among the changes.
  void repair(const std::vector<std::uint32_t>& blocked, const std::vector<std::uint32_t>& opened,
              std::vector<std::uint32_t>& changed) {
    constexpr std::uint8_t none = 255, marked = 3;
    const std::size_t first = changed.size();
    std::vector<std::uint32_t> stack;
    // Another neighbour giving v the same label (a tie, common on a grid) keeps it: v then
    // hangs from that one, and goes with it if it is invalidated later.
    auto keeps = [&](std::uint32_t v) {
      if (!pass_[v]) return false;
      for (std::size_t m = 0; m < moves.size(); ++m) {
        const long u = static_cast<long>(v) - off_[m];
        if (state_[static_cast<std::size_t>(u)] == marked || !legal(u, m)) continue;
        const float du = dist_[static_cast<std::size_t>(u)];
        if (du < inf && du + moves[m].cost == dist_[v] && pass_[static_cast<std::size_t>(u)]) {
          parent_[v] = static_cast<std::uint8_t>(m);
          return true;
        }
      }
      return false;
    };
    auto invalidate = [&](std::uint32_t v) {
      if (state_[v] == marked) return;
      state_[v] = marked;
      dist_[v] = inf;
      parent_[v] = none;
      changed.push_back(v);
      stack.push_back(v);
    };
    auto orphan = [&](std::uint32_t v) {
      if (state_[v] != marked && !keeps(v)) invalidate(v);
    };
    for (const std::uint32_t b : blocked) {
      invalidate(b);
      // Moves whose segment crosses b: their end's label may rest on them.
      for (std::size_t m = 0; m < moves.size(); ++m)
        for (int k = 0; k < moves[m].nvia; ++k) {
          const long u = static_cast<long>(b) - via_[m][static_cast<std::size_t>(k)];
          const long v = u + off_[m];
          if (parent_[static_cast<std::size_t>(v)] == m) orphan(static_cast<std::uint32_t>(v));
        }
    }
    while (!stack.empty()) {  // the descendants of what was invalidated
      const std::uint32_t x = stack.back();
      stack.pop_back();
      for (std::size_t m = 0; m < moves.size(); ++m) {
        const long v = static_cast<long>(x) + off_[m];
        if (parent_[static_cast<std::size_t>(v)] == m) orphan(static_cast<std::uint32_t>(v));
      }
    }
    // Exact bucket queue as in `run` (every move is at least one cell long), over the whole
    // range of labels since the seeds lie anywhere in it.
    auto& buckets = buckets_;
    long lowest = std::numeric_limits<long>::max(), highest = -1;
    auto push = [&](float d, std::uint32_t v) {
      const long k = static_cast<long>(d);
      if (k >= static_cast<long>(buckets.size())) buckets.resize(static_cast<std::size_t>(k) + 64);
      buckets[static_cast<std::size_t>(k)].push_back(v);
      lowest = std::min(lowest, k);
      highest = std::max(highest, k);
    };
    // Best label of v over its neighbours' current labels; true when it lowered v's.
    auto reseed = [&](std::uint32_t v) {
      if (!pass_[v]) return false;
      float best = dist_[v];
      std::uint8_t from = parent_[v];
      for (std::size_t m = 0; m < moves.size(); ++m) {
        const long u = static_cast<long>(v) - off_[m];
        const float du = dist_[static_cast<std::size_t>(u)];
        if (!(du < inf) || !legal(u, m)) continue;
        const float nd = du + moves[m].cost;
        if (nd < best) {
          best = nd;
          from = static_cast<std::uint8_t>(m);
        }
      }
      if (!(best < dist_[v])) return false;
      dist_[v] = best;
      parent_[v] = from;
      push(best, v);
      return true;
    };
    const std::size_t invalidated = changed.size();
    for (std::size_t i = first; i < invalidated; ++i) reseed(changed[i]);
    for (const std::uint32_t o : opened)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const auto v = static_cast<std::uint32_t>(static_cast<long>(o) + dy * pw_ + dx);
          if (reseed(v)) changed.push_back(v);
        }
    constexpr std::uint8_t settled = 5;
    for (long k = lowest; k <= highest; ++k) {
      // By index: a push may grow `buckets` (never bucket k itself: every move costs a cell or
      // more), which moves its elements.
      const auto bk = static_cast<std::size_t>(k);
      for (std::size_t j = 0; j < buckets[bk].size(); ++j) {  // labels in [k, k + 1) are final
        const std::uint32_t v = buckets[bk][j];
        const float d = dist_[v];
        if (state_[v] == settled || static_cast<long>(d) != k) continue;  // stale copy
        state_[v] = settled;
        for (std::size_t m = 0; m < moves.size(); ++m) {
          const std::uint32_t w = static_cast<std::uint32_t>(static_cast<long>(v) + off_[m]);
          if (!pass_[w] || !legal(static_cast<long>(v), m)) continue;
          const float nd = d + moves[m].cost;
          if (nd < dist_[w]) {
            dist_[w] = nd;
            parent_[w] = static_cast<std::uint8_t>(m);
            push(nd, w);
            changed.push_back(w);
          }
        }
      }
      buckets[bk].clear();
    }
    for (std::size_t i = first; i < changed.size(); ++i) state_[changed[i]] = 0;
  }

  /// Whether move m from padded cell u has its crossed cells passable (its ends are checked by
  /// the caller).
  bool legal(long u, std::size_t m) const {
    return !moves[m].nvia || (pass_[static_cast<std::size_t>(u + via_[m][0])] &&
                              pass_[static_cast<std::size_t>(u + via_[m][1])]);
  }

  DistanceField field() const {
    DistanceField f;
    f.width = w_;
    f.height = h_;
    f.metres.assign(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_), inf);
    const float res = static_cast<float>(grid_.resolution());
    if (dist_.empty()) return f;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const float d = dist_[padded(x, y)];
        if (d < inf)
          f.metres[static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) +
                   static_cast<std::size_t>(x)] = d * res;
      }
    return f;
  }

  /// Cells from the source to `target` (both included), after `run(..., parents = true)`.
  std::vector<CellIndex> cells_to(std::size_t target) const {
    std::vector<CellIndex> out;
    if (state_.empty() || state_[target] != 2) return out;
    for (std::size_t v = target;;) {
      const long x = static_cast<long>(v % static_cast<std::size_t>(pw_)) - pad;
      const long y = static_cast<long>(v / static_cast<std::size_t>(pw_)) - pad;
      out.push_back({static_cast<int>(x), static_cast<int>(y)});
      if (v == source_) break;
      v = static_cast<std::size_t>(static_cast<long>(v) - off_[parent_[v]]);
    }
    return {out.rbegin(), out.rend()};
  }

  /// Whether the segment p-q (metres) crosses passable cells only. A segment through a cell
  /// corner needs both side cells, as the diagonal move does.
  bool clear(Point2 p, Point2 q) const {
    const double res = grid_.resolution();
    const double x0 = (p.x - grid_.origin().x) / res, y0 = (p.y - grid_.origin().y) / res;
    const double x1 = (q.x - grid_.origin().x) / res, y1 = (q.y - grid_.origin().y) / res;
    int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
    const int ex = static_cast<int>(std::floor(x1)), ey = static_cast<int>(std::floor(y1));
    const double dx = x1 - x0, dy = y1 - y0;
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double big = std::numeric_limits<double>::infinity();
    const double tdx = dx != 0 ? 1.0 / std::abs(dx) : big;
    const double tdy = dy != 0 ? 1.0 / std::abs(dy) : big;
    double tx = dx > 0 ? (ix + 1 - x0) / dx : dx < 0 ? (x0 - ix) / -dx : big;
    double ty = dy > 0 ? (iy + 1 - y0) / dy : dy < 0 ? (y0 - iy) / -dy : big;
    const int steps = std::abs(ex - ix) + std::abs(ey - iy);
    for (int i = 0; i <= steps + 1; ++i) {
      if (!passable(ix, iy)) return false;
      if (ix == ex && iy == ey) return true;
      if (std::abs(tx - ty) < 1e-9) {
        if (!passable(ix + sx, iy) || !passable(ix, iy + sy)) return false;
        ix += sx;
        iy += sy;
        tx += tdx;
        ty += tdy;
        ++i;
      } else if (tx < ty) {
        ix += sx;
        tx += tdx;
      } else {
        iy += sy;
        ty += tdy;
      }
    }
    return false;  // numerical drift: refuse rather than claim a clear line
  }

 private:
  /// Reused across calls on a thread: a 640 x 480 search touches ~3 MB, and fresh pages cost
  /// more than the search itself on a virtual machine.
  static SearchBuffers& buffers() {
    thread_local SearchBuffers b;
    return b;
  }
  bool scratch_ = false;

  const OccupancyGrid& grid_;
  int w_, h_, pw_;
  std::vector<std::uint8_t>& pass_;
  std::vector<std::uint8_t>& state_;
  std::vector<std::uint8_t>& parent_;
  std::vector<float>& dist_;
  std::vector<std::vector<std::uint32_t>>& buckets_;
  std::array<long, 16> off_{};
  std::array<std::array<long, 2>, 16> via_{};
  std::size_t source_ = 0;
};

constexpr std::size_t npos = static_cast<std::size_t>(-1);

}  // namespace

float DistanceField::at(CellIndex c) const {
  if (c.x < 0 || c.y < 0 || c.x >= width || c.y >= height) return inf;
  return metres[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(c.x)];
}

std::vector<std::uint8_t> passable_cells(const OccupancyGrid& grid, double clearance) {
  std::vector<std::uint8_t> out;
  compute_passable(grid, clearance, 0, out);
  return out;
}

DistanceField geodesic_field(const OccupancyGrid& grid, Point2 source, double clearance) {
  Search s(grid, clearance);
  s.run(source, npos, false);
  return s.field();
}

GeodesicField::GeodesicField() : buffers_(std::make_unique<SearchBuffers>()) {}
GeodesicField::~GeodesicField() = default;
GeodesicField::GeodesicField(GeodesicField&&) noexcept = default;
GeodesicField& GeodesicField::operator=(GeodesicField&&) noexcept = default;

void GeodesicField::compute(const OccupancyGrid& grid, Point2 source, double clearance) {
  if (!buffers_) buffers_ = std::make_unique<SearchBuffers>();
  Search s(grid, clearance, *buffers_, true);
  s.run(source, npos, true);
  field_ = s.field();
  width_ = grid.width();
  height_ = grid.height();
  resolution_ = grid.resolution();
  origin_ = grid.origin();
  clearance_ = clearance;
  source_ = source;
  const auto cell = cell_of(grid, source);
  valid_ = cell && s.passable(cell->x, cell->y);
  if (valid_) source_cell_ = s.padded(cell->x, cell->y);
  free_.resize(grid.cells().size());
  for (std::size_t i = 0; i < free_.size(); ++i) free_[i] = grid.cells()[i] == Cell::free;
  relabelled_ = field_.metres.size();
}

bool GeodesicField::update(const OccupancyGrid& grid) {
  if (!valid_ || grid.width() != width_ || grid.height() != height_ ||
      grid.resolution() != resolution_ || !(grid.origin() == origin_))
    return false;
  const int w = width_;
  const int pw = w + 2 * pad;
  const auto padded = [&](int x, int y) {
    return static_cast<std::uint32_t>((y + pad) * pw + x + pad);
  };
  // The cells whose free state changed, and the cells whose passability they can change.
  const double r = clearance_ / resolution_;
  const auto disc = r > 0.0 ? clearance_disc(r) : std::vector<std::array<int, 2>>{{0, 0}};
  std::vector<std::uint8_t>& pass = buffers_->pass;
  std::vector<std::uint32_t> blocked, opened, seen;
  const auto& cells = grid.cells();
  std::vector<std::uint8_t>& state = buffers_->state;  // 4: looked at in this update
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::uint8_t now = cells[i] == Cell::free;
    if (now == free_[i]) continue;
    free_[i] = now;
    const int x = static_cast<int>(i % static_cast<std::size_t>(w));
    const int y = static_cast<int>(i / static_cast<std::size_t>(w));
    for (const auto& d : disc) {
      const int nx = x + d[0], ny = y + d[1];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::uint32_t v = padded(nx, ny);
      if (state[v] == 4) continue;
      seen.push_back(v);
      state[v] = 4;
      const std::uint8_t p = passable_at(grid, r, disc, nx, ny);
      if (p == pass[v]) continue;
      pass[v] = p;
      (p ? opened : blocked).push_back(v);
    }
  }
  for (const std::uint32_t v : seen) state[v] = 0;
  if (blocked.empty() && opened.empty()) {
    relabelled_ = 0;
    return true;
  }
  if (!pass[source_cell_]) {
    valid_ = false;  // the source's cell changed: only a new computation knows the field
    return false;
  }
  Search s(grid, clearance_, *buffers_, false);
  std::vector<std::uint32_t> changed;
  s.repair(blocked, opened, changed);
  const float res = static_cast<float>(resolution_);
  const auto& dist = buffers_->dist;
  for (const std::uint32_t v : changed) {
    const long x = static_cast<long>(v % static_cast<std::uint32_t>(pw)) - pad;
    const long y = static_cast<long>(v / static_cast<std::uint32_t>(pw)) - pad;
    const float d = dist[v];
    field_.metres[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                  static_cast<std::size_t>(x)] = d < inf ? d * res : inf;
  }
  relabelled_ = changed.size();
  return true;
}

std::vector<Point2> shortest_path(const OccupancyGrid& grid, Point2 a, Point2 b,
                                  double clearance) {
  const auto cell_b = cell_of(grid, b);
  if (!cell_b || !cell_of(grid, a)) return {};
  Search s(grid, clearance);
  const CellIndex cb = *cell_b;
  if (!s.passable(cb.x, cb.y)) return {};
  if (!s.run(a, s.padded(cb.x, cb.y), true)) return {};
  const auto cells = s.cells_to(s.padded(cb.x, cb.y));
  if (cells.empty()) return {};
  std::vector<Point2> raw;
  raw.reserve(cells.size() + 2);
  raw.push_back(a);
  for (const auto& c : cells) raw.push_back(grid.center(c));
  raw.push_back(b);
  // String pulling: keep a waypoint only where the straight line from the last kept one stops
  // being clear. Each raw step is a search move (clear by construction), so this terminates
  // with a valid, shorter polyline.
  std::vector<Point2> out{raw.front()};
  std::size_t anchor = 0;
  for (std::size_t k = 2; k < raw.size(); ++k) {
    if (!s.clear(raw[anchor], raw[k])) {
      out.push_back(raw[k - 1]);
      anchor = k - 1;
    }
  }
  out.push_back(raw.back());
  // Drop zero-length steps (a or b at a cell centre).
  std::vector<Point2> dedup{out.front()};
  for (std::size_t i = 1; i < out.size(); ++i)
    if (!(out[i] == dedup.back())) dedup.push_back(out[i]);
  if (dedup.size() == 1) dedup.push_back(dedup.front());
  return dedup;
}

std::optional<double> shortest_path_length(const OccupancyGrid& grid, Point2 a, Point2 b,
                                           double clearance) {
  const auto path = shortest_path(grid, a, b, clearance);
  if (path.empty()) return std::nullopt;
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += distance(path[i - 1], path[i]);
  return len;
}

Result<Point2> sample_goal(const OccupancyGrid& grid, Point2 start, std::uint64_t seed,
                           double fraction, double clearance) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    return make_error(Errc::invalid_input,
                      "goal fraction must be in [0, 1], got " + std::to_string(fraction));
  const DistanceField f = geodesic_field(grid, start, clearance);
  const auto sc = cell_of(grid, start);
  const auto skip = sc ? grid.index(*sc) : f.metres.size();
  float longest = 0.0f;
  for (std::size_t i = 0; i < f.metres.size(); ++i)
    if (i != skip && f.metres[i] < inf) longest = std::max(longest, f.metres[i]);
  std::vector<std::size_t> candidates;
  if (longest > 0.0f) {
    const double threshold = fraction * longest;
    for (std::size_t i = 0; i < f.metres.size(); ++i)
      if (i != skip && f.metres[i] < inf && f.metres[i] >= threshold) candidates.push_back(i);
  }
  if (candidates.empty())
    return make_error(Errc::unreachable,
                      "no goal can be sampled: no free cell is reachable from the start (" +
                          std::to_string(start.x) + ", " + std::to_string(start.y) + ")");
  std::mt19937_64 rng(seed);
  const std::size_t pick = candidates[uniform_index(rng, candidates.size())];
  const int w = grid.width();
  return grid.center({static_cast<int>(pick % static_cast<std::size_t>(w)),
                      static_cast<int>(pick / static_cast<std::size_t>(w))});
}

}  // namespace pegnav
