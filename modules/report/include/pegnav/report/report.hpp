#pragma once
/// report.html of `pegnav eval`: one self-contained page (inline SVG charts and PNG thumbnails,
/// no network, a few lines of script) for a person to read an evaluation at a glance — the
/// summary table, SPL per policy with its 95 % interval, SPL against shortest length per
/// episode, the paired comparison with the first policy, and pictures of the worst episodes.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "pegnav/core/result.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/plugin/registry.hpp"
#include "pegnav/viz/render.hpp"

namespace pegnav {

/// A picture of one episode for the page.
struct ReportThumbnail {
  std::string policy;
  std::size_t episode = 0;
  std::string caption;
  std::string png;  ///< the PNG file's bytes
};

struct ReportInput {
  std::string command;                 ///< the eval's command line
  std::vector<EpisodeResult> results;  ///< as in episodes.csv (config, then episode order)
  std::vector<ReportThumbnail> thumbnails;
};

/// The page (UTF-8 HTML). Every text that comes from the run (policy and map names, reasons,
/// the command) is escaped.
std::string report_html(const ReportInput& input);

/// Writes the page atomically (beside the file, then renamed). Errors name the file.
Result<void> write_report(const ReportInput& input, const std::filesystem::path& file);

/// The episodes worth a picture: per policy the `per_policy` with the lowest SPL, failures
/// first (lowest SPL, then longest path, then the lower episode index); in the order of
/// `results`' policies.
struct EpisodeRef {
  std::string policy;
  std::size_t episode = 0;
};
std::vector<EpisodeRef> worst_episodes(const std::vector<EpisodeResult>& results,
                                       std::size_t per_policy);

/// One episode as a picture (report.html's thumbnails, `pegnav figure`'s panels): the ground
/// truth, what the run explored (`recording`'s belief), its trajectory, start, goals and final
/// pose, `title` in the corner; longer side `side_px`.
Result<Image> draw_episode(const Scenario& scenario, const EpisodeRecording& recording,
                           const EpisodeResult& result, int side_px, std::string title = {});

/// Runs the episodes `which` of the evaluation `options` again (each is deterministic: the
/// same task, seed and config give the same trajectory) on `jobs` threads and draws each as
/// a thumbnail (ground truth, final belief, roadmap, trajectory; longer side `side_px`). The
/// caption gives the re-run's figures and says so when they differ from `results`' row.
/// Policies are matched to configs by the config's stem, as `pegnav eval` labels them.
Result<std::vector<ReportThumbnail>> render_thumbnails(const EvalOptions& options,
                                                       const Registry& registry,
                                                       const std::vector<EpisodeResult>& results,
                                                       const std::vector<EpisodeRef>& which,
                                                       int side_px = 360);

}  // namespace pegnav
