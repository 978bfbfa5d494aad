#pragma once
/// Simulated 2-D LiDAR, the belief update it drives and the local window cut from the belief.
///
/// Geometry (docs/sim.md): a beam blocks on a cell only when it crosses the cell's interior.
/// A beam passing exactly through a cell corner is stopped there only when both cells beside
/// the corner block (a diagonal wall has no gaps), and a beam running exactly along a grid line
/// is stopped where the cells on both sides of the line block (it grazes a single wall).

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/scenario.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

struct LidarParams {
  double range = 16.0;          ///< metres (ARiADNE / CAN simulators: 80 px at 0.2 m)
  double resolution_deg = 0.5;  ///< angular step; 360 / step beams, rounded to an integer
  double noise_std = 0.0;       ///< metres, Gaussian, on the returns that hit something
};

/// Checks the ranges of `p` (finite range > 0, step in (0, 360], noise >= 0); the message names
/// the field (`lidar.range: ...`).
Result<void> validate(const LidarParams& p);

struct Scan {
  Pose2 pose;                     // sensor pose (the robot pose)
  std::vector<float> angles;      // beam angle relative to pose.theta (rad), ascending
  std::vector<float> ranges;      // metres; == range when nothing was hit
  std::vector<std::uint8_t> hit;  // 1 when the beam stopped at an occupied cell / obstacle
  /// 1 when the return came from a dynamic disc (the simulator's perfect tracker). `integrate`
  /// maps no such return; empty means "no dynamic returns" (e.g. a scan built by hand).
  std::vector<std::uint8_t> dynamic;
};

class Lidar {
 public:
  /// Throws std::invalid_argument when `validate(p)` fails; use `create` for an error value.
  explicit Lidar(const LidarParams& p = {});
  static Result<Lidar> create(const LidarParams& p);

  /// Casts every beam on the ground truth (exact grid traversal, Amanatides-Woo DDA, stopping
  /// at the first occupied cell; the map border counts as occupied) and against the dynamic
  /// discs; seeded Gaussian range noise when noise_std > 0 (rng advanced deterministically).
  Scan scan(const OccupancyGrid& truth, Pose2 pose, std::span<const DynamicObstacle> obstacles,
            std::mt19937_64& rng) const;
  /// Same as `scan`, reusing `out`'s storage (no allocation once `out` has held one scan).
  void scan_into(const OccupancyGrid& truth, Pose2 pose, std::span<const DynamicObstacle> obstacles,
                 std::mt19937_64& rng, Scan& out) const;

  const LidarParams& params() const noexcept { return p_; }
  std::size_t beam_count() const noexcept { return angles_.size(); }
  /// Beam angles relative to the heading: -pi + i * 2 pi / n, i = 0..n-1 (0 is beam n / 2).
  std::span<const float> angles() const noexcept { return angles_; }

 private:
  LidarParams p_;
  std::vector<float> angles_;
  std::vector<double> unit_x_, unit_y_;  ///< beam directions in the sensor frame
};

/// Marks cells along each beam free and the hit cell occupied in `belief` (same geometry as the
/// truth). Appends to `newly_free` the cells that changed from unknown to free (the roadmap
/// samples new nodes there). Returns the number of cells whose state changed.
/// Dynamic obstacles must not leave permanent occupied marks (document your rule).
///
/// Rule (docs/sim.md): unknown -> free for every cell whose interior the beam crosses before
/// its end point; the end cell of a static return -> occupied; occupied cells stay occupied
/// (a noisy beam never erodes a wall); returns flagged `dynamic` mark only the cells before
/// the disc. Works for any belief geometry (the traversal runs on the belief's own lattice).
std::size_t integrate(OccupancyGrid& belief, const Scan& scan,
                      std::vector<CellIndex>* newly_free = nullptr);

/// The ranges of `scan` shaped as a sensor_msgs/LaserScan's: the range where a beam hit
/// something, +inf where it did not. Writes into `out` (resized to the beam count).
void laser_ranges(const Scan& scan, std::vector<float>& out);
std::vector<float> laser_ranges(const Scan& scan);

/// A square window of `half_size` metres around `center`, cut from `belief` (cells outside the
/// belief are occupied), for local planning and frontier detection.
///
/// The window is aligned with the belief's lattice (cells copy one to one) and always holds
/// n x n cells, n = max(1, round(2 half_size / resolution)), whatever `center` is; its centre
/// is within half a cell of `center`. A non-finite or non-positive `half_size`, a window wider
/// than 16384 cells or an empty belief give an empty (0 x 0) grid.
OccupancyGrid local_window(const OccupancyGrid& belief, Point2 center, double half_size);

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
