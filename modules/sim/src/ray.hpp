#pragma once
/// The grid traversal shared by `Lidar::scan_into` and `integrate`. Both must walk bit-identical
/// cell sequences for the same beam (the belief update re-traces the sensor's beams), so the
/// direction and the DDA set-up live here, once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "pegnav/core/grid.hpp"

namespace pegnav::detail {

inline constexpr double pi = 3.14159265358979323846;
/// Two crossings closer than this (in cells) are one corner crossing.
inline constexpr double tie_eps = 1e-9;
/// Origins farther than this from the grid (in cells) are treated as outside it: keeps the
/// integer cell indices far from overflow.
inline constexpr double max_cells = 1e8;

struct Dir {
  double x = 1.0;
  double y = 0.0;
};

/// Unit vector of a beam angle. Angles within 1e-6 rad of a multiple of pi/4 snap to it, so
/// that axis-aligned and diagonal beams (stored as float) are exact: the tie rules of the
/// traversal then apply to them as they would to the ideal beam.
inline Dir beam_unit(float angle) {
  const double a = static_cast<double>(angle);
  if (!(std::abs(a) < 1e6)) return {std::cos(a), std::sin(a)};  // NaN / huge: no snapping
  const double k = std::nearbyint(a / (pi / 4.0));
  if (std::abs(a - k * (pi / 4.0)) <= 1e-6) {
    constexpr double h = 0.70710678118654752440;
    static constexpr double cx[8] = {1.0, h, 0.0, -h, -1.0, -h, 0.0, h};
    static constexpr double cy[8] = {0.0, h, 1.0, h, 0.0, -h, -1.0, -h};
    const int i = ((static_cast<int>(k) % 8) + 8) % 8;
    return {cx[i], cy[i]};
  }
  return {std::cos(a), std::sin(a)};
}

/// Rotates a sensor-frame unit vector into the map frame (cos/sin of the heading given).
inline Dir rotate(Dir u, double c, double s) {
  return {c * u.x - s * u.y, s * u.x + c * u.y};
}

/// DDA state in grid units (one cell = 1). `tmx`/`tmy` are the beam parameters (cells
/// travelled) of the next vertical / horizontal grid line; `ddx`/`ddy` their increments.
struct Ray {
  int ix = 0, iy = 0;  ///< current cell
  int sx = 0, sy = 0;  ///< step signs (0 when the beam is parallel to that axis)
  double tmx = 0, tmy = 0, ddx = 0, ddy = 0;
  /// The beam runs exactly along a horizontal (`along_x`) or vertical grid line; `line` is
  /// the index of that line (the cells on both sides are line - 1 and line).
  bool along_x = false, along_y = false;
  int line = 0;
  bool valid = false;  ///< false for non-finite or far-away origins
};

/// The sensor origin in grid units, computed once per scan (shared by all its beams).
struct GridOrigin {
  double u = 0, v = 0, fu = 0, fv = 0;
  bool on_line_u = false, on_line_v = false;  ///< within tie_eps of a vertical / horizontal line
  bool valid = false;
};

inline GridOrigin grid_origin(const OccupancyGrid& g, Point2 origin) {
  GridOrigin o;
  const double res = g.resolution();
  if (!(res > 0.0) || !std::isfinite(origin.x) || !std::isfinite(origin.y)) return o;
  o.u = (origin.x - g.origin().x) / res;
  o.v = (origin.y - g.origin().y) / res;
  if (!(std::abs(o.u) < max_cells && std::abs(o.v) < max_cells)) return o;
  o.fu = std::floor(o.u);
  o.fv = std::floor(o.v);
  o.on_line_u = std::abs(o.u - std::nearbyint(o.u)) <= tie_eps;
  o.on_line_v = std::abs(o.v - std::nearbyint(o.v)) <= tie_eps;
  o.valid = true;
  return o;
}

inline Ray setup_ray(const GridOrigin& o, Dir d) {
  Ray r;
  if (!o.valid || !std::isfinite(d.x) || !std::isfinite(d.y)) return r;
  double dx = d.x, dy = d.y;
  if (std::abs(dx) < 1e-12) dx = 0.0;
  if (std::abs(dy) < 1e-12) dy = 0.0;
  if (dx == 0.0 && dy == 0.0) return r;
  r.ix = static_cast<int>(o.fu);
  r.iy = static_cast<int>(o.fv);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // 1 / |dx| and 1 / |dy|, both divisions at once where SSE2 has them (correctly rounded,
  // so the same values as one by one). A zero component divides 1 instead (no division by
  // zero); its value is replaced below.
  const double ax = dx != 0.0 ? std::abs(dx) : 1.0, ay = dy != 0.0 ? std::abs(dy) : 1.0;
#if defined(__SSE2__)
  const __m128d q = _mm_div_pd(_mm_set1_pd(1.0), _mm_set_pd(ay, ax));
  const double qx = _mm_cvtsd_f64(q), qy = _mm_cvtsd_f64(_mm_unpackhi_pd(q, q));
#else
  const double qx = 1.0 / ax, qy = 1.0 / ay;
#endif
  if (dx > 0) {
    r.sx = 1, r.ddx = qx, r.tmx = (o.fu + 1.0 - o.u) * r.ddx;
  } else if (dx < 0) {
    r.sx = -1, r.ddx = qx, r.tmx = (o.u - o.fu) * r.ddx;
  } else {
    r.ddx = inf, r.tmx = inf;
  }
  if (dy > 0) {
    r.sy = 1, r.ddy = qy, r.tmy = (o.fv + 1.0 - o.v) * r.ddy;
  } else if (dy < 0) {
    r.sy = -1, r.ddy = qy, r.tmy = (o.v - o.fv) * r.ddy;
  } else {
    r.ddy = inf, r.tmy = inf;
  }
  if (dy == 0.0 && o.on_line_v) {
    r.along_x = true;
    r.line = static_cast<int>(std::nearbyint(o.v));
  } else if (dx == 0.0 && o.on_line_u) {
    r.along_y = true;
    r.line = static_cast<int>(std::nearbyint(o.u));
  }
  r.valid = true;
  return r;
}

inline Ray setup_ray(const OccupancyGrid& g, Point2 origin, Dir d) {
  return setup_ray(grid_origin(g, origin), d);
}

/// Upper bound on DDA iterations for a beam of `len` cells (each iteration advances t by at
/// least one cell along some axis, so 2 len + a margin); guards against NaN loops.
inline std::int64_t max_steps(double len) {
  if (!(len >= 0.0)) return 8;
  return static_cast<std::int64_t>(2.0 * std::min(len, 1e15)) + 8;
}

/// Raw read of a grid with "outside is blocking": anything but free blocks the beam.
struct Blocker {
  const Cell* cells;
  int w, h;
  bool operator()(int x, int y) const noexcept {
    return static_cast<unsigned>(x) >= static_cast<unsigned>(w) ||
           static_cast<unsigned>(y) >= static_cast<unsigned>(h) ||
           cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                 static_cast<std::size_t>(x)] != Cell::free;
  }
};

}  // namespace pegnav::detail

