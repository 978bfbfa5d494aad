#include "pegnav/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ray.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

namespace {

using detail::Blocker;
using detail::Ray;

struct Cast {
  double t = 0.0;  ///< cells travelled
  bool hit = false;
};

/// A beam running exactly along grid line `line` between the two rows (or columns) line - 1
/// and line. It crosses no cell interior, so it is stopped only where the cells on both sides
/// block (it is inside a wall) or where a diagonal pair meets at a corner on the line.
/// `cell(a, b)` reads the cell at position a along the beam's axis, b across it.
template <class CellAt>
Cast cast_along_line(const CellAt& cell, int a, int sa, double ta, double dda, int line, double R,
                     std::int64_t steps) {
  if (ta > detail::tie_eps && cell(a, line - 1) && cell(a, line)) return {0.0, true};
  for (; steps > 0; --steps) {
    const double t = ta;
    if (t >= R) return {R, false};
    const bool behind_lo = cell(a, line - 1), behind_hi = cell(a, line);
    const bool ahead_lo = cell(a + sa, line - 1), ahead_hi = cell(a + sa, line);
    if ((ahead_lo && ahead_hi) || (behind_hi && ahead_lo) || (behind_lo && ahead_hi))
      return {t, true};
    a += sa;
    ta += dda;
  }
  return {R, false};
}

/// Special cases of a beam before the traversal; returns true (with the result in `out`) when
/// the beam is settled without traversal.
bool settle(const Blocker& B, const Ray& r, double R, Cast& out) {
  const std::int64_t steps = detail::max_steps(R);
  if (!r.valid) {
    out = {0.0, true};
    return true;
  }
  if (r.along_x) {
    out = cast_along_line([&](int a, int b) { return B(a, b); }, r.ix, r.sx, r.tmx, r.ddx, r.line,
                          R, steps);
    return true;
  }
  if (r.along_y) {
    out = cast_along_line([&](int a, int b) { return B(b, a); }, r.iy, r.sy, r.tmy, r.ddy, r.line,
                          R, steps);
    return true;
  }
  // The origin cell blocks only if the beam crosses its interior (a sensor on a cell edge,
  // looking away from the cell, is not blinded by it).
  if (B(r.ix, r.iy) && std::min(r.tmx, r.tmy) > detail::tie_eps) {
    out = {0.0, true};
    return true;
  }
  return false;
}

/// One crossing of a beam; true (with `out`) when it is done.
template <class Block>
[[gnu::always_inline]] inline bool advance(const Block& b, detail::Dda& d, double R, Cast& out) {
  const double t = d.next();
  if (t >= R) {
    out = {R, false};
    return true;
  }
  if (d.at_corner()) [[unlikely]] {
    // Exact corner crossing: the two side cells are touched at one point only.
    if (b(d.ix + d.sx, d.iy) && b(d.ix, d.iy + d.sy)) {
      out = {t, true};
      return true;
    }
    d.step_corner();
  } else {
    d.step();
  }
  if (b(d.ix, d.iy)) {
    out = {t, true};
    return true;
  }
  return false;
}

/// One exact crossing of a beam in its bounds-free phase, as `advance` takes it (the range
/// was tested by the caller).
[[gnu::always_inline]] inline int exact_step(detail::Run& u, const Cell*& p, Cast& out) {
  const Cell* from = p;
  bool corner = false;
  const double t = u.exact(p, corner);
  if ((corner && from[u.oj] != Cell::free && from[u.on] != Cell::free) || *p != Cell::free) {
    out = {t, true};
    return 1;
  }
  return 0;
}

/// A beam in its bounds-free phase: every cell it enters before `lim` (<= R) is inside the
/// grid. `whole`: `lim == R`, the beam reaches its range inside the grid.
struct Fast {
  detail::Run u;
  const Cell* p = nullptr;
  double lim = 0.0;
  bool whole = false;
  const std::ptrdiff_t* minor_off = nullptr;  ///< {0, u.on}: selected by the minor-step bit
};

/// One iteration of a beam in its bounds-free phase: 0 = it goes on, 1 = it is done (`out`
/// set), 2 = it leaves the phase.
[[gnu::always_inline]] inline int fast_step(Fast& f, Cast& out) {
  if (!(f.u.major() < f.lim)) [[unlikely]] {
    if (!f.whole) return 2;
    // The last crossings before the range.
    if (!(std::min(f.u.major(), f.u.minor()) < f.lim)) {
      out = {f.lim, false};
      return 1;
    }
    return exact_step(f.u, f.p, out);
  }
  detail::Run::Value tn1;
  std::ptrdiff_t minor;
  if (f.u.plan(tn1, minor)) [[likely]] {
    // The minor crossing first, if any (else `q` is the current cell, which is free).
    const Cell* q = f.p + f.minor_off[minor];
    if (*q != Cell::free) {
      out = {f.u.minor(), true};
      return 1;
    }
    f.p = q + f.u.oj;
    if (*f.p != Cell::free) {
      out = {f.u.major(), true};
      return 1;
    }
    f.u.commit(tn1);
    return 0;
  }
  return exact_step(f.u, f.p, out);  // two crossings within 2 tie_eps
}

/// A beam after its bounds-free phase (state `s` of `fast_step`): the rest with bounds tests.
/// Takes its state by value, so that the caller's stays in registers.
[[gnu::noinline]] void finish_beam(const Blocker& B, detail::Dda d, Fast f, double R, int s,
                                   Cast& out) {
  while (s == 0) s = fast_step(f, out);
  if (s == 1) return;
  f.u.store(d);
  detail::RowMajor(B.w).cell(f.p - B.cells, d.ix, d.iy);
  while (!advance(B, d, R, out)) {
  }
}

/// Amanatides-Woo traversal of two beams up to R cells, `e0` / `e1` the extents of their
/// bounds-free phases (`detail::inner_extent`). Each beam is a chain of dependent steps;
/// stepping two (neighbouring, so of similar length) in turn lets the chains overlap in the
/// core. The first crossing and the phase past the extent test bounds (the origin cell may
/// block, or be outside).
void cast_two(const Blocker& B, const Ray& r0, const Ray& r1, double R, double e0, double e1,
              Cast& c0, Cast& c1) {
  bool done0 = settle(B, r0, R, c0), done1 = settle(B, r1, R, c1);
  detail::Dda d0(r0), d1(r1);
  // No step bound is needed: the crossings grow by >= ~1 cell every two steps, so a beam
  // ends at R, or at the border (outside blocks; an origin outside is settled above).
  if (!done0) done0 = advance(B, d0, R, c0);
  if (!done1) done1 = advance(B, d1, R, c1);
  const std::ptrdiff_t w = B.w;
  // Not done: the current cell is free, so inside the grid.
  Fast f0{detail::Run(d0, w), done0 ? B.cells : B.cells + d0.iy * w + d0.ix, std::min(R, e0),
          R <= e0};
  Fast f1{detail::Run(d1, w), done1 ? B.cells : B.cells + d1.iy * w + d1.ix, std::min(R, e1),
          R <= e1};
  const std::ptrdiff_t off0[2] = {0, f0.u.on}, off1[2] = {0, f1.u.on};
  f0.minor_off = off0;
  f1.minor_off = off1;
  int s0 = done0 ? 1 : 0, s1 = done1 ? 1 : 0;
  Cast o0 = c0, o1 = c1;
  while (s0 == 0 && s1 == 0) {
    s0 = fast_step(f0, o0);
    s1 = fast_step(f1, o1);
  }
  c0 = o0;
  c1 = o1;
  if (s0 != 1) finish_beam(B, d0, f0, R, s0, c0);
  if (s1 != 1) finish_beam(B, d1, f1, R, s1, c1);
}

/// First intersection (metres) of the ray o + t d, t >= 0, with a disc; 0 when o is inside.
/// Returns a negative value when the ray misses.
double ray_disc(Point2 o, detail::Dir d, const DynamicObstacle& ob) {
  const double ox = ob.position.x - o.x, oy = ob.position.y - o.y;
  const double b = ox * d.x + oy * d.y;
  const double c = ox * ox + oy * oy - ob.radius * ob.radius;
  if (c <= 0.0) return 0.0;
  if (b <= 0.0) return -1.0;
  const double disc = b * b - c;
  if (disc < 0.0) return -1.0;
  return b - std::sqrt(disc);
}

/// Uniform double in (0, 1] from 53 random bits (portable, unlike std distributions).
double uniform01(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

}  // namespace

Result<void> validate(const LidarParams& p) {
  if (!(std::isfinite(p.range) && p.range > 0.0 && p.range <= 1e5))
    return make_error(Errc::invalid_input,
                      "lidar.range: must be in (0, 1e5] m, got " + std::to_string(p.range));
  if (!(std::isfinite(p.resolution_deg) && p.resolution_deg > 0.0 && p.resolution_deg <= 360.0))
    return make_error(Errc::invalid_input, "lidar.resolution_deg: must be in (0, 360], got " +
                                               std::to_string(p.resolution_deg));
  if (360.0 / p.resolution_deg > 1e6)
    return make_error(Errc::invalid_input, "lidar.resolution_deg: more than 10^6 beams (step " +
                                               std::to_string(p.resolution_deg) + " deg)");
  if (!(std::isfinite(p.noise_std) && p.noise_std >= 0.0))
    return make_error(Errc::invalid_input, "lidar.noise_std: must be a finite number >= 0 m, got " +
                                               std::to_string(p.noise_std));
  return ok();
}

Lidar::Lidar(const LidarParams& p) : p_(p) {
  if (auto v = validate(p); !v) throw std::invalid_argument(v.error().message);
  const auto n =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(360.0 / p.resolution_deg)));
  angles_.resize(n);
  unit_x_.resize(n);
  unit_y_.resize(n);
  const double step = 2.0 * detail::pi / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    angles_[i] = static_cast<float>(-detail::pi + static_cast<double>(i) * step);
    const detail::Dir u = detail::beam_unit(angles_[i]);
    unit_x_[i] = u.x;
    unit_y_[i] = u.y;
  }
}

