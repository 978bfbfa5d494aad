#include "test_util.hpp"

#include <png.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace pegnav::test {

namespace fs = std::filesystem;

void write_raw_png(const fs::path& file, int width, int height, int channels,
                   const std::vector<std::uint8_t>& pixels, bool sixteen_bit) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = channels == 1   ? PNG_FORMAT_GRAY
                 : channels == 3 ? PNG_FORMAT_RGB
                                 : PNG_FORMAT_RGBA;
  int ok = 0;
  if (sixteen_bit) {
    image.format |= PNG_FORMAT_FLAG_LINEAR;
    std::vector<png_uint_16> wide(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) wide[i] = static_cast<png_uint_16>(pixels[i] * 257);
    ok = png_image_write_to_file(&image, file.c_str(), 0, wide.data(), 0, nullptr);
  } else {
    ok = png_image_write_to_file(&image, file.c_str(), 0, pixels.data(), 0, nullptr);
  }
  if (!ok) throw std::runtime_error(std::string("test png write failed: ") + image.message);
}

void write_palette_png(const fs::path& file, int width, int height,
                       const std::vector<std::uint8_t>& index,
                       const std::vector<std::uint8_t>& palette) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB_COLORMAP;
  image.colormap_entries = static_cast<png_uint_32>(palette.size() / 3);
  if (!png_image_write_to_file(&image, file.c_str(), 0, index.data(), 0, palette.data()))
    throw std::runtime_error(std::string("test png write failed: ") + image.message);
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

OccupancyGrid ascii_grid(const std::vector<std::string>& rows, double resolution, Point2 origin) {
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  OccupancyGrid g(w, h, resolution, origin, Cell::occupied);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      g.set({c, h - 1 - r}, ch == '.' ? Cell::free : ch == '?' ? Cell::unknown : Cell::occupied);
    }
  return g;
}

Raster::Raster(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3) {
  fill(0, 0, w, h, r, g, b);
}

void Raster::set(int col, int row, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  auto* p = &rgb[3 * (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                      static_cast<std::size_t>(col))];
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

void Raster::fill(int col0, int row0, int cols, int rows, std::uint8_t r, std::uint8_t g,
                  std::uint8_t b) {
  for (int row = row0; row < row0 + rows; ++row)
    for (int col = col0; col < col0 + cols; ++col) set(col, row, r, g, b);
}

std::vector<std::uint8_t> Raster::rgba(std::uint8_t alpha) const {
  std::vector<std::uint8_t> out;
  out.reserve(rgb.size() / 3 * 4);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    out.insert(out.end(), {rgb[i], rgb[i + 1], rgb[i + 2], alpha});
  }
  return out;
}

}  // namespace pegnav::test
