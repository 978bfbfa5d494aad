#include "pegnav/viz/render.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include <fmt/core.h>

namespace pegnav {
namespace {

/// cairo refuses image surfaces wider or higher than this.
constexpr int cairo_max_side = 32767;
constexpr double pi = 3.14159265358979323846;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

Error invalid(std::string message) {
  return make_error(Errc::invalid_input, std::move(message));
}

std::string show(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string show(Point2 p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x, p.y);
  return buf;
}
bool finite(Point2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// ---------------------------------------------------------------------------------------------
// Input checks: a bad scene gives a message naming the field, never a crash or a wrong picture.

Result<void> check_style(const RenderStyle& s) {
  if (s.max_side_px < 1 || s.max_side_px > cairo_max_side)
    return invalid("style.max_side_px: " + std::to_string(s.max_side_px) + " outside [1, " +
                   std::to_string(cairo_max_side) + "]");
  const std::pair<std::string_view, Rgba> colours[] = {{"background", s.background},
                                                       {"truth_free", s.truth_free},
                                                       {"truth_occupied", s.truth_occupied},
                                                       {"truth_unknown", s.truth_unknown},
                                                       {"belief_free", s.belief_free},
                                                       {"belief_occupied", s.belief_occupied},
                                                       {"belief_unknown", s.belief_unknown},
                                                       {"roadmap_edge", s.roadmap_edge},
                                                       {"node_known", s.node_known},
                                                       {"node_frontier", s.node_frontier},
                                                       {"node_path", s.node_path},
                                                       {"node_robot", s.node_robot},
                                                       {"policy_edge", s.policy_edge},
                                                       {"action_ring", s.action_ring},
                                                       {"frontier_cell", s.frontier_cell},
                                                       {"trajectory", s.trajectory},
                                                       {"obstacle", s.obstacle},
                                                       {"robot", s.robot},
                                                       {"start", s.start},
                                                       {"goal", s.goal},
                                                       {"waypoint", s.waypoint},
                                                       {"outline", s.outline}};
  for (const auto& [name, c] : colours)
    for (double v : {c.r, c.g, c.b, c.a})
      if (!(v >= 0.0 && v <= 1.0))
        return invalid("style." + std::string(name) + ": component " + show(v) + " outside [0, 1]");
  const std::pair<std::string_view, double> sizes[] = {
      {"roadmap_edge_width_px", s.roadmap_edge_width_px},
      {"roadmap_node_radius_px", s.roadmap_node_radius_px},
      {"policy_edge_width_px", s.policy_edge_width_px},
      {"policy_node_radius_px", s.policy_node_radius_px},
      {"action_ring_width_px", s.action_ring_width_px},
      {"frontier_cell_min_px", s.frontier_cell_min_px},
      {"trajectory_width_px", s.trajectory_width_px},
      {"robot_radius_px", s.robot_radius_px},
      {"marker_radius_px", s.marker_radius_px},
      {"waypoint_radius_px", s.waypoint_radius_px},
      {"title_size_px", s.title_size_px},
      {"legend_text_px", s.legend_text_px}};
  for (const auto& [name, v] : sizes)
    if (!(v >= 0.0 && v <= 1000.0))
      return invalid("style." + std::string(name) + ": " + show(v) + " outside [0, 1000]");
  if (s.annotate_min_side_px < 0)
    return invalid("style.annotate_min_side_px: " + std::to_string(s.annotate_min_side_px) +
                   " is negative");
  return ok();
}

Result<void> check_grid(const OccupancyGrid& g, std::string_view name) {
  const std::string field = "scene." + std::string(name);
  if (g.width() < 0 || g.height() < 0)
    return invalid(field + ": negative size " + std::to_string(g.width()) + " x " +
                   std::to_string(g.height()));
  const auto expected = static_cast<std::size_t>(g.width()) * static_cast<std::size_t>(g.height());
  if (g.cells().size() != expected)
    return invalid(field + ": " + std::to_string(g.cells().size()) + " cells for a " +
                   std::to_string(g.width()) + " x " + std::to_string(g.height()) + " grid");
  if (!(g.resolution() > 0.0) || !std::isfinite(g.resolution()))
    return invalid(field + ": resolution " + show(g.resolution()) + " m is not positive");
  if (!finite(g.origin())) return invalid(field + ": origin " + show(g.origin()) + " not finite");
  for (std::size_t i = 0; i < g.cells().size(); ++i)
    if (static_cast<std::uint8_t>(g.cells()[i]) > static_cast<std::uint8_t>(Cell::unknown))
      return invalid(field + ": cell " + std::to_string(i) + " has value " +
                     std::to_string(static_cast<int>(g.cells()[i])) +
                     " (not free/occupied/unknown)");
  return ok();
}

bool drawable(const OccupancyGrid* g) {
  return g && g->width() > 0 && g->height() > 0;
}

/// The grid frontier cells refer to: the belief, else the ground truth.
const OccupancyGrid* frontier_grid(const Scene& s) {
  if (drawable(s.belief)) return s.belief;
  if (drawable(s.ground_truth)) return s.ground_truth;
  return nullptr;
}

Result<void> check_scene(const Scene& s, const RenderStyle& style) {
  if (s.ground_truth)
    if (auto r = check_grid(*s.ground_truth, "ground_truth"); !r) return r;
  if (s.belief)
    if (auto r = check_grid(*s.belief, "belief"); !r) return r;
  if (s.roadmap) {
    const auto n = boost::num_vertices(*s.roadmap);
    for (std::size_t v = 0; v < n; ++v) {
      const RoadmapNode& node = (*s.roadmap)[v];
      if (!finite(node.position))
        return invalid("scene.roadmap: node " + std::to_string(v) + " at " + show(node.position) +
                       " is not finite");
      if (static_cast<std::uint8_t>(node.category) > static_cast<std::uint8_t>(NodeCategory::robot))
        return invalid("scene.roadmap: node " + std::to_string(v) + " has category " +
                       std::to_string(static_cast<int>(node.category)));
    }
  }
  if (s.policy_graph) {
    const PolicyInput& p = *s.policy_graph;
    const auto n = static_cast<std::int64_t>(p.positions.size());
    const std::string f = "scene.policy_graph";
    for (std::size_t i = 0; i < p.positions.size(); ++i)
      if (!finite(p.positions[i]))
        return invalid(f + ": node " + std::to_string(i) + " at " + show(p.positions[i]) +
                       " is not finite");
    for (std::size_t i = 0; i < p.edges.size(); ++i) {
      const auto& e = p.edges[i];
      if (e[0] < 0 || e[1] < 0 || e[0] >= n || e[1] >= n)
        return invalid(f + ": edge " + std::to_string(i) + " (" + std::to_string(e[0]) + ", " +
                       std::to_string(e[1]) + ") out of range for " + std::to_string(n) + " nodes");
    }
    if (p.robot_index < -1 || p.robot_index >= n)
      return invalid(f + ": robot index " + std::to_string(p.robot_index) + " out of range for " +
                     std::to_string(n) + " nodes");
    for (std::size_t i = 0; i < p.action_indices.size(); ++i) {
      const auto a = p.action_indices[i];
      if (a < 0 || a >= n)
        return invalid(f + ": action " + std::to_string(i) + " = node " + std::to_string(a) +
                       " out of range for " + std::to_string(n) + " nodes");
    }
  }
  for (std::size_t i = 0; i < s.trajectory.size(); ++i)
    if (!finite(s.trajectory[i]))
      return invalid("scene.trajectory[" + std::to_string(i) + "] = " + show(s.trajectory[i]) +
                     " is not finite");
  if (!s.frontier_cells.empty()) {
    const OccupancyGrid* g = frontier_grid(s);
    if (!g) return invalid("scene.frontier_cells: given without a belief or ground truth grid");
    for (std::size_t i = 0; i < s.frontier_cells.size(); ++i) {
      const CellIndex c = s.frontier_cells[i];
      if (!g->contains(c))
        return invalid("scene.frontier_cells[" + std::to_string(i) + "] = (" + std::to_string(c.x) +
                       ", " + std::to_string(c.y) + ") outside the " + std::to_string(g->width()) +
                       " x " + std::to_string(g->height()) + " " +
                       (g == s.belief ? "belief" : "ground truth"));
    }
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const DynamicObstacle& o = s.obstacles[i];
    if (!finite(o.position) || !finite(o.velocity) || !(o.radius >= 0.0) ||
        !std::isfinite(o.radius))
      return invalid("scene.obstacles[" + std::to_string(i) + "]: position " + show(o.position) +
                     ", velocity " + show(o.velocity) + ", radius " + show(o.radius) +
                     " (need finite values and radius >= 0)");
  }
  if (s.robot && !(finite(s.robot->position()) && std::isfinite(s.robot->theta)))
    return invalid("scene.robot: pose (" + show(s.robot->x) + ", " + show(s.robot->y) + ", " +
                   show(s.robot->theta) + ") is not finite");
  if (s.start && !finite(*s.start))
    return invalid("scene.start: " + show(*s.start) + " not finite");
  for (std::size_t i = 0; i < s.goals.size(); ++i)
    if (!finite(s.goals[i]))
      return invalid("scene.goals[" + std::to_string(i) + "] = " + show(s.goals[i]) +
                     " is not finite");
  if (s.waypoint && !finite(*s.waypoint))
    return invalid("scene.waypoint: " + show(*s.waypoint) + " not finite");
  return check_style(style);
}

// ---------------------------------------------------------------------------------------------
// Colours.

/// Premultiplied ARGB32 word, as cairo stores it.
std::uint32_t argb32(Rgba c) {
  auto byte = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  const double a = std::clamp(c.a, 0.0, 1.0);
  return byte(a) << 24 | byte(c.r * a) << 16 | byte(c.g * a) << 8 | byte(c.b * a);
}

void set_colour(cairo_t* cr, Rgba c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

Rgba node_colour(NodeCategory c, const RenderStyle& s) {
  switch (c) {
    case NodeCategory::known:
      return s.node_known;
    case NodeCategory::frontier:
      return s.node_frontier;
    case NodeCategory::path:
      return s.node_path;
    case NodeCategory::robot:
      return s.node_robot;
  }
  return s.node_known;
}

// ---------------------------------------------------------------------------------------------
// Drawing, bottom layer first.

/// One blit per grid: the cell array becomes an image surface (row 0 = top = highest y), which
/// cairo scales with nearest-neighbour filtering so cells stay crisp squares.
Result<void> draw_grid(cairo_t* cr, const Viewport& view, const OccupancyGrid& g,
                       const std::array<std::uint32_t, 3>& colours) {
  const int w = g.width();
  const int h = g.height();
  const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, w);
  if (stride < 0) return invalid("grid of " + std::to_string(w) + " cells is too wide for cairo");
  // Reused between calls: fresh megabyte buffers cost more in page faults than the blit.
  thread_local std::vector<std::uint32_t> pixels;
  pixels.resize(static_cast<std::size_t>(stride / 4) * static_cast<std::size_t>(h));
  const Cell* cells = g.cells().data();
  for (int row = 0; row < h; ++row) {
    const Cell* src = cells + static_cast<std::size_t>(h - 1 - row) * static_cast<std::size_t>(w);
    std::uint32_t* dst = pixels.data() + static_cast<std::size_t>(row) * (stride / 4);
    for (int x = 0; x < w; ++x) dst[x] = colours[static_cast<std::size_t>(src[x])];
  }
  SurfacePtr surface(cairo_image_surface_create_for_data(
      reinterpret_cast<unsigned char*>(pixels.data()), CAIRO_FORMAT_ARGB32, w, h, stride));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    return make_error(Errc::internal,
                      std::string("cairo grid surface: ") +
                          cairo_status_to_string(cairo_surface_status(surface.get())));
  const double cell_px = g.resolution() * view.px_per_m;
  const Point2 top_left = view.to_pixel({g.origin().x, g.origin().y + g.extent_y()});
  cairo_save(cr);
  cairo_translate(cr, top_left.x, top_left.y);
  cairo_scale(cr, cell_px, cell_px);
  cairo_set_source_surface(cr, surface.get(), 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0.0, 0.0, w, h);
  cairo_fill(cr);
  cairo_restore(cr);  // also drops the pattern, the last user of `surface`
  return ok();
}

void draw_frontier_cells(cairo_t* cr, const Viewport& view, const OccupancyGrid& g,
                         std::span<const CellIndex> cells, const RenderStyle& s) {
  const double cell_px = g.resolution() * view.px_per_m;
  const double side = std::max(cell_px, s.frontier_cell_min_px);
  for (const CellIndex c : cells) {
    const Point2 p = view.to_pixel(g.center(c));
    cairo_rectangle(cr, p.x - side / 2, p.y - side / 2, side, side);
  }
  set_colour(cr, s.frontier_cell);
  cairo_fill(cr);
}

void disc(cairo_t* cr, Point2 px, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, px.x, px.y, radius, 0.0, 2.0 * pi);
}

void draw_roadmap(cairo_t* cr, const Viewport& view, const Roadmap& g, const RenderStyle& s) {
  if (s.roadmap_edge_width_px > 0.0) {
    for (auto [it, end] = boost::edges(g); it != end; ++it) {
      const Point2 a = view.to_pixel(g[boost::source(*it, g)].position);
      const Point2 b = view.to_pixel(g[boost::target(*it, g)].position);
      cairo_move_to(cr, a.x, a.y);
      cairo_line_to(cr, b.x, b.y);
      cairo_set_line_width(cr, s.roadmap_edge_width_px);
      set_colour(cr, s.roadmap_edge);
      cairo_stroke(cr);
    }
  }
  if (s.roadmap_node_radius_px <= 0.0) return;
  // Known nodes first, so the rarer frontier / path / robot nodes stay on top.
  for (auto cat :
       {NodeCategory::known, NodeCategory::path, NodeCategory::frontier, NodeCategory::robot}) {
    set_colour(cr, node_colour(cat, s));
    for (auto [it, end] = boost::vertices(g); it != end; ++it)
      if (g[*it].category == cat) {
        disc(cr, view.to_pixel(g[*it].position), s.roadmap_node_radius_px);
        cairo_fill(cr);
      }
  }
}

NodeCategory policy_node_category(const PolicyInput& p, std::size_t i, const Roadmap* roadmap) {
  if (p.features.rows() == static_cast<Eigen::Index>(p.positions.size()) &&
      p.features.cols() > feature::category)
    return category_from_feature(p.features(static_cast<Eigen::Index>(i), feature::category));
  if (roadmap && i < p.vertices.size() && p.vertices[i] < boost::num_vertices(*roadmap))
    return (*roadmap)[p.vertices[i]].category;
  return NodeCategory::known;
}

void draw_policy_graph(cairo_t* cr, const Viewport& view, const PolicyInput& p,
                       const Roadmap* roadmap, const RenderStyle& s) {
  if (s.policy_edge_width_px > 0.0 && !p.edges.empty()) {
    for (const auto& e : p.edges) {
      const Point2 a = view.to_pixel(p.positions[static_cast<std::size_t>(e[0])]);
      const Point2 b = view.to_pixel(p.positions[static_cast<std::size_t>(e[1])]);
      cairo_move_to(cr, a.x, a.y);
      cairo_line_to(cr, b.x, b.y);
    }
    cairo_set_line_width(cr, s.policy_edge_width_px);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    set_colour(cr, s.policy_edge);
    cairo_stroke(cr);
  }
  const double r = s.policy_node_radius_px;
  if (r <= 0.0) return;
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    const bool is_robot = static_cast<std::int64_t>(i) == p.robot_index;
    const NodeCategory c = is_robot ? NodeCategory::robot : policy_node_category(p, i, roadmap);
    disc(cr, view.to_pixel(p.positions[i]), r);
    set_colour(cr, node_colour(c, s));
    cairo_fill_preserve(cr);
    set_colour(cr, s.outline);
    cairo_set_line_width(cr, 0.75);
    cairo_stroke(cr);
  }
  if (s.action_ring_width_px > 0.0) {
    for (const auto a : p.action_indices)
      disc(cr, view.to_pixel(p.positions[static_cast<std::size_t>(a)]),
           r + 1.0 + s.action_ring_width_px / 2);
    cairo_set_line_width(cr, s.action_ring_width_px);
    set_colour(cr, s.action_ring);
    cairo_stroke(cr);
  }
}

void draw_trajectory(cairo_t* cr, const Viewport& view, std::span<const Point2> t,
                     const RenderStyle& s) {
  if (t.empty() || s.trajectory_width_px <= 0.0) return;
  set_colour(cr, s.trajectory);
  if (t.size() == 1) {
    disc(cr, view.to_pixel(t[0]), s.trajectory_width_px);
    cairo_fill(cr);
    return;
  }
  const Point2 p0 = view.to_pixel(t[0]);
  cairo_move_to(cr, p0.x, p0.y);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const Point2 p = view.to_pixel(t[i]);
    cairo_line_to(cr, p.x, p.y);
  }
  cairo_set_line_width(cr, s.trajectory_width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}

void draw_obstacles(cairo_t* cr, const Viewport& view, std::span<const DynamicObstacle> obs,
                    const RenderStyle& s) {
  for (const DynamicObstacle& o : obs) {
    const Point2 c = view.to_pixel(o.position);
    disc(cr, c, std::max(o.radius * view.px_per_m, 4.0));  // visible on large maps
    set_colour(cr, s.obstacle);
    cairo_fill_preserve(cr);
    set_colour(cr, s.outline);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    // Where it will be in one second.
    if (norm(o.velocity) > 0.0) {
      const Point2 e = view.to_pixel(o.position + o.velocity);
      cairo_move_to(cr, c.x, c.y);
      cairo_line_to(cr, e.x, e.y);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    }
  }
}

/// Fills the current path and outlines it.
void fill_outlined(cairo_t* cr, Rgba fill, double outline_px, const RenderStyle& s) {
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  set_colour(cr, s.outline);
  cairo_set_line_width(cr, outline_px);
  cairo_stroke(cr);
}

void diamond(cairo_t* cr, Point2 px, double d) {
  cairo_move_to(cr, px.x, px.y - d);
  cairo_line_to(cr, px.x + d, px.y);
  cairo_line_to(cr, px.x, px.y + d);
  cairo_line_to(cr, px.x - d, px.y);
  cairo_close_path(cr);
}

void marker(cairo_t* cr, Point2 px, double radius, Rgba fill, const RenderStyle& s) {
  if (radius <= 0.0) return;
  disc(cr, px, radius);
  fill_outlined(cr, fill, 1.5, s);
}

/// The goal: a dot of 0.55 r and a ring from 1.3 r to 1.9 r, both outlined.
void goal_marker(cairo_t* cr, Point2 px, double r, const RenderStyle& s) {
  if (r <= 0.0) return;
  marker(cr, px, 0.55 * r, s.goal, s);
  cairo_new_sub_path(cr);
  cairo_arc(cr, px.x, px.y, 1.9 * r, 0.0, 2.0 * pi);
  cairo_new_sub_path(cr);
  cairo_arc_negative(cr, px.x, px.y, 1.3 * r, 2.0 * pi, 0.0);
  fill_outlined(cr, s.goal, 1.0, s);
}

void label(cairo_t* cr, Point2 px, const std::string& text, double size, const RenderStyle& s) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, px.x, px.y);
  cairo_text_path(cr, text.c_str());
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_set_line_width(cr, 2.5);
  cairo_stroke_preserve(cr);
  set_colour(cr, s.outline);
  cairo_fill(cr);
}