Result<Lidar> Lidar::create(const LidarParams& p) {
  if (auto v = validate(p); !v) return std::move(v).error();
  return Lidar(p);
}

Scan Lidar::scan(const OccupancyGrid& truth, Pose2 pose, std::span<const DynamicObstacle> obstacles,
                 std::mt19937_64& rng) const {
  Scan s;
  scan_into(truth, pose, obstacles, rng, s);
  return s;
}

void Lidar::scan_into(const OccupancyGrid& truth, Pose2 pose,
                      std::span<const DynamicObstacle> obstacles, std::mt19937_64& rng,
                      Scan& out) const {
  const std::size_t n = angles_.size();
  out.pose = pose;
  out.angles.assign(angles_.begin(), angles_.end());
  out.ranges.resize(n);
  out.hit.resize(n);
  out.dynamic.assign(n, 0);

  const double range = p_.range;
  const double res = truth.resolution();
  const bool pose_ok =
      std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta) && res > 0.0;
  const Blocker B{truth.cells().data(), truth.width(), truth.height()};
  const double R = pose_ok ? range / res : 0.0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Point2 o = pose.position();

  // Only the discs the sensor can reach are tested per beam.
  thread_local std::vector<DynamicObstacle> near;
  near.clear();
  if (pose_ok)
    for (const auto& ob : obstacles)
      if (std::isfinite(ob.position.x) && std::isfinite(ob.position.y) && ob.radius > 0.0 &&
          distance(ob.position, o) < range + ob.radius)
        near.push_back(ob);

  // The result of beam i, in cells, then the dynamic discs in metres.
  // Without a disc in reach the beam's direction is not needed again (`dynamic` is 0 already).
  auto finish = [&](std::size_t i, Cast cg) {
    double r = cg.hit ? std::min(cg.t * res, range) : range;
    bool hit = cg.hit;
    if (!near.empty()) {
      const detail::Dir d = detail::rotate({unit_x_[i], unit_y_[i]}, c, s);
      bool dyn = false;
      for (const auto& ob : near) {
        const double t = ray_disc(o, d, ob);
        if (t >= 0.0 && t < r) {
          r = t;
          hit = true;
          dyn = true;
        }
      }
      out.dynamic[i] = dyn ? 1 : 0;
    }
    out.ranges[i] = static_cast<float>(r);
    out.hit[i] = hit ? 1 : 0;
  };
  if (!pose_ok) {
    // Without a pose there is nothing to see: a blinded sensor, never a fake free view.
    std::fill(out.ranges.begin(), out.ranges.end(), 0.0f);
    std::fill(out.hit.begin(), out.hit.end(), std::uint8_t{1});
  } else {
    const detail::GridOrigin go = detail::grid_origin(truth, o);
    for (std::size_t i = 0; i < n; i += 2) {
      const std::size_t j = std::min(i + 1, n - 1);  // an odd count repeats the last beam
      const detail::Dir e0 = detail::rotate({unit_x_[i], unit_y_[i]}, c, s);
      const detail::Dir e1 = detail::rotate({unit_x_[j], unit_y_[j]}, c, s);
      const Ray r0 = detail::setup_ray(go, e0), r1 = detail::setup_ray(go, e1);
      Cast c0{R, false}, c1{R, false};
      cast_two(B, r0, r1, R, detail::inner_extent(go, r0, B.w, B.h),
               detail::inner_extent(go, r1, B.w, B.h), c0, c1);
      finish(i, c0);
      finish(j, c1);
    }
  }

  if (p_.noise_std > 0.0) {
    // Box-Muller, one pair of normals per two beams: the generator advances exactly
    // 2 * ceil(n / 2) times per scan, whatever was hit.
    const float maxr = static_cast<float>(range);
    for (std::size_t i = 0; i < n; i += 2) {
      const double u1 = uniform01(rng), u2 = uniform01(rng);
      const double m = std::sqrt(-2.0 * std::log(u1));
      const double z[2] = {m * std::cos(2.0 * detail::pi * u2),
                           m * std::sin(2.0 * detail::pi * u2)};
      for (std::size_t k = 0; k < 2 && i + k < n; ++k) {
        if (!out.hit[i + k] || !pose_ok) continue;
        const double r = static_cast<double>(out.ranges[i + k]) + p_.noise_std * z[k];
        out.ranges[i + k] = std::clamp(static_cast<float>(r), 0.0f, maxr);
      }
    }
  }
}

void laser_ranges(const Scan& scan, std::vector<float>& out) {
  const std::size_t n = std::min(scan.ranges.size(), scan.hit.size());
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = scan.hit[i] ? scan.ranges[i] : std::numeric_limits<float>::infinity();
}

std::vector<float> laser_ranges(const Scan& scan) {
  std::vector<float> out;
  laser_ranges(scan, out);
  return out;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