namespace pegnav::detail {

/// One Amanatides-Woo crossing at a time, free of data-dependent branches: whether the next
/// crossing is vertical or horizontal flips unpredictably along most beams, and a mispredicted
/// branch per crossing would cost more than the whole step. Shared by the sensor and the
/// belief update so that both walk identical cell sequences.
struct Dda {
  int ix, iy, sx, sy;
#if defined(__SSE2__)
  __m128d tx, ty, dx, dy;
  explicit Dda(const Ray& r)
      : ix(r.ix),
        iy(r.iy),
        sx(r.sx),
        sy(r.sy),
        tx(_mm_set_sd(r.tmx)),
        ty(_mm_set_sd(r.tmy)),
        dx(_mm_set_sd(r.ddx)),
        dy(_mm_set_sd(r.ddy)) {}
  double tmx() const {
    return _mm_cvtsd_f64(tx);
  }
  double tmy() const {
    return _mm_cvtsd_f64(ty);
  }
  double ddx() const {
    return _mm_cvtsd_f64(dx);
  }
  double ddy() const {
    return _mm_cvtsd_f64(dy);
  }
  /// Parameter of the next crossing.
  double next() const {
    return _mm_cvtsd_f64(_mm_min_sd(tx, ty));
  }
  bool at_corner() const {
    return std::abs(_mm_cvtsd_f64(_mm_sub_sd(tx, ty))) <= tie_eps;
  }
  /// Takes the next crossing (x when tmx < tmy, else y).
  void step() {
    const __m128d m = _mm_cmplt_sd(tx, ty);
    const int bx = _mm_movemask_pd(m) & 1;
    tx = _mm_add_sd(tx, _mm_and_pd(m, dx));
    ty = _mm_add_sd(ty, _mm_andnot_pd(m, dy));
    ix += sx & -bx;
    iy += sy & (bx - 1);
  }
  /// Takes a corner crossing: both lines at once, into the diagonal cell.
  void step_corner() {
    tx = _mm_add_sd(tx, dx);
    ty = _mm_add_sd(ty, dy);
    ix += sx;
    iy += sy;
  }
#else
  double tx, ty, dx, dy;
  explicit Dda(const Ray& r)
      : ix(r.ix), iy(r.iy), sx(r.sx), sy(r.sy), tx(r.tmx), ty(r.tmy), dx(r.ddx), dy(r.ddy) {}
  double tmx() const {
    return tx;
  }
  double tmy() const {
    return ty;
  }
  double ddx() const {
    return dx;
  }
  double ddy() const {
    return dy;
  }
  double next() const {
    return std::min(tx, ty);
  }
  bool at_corner() const {
    return std::abs(tx - ty) <= tie_eps;
  }
  void step() {
    const bool bx = tx < ty;
    tx += bx ? dx : 0.0;
    ty += bx ? 0.0 : dy;
    ix += bx ? sx : 0;
    iy += bx ? 0 : sy;
  }
  void step_corner() {
    tx += dx;
    ty += dy;
    ix += sx;
    iy += sy;
  }
#endif
};

}  // namespace pegnav::detail