void draw_markers(cairo_t* cr, const Viewport& view, const Scene& sc, const RenderStyle& s) {
  const double r = s.marker_radius_px;
  if (sc.start) marker(cr, view.to_pixel(*sc.start), r, s.start, s);
  if (sc.waypoint && s.waypoint_radius_px > 0.0) {
    diamond(cr, view.to_pixel(*sc.waypoint), s.waypoint_radius_px);
    fill_outlined(cr, s.waypoint, 1.5, s);
  }
  if (sc.robot && s.robot_radius_px > 0.0) {
    const Point2 c = view.to_pixel(sc.robot->position());
    const double rr = s.robot_radius_px;
    marker(cr, c, rr, s.robot, s);
    // Heading: y is up in the map and down in the image.
    cairo_move_to(cr, c.x, c.y);
    cairo_line_to(cr, c.x + 1.8 * rr * std::cos(sc.robot->theta),
                  c.y - 1.8 * rr * std::sin(sc.robot->theta));
    set_colour(cr, s.outline);
    cairo_set_line_width(cr, 2.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_stroke(cr);
  }
  // Goals last, as targets: a dot and a ring with the robot's marker visible between them,
  // so that a robot standing on its goal hides neither.
  for (std::size_t i = 0; i < sc.goals.size(); ++i) {
    const Point2 p = view.to_pixel(sc.goals[i]);
    goal_marker(cr, p, r, s);
    // Several goals are visited in order: number them.
    if (sc.goals.size() > 1 && r > 0.0)
      label(cr, {p.x + 1.9 * r + 2.0, p.y - r}, std::to_string(i + 1), std::max(10.0, 1.6 * r),
            s);
  }
}

void draw_title(cairo_t* cr, const std::string& title, const RenderStyle& s) {
  if (title.empty() || s.title_size_px <= 0.0) return;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, s.title_size_px);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, title.c_str(), &ext);
  const double pad = 0.4 * s.title_size_px;
  cairo_rectangle(cr, 0.0, 0.0, ext.x_advance + 2 * pad, s.title_size_px * 1.25 + 2 * pad);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.8);
  cairo_fill(cr);
  cairo_move_to(cr, pad, pad + s.title_size_px);
  set_colour(cr, s.outline);
  cairo_show_text(cr, title.c_str());
}

