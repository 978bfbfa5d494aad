#pragma once
/// Pictures of an episode, in the manner of the paper's Fig. 4: the ground truth, the belief
/// (explored light gray, unknown dark gray), the roadmap, the policy graph, the frontiers, the
/// trajectory and the start (purple) / goal (blue) markers, rendered with cairo to PNG.
///
/// Grids are drawn through a cairo image surface built from the cell array and scaled with
/// nearest-neighbour filtering, so a 640 x 480 map costs one blit, not 307,200 rectangles.
/// Line widths and marker sizes are in image pixels, so pictures read the same at any scale.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "pegnav/core/policy_input.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/core/roadmap.hpp"
#include "pegnav/core/scenario.hpp"
#include "pegnav/core/types.hpp"

namespace pegnav {

/// Straight (not premultiplied) colour, components in [0, 1].
struct Rgba {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
  friend constexpr bool operator==(Rgba, Rgba) = default;
};

/// Colours and sizes. The defaults are the legend of docs/viz.md.
struct RenderStyle {
  /// Longer image side in pixels (raised to one pixel per cell for finer grids).
  int max_side_px = 1280;
  bool draw_roadmap = true;
  bool draw_policy_graph = true;

  Rgba background{0.50, 0.50, 0.50};      ///< where no grid covers the view
  Rgba truth_free{1.00, 1.00, 1.00};      ///< ground truth, free
  Rgba truth_occupied{0.22, 0.22, 0.22};  ///< ground truth, occupied
  Rgba truth_unknown{0.50, 0.50, 0.50};   ///< a ground truth should have none; shown neutral
  /// Belief cells are drawn over the ground truth; unknown is translucent so that the hidden
  /// map stays faintly visible ("dimmed"), as the dark regions of Fig. 4.
  Rgba belief_free{0.80, 0.80, 0.80};           ///< explored: light gray
  Rgba belief_occupied{0.08, 0.08, 0.08};       ///< observed obstacle
  Rgba belief_unknown{0.30, 0.30, 0.30, 0.80};  ///< unexplored: dark gray

  Rgba roadmap_edge{0.35, 0.45, 0.55, 0.70};
  double roadmap_edge_width_px = 1.0;
  double roadmap_node_radius_px = 2.0;
  /// Node colours by NodeCategory, shared by the roadmap and the policy graph.
  Rgba node_known{0.00, 0.60, 0.60};
  Rgba node_frontier{1.00, 0.55, 0.00};
  Rgba node_path{0.15, 0.70, 0.15};
  Rgba node_robot{0.90, 0.10, 0.10};

  Rgba policy_edge{0.00, 0.45, 0.45, 0.90};
  double policy_edge_width_px = 2.5;
  double policy_node_radius_px = 4.5;
  Rgba action_ring{1.00, 0.85, 0.00};  ///< ring around the policy's candidate nodes
  double action_ring_width_px = 2.0;

  Rgba frontier_cell{1.00, 0.45, 0.00, 0.90};
  double frontier_cell_min_px = 2.0;  ///< frontier cells stay visible on large maps

  Rgba trajectory{0.85, 0.05, 0.25};
  double trajectory_width_px = 2.5;

  Rgba obstacle{0.95, 0.35, 0.75, 0.85};  ///< dynamic obstacles (discs of their radius)
  Rgba robot{0.90, 0.10, 0.10};
  double robot_radius_px = 7.0;  ///< drawn at least as large as this, with a heading tick
  Rgba start{0.60, 0.15, 0.80};  ///< purple, as in Fig. 4
  Rgba goal{0.10, 0.30, 0.95};   ///< blue, as in Fig. 4
  double marker_radius_px = 7.0;
  Rgba waypoint{1.00, 0.80, 0.00};  ///< the chosen frontier: a diamond
  double waypoint_radius_px = 8.0;
  Rgba outline{0.00, 0.00, 0.00};  ///< thin outline of markers, for contrast on any ground
  double title_size_px = 16.0;
  /// A legend of what the scene holds (bottom right) and a scale bar (bottom left), on
  /// pictures at least `annotate_min_side_px` on their shorter side.
  bool legend = true;
  bool scale_bar = true;
  double legend_text_px = 12.0;
  int annotate_min_side_px = 240;
};

/// Everything is optional (null / empty = not drawn); all coordinates in metres, map frame.
/// The pointers and spans must stay valid during the call only.
struct Scene {
  const OccupancyGrid* ground_truth = nullptr;  ///< free light, occupied dark
  const OccupancyGrid* belief = nullptr;        ///< over the truth: explored light, unknown dark
  const Roadmap* roadmap = nullptr;             ///< thin edges + small nodes coloured by category
  const PolicyInput* policy_graph = nullptr;    ///< thick edges, nodes by category / role
  std::span<const Point2> trajectory;           ///< polyline
  std::span<const CellIndex> frontier_cells;    ///< cells of the belief (else of the truth)
  std::span<const DynamicObstacle> obstacles;
  std::optional<Pose2> robot;
  std::optional<Point2> start;
  std::vector<Point2> goals;
  std::optional<Point2> waypoint;  ///< the chosen frontier
  std::string title;               ///< optional caption, top left
};

/// Where the world lands in the image: pixel (0, 0) is the top-left corner, y grows down in
/// the image and up in the map.
struct Viewport {
  Point2 world_min{};     ///< map-frame point at the image's lower-left corner
  double px_per_m = 1.0;  ///< one scale for both axes: the aspect ratio is kept
  int width = 0;
  int height = 0;

