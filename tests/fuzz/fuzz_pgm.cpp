// ROS map images (world/src/ros_map.cpp: PGM P5 and P2, and PNG): any bytes as the image of
// a fixed map_server YAML. The input's length picks the mode (trinary, scale, raw), so one
// corpus covers all three without a header the images would have to carry.
#include <cstdint>

#include "fuzz_util.hpp"
#include "pegnav/world/map_io.hpp"

namespace {

constexpr const char* modes[] = {"trinary", "scale", "raw"};

std::filesystem::path yaml_for(std::size_t size) {
  return pegnav::fuzz::scratch() / (std::string(modes[size % 3]) + ".yaml");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (std::size_t m = 0; m < 3; ++m)
    pegnav::fuzz::write_file(yaml_for(m),
                             std::string("image: map.pgm\nresolution: 0.05\n") +
                                 "origin: [-1.5, 2.0, 0.0]\nnegate: " + (m == 1 ? "1" : "0") +
                                 "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                                 "mode: " +
                                 modes[m] + "\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  fuzz::write_file(fuzz::scratch() / "map.pgm", {reinterpret_cast<const char*>(data), size});
  const auto yaml = yaml_for(size);
  auto grid = read_ros_map(yaml);
  if (!grid) {
    fuzz::check_names(grid.error().message, yaml);
    return 0;
  }
  fuzz::check(grid->width() > 0 && grid->height() > 0, "a loaded map is not empty");
  return 0;
}
