// Dungeon dataset images (world/map_io.hpp: load_dungeon_png): any bytes as the PNG file.
#include <cstdint>

#include "fuzz_util.hpp"
#include "pegnav/world/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  const auto file = fuzz::scratch() / "map.png";
  fuzz::write_file(file, {reinterpret_cast<const char*>(data), size});
  auto s = load_dungeon_png(file);
  if (!s) {
    fuzz::check_names(s.error().message, file);
    return 0;
  }
  const OccupancyGrid& g = s->ground_truth;
  fuzz::check(g.width() > 0 && g.height() > 0, "a loaded map is not empty");
  // The start is the centre of a block of start pixels, which are free.
  const Point2 p{s->start.x, s->start.y};
  fuzz::check(g.contains(g.to_cell(p)) && g.at(p) == Cell::free, "the start lies in free space");
  for (const Point2& goal : s->goals)
    fuzz::check(g.contains(g.to_cell(goal)) && g.at(goal) == Cell::free,
                "the goal lies in free space");
  return 0;
}
