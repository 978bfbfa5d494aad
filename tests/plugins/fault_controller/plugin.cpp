// Fault injection: a motion controller that answers NaN (`fault: nan`) or stays put forever
// while reporting `following` (`fault: never_arrives`).
#include <limits>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct FaultController {
  using concept_tag = pegnav::motion_controller_tag;
  static constexpr std::uint64_t capabilities = pegnav::capability::kinematic_mode |
                                                pegnav::capability::waypoint_mode |
                                                pegnav::capability::test_only;
  struct Params {
    std::string fault = "nan";
    static auto fields() {
      using pegnav::param;
      return std::tuple{
          param("fault", &Params::fault, "what goes wrong").one_of({"nan", "never_arrives"})};
    }
  };
  explicit FaultController(const Params& p) : p_(p) {}

  pegnav::Result<void> set_path(std::span<const pegnav::Point2>) { return pegnav::ok(); }
  pegnav::Result<pegnav::ControlOutput> compute(const pegnav::ControlInput& in) {
    using namespace pegnav;
    ControlOutput out;
    out.status = ControlStatus::following;
    out.next_pose = in.pose;
    if (p_.fault == "nan") {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out.command = Twist{nan, nan};
      out.next_pose = Pose2{nan, nan, nan};
    }
    return out;
  }
  void reset() {}

  Params p_;
};

}  // namespace

PEGNAV_PLUGIN(FaultController);