bool annotate(const Viewport& view, const RenderStyle& s) {
  return std::min(view.width, view.height) >= s.annotate_min_side_px && s.legend_text_px > 0.0;
}

/// Bottom left: a bar of scale_bar_length(view width) with its length written above it.
void draw_scale_bar(cairo_t* cr, const Viewport& view, const RenderStyle& s) {
  if (!s.scale_bar || !annotate(view, s)) return;
  const double len_m = scale_bar_length(view.width / view.px_per_m);
  if (len_m <= 0.0) return;
  const double t = s.legend_text_px, len = len_m * view.px_per_m;
  const double x = t, y = view.height - t;
  const std::string text = fmt::format("{:g} m", len_m);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, t);
  cairo_rectangle(cr, x - 0.4 * t, y - 2.0 * t, len + 0.8 * t, 2.4 * t);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.8);
  cairo_fill(cr);
  set_colour(cr, s.outline);
  cairo_rectangle(cr, x, y - 0.35 * t, len, 0.35 * t);
  cairo_fill(cr);
  cairo_move_to(cr, x, y - 0.7 * t);
  cairo_show_text(cr, text.c_str());
}

/// Bottom right: one line per kind of thing the scene holds, each with its symbol.
void draw_legend(cairo_t* cr, const Viewport& view, const Scene& sc, const RenderStyle& s) {
  if (!s.legend || !annotate(view, s)) return;
  enum class Sym { disc, square, line, thick_line, diamond, target, robot };
  struct Entry {
    Sym sym;
    Rgba colour;
    std::string text;
  };
  std::vector<Entry> rows;
  if (sc.start) rows.push_back({Sym::disc, s.start, "start"});
  if (!sc.goals.empty()) rows.push_back({Sym::target, s.goal, sc.goals.size() > 1 ? "goals, in order" : "goal"});
  if (sc.robot) rows.push_back({Sym::robot, s.robot, "robot"});
  if (!sc.trajectory.empty()) rows.push_back({Sym::line, s.trajectory, "trajectory"});
  if (sc.waypoint) rows.push_back({Sym::diamond, s.waypoint, "chosen frontier"});
  if (sc.policy_graph && s.draw_policy_graph)
    rows.push_back({Sym::thick_line, s.policy_edge, "policy graph"});
  if ((sc.roadmap && s.draw_roadmap) || (sc.policy_graph && s.draw_policy_graph)) {
    rows.push_back({Sym::disc, s.node_known, "node: known"});
    rows.push_back({Sym::disc, s.node_frontier, "node: frontier"});
    rows.push_back({Sym::disc, s.node_path, "node: robot's path"});
  }
  if (!sc.frontier_cells.empty()) rows.push_back({Sym::square, s.frontier_cell, "frontier cells"});
  if (!sc.obstacles.empty()) rows.push_back({Sym::disc, s.obstacle, "moving obstacle"});
  if (drawable(sc.belief)) {
    rows.push_back({Sym::square, s.belief_free, "explored"});
    rows.push_back({Sym::square, s.belief_unknown, "unexplored"});
  }
  if (rows.empty()) return;
  const double t = s.legend_text_px, line = 1.5 * t, sym = 1.6 * t, pad = 0.5 * t;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, t);
  double text_w = 0.0;
  for (const auto& e : rows) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.text.c_str(), &ext);
    text_w = std::max(text_w, ext.x_advance);
  }
  const double w = pad + sym + pad + text_w + pad, h = 2 * pad + line * rows.size();
  const double x0 = view.width - w - t, y0 = view.height - h - t;
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
  cairo_fill_preserve(cr);
  set_colour(cr, s.outline);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Entry& e = rows[i];
    const Point2 c{x0 + pad + sym / 2, y0 + pad + line * (i + 0.5)};
    const double r = 0.35 * t;
    switch (e.sym) {
      case Sym::disc: marker(cr, c, r, e.colour, s); break;
      case Sym::robot: marker(cr, c, r * 1.2, e.colour, s); break;
      case Sym::target: goal_marker(cr, c, 0.32 * t, s); break;
      case Sym::square:
        cairo_rectangle(cr, c.x - r * 1.3, c.y - r * 1.3, 2.6 * r, 2.6 * r);
        fill_outlined(cr, e.colour, 0.8, s);
        break;
      case Sym::line:
      case Sym::thick_line:
        cairo_move_to(cr, c.x - sym / 2, c.y);
        cairo_line_to(cr, c.x + sym / 2, c.y);
        set_colour(cr, e.colour);
        cairo_set_line_width(cr, e.sym == Sym::line ? s.trajectory_width_px : s.policy_edge_width_px);
        cairo_stroke(cr);
        break;
      case Sym::diamond:
        diamond(cr, c, 1.4 * r);
        fill_outlined(cr, e.colour, 1.0, s);
        break;
    }
    set_colour(cr, s.outline);
    cairo_move_to(cr, x0 + pad + sym + pad, c.y + 0.35 * t);
    cairo_show_text(cr, e.text.c_str());
  }
}

