// Line charts: a written PNG has the requested size and draws the series; bad input is refused.
#include <catch2/catch.hpp>

#include <cairo.h>
#include <unistd.h>

#include <filesystem>

#include "pegnav/viz/plot.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

TEST_CASE("plot: panels side by side with bands", "[viz][plot]") {
  const fs::path file =
      fs::temp_directory_path() / ("pegnav_plot_" + std::to_string(::getpid()) + ".png");
  viz::Series s{"seed mean", {0, 1, 2, 3}, {1, 2, 1.5, 3}, {0.1, 0.3, 0.2, 0.4}};
  viz::Panel a{"reward", "episodes", "reward", {s}}, b{"steps", "episodes", "steps", {s}};
  REQUIRE(viz::write_plot_png({a, b}, file, 300, 200).ok());
  cairo_surface_t* img = cairo_image_surface_create_from_png(file.c_str());
  REQUIRE(cairo_surface_status(img) == CAIRO_STATUS_SUCCESS);
  CHECK(cairo_image_surface_get_width(img) == 600);
  CHECK(cairo_image_surface_get_height(img) == 200);
  // The first series colour appears somewhere (the line was drawn).
  cairo_surface_flush(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  bool blue = false;
  for (int y = 0; y < 200 && !blue; ++y)
    for (int x = 0; x < 300 && !blue; ++x) {
      const unsigned char* p = px + y * stride + 4 * x;  // B, G, R, A
      blue = p[0] > 150 && p[2] < 60 && p[1] > 90 && p[1] < 150;
    }
  CHECK(blue);
  cairo_surface_destroy(img);
  fs::remove(file);
}

TEST_CASE("plot: bad input is refused", "[viz][plot]") {
  viz::Panel empty{"empty", "x", "y", {}};
  CHECK_THAT(viz::write_plot_png({empty}, "/tmp/x.png").error().message,
             Catch::Contains("no point"));
  viz::Panel skew{"skew", "x", "y", {viz::Series{"s", {0, 1}, {1}, {}}}};
  CHECK_THAT(viz::write_plot_png({skew}, "/tmp/x.png").error().message,
             Catch::Contains("differ in length"));
  viz::Panel nan{"nan", "x", "y", {viz::Series{"s", {0, 1}, {1, std::nan("")}, {}}}};
  CHECK_THAT(viz::write_plot_png({nan}, "/tmp/x.png").error().message,
             Catch::Contains("not finite"));
  viz::Panel ok{"ok", "x", "y", {viz::Series{"s", {0, 1}, {1, 2}, {}}}};
  CHECK(viz::write_plot_png({ok}, "/dev/null/sub/x.png").error().code == Errc::io);
}
