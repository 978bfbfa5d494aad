#include <algorithm>
#include <cmath>
#include <cstring>

#include "pegnav/sim/lidar.hpp"
#include "ray.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

namespace {

/// Beam directions of the last angle table seen (one per thread): a scan's table rarely
/// changes, and 720 sin/cos per update would cost about as much as the traversal itself.
const std::vector<detail::Dir>& units_for(const std::vector<float>& angles) {
  thread_local std::vector<float> cached;
  thread_local std::vector<detail::Dir> units;
  if (cached.size() != angles.size() ||
      std::memcmp(cached.data(), angles.data(), angles.size() * sizeof(float)) != 0) {
    cached = angles;
    units.resize(angles.size());
    for (std::size_t i = 0; i < angles.size(); ++i) units[i] = detail::beam_unit(angles[i]);
  }
  return units;
}

enum class End { none, static_hit, dynamic_hit };

/// While the two beams of a pair are traced, the cells they free carry the mark of the beam
/// (3 + beam): a cell freed by one and reached by the other is recognised (the order of
/// `newly_free` below), and a return ending in one turns it occupied as one change.
/// When the pair is done its cells become free: later beams see them as known, and the
/// bounds-free loop needs one test per cell (`>= 2`: unknown, or a mark of this pair).
constexpr std::uint8_t mark0 = 3, mark1 = 4;

/// A cell freed by this update: its flat index and its place in the order that defines
/// `newly_free` (the roadmap samples it by index, so it is part of the output): pair by
/// pair, and within a pair the two beams crossing by crossing in turn (crossing j of the
/// first beam, crossing j of the second, ...), as the straightforward update traces them.
/// `key = 2 j + beam`, j the number of crossings the beam took before leaving the cell (0
/// for the sensor's cell); a cell both beams free takes the smaller key. Sorting a pair's
/// cells by key gives that order whatever the order in which the two beams were traced
/// (the bounds-free loop takes one or two crossings per iteration).
struct Freed {
  std::size_t idx;
  std::uint64_t key;
};
constexpr std::uint64_t dead = ~std::uint64_t{0};  ///< freed, then occupied by the same pair

/// The belief being updated and the cells freed so far.
struct Belief {
  Cell* cells;
  int w, h;
  detail::RowMajor rows;
  std::vector<Freed>& buf;  ///< storage of the freed cells: the first `count` entries
  std::size_t count = 0;
  std::size_t pair_begin = 0;  ///< the current pair's entries
  std::size_t changed = 0;

  Cell* at(int x, int y) const {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(w) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(h))
      return nullptr;
    return cells + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(x);
  }
  /// The current pair's entry of a cell, or nullptr.
  Freed* entry(std::size_t idx) {
    for (std::size_t i = count; i-- > pair_begin;)
      if (buf[i].idx == idx) return &buf[i];
    return nullptr;
  }
  [[gnu::noinline]] void grow() { buf.resize(std::max<std::size_t>(1024, 2 * buf.size())); }
  /// A cell freed by the other beam of the pair: the earlier crossing in the reference order
  /// takes it.
  [[gnu::noinline]] void lower(std::size_t idx, std::uint64_t key) {
    if (Freed* e = entry(idx)) e->key = std::min(e->key, key);
  }
  /// Beam `beam` leaves cell `c` over its interior, before its end point, at its crossing
  /// number `j` (from 0): unknown -> free. `cornered`: the beam took a corner crossing
  /// before. Cells below 2 (free, occupied) need nothing: the caller may skip the call.
  [[gnu::always_inline]] void free(Cell* c, int beam, std::size_t j, bool cornered) {
    const auto v = static_cast<std::uint8_t>(*c);
    const std::uint64_t key = 2 * static_cast<std::uint64_t>(j) + static_cast<std::uint64_t>(beam);
    if (v == static_cast<std::uint8_t>(Cell::unknown)) {
      *c = static_cast<Cell>(beam == 0 ? mark0 : mark1);
      ++changed;
      if (count == buf.size()) grow();
      buf[count++] = {static_cast<std::size_t>(c - cells), key};
    } else if (v == (beam == 0 ? mark1 : mark0) && cornered) {
      // Freed by the other beam. Both reach the cell after the same number of cell steps
      // (from the same cell, monotonically), minus one crossing per corner crossing (a
      // diagonal step): without a corner crossing of its own this beam's key is at least
      // the other's - 1, and no key lies in between, so the order stands as it is.
      lower(static_cast<std::size_t>(c - cells), key);
    }  // occupied stays occupied; free stays free; its own mark: the cell it has just left
       // (`fast_step` reads it again when no minor crossing came first)
  }
  /// The end cell of a static return -> occupied.
  void occupy(Cell* c) {
    const auto v = static_cast<std::uint8_t>(*c);
    if (v == static_cast<std::uint8_t>(Cell::occupied)) return;
    if (v == mark0 || v == mark1) {
      if (Freed* e = entry(static_cast<std::size_t>(c - cells)))
        e->key = dead;  // freed by this pair: counted already
      else
        changed += v != mark0;  // a stray value in the belief (mark0 was the old fresh mark)
    } else {
      ++changed;  // may be a cell freed by an earlier pair (now free): corrected at the end
    }
    *c = Cell::occupied;
  }
  /// The pair is traced: its cells go free, in the order of their keys.
  void close_pair() {
    std::size_t n = pair_begin;
    for (std::size_t i = pair_begin; i < count; ++i) {
      if (buf[i].key == dead) continue;
      cells[buf[i].idx] = Cell::free;
      // Insertion: the keys of each beam ascend, the two beams' interleave.
      const Freed e = buf[i];
      std::size_t k = n++;
      for (; k > pair_begin && buf[k - 1].key > e.key; --k) buf[k] = buf[k - 1];
      buf[k] = e;
    }
    count = n;
    pair_begin = n;
  }
};