void extend(Point2& lo, Point2& hi, Point2 p, double r = 0.0) {
  lo = {std::min(lo.x, p.x - r), std::min(lo.y, p.y - r)};
  hi = {std::max(hi.x, p.x + r), std::max(hi.y, p.y + r)};
}

}  // namespace

double scale_bar_length(double width_m) noexcept {
  if (!(width_m > 0.0 && std::isfinite(width_m))) return 0.0;
  const double target = width_m / 5.0;
  double best = 0.0;
  for (double decade = std::pow(10.0, std::floor(std::log10(target)) - 1.0); decade <= target;
       decade *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade <= target * (1.0 + 1e-12)) best = std::max(best, m * decade);
  return best;
}

NodeCategory category_from_feature(float value) noexcept {
  if (!std::isfinite(value)) return NodeCategory::known;
  const long level = std::lround((static_cast<double>(value) + 1.0) * 1.5);
  return static_cast<NodeCategory>(std::clamp(level, 0L, 3L));
}

Result<Viewport> compute_viewport(const Scene& scene, const RenderStyle& style) {
  if (auto r = check_scene(scene, style); !r) return std::move(r).error();
  constexpr double inf = std::numeric_limits<double>::infinity();
  Point2 lo{inf, inf};
  Point2 hi{-inf, -inf};
  double finest = inf;
  for (const OccupancyGrid* g : {scene.ground_truth, scene.belief}) {
    if (!drawable(g)) continue;
    extend(lo, hi, g->origin());
    extend(lo, hi, g->origin() + Point2{g->extent_x(), g->extent_y()});
    finest = std::min(finest, g->resolution());
  }
  if (!std::isfinite(finest)) {
    // No grid: frame whatever else the scene holds.
    if (scene.roadmap)
      for (auto [it, end] = boost::vertices(*scene.roadmap); it != end; ++it)
        extend(lo, hi, (*scene.roadmap)[*it].position);
    if (scene.policy_graph)
      for (Point2 p : scene.policy_graph->positions) extend(lo, hi, p);
    for (Point2 p : scene.trajectory) extend(lo, hi, p);
    for (const DynamicObstacle& o : scene.obstacles) extend(lo, hi, o.position, o.radius);
    if (scene.robot) extend(lo, hi, scene.robot->position());
    if (scene.start) extend(lo, hi, *scene.start);
    for (Point2 p : scene.goals) extend(lo, hi, p);
    if (scene.waypoint) extend(lo, hi, *scene.waypoint);
    if (!(lo.x <= hi.x)) return invalid("scene: nothing to draw (no grid, graph, path or marker)");
    const double margin = std::max(1.0, 0.05 * std::max(hi.x - lo.x, hi.y - lo.y));
    lo = lo - Point2{margin, margin};
    hi = hi + Point2{margin, margin};
  }
  const double ex = hi.x - lo.x;
  const double ey = hi.y - lo.y;
  if (!std::isfinite(ex) || !std::isfinite(ey))
    return invalid("scene: extent " + show(ex) + " x " + show(ey) + " m is not finite");
  double px_per_m = style.max_side_px / std::max(ex, ey);
  if (std::isfinite(finest)) px_per_m = std::max(px_per_m, 1.0 / finest);
  const double w = std::max(1.0, std::round(ex * px_per_m));
  const double h = std::max(1.0, std::round(ey * px_per_m));
  if (w > cairo_max_side || h > cairo_max_side)
    return invalid("scene: image would be " + show(w) + " x " + show(h) +
                   " px (one pixel per cell at least; cairo's limit is " +
                   std::to_string(cairo_max_side) + " px a side)");
  return Viewport{lo, px_per_m, static_cast<int>(w), static_cast<int>(h)};
}

