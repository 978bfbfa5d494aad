#include "pegnav/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

namespace {

double finite_or_zero(double x) {
  return std::isfinite(x) ? x : 0.0;
}

/// sin(x) / x, accurate near 0 (where the arc becomes a straight segment).
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

bool blocks(Cell c, bool unknown_blocks) {
  return c == Cell::occupied || (unknown_blocks && c == Cell::unknown);
}

/// Squared distance from p to the axis-aligned square [x0, x1] x [y0, y1] (0 inside).
double dist2_to_box(Point2 p, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - p.x, 0.0, p.x - x1});
  const double dy = std::max({y0 - p.y, 0.0, p.y - y1});
  return dx * dx + dy * dy;
}

/// Squared distance from p to the segment a-b.
double dist2_to_segment(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a, ap = p - a;
  const double l2 = ab.x * ab.x + ab.y * ab.y;
  double t = l2 > 0.0 ? (ap.x * ab.x + ap.y * ab.y) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = ap.x - t * ab.x, ey = ap.y - t * ab.y;
  return ex * ex + ey * ey;
}

/// True when the segment a-b meets the closed box (Liang-Barsky slab clipping).
bool segment_hits_box(Point2 a, Point2 b, double x0, double y0, double x1, double y1) {
  double lo = 0.0, hi = 1.0;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double o[2] = {a.x, a.y};
  const double mn[2] = {x0, y0}, mx[2] = {x1, y1};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < mn[k] || o[k] > mx[k]) return false;
      continue;
    }
    double t0 = (mn[k] - o[k]) / d[k], t1 = (mx[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  return true;
}

/// Squared distance between the segment a-b and a box: 0 when they meet, otherwise the
/// smallest of the end-point-to-box and corner-to-segment distances (two disjoint convex
/// sets are closest at a vertex of one of them).
double seg_box_dist2(Point2 a, Point2 b, double x0, double y0, double x1, double y1) {
  if (segment_hits_box(a, b, x0, y0, x1, y1)) return 0.0;
  double d = std::min(dist2_to_box(a, x0, y0, x1, y1), dist2_to_box(b, x0, y0, x1, y1));
  for (Point2 c : {Point2{x0, y0}, Point2{x1, y0}, Point2{x0, y1}, Point2{x1, y1}})
    d = std::min(d, dist2_to_segment(c, a, b));
  return d;
}

bool overlaps(double d2, double r) {
  return d2 < r * r || d2 == 0.0;
}

bool finite(Point2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// Cell index range [lo, hi] covering the interval [a, b] (metres) along one axis, clamped to
/// one cell outside the grid (everything farther out is as occupied as the border ring).
void cell_span(double a, double b, double origin, double res, int n, int& lo, int& hi) {
  const double l = std::floor((a - origin) / res), h = std::floor((b - origin) / res);
  lo = static_cast<int>(std::clamp(l, -1.0, static_cast<double>(n)));
  hi = static_cast<int>(std::clamp(h, -1.0, static_cast<double>(n)));
}

}  // namespace

Result<void> validate(const RobotParams& p) {
  auto bad = [](const char* field, const char* rule, double v) {
    return make_error(Errc::invalid_input,
                      std::string("robot.") + field + ": " + rule + ", got " + std::to_string(v));
  };
  if (!(std::isfinite(p.radius) && p.radius > 0.0)) return bad("radius", "must be > 0 m", p.radius);
  if (!(std::isfinite(p.max_speed) && p.max_speed >= 0.0))
    return bad("max_speed", "must be >= 0 m/s", p.max_speed);
  if (!(std::isfinite(p.max_turn_rate) && p.max_turn_rate >= 0.0))
    return bad("max_turn_rate", "must be >= 0 rad/s", p.max_turn_rate);
  if (!(std::isfinite(p.dt) && p.dt > 0.0)) return bad("dt", "must be > 0 s", p.dt);
  return ok();
}

Pose2 integrate_motion(const RobotParams& p, Pose2 pose, Twist cmd) {
  const double vmax = std::max(0.0, finite_or_zero(p.max_speed));
  const double wmax = std::max(0.0, finite_or_zero(p.max_turn_rate));
  const double dt = std::max(0.0, finite_or_zero(p.dt));
  const double v = std::clamp(finite_or_zero(cmd.v), -vmax, vmax);
  const double w = std::clamp(finite_or_zero(cmd.omega), -wmax, wmax);
  const double dth = w * dt;
  // Exact arc: the chord has length v dt sinc(dth / 2) and points along theta + dth / 2.
  const double chord = v * dt * sinc(0.5 * dth);
  const double mid = pose.theta + 0.5 * dth;
  return {pose.x + chord * std::cos(mid), pose.y + chord * std::sin(mid),
          wrap_angle(pose.theta + dth)};
}

bool disc_collides(const OccupancyGrid& grid, Point2 p, double radius, bool unknown_blocks) {
  if (!finite(p)) return true;
  const double r = std::isfinite(radius) ? std::max(0.0, radius) : 0.0;
  const double res = grid.resolution();
  if (!(res > 0.0)) return true;
  int x0, x1, y0, y1;
  cell_span(p.x - r, p.x + r, grid.origin().x, res, grid.width(), x0, x1);
  cell_span(p.y - r, p.y + r, grid.origin().y, res, grid.height(), y0, y1);
  const Point2 o = grid.origin();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!blocks(grid.at(CellIndex{x, y}), unknown_blocks)) continue;
      const double bx = o.x + x * res, by = o.y + y * res;
      if (overlaps(dist2_to_box(p, bx, by, bx + res, by + res), r)) return true;
    }
  // The grid's outside is occupied too (the loop above only sees the ring of cells around
  // it, which misses discs far outside). Touching the border from inside is no overlap.
  const double ex = o.x + grid.width() * res, ey = o.y + grid.height() * res;
  return p.x - r < o.x || p.y - r < o.y || p.x + r > ex || p.y + r > ey;
}

