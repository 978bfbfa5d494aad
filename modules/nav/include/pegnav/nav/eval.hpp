#pragma once
/// The evaluation harness: the same episodes (maps, starts, goals, seeds) for every config,
/// run in parallel threads, written as one CSV and a summary per policy. Results do not
/// depend on the number of threads.

#include <filesystem>
#include <functional>
#include <string>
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
  bool progress = true;                ///< progress bar on stderr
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

/// Runs every task for every config; results are ordered by config, then episode.
Result<std::vector<EpisodeResult>> run_eval(const EvalOptions& options, const Registry& registry);

/// The columns of episodes.csv, in order (an interface: other tools read it).
inline constexpr const char* episodes_csv_header =
    "episode,map,seed,policy,resolution_m,start_x,start_y,goal_x,goal_y,success,steps,"
    "decisions,path_length_m,shortest_length_m,spl,avg_map_nodes,explored_area_m2,wall_ms,"
    "decision_ms_mean,collisions";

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
  std::uint64_t collisions = 0;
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

/// One `PairedSpl` per policy after the first (in the order of `results`); empty for one policy.
std::vector<PairedSpl> paired_spl(const std::vector<EpisodeResult>& results);

/// summary.json and summary.md (one row per policy: SR, SPL, Avg Map, decision time; then the
/// paired comparison of the first policy with each other one, when given).
Result<void> write_summaries(const std::vector<PolicySummary>& summary,
                             const std::filesystem::path& dir, const std::string& command,
                             const std::vector<PairedSpl>& paired = {});

}  // namespace pegnav