/// One beam re-traced on the belief's lattice. A cell [t_in, t_out] along the beam is marked
/// free when the beam crosses its interior (longer than the tie tolerance, as in the sensor)
/// before the end point; the first cell left past `limit` holds the end point: the hit cell
/// of a static return.
struct Trace {
  detail::Dda d;
  double R, tol, limit, t_in = 0.0;
  End end;
  bool done;
  int beam = 0;
  std::size_t steps = 0;  ///< crossings taken
  bool cornered = false;  ///< a corner crossing among them

  Trace(const detail::Ray& r, double range_cells, End e)
      : d(r),
        R(range_cells),
        // Ranges travel as float metres: the end point is known to ~1e-7 R, so crossings
        // that close to R are taken as the end point itself.
        tol(1e-6 * range_cells + 1e-9),
        limit(e == End::none ? R : R + tol),
        end(e),
        // A beam along a grid line crosses no cell interior: it observes nothing.
        done(!r.valid || r.along_x || r.along_y) {}
};

/// One crossing with bounds tests; true when the beam is done.
template <bool first = false>
bool advance(Belief& m, Trace& b) {
  const double t_out = b.d.next();
  Cell* c = m.at(b.d.ix, b.d.iy);
  if (t_out > b.limit) {
    if (c && b.end == End::static_hit)
      m.occupy(c);
    else if (c && b.end == End::none && b.t_in < b.R - b.tol)
      m.free(c, b.beam, b.steps, b.cornered);
    return true;
  }
  // Past the first crossing a cell is always crossed over more than tie_eps: a step is
  // taken only when the two next crossings are more than tie_eps apart (else it is a corner
  // step), and every line is at least ~1 cell beyond the one just crossed.
  if (c && (!first || t_out - b.t_in > detail::tie_eps)) m.free(c, b.beam, b.steps, b.cornered);
  if (b.d.at_corner()) [[unlikely]] {
    // The beam ended exactly on a corner: either both side cells or the diagonal one
    // stopped it. No cell is marked rather than a possibly wrong one.
    if (b.end != End::none && std::abs(t_out - b.R) <= b.tol) return true;
    b.d.step_corner();
    b.cornered = true;
  } else {
    b.d.step();
  }
  ++b.steps;
  b.t_in = t_out;
  return false;
}

/// A beam in its bounds-free phase (`detail::Run`): every cell it enters up to `lim` is
/// inside the belief. `whole`: the beam ends before `lim` (`lim == limit`), so the end
/// point is handled here too.
struct Fast {
  detail::Run u;
  Cell* p = nullptr;
  double lim = 0.0, t_in = 0.0;
  bool whole = false, cornered = false;
  const std::ptrdiff_t* minor_off = nullptr;  ///< {0, u.on}: selected by the minor-step bit
};

