// `pegnav run` (one episode) and `pegnav eval` (many episodes, several configs side by side).
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <sstream>

#include "commands.hpp"
#include "pegnav/core/log.hpp"
#include "pegnav/config/config.hpp"
#include "pegnav/nav/compose.hpp"
#include "pegnav/nav/episode.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/report/report.hpp"
#ifdef PEGNAV_WITH_MPI
#include "pegnav/mpi/mpi_eval.hpp"
#endif
#include "pegnav/viz/render.hpp"

namespace pegnav::cli {

namespace fs = std::filesystem;

namespace {

/// "x,y" in metres.
Result<Point2> parse_point(const std::string& flag, const std::string& text) {
  const auto comma = text.find(',');
  auto num = [](std::string_view s, double& v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc{} && p == s.data() + s.size() && !s.empty();
  };
  Point2 p;
  if (comma == std::string::npos || !num(std::string_view(text).substr(0, comma), p.x) ||
      !num(std::string_view(text).substr(comma + 1), p.y))
    return make_error(Errc::invalid_input, flag + " '" + text + "': expected x,y in metres");
  return p;
}

struct RunOpts {
  std::string config, map, difficulty, start, out;
  std::vector<std::string> goals;
  std::vector<std::string> set;
  std::uint64_t seed = 0;
  bool frames = false;  ///< --frames: one picture per decision in DIR/frames/
};

/// The map source follows the command line when it names one: `map` (a ROS map_server YAML or
/// a dungeon image) or a generated `difficulty`.
void choose_map_source(NavigatorConfig& cfg, const std::string& map, const std::string& difficulty) {
  auto& ms = cfg.map_source;
  if (!map.empty()) {
    auto ext = fs::path(map).extension().string();
    const std::string plugin = (ext == ".yaml" || ext == ".yml") ? "ros_map" : "dungeon_png";
    if (ms.plugin != plugin) ms.values.clear();
    ms.plugin = plugin;
  } else if (!difficulty.empty()) {
    if (ms.plugin != "dungeon_generator") ms.values.clear();
    ms.plugin = "dungeon_generator";
    ms.values["difficulty"] = ParamValue{difficulty, "", 0};
  }
}

int run_command(const Common& common, const RunOpts& o) {
  auto cfg = load_navigator_config(o.config, o.set);
  if (!cfg) return fail(cfg.error());
  choose_map_source(*cfg, o.map, o.difficulty);
  const Registry reg = load_registry(common);
  auto pipeline = compose(*cfg, reg);
  if (!pipeline) return fail(pipeline.error());
  log_pipeline(*pipeline);

  EpisodeRequest req;
  req.seed = o.seed;
  req.map_path = o.map;
  if (!o.start.empty()) {
    auto p = parse_point("--start", o.start);
    if (!p) return fail(p.error());
    req.start = *p;
  }
  for (const auto& g : o.goals) {
    auto p = parse_point("--goal", g);
    if (!p) return fail(p.error());
    req.goals.push_back(*p);
  }
  auto scenario = pipeline->map_source->load(req);
  if (!scenario) return fail(scenario.error());

  EpisodeRecording rec;
  std::optional<FrameWriter> frames;
  std::optional<Error> frame_error;
  if (o.frames) {
    frames.emplace(fs::path(o.out) / "frames", "frame");
    rec.on_decision = [&](const DecisionView& v) {
      if (frame_error) return;
      const auto frame_trail = trajectory_positions(v.trajectory);
      Scene scene;
      scene.ground_truth = &scenario->ground_truth;
      scene.belief = v.belief;
      scene.roadmap = v.roadmap;
      scene.policy_graph = v.input;
      scene.trajectory = frame_trail;
      scene.obstacles = v.obstacles;
      scene.robot = v.robot;
      scene.start = scenario->start.position();
      scene.goals = scenario->goals;
      scene.waypoint = v.waypoint;
      scene.title = fmt::format("{} - decision {}", cfg->name, v.decision);
      if (auto w = frames->add(scene); !w) frame_error = w.error();
    };
  }
  EpisodeResult r = run_episode(*pipeline, *scenario, o.seed, &rec);
  if (frame_error) return fail(*frame_error);
  r.policy = cfg->name;
  const fs::path out = o.out;
  if (auto w = write_episode_json(r, out / "episode.json"); !w) return fail(w.error());
  if (auto w = write_trajectory_csv(r, out / "trajectory.csv"); !w) return fail(w.error());
  const auto trail = trajectory_positions(r.trajectory);
  Scene scene;
  scene.ground_truth = &scenario->ground_truth;
  scene.belief = &rec.belief;
  scene.roadmap = &rec.roadmap;
  scene.policy_graph = rec.last_input.node_count() ? &rec.last_input : nullptr;
  scene.trajectory = trail;
  scene.start = scenario->start.position();
  scene.goals = scenario->goals;
  scene.robot = r.trajectory.empty() ? std::optional<Pose2>{} : r.trajectory.back().pose;
  scene.waypoint = rec.last_waypoint;
  scene.title = fmt::format("{} - {} - {} ({:.1f} m, SPL {:.2f})", cfg->name, r.map,
                            to_string(r.status), r.path_length_m, r.spl);
  if (auto w = render_png(scene, out / "trajectory.png"); !w) return fail(w.error());

  fmt::print("{}: {} ({}) after {} steps, {} decisions, path {:.1f} m, shortest {:.1f} m, "
             "SPL {:.3f}, collisions {}\n",
             r.map, to_string(r.status), r.reason, r.steps, r.decisions, r.path_length_m,
             r.shortest_length_m, r.spl, r.collisions);
  fmt::print("wrote {}/episode.json, trajectory.csv, trajectory.png\n", out.string());
  if (r.status == EpisodeStatus::error) {
    log::error(r.reason);
    return 1;
  }
  return r.success ? 0 : 1;
}

struct FigureOpts {
  std::vector<std::string> configs, set;
  std::string map, difficulty, out;
  std::uint64_t seed = 0;
  int columns = 0;  ///< 0: one row
  int side = 480;   ///< longer side of each panel (px)
};

/// `pegnav figure`: one task, several configs, their episodes side by side in one picture (the
/// paper's Fig. 4): per panel the ground truth, what that run explored, its trajectory.
int figure_command(const Common& common, const FigureOpts& o) {
  if (o.map.empty() && o.difficulty.empty())
    return fail(make_error(Errc::invalid_input,
                           "figure: --map or --difficulty is required (every panel must run the "
                           "same task)"));
  const Registry reg = load_registry(common);
  std::vector<Image> panels;
  for (const auto& file : o.configs) {
    auto cfg = load_navigator_config(file, o.set);
    if (!cfg) return fail(cfg.error());
    choose_map_source(*cfg, o.map, o.difficulty);
    auto pipeline = compose(*cfg, reg);
    if (!pipeline) return fail(pipeline.error());
    EpisodeRequest req;
    req.seed = o.seed;
    req.map_path = o.map;
    auto scenario = pipeline->map_source->load(req);
    if (!scenario) return fail(scenario.error());
    EpisodeRecording rec;
    const EpisodeResult r = run_episode(*pipeline, *scenario, o.seed, &rec);
    auto image = draw_episode(*scenario, rec, r, o.side,
                              fmt::format("{}: {}, path {:.1f} m, SPL {:.2f}", cfg->name,
                                          to_string(r.status), r.path_length_m, r.spl));
    if (!image) return fail(image.error());
    panels.push_back(std::move(*image));
    fmt::print("{}: {} ({}), path {:.1f} m, shortest {:.1f} m, SPL {:.3f}\n", cfg->name,
               to_string(r.status), r.reason, r.path_length_m, r.shortest_length_m, r.spl);
  }
  auto picture = tile(panels, o.columns > 0 ? o.columns : static_cast<int>(panels.size()));
  if (!picture) return fail(picture.error());
  if (auto w = write_png(*picture, o.out); !w) return fail(w.error());
  fmt::print("wrote {}\n", o.out);
  return 0;
}

struct EvalCli {
  std::vector<std::string> configs, set;
  std::string maps, difficulty, out;
  std::uint64_t seed = 0;
  int episodes = 0, jobs = 0, limit = 0, offset = 0;
  bool trajectories = false;
  bool resume = false;  ///< --resume: continue the run in --out
  bool mpi = false;     ///< --mpi: the episodes spread over the ranks of an MPI job
  int report_pictures = 2;  ///< --report-pictures: worst episodes drawn per policy
};

int eval_command(const Common& common, const EvalCli& c, const std::string& cmdline) {
  EvalOptions o;
  for (const auto& f : c.configs) o.configs.emplace_back(f);
  o.overrides = c.set;
  o.maps_dir = c.maps;
  o.limit = c.limit;
  o.offset = c.offset;
  o.difficulty = c.difficulty;
  o.episodes = c.episodes;
  o.seed = c.seed;
  o.jobs = c.jobs;
  o.progress = !common.quiet;
  // Policies are labelled by the config's stem: two configs with one stem would mix.
  for (std::size_t i = 0; i < o.configs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.configs[i].stem() == o.configs[j].stem())
        return fail(make_error(Errc::invalid_input, "--config " + o.configs[i].string() +
                                                        " and " + o.configs[j].string() +
                                                        " share the label '" +
                                                        o.configs[i].stem().string() + "'"));
  const Registry reg = load_registry(common);
  const fs::path out = c.out;
  // The command recorded in summary.* is the run's, with or without --resume or --mpi.
  std::string command = cmdline + " ";
  for (const std::string flag : {" --resume ", " --mpi "})
    for (std::size_t at; (at = command.find(flag)) != std::string::npos;)
      command.erase(at, flag.size() - 1);
  command.pop_back();
  const EvalRunOptions run{command, c.resume, c.trajectories, {}};
  Result<std::vector<EpisodeResult>> results = std::vector<EpisodeResult>{};
  bool mpi = false;
  if (c.mpi) {
#ifdef PEGNAV_WITH_MPI
    mpi = mpi::launched();
    if (!mpi)
      log::note("--mpi: not started by an MPI launcher (mpirun, mpiexec, srun): running as one "
                "rank");
#else
    log::note("--mpi: this pegnav was built without MPI (apt-get install libopenmpi-dev "
              "openmpi-bin, then configure again): running as one rank");
#endif
  }
  if (mpi) {
#ifdef PEGNAV_WITH_MPI
    auto outcome = mpi::run_eval(o, reg, out, run);
    if (!outcome) return fail(outcome.error());
    if (!outcome->writes) return 0;  // rank 0 writes and reports
    results = std::move(outcome->results);
#endif
  } else {
    results = run_eval_in(o, reg, out, run);
  }
  if (!results) return fail(results.error());
  // report.html: pictures first (re-running the worst episodes), then the page. Without its
  // pictures the page is still written, and says so.
  ReportInput report{command, *results, {}};
  if (c.report_pictures > 0) {
    auto pictures = render_thumbnails(
        o, reg, *results, worst_episodes(*results, static_cast<std::size_t>(c.report_pictures)));
    if (pictures)
      report.thumbnails = std::move(*pictures);
    else
      log::warning("report.html without pictures: " + pictures.error().message);
  }
  if (auto w = write_report(report, out / "report.html"); !w) return fail(w.error());
  const auto summary = summarise(*results);
  fmt::print("{:<20} {:>8} {:>6} {:>7} {:>9} {:>12}\n", "policy", "episodes", "SR", "SPL",
             "Avg Map", "decision ms");
  for (const auto& s : summary)
    fmt::print("{:<20} {:>8} {:>6.2f} {:>7.3f} {:>9.1f} {:>12.3f}\n", s.policy, s.episodes, s.sr,
               s.spl, s.avg_map, s.decision_ms);
  fmt::print("wrote {}/episodes.csv, legs.csv, summary.json, summary.md, report.html\n",
             out.string());
  return 0;
}

/// `pegnav train ARGS` runs `pegnav-train ARGS` from the same folder: the trainer links
/// LibTorch, which `pegnav` itself does not load.
int run_trainer(const Common& common, const std::vector<std::string>& args) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto trainer = exe.parent_path() / "pegnav-train";
  if (ec || !std::filesystem::exists(trainer)) {
    log::error(fmt::format(
        "train: this build has no trainer ({} is missing); configure with "
        "-DPEGNAV_WITH_TORCH=ON (needs: apt-get install libtorch-dev)",
        trainer.string()));
    return 2;
  }
  std::vector<std::string> storage{trainer.string()};
  storage.insert(storage.end(), args.begin(), args.end());
  if (common.quiet) storage.emplace_back("--quiet");  // `pegnav --quiet train ...`
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(trainer.c_str(), argv.data());
  log::error(fmt::format("train: cannot run {}: {}", trainer.string(), std::strerror(errno)));
  return 2;
}

/// --map | --difficulty and --seed: the one task of `run` and `figure`.
void add_task_options(CLI::App& cmd, std::string& map, std::string& difficulty,
                      std::uint64_t& seed) {
  auto* m = cmd.add_option("--map", map, "map file: .yaml = ROS map_server map, image = dungeon map");
  cmd.add_option("--difficulty", difficulty, "generated map level")
      ->check(CLI::IsMember({"easy", "medium", "complex"}))
      ->excludes(m);
  cmd.add_option("--seed", seed, "episode seed (goal sampling, generator, noise)");
}

}  // namespace

