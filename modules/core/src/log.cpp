#include "pegnav/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>

namespace pegnav::log {

namespace {

std::mutex sink_mutex;
std::shared_ptr<const Sink> current_sink;  // guarded by sink_mutex
std::atomic<int> current_level{static_cast<int>(Level::note)};

std::shared_ptr<const Sink> sink() {
  std::lock_guard lock(sink_mutex);
  return current_sink;
}

}  // namespace

std::string_view to_string(Level level) {
  switch (level) {
    case Level::error: return "error";
    case Level::warning: return "warning";
    case Level::note: return "note";
    case Level::debug: return "debug";
  }
  return "?";
}

void set_sink(Sink s) {
  auto next = s ? std::make_shared<const Sink>(std::move(s)) : nullptr;
  std::lock_guard lock(sink_mutex);
  current_sink = std::move(next);
}

void set_level(Level level) { current_level = static_cast<int>(level); }

Level level() { return static_cast<Level>(current_level.load()); }

bool enabled(Level level) {
  return static_cast<int>(level) <= current_level.load() && sink() != nullptr;
}

Sink stderr_sink() {
  return [](Level level, std::string_view message) {
    static std::mutex out;
    std::lock_guard lock(out);
    std::fprintf(stderr, "pegnav: %.*s: %.*s\n", static_cast<int>(to_string(level).size()),
                 to_string(level).data(), static_cast<int>(message.size()), message.data());
    std::fflush(stderr);
  };
}

void write(Level level, std::string_view message) {
  if (static_cast<int>(level) > current_level.load()) return;
  if (const auto s = sink()) (*s)(level, message);
}

}  // namespace pegnav::log