/// One exact crossing of a beam in its bounds-free phase, as `advance` takes it; 1 when the
/// beam is done.
template <bool first = false>
[[gnu::always_inline]] inline int exact_step(Belief& m, const Trace& b, Fast& f,
                                             std::size_t& steps) {
  const double t_out = std::min(f.u.major(), f.u.minor());
  if (t_out > b.limit) {
    if (b.end == End::static_hit)
      m.occupy(f.p);
    else if (b.end == End::none && f.t_in < b.R - b.tol && static_cast<std::uint8_t>(*f.p) >= 2)
      m.free(f.p, b.beam, steps, f.cornered);
    return 1;
  }
  if ((!first || t_out - f.t_in > detail::tie_eps) && static_cast<std::uint8_t>(*f.p) >= 2)
    m.free(f.p, b.beam, steps, f.cornered);
  if (std::abs(f.u.major() - f.u.minor()) <= detail::tie_eps && b.end != End::none &&
      std::abs(t_out - b.R) <= b.tol)
    return 1;
  bool corner = false;
  (void)f.u.exact(f.p, corner);
  f.cornered = f.cornered || corner;
  ++steps;
  f.t_in = t_out;
  return 0;
}

/// One iteration of the bounds-free phase: 0 = goes on, 1 = done, 2 = leaves the phase.
[[gnu::always_inline]] inline int fast_step(Belief& m, const Trace& b, Fast& f,
                                            std::size_t& steps) {
  if (!(f.u.major() <= f.lim)) [[unlikely]] {
    if (!f.whole) return 2;
    return exact_step(m, b, f, steps);  // the last crossings, up to the end point
  }
  detail::Run::Value tn1;
  std::ptrdiff_t minor;
  if (f.u.plan(tn1, minor)) [[likely]] {
    // The current cell is left at the first crossing, the next one (after a minor crossing)
    // at the major one. Only unknown cells and the pair's marks (all >= 2) need work.
    if (static_cast<std::uint8_t>(*f.p) >= 2) [[unlikely]]
      m.free(f.p, b.beam, steps, f.cornered);
    // Without a minor crossing `q` is the cell just left: read again, harmlessly (it is
    // known now, or carries the beam's own mark).
    Cell* q = f.p + f.minor_off[minor];
    if (static_cast<std::uint8_t>(*q) >= 2) [[unlikely]]
      m.free(q, b.beam, steps + 1, f.cornered);
    f.t_in = f.u.major();
    f.p = q + f.u.oj;
    f.u.commit(tn1);
    steps += 1 + static_cast<std::size_t>(minor);
    return 0;
  }
  return exact_step(m, b, f, steps);  // two crossings within 2 tie_eps
}

/// Starts a beam: bounds-free (state 0, or 1 if done at once) when its origin is in the
/// belief's inner box (`extent > 0`), else with bounds tests from the first crossing on
/// (state 3).
[[gnu::always_inline]] inline int start(Belief& m, Trace& b, double extent, Fast& f) {
  if (b.done) return 1;
  if (!(extent > 0.0)) {
    b.done = advance<true>(m, b);
    return b.done ? 1 : 3;
  }
  f.u = detail::Run(b.d, m.w);
  f.p = m.cells + static_cast<std::ptrdiff_t>(b.d.iy) * m.w + b.d.ix;
  f.whole = b.limit <= extent;
  f.lim = f.whole ? b.limit : extent;
  f.t_in = 0.0;
  f.cornered = false;
  return exact_step<true>(m, b, f, b.steps);
}

/// The rest of a beam after the pair loop (state `s`): bounds-free iterations, then
/// bounds-tested crossings. State by value, so that the caller's stays in registers.
[[gnu::noinline]] void finish_beam(Belief& m, Trace b, Fast f, int s) {
  while (s == 0) s = fast_step(m, b, f, b.steps);
  if (s == 1) return;
  if (s == 2) {
    f.u.store(b.d);
    m.rows.cell(f.p - m.cells, b.d.ix, b.d.iy);
    b.t_in = f.t_in;
    b.cornered = f.cornered;
  }
  while (!advance(m, b)) {
  }
}

/// Two beams stepped in turn (their dependent chains overlap in the core).
void trace_two(Belief& m, Trace a, Trace b, double ea, double eb) {
  b.beam = 1;
  Fast fa, fb;
  int sa = start(m, a, ea, fa), sb = start(m, b, eb, fb);
  const std::ptrdiff_t offa[2] = {0, fa.u.on}, offb[2] = {0, fb.u.on};
  fa.minor_off = offa;
  fb.minor_off = offb;
  std::size_t ja = a.steps, jb = b.steps;
  while (sa == 0 && sb == 0) {
    sa = fast_step(m, a, fa, ja);
    sb = fast_step(m, b, fb, jb);
  }
  a.steps = ja;
  b.steps = jb;
  if (sa != 1) finish_beam(m, a, fa, sa);
  if (sb != 1) finish_beam(m, b, fb, sb);
  m.close_pair();
}

}  // namespace

