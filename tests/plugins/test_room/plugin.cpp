// An empty walled rectangle: the smallest map source, for tests of the plugin machinery.
#include "pegnav/plugin/plugin.hpp"

namespace {

struct TestRoom {
  using concept_tag = pegnav::map_source_tag;
  static constexpr std::uint64_t capabilities =
      pegnav::capability::deterministic | pegnav::capability::test_only;

  struct Params {
    double width = 10.0;
    double height = 8.0;
    double resolution = 0.2;
    static auto fields() {
      using pegnav::param;
      return std::tuple{param("width", &Params::width, "room width (m)").in(1.0, 1000.0),
                        param("height", &Params::height, "room height (m)").in(1.0, 1000.0),
                        param("resolution", &Params::resolution, "m per cell").in(0.01, 1.0)};
    }
  };
  explicit TestRoom(const Params& p) : p_(p) {}

  pegnav::Result<pegnav::Scenario> load(const pegnav::EpisodeRequest& r) const {
    using namespace pegnav;
    const int w = static_cast<int>(p_.width / p_.resolution);
    const int h = static_cast<int>(p_.height / p_.resolution);
    Scenario s;
    s.map_id = "test_room";
    s.ground_truth = OccupancyGrid(w, h, p_.resolution, {}, Cell::free);
    for (int x = 0; x < w; ++x) {
      s.ground_truth.set({x, 0}, Cell::occupied);
      s.ground_truth.set({x, h - 1}, Cell::occupied);
    }
    for (int y = 0; y < h; ++y) {
      s.ground_truth.set({0, y}, Cell::occupied);
      s.ground_truth.set({w - 1, y}, Cell::occupied);
    }
    const Point2 start = r.start.value_or(Point2{1.0, 1.0});
    s.start = Pose2{start.x, start.y, 0.0};
    s.goals = r.goals.empty() ? std::vector<Point2>{{p_.width - 1.0, p_.height - 1.0}} : r.goals;
    if (s.ground_truth.at(start) != Cell::free)
      return make_error(Errc::start_occupied, "test_room: start inside a wall");
    return s;
  }

  Params p_;
};

}  // namespace

PEGNAV_PLUGIN(TestRoom);
