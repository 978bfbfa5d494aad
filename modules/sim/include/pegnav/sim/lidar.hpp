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

/// What the sensor's traversal of a scan saw of the grid's lattice, for `integrate` to reuse
/// instead of tracing every beam a second time: the fused path of the simulated episodes
/// (docs/sim.md, "The fused sensor and belief update"). A hint, never trusted: `integrate`
/// uses it only for a scan with the same pose and angles on a belief of the same lattice, and
/// only for the beam pairs whose result it can prove equal to its own traversal's; it
/// re-traces the others. Filled by `Lidar::scan_into`; reuse one object between scans.
struct ScanTrace {
  /// How a traced beam ended (what the belief update needs to decide the end cell).
  enum class End : std::uint8_t {
    untraced,  ///< not recorded: `integrate` traces the beam itself
    blind,     ///< an invalid ray or a beam along a grid line: it marks nothing
    range,     ///< reached the range; `t_next` is the first crossing not taken
    side,      ///< hit the cell the moves end in, entered across a side; `t_next` leaves it
    corner,    ///< hit at a corner crossing, out of the cell the moves end in
  };
  /// One step of a beam from cell to cell, along the axis whose lines it crosses more often
  /// (the major one) or the other (minor).
  enum class Move : std::uint8_t {
    major,        ///< one crossing, into the next cell along the major axis
    minor_major,  ///< two crossings: along the minor axis, then the major one
    minor,        ///< one crossing along the minor axis
    corner,       ///< one corner crossing, into the diagonal cell
  };
  struct Beam {
    std::uint32_t origin = 0;                         ///< the sensor's cell (flat index)
    std::uint32_t count = 0;                          ///< moves recorded (from `moves[i * stride]`)
    std::int32_t major_offset = 0, minor_offset = 0;  ///< flat-index steps of the two axes
    End end = End::untraced;
    bool free_origin = false;  ///< the first crossing is farther than the tie tolerance
    bool hit_outside = false;  ///< `side`: the cell hit is off the grid (no move into it)
    double t_last = 0.0;       ///< the last crossing taken (cells; 0 when none)
    double t_next = 0.0;       ///< the crossing after it
  };

  bool valid = false;
  Pose2 pose{};
  double resolution = 0.0;
  Point2 origin{};
  int width = 0, height = 0;
  std::vector<float> angles;
  std::vector<Beam> beams;
  std::size_t stride = 0;   ///< slots per beam in `moves`
  std::vector<Move> moves;  ///< in traversal order, beam by beam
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
  /// Same as `scan_into`, recording in `trace` the cells each beam crossed (same `out`, bit for
  /// bit). Nothing is recorded (`trace->valid` false) with range noise, or a pose off the grid.
  void scan_into(const OccupancyGrid& truth, Pose2 pose, std::span<const DynamicObstacle> obstacles,
                 std::mt19937_64& rng, Scan& out, ScanTrace* trace) const;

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
/// Same result as `integrate(belief, scan, newly_free)`, bit for bit, reusing the sensor's
/// `trace` of `scan` where it applies (same pose, angles and lattice; see `ScanTrace`).
std::size_t integrate(OccupancyGrid& belief, const Scan& scan, std::vector<CellIndex>* newly_free,
                      const ScanTrace* trace);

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
