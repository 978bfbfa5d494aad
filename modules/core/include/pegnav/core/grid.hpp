#pragma once
/// Occupancy grid used for the ground truth, the belief and local gridmaps.
///
/// Frame (ROS map_server convention): `origin` is the world position of the lower-left corner
/// of the grid. Cell (ix, iy) has iy growing upwards and its centre at
/// origin + ((ix + 0.5) * resolution, (iy + 0.5) * resolution). An image pixel (col, row) of an
/// image H pixels high is cell (col, H - 1 - row). Everything outside the grid is occupied.

#include <cmath>
#include <cstdint>
#include <vector>

#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

enum class Cell : std::uint8_t { free = 0, occupied = 1, unknown = 2 };

struct CellIndex {
  int x = 0;
  int y = 0;
  friend constexpr bool operator==(CellIndex, CellIndex) = default;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double resolution, Point2 origin = {},
                Cell fill = Cell::unknown)
      : width_(width),
        height_(height),
        resolution_(resolution),
        origin_(origin),
        cells_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill) {}

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  double resolution() const noexcept { return resolution_; }
  Point2 origin() const noexcept { return origin_; }
  /// Width and height of the covered area in metres.
  double extent_x() const noexcept { return width_ * resolution_; }
  double extent_y() const noexcept { return height_ * resolution_; }

  bool contains(CellIndex c) const noexcept {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  /// Outside the grid reads as occupied.
  Cell at(CellIndex c) const noexcept { return contains(c) ? cells_[index(c)] : Cell::occupied; }
  Cell at(Point2 p) const noexcept { return at(to_cell(p)); }
  void set(CellIndex c, Cell v) noexcept {
    if (contains(c)) cells_[index(c)] = v;
  }

  /// A point far outside the grid (or NaN) maps to a cell far outside it too: converting a
  /// coordinate beyond int's range is undefined behaviour (found by tests/fuzz/fuzz_ros_map).
  CellIndex to_cell(Point2 p) const noexcept {
    return {cell_coordinate((p.x - origin_.x) / resolution_),
            cell_coordinate((p.y - origin_.y) / resolution_)};
  }
  Point2 center(CellIndex c) const noexcept {
    return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
  }

  std::size_t index(CellIndex c) const noexcept {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  const std::vector<Cell>& cells() const noexcept { return cells_; }
  std::vector<Cell>& cells() noexcept { return cells_; }

 private:
  static int cell_coordinate(double cells) noexcept {
    constexpr int far = 1 << 30;  // outside every grid: the loaders refuse more than 2^28 cells
    if (!(cells > -far)) return -far;
    if (cells >= far) return far;
    return static_cast<int>(std::floor(cells));
  }

  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.2;
  Point2 origin_{};
  std::vector<Cell> cells_;
};

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