bool sweep_collides(const OccupancyGrid& grid, Point2 a, Point2 b, double radius,
                    bool unknown_blocks) {
  if (!finite(a) || !finite(b)) return true;
  const double r = std::isfinite(radius) ? std::max(0.0, radius) : 0.0;
  const double res = grid.resolution();
  if (!(res > 0.0)) return true;
  const Point2 o = grid.origin();
  const double ex = o.x + grid.width() * res, ey = o.y + grid.height() * res;
  if (std::min(a.x, b.x) - r < o.x || std::min(a.y, b.y) - r < o.y || std::max(a.x, b.x) + r > ex ||
      std::max(a.y, b.y) + r > ey)
    return true;  // the capsule leaves the map (its outside is occupied)
  int y0, y1;
  cell_span(std::min(a.y, b.y) - r, std::max(a.y, b.y) + r, o.y, res, grid.height(), y0, y1);
  for (int y = y0; y <= y1; ++y) {
    // Only the part of the segment within r of this row can reach it: its x extent, grown by
    // r, bounds the cells to test (keeps long sweeps linear in their length).
    const double ry0 = o.y + y * res - r, ry1 = o.y + (y + 1) * res + r;
    double lo = 0.0, hi = 1.0;
    const double dy = b.y - a.y;
    if (dy == 0.0) {
      if (a.y < ry0 || a.y > ry1) continue;
    } else {
      double t0 = (ry0 - a.y) / dy, t1 = (ry1 - a.y) / dy;
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
      if (lo > hi) continue;
    }
    const double xa = a.x + lo * (b.x - a.x), xb = a.x + hi * (b.x - a.x);
    int x0, x1;
    cell_span(std::min(xa, xb) - r, std::max(xa, xb) + r, o.x, res, grid.width(), x0, x1);
    for (int x = x0; x <= x1; ++x) {
      if (!blocks(grid.at(CellIndex{x, y}), unknown_blocks)) continue;
      const double bx = o.x + x * res, by = o.y + y * res;
      if (overlaps(seg_box_dist2(a, b, bx, by, bx + res, by + res), r)) return true;
    }
  }
  return false;
}

std::vector<Point2> retrace(std::span<const Pose2> trajectory, Point2 robot, double length) {
  std::vector<Point2> back{robot};
  double travelled = 0.0;
  for (auto it = trajectory.rbegin(); it != trajectory.rend() && travelled < length; ++it) {
    const Point2 q = it->position();
    if (distance(q, back.back()) < 0.2) continue;
    travelled += distance(q, back.back());
    back.push_back(q);
  }
  return back;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
