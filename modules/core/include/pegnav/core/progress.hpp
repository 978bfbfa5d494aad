#pragma once
/// The one progress bar of pegnav's commands (`eval`, `train`), on stderr:
///
///   [##########          ] 40/100 episodes  success 0.85
///
/// On a terminal it is redrawn in place at every update. Elsewhere (a log file, CI) a line is
/// written only at every tenth of the total and when the caller marks a milestone (the
/// trainer's checkpoints), so logs stay short. Thread-safe: workers may update it directly.

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace pegnav {

class ProgressBar {
 public:
  /// `unit` names what is counted ("episodes"). A disabled bar prints nothing (`--quiet`).
  /// `terminal` defaults to whether `out` is a terminal.
  ProgressBar(std::int64_t total, std::string unit, bool enabled, std::FILE* out = stderr);
  ProgressBar(std::int64_t total, std::string unit, bool enabled, std::FILE* out, bool terminal);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Sets the count to `done` and the text shown after it.
  void update(std::int64_t done, std::string_view status, bool milestone = false);
  /// Adds one to the count.
  void advance(std::string_view status);
  /// Writes `line` on a line of its own; on a terminal the bar is drawn again below it.
  void message(std::string_view line);
  /// Ends the bar's line on a terminal; later updates draw a new one. Called by the destructor.
  void finish();

  std::int64_t done() const;

 private:
  void draw(std::string_view status, bool milestone);  // m_ held

  mutable std::mutex m_;
  std::int64_t total_, done_ = 0, last_tenth_ = 0;
  std::string unit_, status_;
  std::FILE* out_;
  bool enabled_, terminal_, open_ = false;
};

}  // namespace pegnav
