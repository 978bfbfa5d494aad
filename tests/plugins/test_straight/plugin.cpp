// Drives straight at each path point in turn, without obstacle avoidance: for tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct TestStraight {
  using concept_tag = pegnav::motion_controller_tag;
  static constexpr std::uint64_t capabilities =
      pegnav::capability::deterministic | pegnav::capability::kinematic_mode |
      pegnav::capability::waypoint_mode | pegnav::capability::test_only;

  struct Params {
    double max_speed = 1.0;
    double step = 0.5;
    double tolerance = 0.1;
    static auto fields() {
      using pegnav::param;
      return std::tuple{
          param("max_speed", &Params::max_speed, "m/s in kinematic mode").in(0.01, 10.0),
          param("step", &Params::step, "step length in waypoint mode (m)").in(0.01, 10.0),
          param("tolerance", &Params::tolerance, "arrival distance (m)").in(0.001, 5.0)};
    }
  };
  explicit TestStraight(const Params& p) : p_(p) {}

  pegnav::Result<void> set_path(std::span<const pegnav::Point2> path) {
    path_.assign(path.begin(), path.end());
    next_ = 0;
    return pegnav::ok();
  }

  pegnav::Result<pegnav::ControlOutput> compute(const pegnav::ControlInput& in) {
    using namespace pegnav;
    ControlOutput out;
    while (next_ < path_.size() && distance(in.pose.position(), path_[next_]) < p_.tolerance)
      ++next_;
    if (next_ >= path_.size()) {
      out.status = ControlStatus::arrived;
      return out;
    }
    const Point2 d = path_[next_] - in.pose.position();
    const double heading = std::atan2(d.y, d.x);
    const double len = std::min(norm(d), p_.step);
    out.next_pose = Pose2{in.pose.x + len * std::cos(heading), in.pose.y + len * std::sin(heading),
                          heading};
    out.command.omega = wrap_angle(heading - in.pose.theta) / in.dt;
    out.command.v = std::min(p_.max_speed, norm(d) / in.dt);
    return out;
  }
  void reset() {
    path_.clear();
    next_ = 0;
  }

  Params p_;
  std::vector<pegnav::Point2> path_;
  std::size_t next_ = 0;
};

}  // namespace

PEGNAV_PLUGIN(TestStraight);
