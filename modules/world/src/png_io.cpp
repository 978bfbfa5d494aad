#include "png_io.hpp"

#include <png.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace pegnav::detail {

namespace fs = std::filesystem;

namespace {
/// Refuse rasters whose RGBA buffer would exceed 1 GiB: such a "map" is a corrupt header, and
/// allocating it would take the process down instead of reporting the file.
constexpr std::uint64_t max_pixels = std::uint64_t{1} << 28;
}  // namespace

Result<std::string> read_file_bytes(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status))
    return make_error(Errc::io, file.string() + ": no such file");
  if (fs::is_directory(status))
    return make_error(Errc::io, file.string() + ": is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(Errc::io, file.string() + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return make_error(Errc::io, file.string() + ": read error");
  return bytes;
}

Result<RgbaImage> decode_png_rgba(const std::string& bytes, const fs::path& file) {
  const std::string name = file.string();
  if (bytes.size() < 8 ||
      png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    return make_error(Errc::invalid_input, name + ": not a PNG file (bad signature)");

  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    return make_error(Errc::invalid_input,
                      name + ": cannot read the PNG header: " + std::string(image.message));
  if (image.format & PNG_FORMAT_FLAG_LINEAR) {
    png_image_free(&image);
    return make_error(Errc::invalid_input,
                      name + ": 16-bit PNG is not supported (save the map with 8-bit channels)");
  }
  if (image.width == 0 || image.height == 0 ||
      std::uint64_t{image.width} * image.height > max_pixels) {
    png_image_free(&image);
    return make_error(Errc::invalid_input, name + ": unsupported image size " +
                                               std::to_string(image.width) + " x " +
                                               std::to_string(image.height));
  }
  // Deflate packs at most 1032 bytes into one (zlib's technical details) and a row holds a
  // filter byte and at least a bit per pixel, so a file too small for its raster is truncated
  // or forged. Refused before the raster is allocated: a 69-byte PNG claiming 16384 x 16384
  // pixels asked for 1 GiB (found while fuzzing).
  const std::uint64_t raw_bytes = std::uint64_t{image.height} * (1 + (image.width + 7) / 8);
  if (std::uint64_t{bytes.size()} * 1032 < raw_bytes) {
    png_image_free(&image);
    return make_error(Errc::invalid_input,
                      name + ": truncated PNG: " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " pixels need at least " +
                          std::to_string(raw_bytes / 1032) + " bytes of image data, the file has " +
                          std::to_string(bytes.size()));
  }
  RgbaImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  image.format = PNG_FORMAT_RGBA;
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr))
    return make_error(Errc::invalid_input,
                      name + ": truncated or corrupt PNG data: " + std::string(image.message));
  return out;
}

Result<RgbaImage> read_png_rgba(const fs::path& file) {
  auto bytes = read_file_bytes(file);
  if (!bytes) return std::move(bytes).error();
  return decode_png_rgba(*bytes, file);
}

Result<void> write_png_rgb(const fs::path& file, int width, int height,
                           const std::vector<std::uint8_t>& rgb) {
  const std::string name = file.string();
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    return make_error(Errc::invalid_input, name + ": cannot write an empty or inconsistent image (" +
                                               std::to_string(width) + " x " +
                                               std::to_string(height) + ")");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr))
    return make_error(Errc::internal, name + ": PNG encoding failed: " + std::string(image.message));
  std::vector<std::uint8_t> buffer(size);
  if (!png_image_write_to_memory(&image, buffer.data(), &size, 0, rgb.data(), 0, nullptr))
    return make_error(Errc::internal, name + ": PNG encoding failed: " + std::string(image.message));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return make_error(Errc::io, name + ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(size));
  out.close();
  if (!out) return make_error(Errc::io, name + ": write error");
  return ok();
}

}  // namespace pegnav::detail