std::size_t integrate(OccupancyGrid& belief, const Scan& scan, std::vector<CellIndex>* newly_free) {
  const double res = belief.resolution();
  if (!(res > 0.0) || belief.width() <= 0 || belief.height() <= 0) return 0;
  const Pose2 pose = scan.pose;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return 0;
  const std::size_t n = std::min({scan.angles.size(), scan.ranges.size(), scan.hit.size()});
  const bool has_dynamic = scan.dynamic.size() >= n;
  const auto& units = units_for(scan.angles);
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  thread_local std::vector<Freed> freed;
  const detail::GridOrigin go = detail::grid_origin(belief, pose.position());
  Belief m{belief.cells().data(), belief.width(), belief.height(), detail::RowMajor(belief.width()),
           freed};
  // No beam needs to be followed past the farthest corner of the belief (cells): beyond it,
  // it can never come back into the grid. Bounds the work of absurd ranges.
  const double u = (pose.x - belief.origin().x) / res, v = (pose.y - belief.origin().y) / res;
  const double far = std::hypot(std::max(std::abs(u), std::abs(u - belief.width())),
                                std::max(std::abs(v), std::abs(v - belief.height()))) +
                     2.0;
  auto make = [&](std::size_t i, double& extent) __attribute__((always_inline)) {
    const double range = static_cast<double>(scan.ranges[i]);
    const bool usable = std::isfinite(range) && range >= 0.0;
    const detail::Dir d = detail::rotate(units[i], c, s);
    const detail::Ray r = detail::setup_ray(go, d);
    const End end = !scan.hit[i]                       ? End::none
                    : (has_dynamic && scan.dynamic[i]) ? End::dynamic_hit
                                                       : End::static_hit;
    Trace t(r, usable ? std::min(range / res, far) : 0.0, end);
    if (!usable) t.done = true;  // a corrupt beam observes nothing
    extent = t.done ? 0.0 : detail::inner_extent(go, r, belief.width(), belief.height());
    return t;
  };
  for (std::size_t i = 0; i < n; i += 2) {
    double ea = 0.0, eb = 0.0;
    Trace a = make(i, ea);
    Trace b = i + 1 < n ? make(i + 1, eb) : Trace(detail::Ray{}, 0.0, End::none);
    trace_two(m, a, b, ea, eb);
  }
  // Cells freed by a pair and occupied by a later one were counted twice.
  for (std::size_t i = 0; i < m.count; ++i) {
    const Freed& f = freed[i];
    if (belief.cells()[f.idx] != Cell::free) {
      --m.changed;
      continue;
    }
    if (newly_free) {
      CellIndex q;
      m.rows.cell(static_cast<std::ptrdiff_t>(f.idx), q.x, q.y);
      newly_free->push_back(q);
    }
  }
  return m.changed;
}

OccupancyGrid local_window(const OccupancyGrid& belief, Point2 center, double half_size) {
  const double res = belief.resolution();
  if (!(std::isfinite(half_size) && half_size > 0.0) || !(res > 0.0) || !std::isfinite(center.x) ||
      !std::isfinite(center.y) || belief.width() <= 0 || belief.height() <= 0)
    return {};
  const double cells = std::nearbyint(2.0 * half_size / res);
  if (cells > 16384.0) return {};
  const int n = std::max(1, static_cast<int>(cells));
  // Lattice index of the window's lower-left cell: the window centre is the lattice point
  // (n even) or cell centre (n odd) nearest to `center`.
  const double u = (center.x - belief.origin().x) / res - 0.5 * n;
  const double v = (center.y - belief.origin().y) / res - 0.5 * n;
  if (!(std::abs(u) < detail::max_cells && std::abs(v) < detail::max_cells)) return {};
  const int x0 = static_cast<int>(std::nearbyint(u));
  const int y0 = static_cast<int>(std::nearbyint(v));
  OccupancyGrid w(n, n, res, {belief.origin().x + x0 * res, belief.origin().y + y0 * res},
                  Cell::occupied);
  // Copy the overlap row by row.
  const int bx0 = std::max(0, x0), bx1 = std::min(belief.width(), x0 + n);
  const int by0 = std::max(0, y0), by1 = std::min(belief.height(), y0 + n);
  if (bx0 >= bx1) return w;
  for (int by = by0; by < by1; ++by) {
    const Cell* src = belief.cells().data() + belief.index({bx0, by});
    Cell* dst = w.cells().data() + w.index({bx0 - x0, by - y0});
    std::memcpy(dst, src, static_cast<std::size_t>(bx1 - bx0) * sizeof(Cell));
  }
  return w;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