void add_episode_commands(CLI::App& app, Common& common, Action& action) {
  {
    auto o = std::make_shared<FigureOpts>();
    auto* cmd = app.add_subcommand(
        "figure", "run one task with several configs and draw their episodes side by side");
    cmd->add_option("--config,-c", o->configs, "navigator YAML file (repeatable)")->required();
    add_task_options(*cmd, o->map, o->difficulty, o->seed);
    cmd->add_option("--set", o->set, "override a config key for every config");
    cmd->add_option("--columns", o->columns, "panels per row (default: all in one row)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--side", o->side, "longer side of each panel in pixels (default 480)")
        ->check(CLI::Range(64, 4096));
    cmd->add_option("--out", o->out, "the PNG file to write")->required();
    cmd->callback([&common, &action, o] { action = [&common, o] { return figure_command(common, *o); }; });
  }
  {
    auto o = std::make_shared<RunOpts>();
    auto* cmd = app.add_subcommand("run", "run one episode and write episode.json, "
                                          "trajectory.csv and trajectory.png");
    cmd->add_option("--config,-c", o->config, "navigator YAML file")->required();
    add_task_options(*cmd, o->map, o->difficulty, o->seed);
    cmd->add_option("--start", o->start, "start x,y (metres, map frame)");
    cmd->add_option("--goal", o->goals,
                    "goal x,y (metres, map frame); repeat for a multi-target task visited in order")
        ->allow_extra_args(false);
    cmd->add_option("--set", o->set, "override a config key, e.g. fidelity=waypoint");
    cmd->add_option("--out", o->out, "output directory")->required();
    cmd->add_flag("--frames", o->frames, "also write one picture per decision to DIR/frames/");
    cmd->callback([&common, &action, o] { action = [&common, o] { return run_command(common, *o); }; });
  }
  {
    auto o = std::make_shared<EvalCli>();
    auto* cmd = app.add_subcommand("eval", "run many episodes for one or more configs on "
                                           "identical tasks; write episodes.csv and summaries");
    cmd->add_option("--config,-c", o->configs, "navigator YAML file (repeatable)")->required();
    auto* maps = cmd->add_option("--maps", o->maps, "every image in this folder");
    cmd->add_option("--offset", o->offset,
                    "with --maps: skip the first N maps (natural order), e.g. a held-back split")
        ->check(CLI::NonNegativeNumber)
        ->needs(maps);
    cmd->add_option("--limit", o->limit,
                    "with --maps: only the first N maps (natural order, after --offset)")
        ->check(CLI::PositiveNumber)
        ->needs(maps);
    auto* diff = cmd->add_option("--difficulty", o->difficulty, "generated map level")
                     ->check(CLI::IsMember({"easy", "medium", "complex"}))
                     ->excludes(maps);
    cmd->add_option("--episodes", o->episodes, "episodes on generated maps")
        ->check(CLI::PositiveNumber)
        ->needs(diff);
    cmd->add_option("--seed", o->seed, "base seed: episode i uses seed + i");
    cmd->add_option("--jobs,-j", o->jobs, "parallel episodes (default: number of cores)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--trajectories", o->trajectories,
                  "also write trajectories/<policy>/<episode>.csv");
    cmd->add_flag("--mpi", o->mpi,
                  "spread the episodes over the ranks of an MPI job (mpirun -n K pegnav eval "
                  "--mpi ...); rank 0 writes the outputs");
    cmd->add_option("--report-pictures", o->report_pictures,
                    "worst episodes per policy drawn in report.html, re-run for the purpose "
                    "(default 2; 0: none)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--set", o->set, "override a config key for every config");
    cmd->add_option("--out", o->out, "output directory")->required();
    cmd->add_flag("--resume", o->resume,
                  "continue the run in --out (killed or not): finished episodes are kept; the "
                  "arguments must be the same");
    cmd->callback([&common, &action, o] {
      action = [&common, o] { return eval_command(common, *o, common.command_line); };
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "train", "train the learned frontier policy (discrete SAC); `pegnav train --help` "
                 "lists its options: --config C --out DIR [--episodes N] [--maps DIR] "
                 "[--resume] [--seed S]");
    // Everything after `train` goes to pegnav-train, --help included.
    cmd->prefix_command();
    cmd->fallthrough(false);  // the app's fallthrough would hand pegnav-train's options back up
    cmd->set_help_flag();
    cmd->callback([&common, &action, cmd] {
      auto args = cmd->remaining();
      action = [&common, args] { return run_trainer(common, args); };
    });
  }
}

}  // namespace pegnav::cli
