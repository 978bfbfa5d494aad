#pragma once
/// Levelled messages from the library and the tools. A library prints nothing unless its user
/// asks: by default there is no sink and every message is dropped. The `pegnav` CLI installs
/// `stderr_sink()` and sets the level from `--quiet` / `--verbose`; an embedding program can
/// route messages into its own logger with `set_sink`.
///
///   pegnav::log::set_sink([](pegnav::log::Level l, std::string_view m) { my_log(l, m); });
///   pegnav::log::set_level(pegnav::log::Level::debug);
///
/// Messages that a caller must act on are never only logged: they come back as values
/// (`Result`, `Pipeline::notes`, `EpisodeResult::reason`); the log repeats them for people.

#include <functional>
#include <string>
#include <string_view>

namespace pegnav::log {

/// Ordered by verbosity: a message is written when its level is at most the current one.
enum class Level : int {
  error = 0,    ///< why a command failed (--quiet keeps only these)
  warning = 1,  ///< something was skipped or refused, the command goes on
  note = 2,     ///< what a user normally wants to see (the default level)
  debug = 3,    ///< details for --verbose (the plugins composed, the files written)
};

std::string_view to_string(Level level);

using Sink = std::function<void(Level, std::string_view)>;

/// Replaces the sink (thread-safe); an empty function drops every message.
void set_sink(Sink sink);
/// Messages above `level` are dropped (default: note).
void set_level(Level level);
Level level();
/// True when a message at `level` would be written (to skip building an expensive one).
bool enabled(Level level);

/// Writes "pegnav: <level>: <message>" lines to stderr, one at a time across threads.
Sink stderr_sink();

void write(Level level, std::string_view message);
inline void error(std::string_view m) { write(Level::error, m); }
inline void warning(std::string_view m) { write(Level::warning, m); }
inline void note(std::string_view m) { write(Level::note, m); }
inline void debug(std::string_view m) { write(Level::debug, m); }

}  // namespace pegnav::log