Rgba8 Image::pixel(int x, int y) const noexcept {
  if (x < 0 || y < 0 || x >= width || y >= height) return {};
  const std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(stride) +
                         static_cast<std::size_t>(x) * 4;
  if (at + 4 > data.size()) return {};
  std::uint32_t v;
  std::memcpy(&v, data.data() + at, 4);
  const std::uint32_t a = v >> 24;
  if (a == 0) return {};
  auto un = [a](std::uint32_t c) { return static_cast<std::uint8_t>((c * 255 + a / 2) / a); };
  return {un((v >> 16) & 0xffu), un((v >> 8) & 0xffu), un(v & 0xffu), static_cast<std::uint8_t>(a)};
}

Rgba8 Image::pixel_at(Point2 p) const noexcept {
  const Point2 q = view.to_pixel(p);
  if (!finite(q)) return {};
  return pixel(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y)));
}

Result<Image> render(const Scene& scene, const RenderStyle& style) {
  Image img;
  if (auto r = render(scene, img, style); !r) return std::move(r).error();
  return img;
}

Result<void> render(const Scene& scene, Image& img, const RenderStyle& style) {
  auto view = compute_viewport(scene, style);
  if (!view) return std::move(view).error();
  img.width = view->width;
  img.height = view->height;
  img.stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, img.width);
  img.view = *view;
  // No clearing: the background is painted with CAIRO_OPERATOR_SOURCE over every pixel.
  img.data.resize(static_cast<std::size_t>(img.stride) * static_cast<std::size_t>(img.height));
  SurfacePtr surface(cairo_image_surface_create_for_data(img.data.data(), CAIRO_FORMAT_ARGB32,
                                                         img.width, img.height, img.stride));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    return make_error(Errc::internal,
                      std::string("cairo surface: ") +
                          cairo_status_to_string(cairo_surface_status(surface.get())));
  {
    ContextPtr ctx(cairo_create(surface.get()));
    cairo_t* cr = ctx.get();
    set_colour(cr, style.background);
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    if (drawable(scene.ground_truth)) {
      auto r = draw_grid(
          cr, *view, *scene.ground_truth,
          {argb32(style.truth_free), argb32(style.truth_occupied), argb32(style.truth_unknown)});
      if (!r) return std::move(r).error();
    }
    if (drawable(scene.belief)) {
      auto r = draw_grid(
          cr, *view, *scene.belief,
          {argb32(style.belief_free), argb32(style.belief_occupied), argb32(style.belief_unknown)});
      if (!r) return std::move(r).error();
    }
    if (!scene.frontier_cells.empty())
      draw_frontier_cells(cr, *view, *frontier_grid(scene), scene.frontier_cells, style);
    if (scene.roadmap && style.draw_roadmap) draw_roadmap(cr, *view, *scene.roadmap, style);
    if (scene.policy_graph && style.draw_policy_graph)
      draw_policy_graph(cr, *view, *scene.policy_graph, scene.roadmap, style);
    draw_trajectory(cr, *view, scene.trajectory, style);
    draw_obstacles(cr, *view, scene.obstacles, style);
    draw_markers(cr, *view, scene, style);
    draw_title(cr, scene.title, style);
    draw_scale_bar(cr, *view, style);
    draw_legend(cr, *view, scene, style);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
      return make_error(Errc::internal,
                        std::string("cairo drawing: ") + cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface.get());
  return ok();
}

