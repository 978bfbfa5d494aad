#pragma once
/// Line charts with mean ± std bands (training curves): one or more panels side by side, each
/// with its own axes, a title and labelled series.

#include <filesystem>
#include <string>
#include <vector>

#include "pegnav/core/result.hpp"

namespace pegnav::viz {

struct Series {
  std::string label;
  std::vector<double> x, mean;
  std::vector<double> std;  ///< empty: no band; else one per point
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

/// Writes the panels as one PNG (`width` × `height` pixels per panel). Errors name the file;
/// a panel without points, or a series whose vectors differ in length, is refused.
Result<void> write_plot_png(const std::vector<Panel>& panels, const std::filesystem::path& file,
                            int width = 640, int height = 420);

}  // namespace pegnav::viz