namespace pegnav::detail {

/// Beam parameter (cells) up to which ray `r` from `o` stays in the grid's inner box
/// [1, w - 1] x [1, h - 1], less a margin: every cell a traversal enters before it holds a
/// point of the segment up to there, so it lies inside the grid and needs no bounds test.
/// 0 when the origin is outside the box; capped so that the rounding accumulated by the
/// DDA's repeated additions stays far below the margin.
inline double inner_extent(const GridOrigin& o, const Ray& r, int w, int h) {
  const double W = w - 1.0, H = h - 1.0;
  if (!r.valid || !(o.u >= 1.0 && o.u <= W && o.v >= 1.0 && o.v <= H)) return 0.0;
  double t = 1e6;
  if (r.sx > 0) t = std::min(t, (W - o.u) * r.ddx);
  if (r.sx < 0) t = std::min(t, (o.u - 1.0) * r.ddx);
  if (r.sy > 0) t = std::min(t, (H - o.v) * r.ddy);
  if (r.sy < 0) t = std::min(t, (o.v - 1.0) * r.ddy);
  return t - 0.01;
}

/// Flat index <-> cell of a row-major grid of width `w` (the division by a reciprocal,
/// corrected, so it is exact).
struct RowMajor {
  std::ptrdiff_t w;
  double inv_w;
  explicit RowMajor(int width) : w(width), inv_w(1.0 / static_cast<double>(width)) {}
  void cell(std::ptrdiff_t idx, int& x, int& y) const {
    std::ptrdiff_t r = static_cast<std::ptrdiff_t>((static_cast<double>(idx) + 0.5) * inv_w);
    std::ptrdiff_t c = idx - r * w;
    if (c < 0) --r, c += w;
    if (c >= w) ++r, c -= w;
    x = static_cast<int>(c);
    y = static_cast<int>(r);
  }
};

/// The same traversal as `Dda`, seen along the beam's major axis (the one whose lines it
/// crosses more often: `dj <= dn`) and stepping a cell pointer: the bounds-free inner loop of
/// the sensor and the belief update. Between two major crossings there is at most one minor
/// one (the next minor line is never more than `dn >= dj` beyond the last major crossing), so
/// one iteration takes one or two crossings with a single decision, and advances the major
/// parameter unconditionally: fewer instructions per crossing than `Dda::step`, same sums.
///
/// `plan` takes the decision; it declines (returns false) when the two next crossings are
/// within `2 tie_eps` of each other, where `exact` then takes one crossing as `Dda` would
/// (corner rule included). The margin makes the fast decision agree with the exact one
/// whatever the rounding of `tj - 2 tie_eps`.
struct Run {
  static constexpr double fast_eps = 2.0 * tie_eps;
  std::ptrdiff_t oj = 0, on = 0;  ///< pointer offsets of a major / minor step
  bool xmajor = true;
  Run() = default;
  Run(const Dda& d, std::ptrdiff_t w) : xmajor(d.ddx() <= d.ddy()) {
    if (xmajor) {
      tj = d.tx, tn = d.ty, dj = d.dx, dn = d.dy, oj = d.sx, on = d.sy * w;
    } else {
      tj = d.ty, tn = d.tx, dj = d.dy, dn = d.dx, oj = d.sy * w, on = d.sx;
    }
  }
  void store(Dda& d) const {
    if (xmajor)
      d.tx = tj, d.ty = tn;
    else
      d.tx = tn, d.ty = tj;
  }
#if defined(__SSE2__)
  using Value = __m128d;
  __m128d tj = _mm_setzero_pd(), tn = _mm_setzero_pd(), dj = _mm_setzero_pd(),
          dn = _mm_setzero_pd();
  double major() const {
    return _mm_cvtsd_f64(tj);
  }
  double minor() const {
    return _mm_cvtsd_f64(tn);
  }
  /// Next iteration: true when it is clear, with `minor_step` (0 / 1) telling whether a minor
  /// crossing (at `minor()`) comes before the major one (at `major()`); `commit` takes both.
  bool plan(__m128d& tn1, std::ptrdiff_t& minor_step) const {
    const __m128d eps = _mm_set_sd(fast_eps);
    const __m128d m = _mm_cmplt_sd(tn, _mm_sub_sd(tj, eps));
    tn1 = _mm_add_sd(tn, _mm_and_pd(m, dn));
    // The upper lanes of every parameter are +0 (`_mm_set_sd`, and the scalar operations
    // keep their first operand's): the mask's upper bit is 0, no `& 1` is needed.
    minor_step = _mm_movemask_pd(m);
    return _mm_cvtsd_f64(_mm_sub_sd(tn1, tj)) > fast_eps;
  }
  void commit(__m128d tn1) {
    tn = tn1;
    tj = _mm_add_sd(tj, dj);
  }
  /// One exact crossing (`Dda::next` / `at_corner` / `step` / `step_corner`); `p` moves on.
  /// Returns the crossing's parameter; `corner` tells whether it was a corner crossing.
  template <class C>
  double exact(C*& p, bool& corner) {
    const double a = _mm_cvtsd_f64(tj), b = _mm_cvtsd_f64(tn);
    const double t = std::min(a, b);
    corner = std::abs(a - b) <= tie_eps;
    if (corner) {
      tj = _mm_add_sd(tj, dj), tn = _mm_add_sd(tn, dn), p += oj + on;
    } else if (a < b) {
      tj = _mm_add_sd(tj, dj), p += oj;
    } else {
      tn = _mm_add_sd(tn, dn), p += on;
    }
    return t;
  }
#else
  using Value = double;
  double tj = 0, tn = 0, dj = 0, dn = 0;
  double major() const {
    return tj;
  }
  double minor() const {
    return tn;
  }
  bool plan(double& tn1, std::ptrdiff_t& minor_step) const {
    const bool m = tn < tj - fast_eps;
    tn1 = tn + (m ? dn : 0.0);
    minor_step = m ? 1 : 0;
    return tn1 - tj > fast_eps;
  }
  void commit(double tn1) {
    tn = tn1;
    tj += dj;
  }
  template <class C>
  double exact(C*& p, bool& corner) {
    const double t = std::min(tj, tn);
    corner = std::abs(tj - tn) <= tie_eps;
    if (corner) {
      tj += dj, tn += dn, p += oj + on;
    } else if (tj < tn) {
      tj += dj, p += oj;
    } else {
      tn += dn, p += on;
    }
    return t;
  }
#endif
};

}  // namespace pegnav::detail