  /// Image coordinates (pixels, continuous) of a map-frame point.
  Point2 to_pixel(Point2 p) const noexcept {
    return {(p.x - world_min.x) * px_per_m, height - (p.y - world_min.y) * px_per_m};
  }
};

/// The view a scene is rendered with: the union of its grids' extents (or, without a grid,
/// the bounding box of everything else plus a margin), longer side `style.max_side_px`.
/// Fails for an empty scene, a non-positive resolution or an image beyond cairo's limits.
Result<Viewport> compute_viewport(const Scene& scene, const RenderStyle& style = {});

/// 8-bit straight colour of one pixel.
struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  friend constexpr bool operator==(Rgba8, Rgba8) = default;
};

/// A rendered picture: cairo's ARGB32 (premultiplied, native-endian 32-bit words), rows of
/// `stride` bytes, top row first.
struct Image {
  int width = 0;
  int height = 0;
  int stride = 0;
  std::vector<std::uint8_t> data;
  Viewport view{};

  /// Un-premultiplied colour at (x, y); transparent black outside the image.
  Rgba8 pixel(int x, int y) const noexcept;
  /// The pixel under a map-frame point.
  Rgba8 pixel_at(Point2 p) const noexcept;
};

/// Renders into a buffer (for tests and frame sequences).
Result<Image> render(const Scene& scene, const RenderStyle& style = {});

/// Same, reusing `out`'s memory (a frame per decision then allocates nothing). On error `out`
/// is valid but its content unspecified.
Result<void> render(const Scene& scene, Image& out, const RenderStyle& style = {});

/// Writes a PNG; the image keeps the map's aspect ratio, y up (map frame), scaled so the longer
/// side is max_side_px (at least 1 px per cell when the grid is finer). Errors name the file.
Result<void> render_png(const Scene& scene, const std::filesystem::path& file,
                        const RenderStyle& style = {});

/// Writes an already rendered image as PNG.
Result<void> write_png(const Image& image, const std::filesystem::path& file);

/// The PNG file of an already rendered image, as bytes (e.g. to inline it in a page).
Result<std::string> encode_png(const Image& image);

/// Pictures side by side (the paper's Fig. 4: one map, several methods): `images` row by row
/// in a grid of `columns`, each cell the size of the largest image, `gap_px` of white between.
/// The result has no viewport (its `view` is meaningless). Fails for no image, columns <= 0,
/// an inconsistent image or a result beyond cairo's 32767 px.
Result<Image> tile(std::span<const Image> images, int columns, int gap_px = 8);

/// Frame sequences (one frame per decision): `add` writes dir/prefix_000000.png,
/// dir/prefix_000001.png, ... creating `dir` on the first frame. Frames of scenes with the
/// same grids have the same size, so the sequence can be encoded as a video
/// (`ffmpeg -i dir/prefix_%06d.png out.mp4`).
class FrameWriter {
 public:
  FrameWriter(std::filesystem::path dir, std::string prefix, RenderStyle style = {});

  /// Renders and writes the next frame; returns its path. A failed frame does not consume a
  /// number, so a later success continues the sequence without a gap.
  Result<std::filesystem::path> add(const Scene& scene);

  /// Path the next frame will get.
  std::filesystem::path next_path() const;
  std::size_t frames_written() const noexcept { return count_; }
  const RenderStyle& style() const noexcept { return style_; }

 private:
  std::filesystem::path dir_;
  std::string prefix_;
  RenderStyle style_;
  std::size_t count_ = 0;
  bool dir_ready_ = false;
  Image buffer_;  ///< reused from frame to frame
};

/// The scale bar's length for a view `width_m` metres wide: the largest 1, 2 or 5 x 10^k
/// metres not above a fifth of it (0 for a width that is not positive and finite).
double scale_bar_length(double width_m) noexcept;

/// NodeCategory decoded from the policy input's category feature, written as 2c / 3 - 1 by the
/// roadmap module's `category_feature` (known -1, frontier -1/3, path 1/3, robot 1): the
/// nearest level, `known` when not finite.
NodeCategory category_from_feature(float value) noexcept;

}  // namespace pegnav
