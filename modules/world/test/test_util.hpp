#pragma once
/// Helpers for the world tests: raw libpng writers and ASCII grids (and the shared TempDir).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pegnav/core/grid.hpp"
#include "temp_dir.hpp"

namespace pegnav::test {

using pegnav::testing::TempDir;

/// Writes `pixels` (top row first, `channels` bytes per pixel: 1 gray, 3 RGB, 4 RGBA) with
/// libpng directly, bypassing the code under test. `sixteen_bit` writes 16-bit channels.
void write_raw_png(const std::filesystem::path& file, int width, int height, int channels,
                   const std::vector<std::uint8_t>& pixels, bool sixteen_bit = false);
/// A palette PNG: `index` per pixel into `palette` (RGB triples).
void write_palette_png(const std::filesystem::path& file, int width, int height,
                       const std::vector<std::uint8_t>& index,
                       const std::vector<std::uint8_t>& palette);

void write_text(const std::filesystem::path& file, const std::string& text);
std::string read_bytes(const std::filesystem::path& file);

/// Rows top first: '#' occupied, '.' free, '?' unknown.
OccupancyGrid ascii_grid(const std::vector<std::string>& rows, double resolution,
                         Point2 origin = {});

/// An RGB raster of one colour, with helpers to paint rectangles (image coordinates).
struct Raster {
  int width, height;
  std::vector<std::uint8_t> rgb;
  Raster(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b);
  void fill(int col0, int row0, int cols, int rows, std::uint8_t r, std::uint8_t g,
            std::uint8_t b);
  void set(int col, int row, std::uint8_t r, std::uint8_t g, std::uint8_t b);
  std::vector<std::uint8_t> rgba(std::uint8_t alpha = 255) const;
};

}  // namespace pegnav::test
