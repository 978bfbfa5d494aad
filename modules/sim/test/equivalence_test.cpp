// The sensor and the belief update against a plain reference: one beam at a time, one
// crossing per loop iteration, branches instead of SSE masks, bounds tests on every cell.
// The library's traversal is tuned (bounds-free major-axis iterations, beams in pairs,
// deferred ordering of the freed cells); it must give the same ranges, belief, change counts
// and `newly_free` order bit for bit (the roadmap samples `newly_free` by index).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/sim/lidar.hpp"

using namespace pegnav;

/// The reference: its own copy of everything it needs (the beam unit vectors, the set-up of a
/// ray, the bound on absurd ranges) rather than the library's, which is what is under test.
namespace ref {

constexpr double pi = 3.14159265358979323846;
constexpr double tie_eps = 1e-9;
constexpr double max_cells = 1e8;
constexpr double inf = std::numeric_limits<double>::infinity();

struct Dir {
  double x = 1.0, y = 0.0;
};

/// docs/sim.md: angles within 1e-6 rad of a multiple of pi/4 snap to it.
Dir beam_unit(float angle) {
  const double a = static_cast<double>(angle);
  if (!(std::abs(a) < 1e6)) return {std::cos(a), std::sin(a)};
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

Dir rotate(Dir u, double c, double s) {
  return {c * u.x - s * u.y, s * u.x + c * u.y};
}

/// A beam on a grid's lattice, in cells: Amanatides-Woo state.
struct Ray {
  int ix = 0, iy = 0, sx = 0, sy = 0;
  double tx = inf, ty = inf, dx = inf, dy = inf;
  bool along_x = false, along_y = false, valid = false;
  int line = 0;
};

Ray setup(const OccupancyGrid& g, Point2 o, Dir d) {
  Ray r;
  const double res = g.resolution();
  if (!(res > 0.0) || !std::isfinite(o.x) || !std::isfinite(o.y)) return r;
  const double u = (o.x - g.origin().x) / res, v = (o.y - g.origin().y) / res;
  if (!(std::abs(u) < max_cells && std::abs(v) < max_cells)) return r;
  if (!std::isfinite(d.x) || !std::isfinite(d.y)) return r;
  const double fu = std::floor(u), fv = std::floor(v);
  double dx = d.x, dy = d.y;
  if (std::abs(dx) < 1e-12) dx = 0.0;
  if (std::abs(dy) < 1e-12) dy = 0.0;
  if (dx == 0.0 && dy == 0.0) return r;
  r.ix = static_cast<int>(fu);
  r.iy = static_cast<int>(fv);
  if (dx > 0) r.sx = 1, r.dx = 1.0 / dx, r.tx = (fu + 1.0 - u) * r.dx;
  if (dx < 0) r.sx = -1, r.dx = -1.0 / dx, r.tx = (u - fu) * r.dx;
  if (dy > 0) r.sy = 1, r.dy = 1.0 / dy, r.ty = (fv + 1.0 - v) * r.dy;
  if (dy < 0) r.sy = -1, r.dy = -1.0 / dy, r.ty = (v - fv) * r.dy;
  if (dy == 0.0 && std::abs(v - std::nearbyint(v)) <= tie_eps) {
    r.along_x = true;
    r.line = static_cast<int>(std::nearbyint(v));
  } else if (dx == 0.0 && std::abs(u - std::nearbyint(u)) <= tie_eps) {
    r.along_y = true;
    r.line = static_cast<int>(std::nearbyint(u));
  }
  r.valid = true;
  return r;
}

/// One crossing: the corner rule decides first (the caller reads the side cells before).
/// Returns the crossing's parameter.
double step(Ray& r, bool& corner) {
  const double t = std::min(r.tx, r.ty);
  corner = std::abs(r.tx - r.ty) <= tie_eps;
  if (corner) {
    r.tx += r.dx, r.ty += r.dy, r.ix += r.sx, r.iy += r.sy;
  } else if (r.tx < r.ty) {
    r.tx += r.dx, r.ix += r.sx;
  } else {
    r.ty += r.dy, r.iy += r.sy;
  }
  return t;
}

bool blocks(const OccupancyGrid& g, int x, int y) {
  return x < 0 || y < 0 || x >= g.width() || y >= g.height() || g.at(CellIndex{x, y}) != Cell::free;
}

struct Cast {
  double t = 0.0;
  bool hit = false;
};

/// A beam along a grid line: stopped where both sides block or a diagonal pair meets.
template <class CellAt>
Cast along_line(const CellAt& cell, int a, int sa, double ta, double dda, int line, double R) {
  if (ta > tie_eps && cell(a, line - 1) && cell(a, line)) return {0.0, true};
  for (std::int64_t n = static_cast<std::int64_t>(2.0 * std::min(R, 1e15)) + 8; n > 0; --n) {
    if (ta >= R) return {R, false};
    const bool lo = cell(a, line - 1), hi = cell(a, line);
    const bool next_lo = cell(a + sa, line - 1), next_hi = cell(a + sa, line);
    if ((next_lo && next_hi) || (hi && next_lo) || (lo && next_hi)) return {ta, true};
    a += sa;
    ta += dda;
  }
  return {R, false};
}

Cast cast(const OccupancyGrid& g, Ray r, double R) {
  if (!r.valid) return {0.0, true};
  if (r.along_x)
    return along_line([&](int a, int b) { return blocks(g, a, b); }, r.ix, r.sx, r.tx, r.dx, r.line,
                      R);
  if (r.along_y)
    return along_line([&](int a, int b) { return blocks(g, b, a); }, r.iy, r.sy, r.ty, r.dy, r.line,
                      R);
  if (blocks(g, r.ix, r.iy) && std::min(r.tx, r.ty) > tie_eps) return {0.0, true};
  for (;;) {
    if (std::min(r.tx, r.ty) >= R) return {R, false};
    const int x = r.ix, y = r.iy;
    bool corner = false;
    const double t = step(r, corner);
    if (corner && blocks(g, x + r.sx, y) && blocks(g, x, y + r.sy)) return {t, true};
    if (blocks(g, r.ix, r.iy)) return {t, true};
  }
}

/// The sensor without noise: ranges, hits, dynamic flags.
Scan scan(const OccupancyGrid& truth, Pose2 pose, const std::vector<DynamicObstacle>& obs,
          const LidarParams& p) {
  Scan out;
  const auto n =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(360.0 / p.resolution_deg)));
  out.pose = pose;
  const double res = truth.resolution();
  const bool pose_ok =
      std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta) && res > 0.0;
  const double R = pose_ok ? p.range / res : 0.0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (std::size_t i = 0; i < n; ++i) {
    const float a =
        static_cast<float>(-pi + static_cast<double>(i) * (2.0 * pi / static_cast<double>(n)));
    out.angles.push_back(a);
    if (!pose_ok) {
      out.ranges.push_back(0.0f);
      out.hit.push_back(1);
      out.dynamic.push_back(0);
      continue;
    }
    const Dir d = rotate(beam_unit(a), c, s);
    const Cast cg = cast(truth, setup(truth, pose.position(), d), R);
    double r = cg.hit ? std::min(cg.t * res, p.range) : p.range;
    bool hit = cg.hit, dyn = false;
    for (const auto& ob : obs) {
      if (!(ob.radius > 0.0) || !(distance(ob.position, pose.position()) < p.range + ob.radius))
        continue;
      const double ox = ob.position.x - pose.x, oy = ob.position.y - pose.y;
      const double b = ox * d.x + oy * d.y, cc = ox * ox + oy * oy - ob.radius * ob.radius;
      double t = -1.0;
      if (cc <= 0.0)
        t = 0.0;
      else if (b > 0.0 && b * b - cc >= 0.0)
        t = b - std::sqrt(b * b - cc);
      if (t >= 0.0 && t < r) r = t, hit = true, dyn = true;
    }
    out.ranges.push_back(static_cast<float>(r));
    out.hit.push_back(hit ? 1 : 0);
    out.dynamic.push_back(dyn ? 1 : 0);
  }
  return out;
}

