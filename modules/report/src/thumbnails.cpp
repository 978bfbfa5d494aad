// The worst episodes drawn again for report.html: each is re-run from its task (episodes are
// deterministic), so a resumed evaluation, whose trajectories are long gone, gets its pictures
// too.
#include <exception>

#include <fmt/core.h>

#include "pegnav/core/parallel.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/report/report.hpp"
#include "pegnav/viz/render.hpp"

namespace pegnav {

namespace {

std::string figures(const EpisodeResult& r) {
  return fmt::format("{} ({}), SPL {:.3f}, path {:.1f} m, shortest {:.1f} m", to_string(r.status),
                     r.reason, r.spl, r.path_length_m, r.shortest_length_m);
}

}  // namespace

Result<Image> draw_episode(const Scenario& scenario, const EpisodeRecording& recording,
                           const EpisodeResult& result, int side_px, std::string title) {
  const auto trail = trajectory_positions(result.trajectory);
  Scene scene;
  scene.ground_truth = &scenario.ground_truth;
  scene.belief = &recording.belief;
  scene.trajectory = trail;
  scene.start = scenario.start.position();
  scene.goals = scenario.goals;
  if (!result.trajectory.empty()) scene.robot = result.trajectory.back().pose;
  scene.title = std::move(title);
  RenderStyle style;
  style.max_side_px = side_px;
  style.draw_roadmap = false;
  style.draw_policy_graph = false;
  return render(scene, style);
}

Result<std::vector<ReportThumbnail>> render_thumbnails(const EvalOptions& options,
                                                       const Registry& registry,
                                                       const std::vector<EpisodeResult>& results,
                                                       const std::vector<EpisodeRef>& which,
                                                       int side_px) {
  auto tasks = eval_tasks(options);
  if (!tasks) return std::move(tasks).error();
  std::vector<NavigatorConfig> configs;
  for (const auto& c : options.configs) {
    auto cfg = eval_config(c, options);
    if (!cfg) return std::move(cfg).error();
    configs.push_back(std::move(*cfg));
  }
  std::vector<ReportThumbnail> out(which.size());
  ThreadPool pool(static_cast<std::size_t>(std::max(options.jobs, 0)));
  auto draw = [&](std::size_t, std::size_t i) -> Result<void> {
    const EpisodeRef& ref = which[i];
    ReportThumbnail& t = out[i];
    t.policy = ref.policy;
    t.episode = ref.episode;
    const auto cfg = std::find_if(configs.begin(), configs.end(),
                                  [&](const NavigatorConfig& c) { return c.name == ref.policy; });
    const auto row = std::find_if(results.begin(), results.end(), [&](const EpisodeResult& r) {
      return r.policy == ref.policy && r.episode == ref.episode;
    });
    if (cfg == configs.end() || ref.episode >= tasks->size())
      return make_error(Errc::invalid_input, fmt::format("report: no config or task for {}, "
                                                         "episode {}",
                                                         ref.policy, ref.episode));
    const EvalTask& task = (*tasks)[ref.episode];
    t.caption = fmt::format("{}, episode {}: {}", ref.policy, ref.episode, task.map);
    auto pipeline = compose(*cfg, registry);
    if (!pipeline) return std::move(pipeline).error();
    EpisodeRequest req;
    req.seed = task.seed;
    req.map_path = task.map_path;
    auto scenario = pipeline->map_source->load(req);
    if (!scenario) {
      t.caption += " - no picture: map source: " + scenario.error().message;
      return ok();
    }
    EpisodeRecording rec;
    EpisodeResult r;
    try {
      r = run_episode(*pipeline, *scenario, task.seed, &rec);
    } catch (const std::exception& e) {
      t.caption += std::string(" - no picture: the re-run threw: ") + e.what();
      return ok();
    }
    t.caption += " - " + figures(r);
    auto image = draw_episode(*scenario, rec, r, side_px);
    // Compared as printed: the rows read back from episodes.csv are rounded as written there.
    if (row != results.end() && figures(*row) != figures(r))
      t.caption += " (re-run for the picture; episodes.csv has " + figures(*row) + ")";
    if (!image) return std::move(image).error();
    auto png = encode_png(*image);
    if (!png) return std::move(png).error();
    t.png = std::move(*png);
    return ok();
  };
  if (auto r = pool.for_each(which.size(), draw); !r) return std::move(r).error();
  return out;
}

}  // namespace pegnav
