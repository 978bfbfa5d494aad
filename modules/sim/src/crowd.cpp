#include "pegnav/sim/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pegnav/core/random.hpp"
#include "pegnav/sim/robot.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

namespace {

constexpr int waypoint_draws = 16;

}  // namespace

Result<void> validate(const CrowdParams& p) {
  auto bad = [](const char* field, const char* rule, double v) {
    return make_error(Errc::invalid_input,
                      std::string("crowd.") + field + ": " + rule + ", got " + std::to_string(v));
  };
  if (p.count < 0 || p.count > 10000) return bad("count", "must be in [0, 10000]", p.count);
  if (!(std::isfinite(p.speed) && p.speed >= 0.0)) return bad("speed", "must be >= 0 m/s", p.speed);
  if (!(std::isfinite(p.radius) && p.radius > 0.0)) return bad("radius", "must be > 0 m", p.radius);
  if (!(std::isfinite(p.waypoint_range) && p.waypoint_range > 0.0))
    return bad("waypoint_range", "must be > 0 m", p.waypoint_range);
  return ok();
}

Crowd::Crowd(const CrowdParams& p, const OccupancyGrid& truth, std::uint64_t seed,
             Point2 keep_clear_of, double min_distance)
    : p_(p), truth_(truth), rng_(seed) {
  if (p.count == 0 || !validate(p) || truth.width() <= 0 || truth.height() <= 0 ||
      !(truth.resolution() > 0.0))
    return;
  const double clear = std::isfinite(min_distance) ? min_distance : 0.0;
  const bool protect = std::isfinite(keep_clear_of.x) && std::isfinite(keep_clear_of.y);

  // Candidate spawn cells: disc of `radius` at the cell centre free of occupied and unknown
  // cells, far enough from the protected point. Listed once so that spawning ends even on
  // maps with little room.
  std::vector<CellIndex> candidates;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      if (truth.at(CellIndex{x, y}) != Cell::free) continue;
      const Point2 c = truth.center({x, y});
      if (protect && distance(c, keep_clear_of) - p.radius < clear) continue;
      if (disc_collides(truth, c, p.radius, true)) continue;
      candidates.push_back({x, y});
    }
  // Partial Fisher-Yates: agents take distinct random candidates, skipping overlaps.
  const double res = truth.resolution();
  for (std::size_t k = 0;
       k < candidates.size() && agents_.size() < static_cast<std::size_t>(p.count); ++k) {
    const std::size_t j =
        k + static_cast<std::size_t>(uniform01(rng_) * static_cast<double>(candidates.size() - k));
    std::swap(candidates[k], candidates[std::min(j, candidates.size() - 1)]);
    // A random offset within the cell keeps positions off the lattice; the jittered disc is
    // checked again and the cell centre kept when it fails.
    Point2 c = truth.center(candidates[k]);
    const Point2 jittered{c.x + (uniform01(rng_) - 0.5) * res, c.y + (uniform01(rng_) - 0.5) * res};
    if (!disc_collides(truth, jittered, p.radius, true) &&
        !(protect && distance(jittered, keep_clear_of) - p.radius < clear))
      c = jittered;
    const bool overlap = std::any_of(agents_.begin(), agents_.end(), [&](const DynamicObstacle& a) {
      return distance(a.position, c) < a.radius + p.radius;
    });
    if (overlap) continue;
    agents_.push_back(DynamicObstacle{c, {0.0, 0.0}, p.radius});
  }
  waypoints_.assign(agents_.size(), Point2{});
  has_waypoint_.assign(agents_.size(), 0);
}

bool Crowd::pick_waypoint(std::size_t i) {
  const Point2 from = agents_[i].position;
  for (int k = 0; k < waypoint_draws; ++k) {
    const Point2 w{from.x + (2.0 * uniform01(rng_) - 1.0) * p_.waypoint_range,
                   from.y + (2.0 * uniform01(rng_) - 1.0) * p_.waypoint_range};
    if (distance(w, from) < p_.radius) continue;  // too short a walk to be worth it
    if (sweep_collides(truth_, from, w, p_.radius, true)) continue;
    waypoints_[i] = w;
    has_waypoint_[i] = 1;
    return true;
  }
  return false;
}

void Crowd::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) return;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    auto& a = agents_[i];
    if (!has_waypoint_[i] && !pick_waypoint(i)) {
      a.velocity = {0.0, 0.0};
      continue;
    }
    const Point2 to = waypoints_[i] - a.position;
    const double d = norm(to);
    const double reach = p_.speed * dt;
    if (d <= reach) {
      // Arrival: stand on the waypoint this step, head for a new one from the next.
      a.velocity = d > 0.0 ? (1.0 / dt) * to : Point2{0.0, 0.0};
      a.position = waypoints_[i];
      has_waypoint_[i] = 0;
    } else {
      a.velocity = (p_.speed / d) * to;
      a.position = a.position + dt * a.velocity;
    }
  }
}

std::span<const DynamicObstacle> Crowd::obstacles() const {
  return agents_;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