enum class End { none, static_hit, dynamic_hit };
constexpr auto fresh = static_cast<Cell>(3);  // freed by this update

struct Beam {
  Ray r;
  double R = 0, tol = 0, limit = 0, t_in = 0;
  End end = End::none;
  bool done = true;
};

struct Update {
  OccupancyGrid& g;
  std::vector<CellIndex> freed;
  std::size_t changed = 0;

  Cell* at(int x, int y) {
    if (x < 0 || y < 0 || x >= g.width() || y >= g.height()) return nullptr;
    return &g.cells()[g.index({x, y})];
  }
  void free(int x, int y) {
    Cell* c = at(x, y);
    if (!c || *c != Cell::unknown) return;
    *c = fresh;
    ++changed;
    freed.push_back({x, y});
  }
  void occupy(int x, int y) {
    Cell* c = at(x, y);
    if (!c || *c == Cell::occupied) return;
    if (*c != fresh) ++changed;
    *c = Cell::occupied;
  }
  /// One crossing of `b` (the first one marks the sensor's cell only if the beam crosses
  /// its interior); true when the beam is done.
  bool advance(Beam& b, bool first) {
    const double t_out = std::min(b.r.tx, b.r.ty);
    if (t_out > b.limit) {
      if (b.end == End::static_hit)
        occupy(b.r.ix, b.r.iy);
      else if (b.end == End::none && b.t_in < b.R - b.tol)
        free(b.r.ix, b.r.iy);
      return true;
    }
    if (!first || t_out - b.t_in > tie_eps) free(b.r.ix, b.r.iy);
    if (std::abs(b.r.tx - b.r.ty) <= tie_eps && b.end != End::none &&
        std::abs(t_out - b.R) <= b.tol)
      return true;  // ends exactly on a corner: ambiguous, nothing marked
    bool corner = false;
    step(b.r, corner);
    b.t_in = t_out;
    return false;
  }
};

