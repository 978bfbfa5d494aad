#pragma once
/// Shared by the fuzz targets. pegnav's parsers read files (a ROS map names its image, a
/// config its base), so every target writes its input to a scratch folder of its own first.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace pegnav::fuzz {

/// This process's scratch folder (on tmpfs when there is one: a write per execution), removed
/// at a normal exit.
inline const std::filesystem::path& scratch() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      namespace fs = std::filesystem;
      const fs::path base =
          fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
      path = base / ("pegnav-fuzz-" + std::to_string(::getpid()));
      fs::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
}

/// The input cut at NUL bytes into at most `max_parts` pieces (the last keeps the rest, NULs
/// included), so that one input can hold several files.
inline std::vector<std::string_view> split(const std::uint8_t* data, std::size_t size,
                                           std::size_t max_parts) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const auto nul = rest.find('\0');
    if (nul == std::string_view::npos) break;
    parts.push_back(rest.substr(0, nul));
    rest.remove_prefix(nul + 1);
  }
  parts.push_back(rest);
  return parts;
}

/// A property every parser must keep; a violation is a finding like a crash.
inline void check(bool ok, std::string_view what, std::string_view detail = {}) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: property violated: %.*s\n%.*s\n", static_cast<int>(what.size()),
               what.data(), static_cast<int>(detail.size()), detail.data());
  std::abort();
}

/// Errors must name the file the user gave: the message of a refused input contains `file`.
inline void check_names(const std::string& message, const std::filesystem::path& file) {
  check(message.find(file.string()) != std::string::npos, "the error names the file", message);
}

}  // namespace pegnav::fuzz
