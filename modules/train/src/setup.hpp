#pragma once
// Inside the trainer (not installed): what every training algorithm of `pegnav train` shares —
// the run's configuration, its tasks (training split, held-back validation maps), the run
// directory, and the CSV logs a resumed run truncates to its checkpoint.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pegnav/config/config.hpp"
#include "pegnav/train/trainer.hpp"
#include "rollouts.hpp"

namespace pegnav::train::detail::setup {

using Clock = std::chrono::steady_clock;

/// The fields of one CSV line (RFC 4180 quoting, nav/csv.hpp); none when it is malformed.
/// curves.csv is read line by line, so a map path holding a line break is not supported.
std::vector<std::string> split_csv(const std::string& line);

/// Truncates a CSV to its header plus the rows whose first column is <= `last` (a resumed run
/// drops what was logged after its checkpoint, and a line torn by a kill, which always comes
/// after it: the rows up to a checkpoint are flushed before it is written).
Result<void> truncate_csv(const std::filesystem::path& file, std::int64_t last,
                          const char* header);

/// A run's CSV logs as (file name in the run directory, header line).
using RunLog = std::pair<const char*, const char*>;

/// Starts a run's logs: a resumed run truncates each to the rows up to its checkpoint's
/// episode (truncate_csv), a new one writes each with its header alone.
Result<void> start_logs(const std::filesystem::path& run, std::span<const RunLog> logs,
                        bool resume, std::int64_t checkpoint_episodes);

/// Writes `run`/config.yaml: the resolved configuration of the run and its episode budget.
Result<void> write_run_config(const std::filesystem::path& run, const NavigatorConfig& cfg,
                              std::int64_t episodes);

/// The best validation SPL in `run`/eval.csv so far (-1 when it has no row).
double best_validation_spl(const std::filesystem::path& run);

/// The navigator config and the training parameters of a run (`--episodes` wins).
struct Setup {
  NavigatorConfig cfg;
  TrainParams tp;
};
Result<Setup> load_setup(const TrainOptions& o);

struct Tasks {
  std::vector<Task> train, validation;
};
/// Maps (the training split and the first half of the held-back maps, which also makes the
/// map source dungeon_png) or generated seeds (no training tasks; a fixed validation set of
/// seeds no training episode uses).
Result<Tasks> make_tasks(const TrainOptions& o, const TrainParams& tp, NavigatorConfig& cfg);

/// `--resume` needs a checkpoint in `--out`, a new run an `--out` without one.
Result<void> prepare_run_dir(const TrainOptions& o);

double seconds_since(Clock::time_point t);

/// Redraws `run`/curves.png from its curves.csv (`episodes` rows so far, about 60 points); a
/// run with no episode yet, or a plot that fails, leaves the last picture (it is only a view of
/// the CSV).
void plot_run_curves(const std::filesystem::path& run, std::int64_t episodes);

/// The task of training episode i: the seed derived from the run's, and the map it draws from
/// the split (or a generated map of that seed).
TaskOf training_tasks(std::vector<Task> train, std::uint64_t run_seed);

}  // namespace pegnav::train::detail::setup
