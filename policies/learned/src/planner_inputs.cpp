#include "learned/planner_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pegnav::learned {

namespace {
float unit(double d, double scale) {
  if (!std::isfinite(d)) return 1.0f;
  return static_cast<float>(2.0 * std::min(std::max(d, 0.0) / scale, 1.0) - 1.0);
}
/// Fractions of unknown and of occupied cells in the square of half-size `half` (m) around p;
/// cells outside the grid count as occupied.
std::pair<float, float> layout(const OccupancyGrid& belief, Point2 p, double half) {
  const CellIndex c = belief.to_cell(p);
  const int n = static_cast<int>(std::round(half / belief.resolution()));
  std::size_t unknown = 0, occupied = 0;
  for (int y = c.y - n; y <= c.y + n; ++y)
    for (int x = c.x - n; x <= c.x + n; ++x) {
      const CellIndex q{x, y};
      if (!belief.contains(q)) {
        ++occupied;
        continue;
      }
      const Cell v = belief.at(q);
      unknown += v == Cell::unknown;
      occupied += v == Cell::occupied;
    }
  const auto all = static_cast<float>((2 * n + 1) * (2 * n + 1));
  return {static_cast<float>(unknown) / all, static_cast<float>(occupied) / all};
}

}  // namespace

Result<PolicyInput> PlannerInputs::augment(const PolicyInput& in, const NavState& state) {
  if (!state.belief || state.belief->width() <= 0)
    return make_error(Errc::invalid_input,
                      "learned policy: the planner inputs need the belief map, and the "
                      "navigation state has none");
  if (in.features.cols() < feature::count)
    return make_error(Errc::invalid_input,
                      "learned policy: the policy graph has " +
                          std::to_string(in.features.cols()) + " feature columns, expected " +
                          std::to_string(feature::count));
  const DistanceField& field =
      cache_.get(*state.belief, state.goal, state.robot_radius, /*unknown_as_free=*/true);
  const OccupancyGrid& grid = cache_.grid();
  const double search = field_search_radius(state.robot_radius, grid);
  costs_ = node_costs(in, state, field, grid, search);
  const auto& costs = costs_;
  double best = std::numeric_limits<double>::infinity();
  for (const auto a : in.action_indices)
    best = std::min(best, costs[static_cast<std::size_t>(a)].total());

  PolicyInput out = in;
  const Eigen::Index n = in.features.rows();
  out.features = FeatureMatrix(n, feature::count + planner_columns(level_));
  out.features.leftCols(feature::count) = in.features.leftCols(feature::count);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = costs[static_cast<std::size_t>(i)];
    const Point2 p = in.positions[static_cast<std::size_t>(i)];
    out.features(i, feature::count + 0) = unit(c.to_node, p_.distance_scale);
    out.features(i, feature::count + 1) = unit(c.to_goal, p_.distance_scale);
    out.features(i, feature::count + 2) =
        std::isfinite(best) ? unit(c.total() - best, p_.excess_scale) : 1.0f;
    out.features(i, feature::count + 3) =
        unit(unknown_metres(field, *state.belief, p, search), p_.distance_scale);
    if (level_ < 2) continue;
    const auto [u_near, o_near] = layout(*state.belief, p, p_.near);
    const auto [u_far, o_far] = layout(*state.belief, p, p_.far);
    constexpr Eigen::Index base = feature::count + planner_feature_count;
    out.features(i, base + 0) = 2.0f * u_near - 1.0f;
    out.features(i, base + 1) = 2.0f * o_near - 1.0f;
    out.features(i, base + 2) = 2.0f * u_far - 1.0f;
    out.features(i, base + 3) = 2.0f * o_far - 1.0f;
  }
  return out;
}

}  // namespace pegnav::learned