/// The belief update: beams in pairs, the two beams of a pair crossing by crossing in turn
/// (this order defines the order of `newly_free`).
std::size_t integrate(OccupancyGrid& belief, const Scan& scan, std::vector<CellIndex>* newly_free) {
  const double res = belief.resolution();
  if (!(res > 0.0) || belief.width() <= 0 || belief.height() <= 0) return 0;
  const Pose2 pose = scan.pose;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return 0;
  const std::size_t n = std::min({scan.angles.size(), scan.ranges.size(), scan.hit.size()});
  const bool has_dynamic = scan.dynamic.size() >= n;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double u = (pose.x - belief.origin().x) / res, v = (pose.y - belief.origin().y) / res;
  const double far = std::hypot(std::max(std::abs(u), std::abs(u - belief.width())),
                                std::max(std::abs(v), std::abs(v - belief.height()))) +
                     2.0;
  Update up{belief, {}, 0};
  auto make = [&](std::size_t i) {
    Beam b;
    if (i >= n) return b;
    const double range = static_cast<double>(scan.ranges[i]);
    b.r = setup(belief, pose.position(), rotate(beam_unit(scan.angles[i]), c, s));
    b.end = !scan.hit[i]                       ? End::none
            : (has_dynamic && scan.dynamic[i]) ? End::dynamic_hit
                                               : End::static_hit;
    const bool usable = std::isfinite(range) && range >= 0.0;
    b.R = usable ? std::min(range / res, far) : 0.0;
    b.tol = 1e-6 * b.R + 1e-9;
    b.limit = b.end == End::none ? b.R : b.R + b.tol;
    b.done = !usable || !b.r.valid || b.r.along_x || b.r.along_y;
    return b;
  };
  for (std::size_t i = 0; i < n; i += 2) {
    Beam a = make(i), b = make(i + 1);
    if (!a.done) a.done = up.advance(a, true);
    if (!b.done) b.done = up.advance(b, true);
    while (!a.done && !b.done) {
      a.done = up.advance(a, false);
      b.done = up.advance(b, false);
    }
    while (!a.done) a.done = up.advance(a, false);
    while (!b.done) b.done = up.advance(b, false);
  }
  for (const CellIndex q : up.freed) {
    Cell* cell = up.at(q.x, q.y);
    if (*cell != fresh) continue;  // occupied later in the same scan
    *cell = Cell::free;
    if (newly_free) newly_free->push_back(q);
  }
  return up.changed;
}

}  // namespace ref