Result<void> render_png(const Scene& scene, const std::filesystem::path& file,
                        const RenderStyle& style) {
  if (file.empty()) return invalid("render_png: empty file name");
  auto img = render(scene, style);
  if (!img) return std::move(img).error().with_context("render_png '" + file.string() + "'");
  return write_png(*img, file);
}

Result<Image> tile(std::span<const Image> images, int columns, int gap_px) {
  if (images.empty()) return invalid("tile: no images");
  if (columns <= 0 || gap_px < 0)
    return invalid("tile: columns must be > 0 and gap_px >= 0, got " + std::to_string(columns) +
                   " and " + std::to_string(gap_px));
  int cell_w = 0, cell_h = 0;
  for (const Image& im : images) {
    if (im.width <= 0 || im.height <= 0 || im.stride < 4 * im.width ||
        im.data.size() < static_cast<std::size_t>(im.stride) * static_cast<std::size_t>(im.height))
      return invalid("tile: an image's size and buffer disagree");
    cell_w = std::max(cell_w, im.width);
    cell_h = std::max(cell_h, im.height);
  }
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  Image out;
  out.width = cols * cell_w + (cols - 1) * gap_px;
  out.height = rows * cell_h + (rows - 1) * gap_px;
  if (out.width > 32767 || out.height > 32767)
    return invalid("tile: " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                   " px is beyond the image size limit (32767)");
  out.stride = 4 * out.width;
  out.data.assign(static_cast<std::size_t>(out.stride) * static_cast<std::size_t>(out.height),
                  0xff);  // opaque white
  for (int i = 0; i < n; ++i) {
    const Image& im = images[static_cast<std::size_t>(i)];
    const int x0 = (i % cols) * (cell_w + gap_px), y0 = (i / cols) * (cell_h + gap_px);
    for (int y = 0; y < im.height; ++y)
      std::memcpy(out.data.data() + static_cast<std::size_t>(y0 + y) * out.stride + 4 * x0,
                  im.data.data() + static_cast<std::size_t>(y) * im.stride,
                  4 * static_cast<std::size_t>(im.width));
  }
  return out;
}

