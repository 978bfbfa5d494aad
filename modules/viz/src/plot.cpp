#include "pegnav/viz/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>

namespace pegnav::viz {

namespace {

struct Colour {
  double r, g, b;
};
constexpr Colour palette[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                              {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}};

/// A "nice" tick step for a range (1, 2 or 5 times a power of ten).
double tick_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  if (std::fabs(v) < step * 1e-6) v = 0.0;
  if (step >= 1.0 && std::fabs(v) < 1e7) return fmt::format("{:.0f}", v);
  const int digits = std::clamp(static_cast<int>(-std::floor(std::log10(step))), 0, 6);
  return fmt::format("{:.{}f}", v, digits);
}

void draw_panel(cairo_t* cr, const Panel& p, double ox, double w, double h) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double sd = s.std.empty() ? 0.0 : s.std[i];
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.mean[i] - sd);
      y1 = std::max(y1, s.mean[i] + sd);
    }
  if (x1 <= x0) x1 = x0 + 1.0;
  if (y1 <= y0) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const double left = ox + 70, right = ox + w - 20, top = 40, bottom = h - 50;
  auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * (right - left); };
  auto Y = [&](double v) { return bottom - (v - y0) / (y1 - y0) * (bottom - top); };

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, ox, 0, w, h);
  cairo_fill(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  // Grid and ticks.
  const double sx = tick_step(x1 - x0, 6), sy = tick_step(y1 - y0, 6);
  cairo_set_line_width(cr, 1.0);
  for (double v = std::ceil(y0 / sy) * sy; v <= y1; v += sy) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, Y(v));
    cairo_line_to(cr, right, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const auto t = tick_label(v, sy);
    cairo_text_extents_t e;
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, left - 6 - e.width, Y(v) + 4);
    cairo_show_text(cr, t.c_str());
  }
  for (double v = std::ceil(x0 / sx) * sx; v <= x1; v += sx) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(v), top);
    cairo_line_to(cr, X(v), bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    const auto t = tick_label(v, sx);
    cairo_text_extents_t e;
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, X(v) - e.width / 2, bottom + 16);
    cairo_show_text(cr, t.c_str());
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  // Labels.
  cairo_set_font_size(cr, 13);
  cairo_text_extents_t e;
  cairo_text_extents(cr, p.title.c_str(), &e);
  cairo_move_to(cr, (left + right - e.width) / 2, 24);
  cairo_show_text(cr, p.title.c_str());
  cairo_set_font_size(cr, 11);
  cairo_text_extents(cr, p.x_label.c_str(), &e);
  cairo_move_to(cr, (left + right - e.width) / 2, h - 14);
  cairo_show_text(cr, p.x_label.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, p.y_label.c_str(), &e);
  cairo_move_to(cr, ox + 16, (top + bottom + e.width) / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, p.y_label.c_str());
  cairo_restore(cr);
  // Series: band, then line, then legend entry.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const auto& s = p.series[k];
    const Colour c = palette[k % std::size(palette)];
    if (!s.std.empty() && !s.x.empty()) {
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.2);
      cairo_move_to(cr, X(s.x[0]), Y(s.mean[0] + s.std[0]));
      for (std::size_t i = 1; i < s.x.size(); ++i) cairo_line_to(cr, X(s.x[i]), Y(s.mean[i] + s.std[i]));
      for (std::size_t i = s.x.size(); i-- > 0;) cairo_line_to(cr, X(s.x[i]), Y(s.mean[i] - s.std[i]));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 1.8);
    for (std::size_t i = 0; i < s.x.size(); ++i)
      (i ? cairo_line_to : cairo_move_to)(cr, X(s.x[i]), Y(s.mean[i]));
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Colour c = palette[k % std::size(palette)];
    const double ly = top + 14 + 16 * static_cast<double>(k);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, right - 150, ly - 8, 14, 8);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, right - 130, ly);
    cairo_show_text(cr, p.series[k].label.c_str());
  }
}

}  // namespace

Result<void> write_plot_png(const std::vector<Panel>& panels, const std::filesystem::path& file,
                            int width, int height) {
  if (panels.empty()) return make_error(Errc::invalid_input, file.string() + ": no panel to plot");
  for (const auto& p : panels) {
    std::size_t points = 0;
    for (const auto& s : p.series) {
      if (s.x.size() != s.mean.size() || (!s.std.empty() && s.std.size() != s.x.size()))
        return make_error(Errc::invalid_input, file.string() + ": panel '" + p.title +
                                                   "', series '" + s.label +
                                                   "': x, mean and std differ in length");
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.mean[i]) ||
            (!s.std.empty() && !std::isfinite(s.std[i])))
          return make_error(Errc::invalid_input, file.string() + ": panel '" + p.title +
                                                     "' holds a value that is not finite");
      points += s.x.size();
    }
    if (points == 0)
      return make_error(Errc::invalid_input, file.string() + ": panel '" + p.title +
                                                 "' has no point to plot");
  }
  const int W = width * static_cast<int>(panels.size());
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, height), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                        &cairo_destroy);
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(cr.get(), panels[i], static_cast<double>(i) * width, width, height);
  cairo_surface_flush(surface.get());
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (cairo_surface_write_to_png(surface.get(), file.c_str()) != CAIRO_STATUS_SUCCESS)
    return make_error(Errc::io, file.string() + ": cannot be written");
  return ok();
}

}  // namespace pegnav::viz