namespace {

/// Free poses of a map (every `every`-th free cell), with varied in-cell offsets and headings;
/// a share sits exactly on lattice lines or points, with headings on multiples of pi/4 and
/// rational slopes (corner crossings, beams along grid lines, near-ties).
std::vector<Pose2> poses_of(const OccupancyGrid& g, int every, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double res = g.resolution(), pi = ref::pi;
  // pi / 4 + pi / 360: the diagonal beam is an odd one (the second of its pair).
  const double headings[] = {pi / 4,
                             -3 * pi / 4 - pi / 360,
                             std::atan2(1.0, 2.0),
                             pi / 4 + pi / 360,
                             std::atan2(-2.0, 1.0),
                             0.0,
                             pi / 2};
  const double nudge[] = {0.0, 0.6e-9, 1.5e-9, -1.3e-9, 1e-7};
  std::vector<Pose2> out;
  for (int y = 1, i = 0; y < g.height() - 1; ++y)
    for (int x = 1; x < g.width() - 1; ++x) {
      if (g.at(CellIndex{x, y}) != Cell::free || ++i % every != 0) continue;
      const Point2 o{g.origin().x + x * res, g.origin().y + y * res};  // cell corner
      switch ((i / every) % 4) {
        case 0:  // anywhere in the cell
          out.push_back({o.x + res * u01(), o.y + res * u01(), 2.0 * pi * u01() - pi});
          break;
        case 1:  // on a vertical lattice line
          out.push_back({o.x, o.y + res * u01(), headings[(i / every) % 7]});
          break;
        case 2: {  // on (or a hair from) a lattice point
          const double e = nudge[(i / every) % 5] * res;
          out.push_back({o.x + e, o.y - e, headings[(i / every / 5) % 7]});
          break;
        }
        default:  // cell centre
          out.push_back({o.x + 0.5 * res, o.y + 0.5 * res, 0.1 * static_cast<double>(i % 63)});
      }
    }
  return out;
}

/// Bitwise equality of two scans' outputs; `where` names the first difference.
bool same_scan(const Scan& a, const Scan& b, std::string& where) {
  if (a.ranges.size() != b.ranges.size()) return where = "beam count", false;
  for (std::size_t i = 0; i < a.ranges.size(); ++i)
    if (std::memcmp(&a.ranges[i], &b.ranges[i], sizeof(float)) != 0 || a.hit[i] != b.hit[i] ||
        a.dynamic[i] != b.dynamic[i])
      return where = "beam " + std::to_string(i), false;
  return true;
}

/// Runs the library and the reference over `poses` into two copies of `belief0`, comparing
/// every scan, change count, `newly_free` list and the beliefs; returns the poses checked.
std::size_t compare(const OccupancyGrid& truth, const OccupancyGrid& belief0,
                    const std::vector<Pose2>& poses, const LidarParams& p,
                    const std::vector<DynamicObstacle>& obs = {}) {
  const Lidar lidar(p);
  std::mt19937_64 rng(3);
  OccupancyGrid mine = belief0, theirs = belief0;
  Scan s;
  std::vector<CellIndex> f1, f2;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    lidar.scan_into(truth, poses[k], obs, rng, s);
    INFO("pose " << k << " (" << poses[k].x << ", " << poses[k].y << ", " << poses[k].theta << ")");
    if (p.noise_std == 0.0) {
      std::string where;
      const bool same = same_scan(s, ref::scan(truth, poses[k], obs, p), where);
      INFO(where);
      REQUIRE(same);
    }
    f1.assign(3, CellIndex{-1, -1});  // integrate appends
    f2 = f1;
    const std::size_t c1 = integrate(mine, s, &f1), c2 = ref::integrate(theirs, s, &f2);
    REQUIRE(c1 == c2);
    REQUIRE(f1 == f2);
    REQUIRE(mine.cells() == theirs.cells());
    ++checked;
  }
  return checked;
}

OccupancyGrid unknown_like(const OccupancyGrid& g) {
  return OccupancyGrid(g.width(), g.height(), g.resolution(), g.origin(), Cell::unknown);
}

/// A generated complex dungeon (the dataset's kind of map) and poses on it.
struct Map {
  OccupancyGrid truth;
  std::vector<Pose2> poses;
};

const Map& dungeon(std::uint64_t seed) {
  static const Map maps[2] = {{generate_dungeon(Difficulty::complex, 1).value().ground_truth, {}},
                              {generate_dungeon(Difficulty::complex, 2).value().ground_truth, {}}};
  static const bool posed = [] {
    for (std::uint64_t k = 0; k < 2; ++k)
      const_cast<Map&>(maps[k]).poses = poses_of(maps[k].truth, 200, k + 1);
    return true;
  }();
  (void)posed;
  return maps[seed - 1];
}

}  // namespace

TEST_CASE("scan and integrate match the plain reference on generated dungeons",
          "[sim][lidar][integrate]") {
  for (const std::uint64_t seed : {1u, 2u}) {
    const Map& m = dungeon(seed);
    INFO("seed " << seed << ", " << m.poses.size() << " poses");
    REQUIRE(m.poses.size() > 300);
    CHECK(compare(m.truth, unknown_like(m.truth), m.poses, LidarParams{}) == m.poses.size());
  }
}

