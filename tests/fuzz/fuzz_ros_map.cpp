// ROS map_server maps (world/map_io.hpp: load_ros_map): the input is the YAML, its image
// (written as map.pgm; the loader goes by content, not by name) and the `--start` and
// `--goal` texts (parse_point2), separated by NUL bytes.
#include <cstdint>

#include "fuzz_util.hpp"
#include "pegnav/world/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  const auto parts = fuzz::split(data, size, 4);
  const auto yaml = fuzz::scratch() / "map.yaml";
  fuzz::write_file(yaml, parts[0]);
  fuzz::write_file(fuzz::scratch() / "map.pgm", parts.size() > 1 ? parts[1] : "");
  std::optional<Point2> start, goal;
  if (parts.size() > 2)
    if (auto p = parse_point2(parts[2])) start = *p;
  if (parts.size() > 3)
    if (auto p = parse_point2(parts[3])) goal = *p;
  auto s = load_ros_map(yaml, start, goal);
  if (!s) {
    fuzz::check_names(s.error().message, yaml);
    return 0;
  }
  const OccupancyGrid& g = s->ground_truth;
  fuzz::check(g.width() > 0 && g.height() > 0, "a loaded map is not empty");
  fuzz::check(g.at(Point2{s->start.x, s->start.y}) == Cell::free, "the start lies in free space");
  return 0;
}
