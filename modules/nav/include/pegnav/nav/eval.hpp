#pragma once
/// The evaluation harness: the same episodes (maps, starts, goals, seeds) for every config,
/// run in parallel threads, written as one CSV and a summary per policy. Results do not
/// depend on the number of threads.

#include <filesystem>
#include <functional>
#include <span>
#include <stop_token>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pegnav/nav/episode.hpp"

namespace pegnav {

struct EvalOptions {
  std::vector<std::filesystem::path> configs;
  std::vector<std::string> overrides;  ///< --set, applied to every config
  std::filesystem::path maps_dir;      ///< --maps: every image in the folder
  int offset = 0;                      ///< --offset: skip the first N maps (natural order)
  int limit = 0;                       ///< --limit: only the first N maps after the offset (0: all)
  std::string difficulty;              ///< --difficulty (generated maps)
  int episodes = 0;                    ///< --episodes (generated maps)
  std::uint64_t seed = 0;              ///< episode i uses seed + i
  int jobs = 0;                        ///< 0: number of cores
  bool progress = false;               ///< progress bar on stderr (a library prints if asked)
  /// Episodes already finished (a resumed run), matched by (policy, episode): not run again,
  /// returned as they are.
  std::vector<EpisodeResult> done;
  /// Called once per episode as it finishes (one call at a time); an error stops the run.
  std::function<Result<void>(const EpisodeResult&)> on_result;
  /// false: each result's trajectory is dropped once `on_result` has seen it, so a long
  /// evaluation holds only its rows (`run_eval_in` writes the trajectories as they come).
  bool keep_trajectories = true;
  /// A fixed share of the work (several processes, e.g. MPI ranks): the episodes are numbered
  /// config by config, task by task, and episode i runs where i % shards == shard. The others
  /// are left out (default results in the returned list).
  std::size_t shard = 0, shards = 1;
};

/// One episode of the task list, shared by every config.
struct EvalTask {
  std::size_t episode = 0;
  std::string map;       ///< as written to episodes.csv
  std::string map_path;  ///< empty for generated maps
  std::uint64_t seed = 0;
};

/// The task list of `options` (sorted map files, or generated seeds). Errors name the folder.
Result<std::vector<EvalTask>> eval_tasks(const EvalOptions& options);

/// The config as the evaluation runs it: `--set` applied, its map source replaced by the one
/// the evaluation imposes (`dungeon_png` for --maps, `dungeon_generator` otherwise).
Result<NavigatorConfig> eval_config(const std::filesystem::path& file, const EvalOptions& options);

/// Runs every task for every config; results are ordered by config, then episode. An episode
/// that fails (its map does not load, a plugin throws, returns NaN or an out-of-range index, a
/// time limit) is a result with status and reason like any other: the others still run.
Result<std::vector<EpisodeResult>> run_eval(const EvalOptions& options, const Registry& registry);

/// The columns of episodes.csv, in order (an interface: other tools read it).
inline constexpr const char* episodes_csv_header =
    "episode,map,seed,policy,resolution_m,start_x,start_y,goal_x,goal_y,success,steps,"
    "decisions,path_length_m,shortest_length_m,spl,avg_map_nodes,explored_area_m2,wall_ms,"
    "decision_ms_mean,collisions";
/// The columns after the pinned ones: how the episode ended (`reached`, `timeout`,
/// `unreachable`, `stuck`, `error`), why, in words, and how often a moving disc walked into the
/// robot (`crowd_contacts`, apart from the robot's own `collisions`). Files of older runs end
/// after `reason`, or after the pinned columns; they are read with the missing figures 0.
inline constexpr const char* episodes_csv_status_columns = "status,reason,crowd_contacts";

/// One line of episodes.csv (the pinned columns, then status and reason) ending in '\n'; a
/// field holding a comma, a quote or a line break is quoted ("" for a quote inside).
std::string episodes_csv_row(const EpisodeResult& r);

/// The columns of legs.csv, next to episodes.csv: one row per leg of every episode, in the
/// order its goals are visited (a single-goal task has one leg). `reached` is 0 or 1 (the
/// figures of a leg not reached are 0, as in episode.json); `time_s` is simulated time,
/// `explored_area_m2` the area known when the leg ended.
inline constexpr const char* legs_csv_header =
    "episode,map,seed,policy,leg,goal_x,goal_y,reached,shortest_length_m,path_length_m,time_s,"
    "steps,explored_area_m2";

/// The legs.csv lines of one episode (legs numbered from 1), each ending in '\n'; none for an
/// episode that ended before its legs were set up (an unreadable map, a start in a wall).
std::string legs_csv_rows(const EpisodeResult& r);

/// episodes.csv as read back: the rows hold what the columns hold (one goal, no legs, no
/// trajectory; `status` and `reason` stay empty/`running` in a file without those columns).
struct EpisodesCsv {
  std::vector<EpisodeResult> rows;
  /// Length of the text up to the end of the last complete line (the header's, with no row).
  std::size_t complete_bytes = 0;
  /// The text after `complete_bytes` is an unfinished line (an append interrupted by a
  /// kill): it is not in `rows`.
  bool torn = false;
  /// The header is this version's (not an older run's, with fewer columns).
  bool current_header = false;
};

/// Parses episodes.csv text. Only a last line without its line end counts as torn; any other
/// malformed line, or a header other than the pinned one (with or without status,reason), is
/// an error naming the line and the column.
Result<EpisodesCsv> parse_episodes_csv(std::string_view text);

Result<void> write_episodes_csv(const std::vector<EpisodeResult>& results,
                                const std::filesystem::path& file);

struct PolicySummary {
  std::string policy;
  std::size_t episodes = 0;
  double sr = 0.0;
  double spl = 0.0;
  double avg_map = 0.0;  ///< mean Avg Map over the succeeded episodes (as in the paper)
  double decision_ms = 0.0;
  double path_length_m = 0.0;
  std::uint64_t collisions = 0;      ///< the robot's own (EpisodeResult::collisions)
  std::uint64_t crowd_contacts = 0;  ///< discs that walked into the robot
  struct Failure {
    std::string status, reason;
    std::size_t episodes = 0;
  };
  /// Episodes that did not succeed, by status and reason (most frequent first, then by text).
  std::vector<Failure> failures;
};

std::vector<PolicySummary> summarise(const std::vector<EpisodeResult>& results);

/// The first policy of an eval against another one on the same episodes (paired by episode).
struct PairedSpl {
  std::string first, other;
  std::size_t episodes = 0;  ///< episodes both ran
  double mean_diff = 0.0;    ///< mean of SPL_first - SPL_other
  /// 95 % paired bootstrap interval of mean_diff: 10000 resamples of the episodes with
  /// replacement (mt19937_64 seeded 0 and an integer mapping of its own, so the same on every
  /// standard library), the 2.5th and 97.5th percentiles of the resampled means.
  double ci_low = 0.0, ci_high = 0.0;
  std::size_t better = 0, worse = 0;  ///< episodes where the first is ahead / behind (> 1e-9)
};

/// 95 % bootstrap interval of the mean of `values`: 10000 resamples with replacement
/// (mt19937_64 seeded 0 and an integer mapping of its own, so the same on every standard
/// library), the 2.5th and 97.5th percentiles of the resampled means; (0, 0) when empty.
std::pair<double, double> bootstrap_mean_ci(std::span<const double> values);

/// One `PairedSpl` per policy after the first (in the order of `results`); empty for one policy.
std::vector<PairedSpl> paired_spl(const std::vector<EpisodeResult>& results);

/// summary.json and summary.md (one row per policy: SR, SPL, Avg Map, decision time; then the
/// failures by reason; then the paired comparison of the first policy with each other one, when
/// given). Each file is replaced atomically (written beside it, then renamed).
Result<void> write_summaries(const std::vector<PolicySummary>& summary,
                             const std::filesystem::path& dir, const std::string& command,
                             const std::vector<PairedSpl>& paired = {});

/// `pegnav eval --out DIR [--resume]`: runs `options` into `dir` so that a kill at any moment
/// loses no finished episode. `eval.json` (the arguments, the resolved configs, the task list)
/// is written first; each episode, as it finishes, has its trajectory written (with
/// `trajectories`) and then its line appended to episodes.csv; at the end episodes.csv is
/// rewritten in (config, episode) order and the summaries are written, every file atomically.
/// `resume`: continues the run in `dir`: a torn last line is dropped, finished episodes are
/// kept, the rest run; refused, naming the difference, when the arguments or configs are not
/// those of `eval.json`. Summaries come from episodes.csv as written, so a resumed run's
/// outputs equal an uninterrupted run's apart from the wall-clock columns.
struct EvalRunOptions {
  std::string command;  ///< recorded in summary.* (a resumed run keeps the first command)
  bool resume = false;
  bool trajectories = false;  ///< also write trajectories/<policy>/<episode>.csv
  /// Episodes run elsewhere (the other shards, `EvalOptions::shard`): called once `dir` is
  /// ready with the episodes already finished (none for a fresh run), on a thread of its own
  /// beside this process's share; it hands every finished episode of the others, as
  /// `eval_record` made it, to `append` (which writes it as this process's own are written)
  /// and returns when they are all done, or with the first error. When this process's share
  /// fails, `stop` is requested and it must return soon.
  using Append = std::function<Result<void>(std::string_view record)>;
  std::function<Result<void>(std::stop_token stop, const std::vector<EpisodeResult>& finished,
                             const Append& append)>
      elsewhere;
};

/// One finished episode as text, for the process that writes the run's files: its
/// episodes.csv line, its legs.csv lines and, with `trajectory`, its trajectory.csv.
std::string eval_record(const EpisodeResult& r, bool trajectory);
Result<std::vector<EpisodeResult>> run_eval_in(const EvalOptions& options, const Registry& registry,
                                               const std::filesystem::path& dir,
                                               const EvalRunOptions& run);

}  // namespace pegnav