TEST_CASE("the reference match holds for other ranges and beam counts", "[sim][lidar][integrate]") {
  for (const std::uint64_t seed : {1u, 2u}) {
    const Map& m = dungeon(seed);
    INFO("seed " << seed);
    const std::vector<Pose2> some(m.poses.begin(), m.poses.begin() + 100);
    compare(m.truth, unknown_like(m.truth), some, LidarParams{3.0, 0.5, 0.0});
    compare(m.truth, unknown_like(m.truth), some, LidarParams{300.0, 1.0, 0.0});
    compare(m.truth, unknown_like(m.truth), some, LidarParams{16.0, 360.0 / 301.0, 0.0});
  }
}

TEST_CASE("the reference match holds with noise and moving discs", "[sim][lidar][integrate]") {
  for (const std::uint64_t seed : {1u, 2u}) {
    const Map& m = dungeon(seed);
    INFO("seed " << seed);
    std::mt19937_64 rng(seed);
    std::vector<DynamicObstacle> obs;
    for (int k = 0; k < 40; ++k)
      obs.push_back({{128.0 * static_cast<double>(rng() % 1000) / 1000.0,
                      96.0 * static_cast<double>(rng() % 1000) / 1000.0},
                     {0.0, 0.0},
                     0.3});
    const std::vector<Pose2> some(m.poses.begin(), m.poses.begin() + 150);
    compare(m.truth, unknown_like(m.truth), some, LidarParams{16.0, 0.5, 0.0}, obs);
    compare(m.truth, unknown_like(m.truth), some, LidarParams{16.0, 0.5, 0.03}, obs);
  }
}

TEST_CASE("the reference match holds on beliefs of other lattices, partly known",
          "[sim][integrate]") {
  for (const std::uint64_t seed : {1u, 2u}) {
    const Map& m = dungeon(seed);
    INFO("seed " << seed);
    const std::vector<Pose2> some(m.poses.begin(), m.poses.begin() + 150);
    // Smaller than the map, coarser, shifted: beams leave it, poses lie outside it.
    compare(m.truth, OccupancyGrid(200, 150, 0.3, {10.05, 7.3}, Cell::unknown), some, {});
    compare(m.truth,
            OccupancyGrid(m.truth.width(), m.truth.height(), 0.2, {0.1, -0.1}, Cell::unknown), some,
            {});
    OccupancyGrid mixed = unknown_like(m.truth);
    std::mt19937_64 rng(seed + 10);
    for (auto& c : mixed.cells()) {
      const auto r = rng() % 100;
      c = r < 20 ? Cell::free : r < 25 ? Cell::occupied : Cell::unknown;
    }
    compare(m.truth, mixed, some, {});
  }
}

TEST_CASE("the reference match holds for poses outside and on the border of the map",
          "[sim][lidar][integrate]") {
  const Map& m = dungeon(1);
  std::vector<Pose2> out;
  std::mt19937_64 rng(20);
  for (int k = 0; k < 60; ++k)
    out.push_back({-5.0 + 140.0 * static_cast<double>(rng() % 10000) / 10000.0,
                   -5.0 + 106.0 * static_cast<double>(rng() % 10000) / 10000.0,
                   static_cast<double>(rng() % 628) / 100.0});
  out.push_back({0.0, 0.0, 0.3});
  out.push_back({128.0, 96.0, 2.0});
  out.push_back({128.0, 0.0, ref::pi / 4});
  compare(m.truth, unknown_like(m.truth), out, {});
}

TEST_CASE("the reference match holds for fresh beliefs seen from lattice points",
          "[sim][integrate]") {
  // Beams through cell corners take corner crossings: two beams of a pair then reach a cell
  // after different numbers of crossings, and `newly_free` must still list it where the
  // reference's crossing-by-crossing order puts it.
  const Map& m = dungeon(2);
  const double pi = ref::pi;
  const double headings[] = {pi / 4 + pi / 360, -3 * pi / 4 - pi / 360, pi / 4, 3 * pi / 4,
                             std::atan2(1.0, 2.0) + pi / 360};
  std::size_t n = 0;
  for (int y = 2; y < m.truth.height() - 2 && n < 60; y += 7)
    for (int x = 2; x < m.truth.width() - 2 && n < 60; x += 5) {
      if (m.truth.at(CellIndex{x, y}) != Cell::free ||
          m.truth.at(CellIndex{x - 1, y - 1}) != Cell::free)
        continue;
      const Pose2 p{x * 0.2, y * 0.2, headings[n % 5]};
      INFO("lattice point " << x << ", " << y);
      compare(m.truth, unknown_like(m.truth), {p}, {});
      ++n;
    }
  CHECK(n == 60);
}
