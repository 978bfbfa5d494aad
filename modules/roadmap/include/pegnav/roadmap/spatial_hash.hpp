#pragma once
/// A uniform bucket grid over the plane for radius and nearest queries on roadmap vertices.
/// Buckets are hashed, so the structure needs no map bounds and a query costs what the points
/// near it cost, whatever the total number of points (the roadmap's update must not slow down
/// as the roadmap grows).

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {

class SpatialHash {
 public:
  /// `cell` (m) is the bucket side; queries with radius <= cell touch 3 x 3 buckets.
  explicit SpatialHash(double cell = 1.0) : cell_(cell > 0.0 ? cell : 1.0) {}

  double cell() const noexcept { return cell_; }
  std::size_t size() const noexcept { return size_; }
  void clear() {
    buckets_.clear();
    size_ = 0;
  }

  void insert(RoadmapVertex v, Point2 p) {
    buckets_[key(p)].push_back(v);
    ++size_;
  }
  /// Removes `v` stored at `p` (the position it was inserted with); false when absent.
  bool erase(RoadmapVertex v, Point2 p) {
    auto it = buckets_.find(key(p));
    if (it == buckets_.end()) return false;
    auto& b = it->second;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (b[i] == v) {
        b[i] = b.back();
        b.pop_back();
        --size_;
        return true;
      }
    return false;
  }

  /// Calls `f(v)` for every stored vertex in the buckets overlapping the square of half side
  /// `r` around `p`; the caller filters by exact distance (it knows the positions).
  template <class F>
  void for_each_near(Point2 p, double r, F&& f) const {
    const auto x0 = coord(p.x - r), x1 = coord(p.x + r);
    const auto y0 = coord(p.y - r), y1 = coord(p.y + r);
    for (auto by = y0; by <= y1; ++by)
      for (auto bx = x0; bx <= x1; ++bx) {
        auto it = buckets_.find(pack(bx, by));
        if (it == buckets_.end()) continue;
        for (auto v : it->second) f(v);
      }
  }

 private:
  /// Beyond 2^30 buckets from the origin a coordinate shares the outermost bucket: converting it
  /// to an integer would be undefined behaviour (a pose 1e233 m away, found by
  /// tests/fuzz/fuzz_c_api_step).
  std::int64_t coord(double x) const {
    constexpr double far = 1 << 30;
    const double b = std::floor(x / cell_);
    if (!(b > -far)) return -(std::int64_t{1} << 30);
    if (!(b < far)) return std::int64_t{1} << 30;
    return static_cast<std::int64_t>(b);
  }
  static std::int64_t pack(std::int64_t bx, std::int64_t by) {
    return (bx << 32) ^ (by & 0xffffffffLL);
  }
  std::int64_t key(Point2 p) const { return pack(coord(p.x), coord(p.y)); }

  double cell_;
  std::size_t size_ = 0;
  std::unordered_map<std::int64_t, std::vector<RoadmapVertex>> buckets_;
};

}  // namespace pegnav
