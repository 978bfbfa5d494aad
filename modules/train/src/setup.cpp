#include "setup.hpp"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>

#include "pegnav/core/random.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/nav/files.hpp"

namespace pegnav::train::detail::setup {

namespace fs = std::filesystem;

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::size_t pos = 0;
  if (csv::next_record(line + "\n", pos, f) != csv::Read::record) f.clear();
  return f;
}


Result<Setup> load_setup(const TrainOptions& o) {
  auto cfg = load_navigator_config(o.config, o.overrides);
  if (!cfg) return std::move(cfg).error();
  auto tp = parse_params<TrainParams>(cfg->training);
  if (!tp) return std::move(tp).error();
  if (o.episodes > 0) tp->episodes = o.episodes;
  return Setup{std::move(*cfg), *tp};
}


Result<Tasks> make_tasks(const TrainOptions& o, const TrainParams& tp, NavigatorConfig& cfg) {
  const fs::path maps = !o.maps.empty() ? o.maps : fs::path(tp.maps);
  Tasks t;
  if (!maps.empty()) {
    EvalOptions eo;
    eo.maps_dir = maps;
    auto files = eval_tasks(eo);
    if (!files) return std::move(files).error();
    const auto n = static_cast<std::int64_t>(files->size());
    if (n - tp.holdout < 1)
      return make_error(Errc::invalid_input,
                        fmt::format("{}: {} maps, but training.holdout holds back {}: nothing "
                                    "left to train on",
                                    maps.string(), n, tp.holdout));
    const std::int64_t val_end = n - tp.holdout + (tp.holdout + 1) / 2;
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& f = (*files)[static_cast<std::size_t>(i)];
      Task task{f.map, f.map_path, 0};
      if (i < n - tp.holdout)
        t.train.push_back(task);
      else if (i < val_end)
        t.validation.push_back(task);
    }
    if (t.validation.empty() && tp.eval_every > 0)
      return make_error(Errc::invalid_input,
                        fmt::format("{}: training.holdout {} leaves no validation map for the "
                                    "periodic evaluation (hold back at least 2, or set "
                                    "training.eval_every: 0)",
                                    maps.string(), tp.holdout));
    auto& ms = cfg.map_source;
    if (ms.plugin != "dungeon_png") ms.values.clear();
    ms.plugin = "dungeon_png";
  } else if (cfg.map_source.plugin.empty()) {
    return make_error(Errc::invalid_input,
                      o.config.string() + ": no training maps (give --maps DIR, training.maps, "
                                          "or a navigator.map_source)");
  }
  if (t.validation.empty())
    for (std::int64_t i = 0; i < tp.eval_episodes; ++i)
      t.validation.push_back(
          {fmt::format("validation:{}", i), "", (1ULL << 62) + static_cast<std::uint64_t>(i)});
  if (static_cast<std::int64_t>(t.validation.size()) > tp.eval_episodes)
    t.validation.resize(static_cast<std::size_t>(tp.eval_episodes));
  return t;
}

Result<void> prepare_run_dir(const TrainOptions& o) {
  const fs::path ckpt = o.out / run_files::checkpoint;
  if (o.resume && !fs::exists(ckpt))
    return make_error(Errc::invalid_input,
                      (o.out).string() + ": --resume, but there is no " +
                          std::string(run_files::checkpoint) + " to continue from");
  if (!o.resume && fs::exists(ckpt))
    return make_error(Errc::invalid_input,
                      o.out.string() + ": already holds a training run (use --resume to continue "
                                       "it, or another --out)");
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return make_error(Errc::io, o.out.string() + ": " + ec.message());
  return ok();
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

TaskOf training_tasks(std::vector<Task> train, std::uint64_t run_seed) {
  return [train = std::move(train), run_seed](std::int64_t i) {
    const std::uint64_t seed = derive_seed(run_seed, static_cast<std::uint64_t>(i));
    if (train.empty())
      return Task{fmt::format("generated:{}", seed % (1ULL << 40)), "", seed % (1ULL << 40)};
    Task t = train[seed % train.size()];
    t.seed = seed;
    return t;
  };
}

Result<void> truncate_csv(const fs::path& file, std::int64_t last, const char* header) {
  std::ifstream in(file);
  std::vector<std::string> keep{header};
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    try {
      if (!line.empty() && std::stoll(line.substr(0, line.find(','))) <= last &&
          split_csv(line).size() == split_csv(header).size())
        keep.push_back(line);
    } catch (const std::exception&) {
    }
  }
  in.close();
  std::string text;
  for (const auto& k : keep) text += k + "\n";
  return files::write_atomically(file, text);
}

Result<void> start_logs(const fs::path& run, std::span<const RunLog> logs, bool resume,
                        std::int64_t checkpoint_episodes) {
  for (const auto& [file, header] : logs) {
    auto r = resume ? truncate_csv(run / file, checkpoint_episodes, header)
                    : files::write_atomically(run / file, std::string(header) + "\n");
    if (!r) return r;
  }
  return ok();
}

Result<void> write_run_config(const fs::path& run, const NavigatorConfig& cfg,
                              std::int64_t episodes) {
  return files::write_atomically(
      run / run_files::config,
      "# Resolved training configuration of this run (pegnav train)\n" + to_yaml(cfg) +
          "# effective training parameters\n# episodes: " + std::to_string(episodes) + "\n");
}

double best_validation_spl(const fs::path& run) {
  double best = -1.0;
  std::ifstream ev(run / run_files::eval_csv);
  std::string line;
  std::getline(ev, line);
  while (std::getline(ev, line)) {
    const auto f = split_csv(line);
    if (f.size() != 7) continue;
    try {
      best = std::max(best, std::stod(f[4]));
    } catch (const std::exception&) {  // a row torn by a kill: truncate_csv drops it on resume
    }
  }
  return best;
}

void plot_run_curves(const fs::path& run, std::int64_t episodes) {
  if (episodes < 1) return;
  if (write_curves({run}, run / "plot", std::max<std::int64_t>(1, episodes / 60))) {
    std::error_code ec;
    fs::rename(run / "plot" / run_files::curves_png, run / run_files::curves_png, ec);
    fs::remove_all(run / "plot", ec);
  }
}

}  // namespace pegnav::train::detail::setup
