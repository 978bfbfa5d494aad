#include "pegnav/nav/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace pegnav::files {

namespace fs = std::filesystem;

namespace {

Result<void> write_all(int fd, std::string_view text, const fs::path& file) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      return make_error(Errc::io, file.string() + ": write failed: " + std::strerror(errno));
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return ok();
}

Result<void> write_fd(const fs::path& file, std::string_view text, int flags) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  const int fd = ::open(file.c_str(), flags | O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return make_error(Errc::io, file.string() + ": cannot be written: " + std::strerror(errno));
  auto w = write_all(fd, text, file);
  if (::close(fd) != 0 && w)
    return make_error(Errc::io, file.string() + ": write failed: " + std::strerror(errno));
  return w;
}

}  // namespace

Result<void> write_atomically(const fs::path& file, std::string_view text) {
  fs::path tmp = file;
  tmp += ".tmp";
  if (auto w = write_fd(tmp, text, O_TRUNC); !w) return w;
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) return make_error(Errc::io, file.string() + ": cannot be replaced: " + ec.message());
  return ok();
}

Result<void> append(const fs::path& file, std::string_view text) {
  return write_fd(file, text, O_APPEND);
}

Result<std::string> read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(Errc::io, file.string() + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pegnav::files
