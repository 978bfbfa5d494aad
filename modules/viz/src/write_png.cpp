// PNG encoding of a rendered image with libpng.
//
// cairo draws the picture; libpng encodes it. cairo's own writer always stores RGBA with
// zlib's default level 6 and adaptive filters: 39 ms CPU for the 1280 x 960 demo frame. An
// opaque picture stored as RGB with level 1 and no filter takes 16 ms (less than half) and is
// smaller, since maps are large flat areas that deflate well without filtering.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

#include "pegnav/viz/render.hpp"

namespace pegnav {
namespace {

constexpr int zlib_level = 1;

struct PngJob {
  std::FILE* file = nullptr;     ///< the destination, or
  std::string* bytes = nullptr;  ///< the in-memory one (encode_png)
  const Image* image = nullptr;
  unsigned char* row = nullptr;  ///< width * 4 bytes
  bool alpha = false;
  char message[256] = {};  ///< first libpng error
  int error = 0;           ///< errno at that error (write failures)
};

[[noreturn]] void on_error(png_structp png, png_const_charp msg) {
  auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
  if (job->message[0] == '\0') {
    job->error = errno;
    std::snprintf(job->message, sizeof job->message, "%s", msg);
  }
  // Back to the setjmp in encode() (returning would make libpng print to stderr first).
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}
void append(png_structp png, png_bytep data, png_size_t n) {
  auto* job = static_cast<PngJob*>(png_get_io_ptr(png));
  job->bytes->append(reinterpret_cast<const char*>(data), n);
}
void flush(png_structp) {}

/// Only trivially destructible locals here: a libpng error longjmps out of this frame.
bool encode(png_structp png, png_infop info, PngJob& job) {
  if (setjmp(png_jmpbuf(png))) return false;
  const Image& img = *job.image;
  if (job.file)
    png_init_io(png, job.file);
  else
    png_set_write_fn(png, &job, append, flush);
  png_set_compression_level(png, zlib_level);
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height),
               8, job.alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int channels = job.alpha ? 4 : 3;
  for (int y = 0; y < img.height; ++y) {
    unsigned char* out = job.row;
    for (int x = 0; x < img.width; ++x, out += channels) {
      const Rgba8 c = img.pixel(x, y);
      out[0] = c.r;
      out[1] = c.g;
      out[2] = c.b;
      if (job.alpha) out[3] = c.a;
    }
    png_write_row(png, job.row);
  }
  png_write_end(png, info);
  return true;
}

Error io_error(const std::filesystem::path& file, const std::string& reason) {
  return make_error(Errc::io, "cannot write PNG '" + file.string() + "': " + reason);
}

bool opaque(const Image& img) {
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* row = img.data.data() + static_cast<std::size_t>(y) * img.stride;
    for (int x = 0; x < img.width; ++x) {
      std::uint32_t v;
      std::memcpy(&v, row + static_cast<std::size_t>(x) * 4, 4);
      if ((v >> 24) != 0xffu) return false;
    }
  }
  return true;
}

/// Empty when the image's dimensions agree with its buffer, else what is wrong.
std::string inconsistency(const Image& image) {
  if (image.width > 0 && image.height > 0 && image.stride >= 4 * image.width &&
      image.data.size() >=
          static_cast<std::size_t>(image.stride) * static_cast<std::size_t>(image.height))
    return {};
  return "image " + std::to_string(image.width) + " x " + std::to_string(image.height) +
         ", stride " + std::to_string(image.stride) + ", " + std::to_string(image.data.size()) +
         " bytes is inconsistent";
}

}  // namespace

Result<std::string> encode_png(const Image& image) {
  if (const auto bad = inconsistency(image); !bad.empty())
    return make_error(Errc::invalid_input, "encode_png: " + bad);
  std::vector<unsigned char> row(static_cast<std::size_t>(image.width) * 4);
  std::string bytes;
  PngJob job;
  job.bytes = &bytes;
  job.image = &image;
  job.row = row.data();
  job.alpha = !opaque(image);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool written = png && info && encode(png, info, job);
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  if (!written)
    return make_error(Errc::internal, std::string("encode_png: ") +
                                          (job.message[0] ? job.message
                                                          : "libpng could not be initialised"));
  return bytes;
}

Result<void> write_png(const Image& image, const std::filesystem::path& file) {
  if (file.empty()) return make_error(Errc::invalid_input, "write_png: empty file name");
  if (const auto bad = inconsistency(image); !bad.empty())
    return make_error(Errc::invalid_input, "write_png '" + file.string() + "': " + bad);
  std::vector<unsigned char> row(static_cast<std::size_t>(image.width) * 4);
  PngJob job;
  job.image = &image;
  job.row = row.data();
  job.alpha = !opaque(image);

  errno = 0;
  job.file = std::fopen(file.c_str(), "wb");
  if (!job.file) return io_error(file, std::strerror(errno ? errno : EIO));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  errno = 0;
  bool written = png && info && encode(png, info, job);
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  errno = 0;
  if (std::fclose(job.file) != 0 && written) {
    written = false;
    job.error = errno;
  }
  if (!written) {
    // No truncated PNG left behind (but never unlink a device such as /dev/full).
    std::error_code ignored;
    if (std::filesystem::is_regular_file(file, ignored)) std::filesystem::remove(file, ignored);
    std::string reason = job.message[0] ? job.message : "libpng could not be initialised";
    if (job.error) reason += std::string(" (") + std::strerror(job.error) + ")";
    if (!job.message[0] && job.error) reason = std::strerror(job.error);
    return io_error(file, reason);
  }
  return ok();
}

}  // namespace pegnav