FrameWriter::FrameWriter(std::filesystem::path dir, std::string prefix, RenderStyle style)
    : dir_(std::move(dir)), prefix_(std::move(prefix)), style_(std::move(style)) {}

std::filesystem::path FrameWriter::next_path() const {
  char number[32];
  std::snprintf(number, sizeof number, "%06zu", count_);
  return dir_ / (prefix_ + "_" + number + ".png");
}

Result<std::filesystem::path> FrameWriter::add(const Scene& scene) {
  if (prefix_.empty() || prefix_.find('/') != std::string::npos || prefix_ == "." ||
      prefix_ == "..")
    return invalid("FrameWriter: prefix '" + prefix_ + "' must be a non-empty file name");
  if (!dir_ready_) {
    std::error_code ec;
    if (dir_.empty()) return invalid("FrameWriter: empty directory name");
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_, ec))
      return make_error(Errc::io, "FrameWriter: cannot create directory '" + dir_.string() +
                                      "': " + (ec ? ec.message() : "not a directory"));
    dir_ready_ = true;
  }
  auto path = next_path();
  if (auto r = render(scene, buffer_, style_); !r)
    return std::move(r).error().with_context("FrameWriter '" + path.string() + "'");
  if (auto r = write_png(buffer_, path); !r) return std::move(r).error();
  ++count_;
  return path;
}

}  // namespace pegnav
