#include "pegnav/core/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace pegnav {

ProgressBar::ProgressBar(std::int64_t total, std::string unit, bool enabled, std::FILE* out)
    : ProgressBar(total, std::move(unit), enabled, out, isatty(fileno(out)) != 0) {}

ProgressBar::ProgressBar(std::int64_t total, std::string unit, bool enabled, std::FILE* out,
                         bool terminal)
    : total_(std::max<std::int64_t>(total, 0)),
      unit_(std::move(unit)),
      out_(out),
      enabled_(enabled && out != nullptr),
      terminal_(terminal) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::int64_t done, std::string_view status, bool milestone) {
  std::lock_guard lock(m_);
  done_ = done;
  draw(status, milestone);
}

void ProgressBar::advance(std::string_view status) {
  std::lock_guard lock(m_);
  ++done_;
  draw(status, false);
}

std::int64_t ProgressBar::done() const {
  std::lock_guard lock(m_);
  return done_;
}

void ProgressBar::message(std::string_view line) {
  std::lock_guard lock(m_);
  if (!enabled_) return;
  const bool redraw = open_;
  if (open_) std::fputc('\n', out_);
  open_ = false;
  std::fprintf(out_, "%.*s\n", static_cast<int>(line.size()), line.data());
  if (redraw) draw(status_, false);
  std::fflush(out_);
}

void ProgressBar::finish() {
  std::lock_guard lock(m_);
  if (enabled_ && open_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  open_ = false;
}

void ProgressBar::draw(std::string_view status, bool milestone) {
  if (!enabled_) return;
  status_ = status;
  const std::int64_t total = std::max<std::int64_t>(total_, 1);
  const std::int64_t done = std::clamp<std::int64_t>(done_, 0, total);
  const std::int64_t tenth = done * 10 / total;
  const bool crossed = tenth > last_tenth_;
  last_tenth_ = std::max(last_tenth_, tenth);
  if (!terminal_ && !crossed && !milestone) return;
  constexpr std::int64_t width = 30;
  const auto filled = static_cast<std::size_t>(width * done / total);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, ' ');
  std::fprintf(out_, "%s[%s] %lld/%lld %s%s%.*s", terminal_ ? "\r" : "", bar.c_str(),
               static_cast<long long>(done_), static_cast<long long>(total_), unit_.c_str(),
               status.empty() ? "" : "  ", static_cast<int>(status.size()), status.data());
  if (terminal_ && done_ < total_) {
    std::fputs("\x1b[K", out_);  // erase what a longer previous line left
    open_ = true;
  } else {
    std::fputc('\n', out_);
    open_ = false;
  }
  std::fflush(out_);
}

}  // namespace pegnav
