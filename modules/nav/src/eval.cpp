#include "pegnav/nav/eval.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <tuple>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "pegnav/core/log.hpp"
#include "pegnav/core/parallel.hpp"
#include "pegnav/core/progress.hpp"
#include "pegnav/nav/files.hpp"

namespace pegnav {

namespace fs = std::filesystem;

Result<std::vector<EvalTask>> eval_tasks(const EvalOptions& o) {
  std::vector<EvalTask> tasks;
  if (!o.maps_dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(o.maps_dir, ec))
      return make_error(Errc::invalid_input, o.maps_dir.string() + ": not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(o.maps_dir, ec)) {
      auto ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (e.is_regular_file() && (ext == ".png" || ext == ".pgm")) files.push_back(e.path());
    }
    // Natural order (img_2 before img_10) so that episode numbers read like the file names.
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      const auto sa = a.filename().string(), sb = b.filename().string();
      return std::pair(sa.size(), sa) < std::pair(sb.size(), sb);
    });
    if (files.empty())
      return make_error(Errc::invalid_input, o.maps_dir.string() + ": no .png or .pgm map in it");
    if (o.offset > 0) {
      if (static_cast<std::size_t>(o.offset) >= files.size())
        return make_error(Errc::invalid_input,
                          fmt::format("--offset {} skips all {} maps of {}", o.offset,
                                      files.size(), o.maps_dir.string()));
      files.erase(files.begin(), files.begin() + o.offset);
    }
    if (o.limit > 0 && files.size() > static_cast<std::size_t>(o.limit))
      files.resize(static_cast<std::size_t>(o.limit));
    for (std::size_t i = 0; i < files.size(); ++i)
      tasks.push_back({i, files[i].string(), files[i].string(), o.seed + i});
  } else {
    if (o.difficulty.empty() || o.episodes <= 0)
      return make_error(Errc::invalid_input, "give --maps DIR or --difficulty D --episodes N");
    for (std::size_t i = 0; i < static_cast<std::size_t>(o.episodes); ++i)
      tasks.push_back(
          {i, fmt::format("generated:{}:{}", o.difficulty, o.seed + i), "", o.seed + i});
  }
  return tasks;
}

Result<NavigatorConfig> eval_config(const fs::path& file, const EvalOptions& o) {
  auto cfg = load_navigator_config(file, o.overrides);
  if (!cfg) return cfg;
  auto& ms = cfg->map_source;
  if (!o.maps_dir.empty()) {
    if (ms.plugin != "dungeon_png") ms.values.clear();
    ms.plugin = "dungeon_png";
  } else {
    if (ms.plugin != "dungeon_generator") ms.values.clear();
    ms.plugin = "dungeon_generator";
    ms.values["difficulty"] = ParamValue{o.difficulty, "", 0};
  }
  return cfg;
}

Result<std::vector<EpisodeResult>> run_eval(const EvalOptions& o, const Registry& registry) {
  auto tasks = eval_tasks(o);
  if (!tasks) return std::move(tasks).error();
  std::vector<NavigatorConfig> configs;
  for (const auto& c : o.configs) {
    auto cfg = eval_config(c, o);
    if (!cfg) return std::move(cfg).error();
    // Compose once up front so that bad configs fail before any episode runs.
    auto p = compose(*cfg, registry);
    if (!p) return std::move(p).error();
    for (const auto& note : p->notes) log::note(note);
    if (log::enabled(log::Level::debug))
      log::debug(fmt::format("{}: {}, {}, {}, {}", c.string(), p->graph_extractor_info.name,
                             p->frontier_policy_info.name, p->global_planner_info.name,
                             p->motion_controller_info.name));
    configs.push_back(std::move(*cfg));
  }
  const std::size_t n_tasks = tasks->size(), n = n_tasks * configs.size();
  std::vector<EpisodeResult> results(n);
  std::vector<char> finished(n, 0);
  for (const auto& r : o.done)
    for (std::size_t c = 0; c < configs.size(); ++c)
      if (r.policy == configs[c].name && r.episode < n_tasks) {
        results[c * n_tasks + r.episode] = r;
        finished[c * n_tasks + r.episode] = 1;
      }
  std::size_t to_run = 0;
  for (std::size_t i = 0; i < n; ++i)
    to_run += !finished[i] && i % std::max<std::size_t>(o.shards, 1) == o.shard;
  ProgressBar progress(static_cast<std::int64_t>(to_run), "episodes", o.progress);
  std::mutex result_mutex;
  std::int64_t ran = 0, succeeded = 0;  // guarded by result_mutex

  ThreadPool pool(static_cast<std::size_t>(std::max(o.jobs, 0)));
  // One pipeline per worker and config, composed on first use.
  std::vector<std::vector<std::optional<Pipeline>>> pipelines(pool.size());
  for (auto& w : pipelines) w.resize(configs.size());
  auto episode = [&](std::size_t worker, std::size_t item) -> Result<void> {
    if (finished[item] || item % std::max<std::size_t>(o.shards, 1) != o.shard) return ok();
    const std::size_t c = item / n_tasks, t = item % n_tasks;
    const EvalTask& task = (*tasks)[t];
    auto& pipeline = pipelines[worker][c];
    if (!pipeline) {
      auto p = compose(configs[c], registry);
      if (!p) return std::move(p).error();
      pipeline = std::move(*p);
    }
    Pipeline& p = *pipeline;
    EpisodeRequest req;
    req.seed = task.seed;
    req.map_path = task.map_path;
    // A map that does not load, like a plugin that fails, is a failed episode.
    auto scenario = p.map_source->load(req);
    EpisodeResult r;
    if (!scenario) {
      r.status = EpisodeStatus::error;
      r.reason = "map source: " + scenario.error().message;
    } else {
      try {
        r = run_episode(p, *scenario, task.seed);
      } catch (const std::exception& e) {
        r = EpisodeResult{};
        r.status = EpisodeStatus::error;
        r.reason = std::string("episode: ") + e.what();
      }
    }
    r.map = task.map;
    r.episode = task.episode;
    r.seed = task.seed;
    r.policy = configs[c].name;
    {
      std::lock_guard lock(result_mutex);
      ++ran;
      succeeded += r.success ? 1 : 0;
      progress.update(ran, fmt::format("success {:.2f}", static_cast<double>(succeeded) /
                                                              static_cast<double>(ran)));
      if (o.on_result)
        if (auto w = o.on_result(r); !w) return w;  // the others stop after their episode
    }
    // Frees the samples (`r.trajectory = {}` would pick the initializer-list assignment, which
    // empties the vector but keeps its capacity).
    if (!o.keep_trajectories) r.trajectory = std::vector<TrajectorySample>();
    results[item] = std::move(r);
    return ok();
  };
  if (auto r = pool.for_each(n, episode); !r) return std::move(r).error();
  return results;
}

Result<void> write_episodes_csv(const std::vector<EpisodeResult>& results, const fs::path& file) {
  std::string text = fmt::format("{},{}\n", episodes_csv_header, episodes_csv_status_columns);
  for (const auto& r : results) text += episodes_csv_row(r);
  return files::write_atomically(file, text);
}

std::vector<PolicySummary> summarise(const std::vector<EpisodeResult>& results) {
  std::vector<PolicySummary> out;
  std::map<std::string, std::size_t> index;
  std::vector<std::size_t> succeeded;
  std::vector<std::map<std::pair<std::string, std::string>, std::size_t>> failures;
  for (const auto& r : results) {
    auto [it, fresh] = index.try_emplace(r.policy, out.size());
    if (fresh) {
      PolicySummary s;
      s.policy = r.policy;
      out.push_back(std::move(s));
      succeeded.push_back(0);
      failures.emplace_back();
    }
    if (!r.success) ++failures[it->second][{std::string(to_string(r.status)), r.reason}];
    auto& s = out[it->second];
    ++s.episodes;
    s.sr += r.success ? 1.0 : 0.0;
    s.spl += r.spl;
    s.decision_ms += r.decision_ms_mean;
    s.path_length_m += r.path_length_m;
    s.collisions += r.collisions;
    s.crowd_contacts += r.crowd_contacts;
    if (r.success) {
      s.avg_map += r.avg_map_nodes;
      ++succeeded[it->second];
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    auto& s = out[i];
    const auto n = static_cast<double>(s.episodes);
    s.sr /= n;
    s.spl /= n;
    s.decision_ms /= n;
    s.path_length_m /= n;
    s.avg_map = succeeded[i] ? s.avg_map / static_cast<double>(succeeded[i]) : 0.0;
    for (const auto& [key, count] : failures[i])
      s.failures.push_back({key.first, key.second, count});
    std::stable_sort(s.failures.begin(), s.failures.end(),
                     [](const auto& a, const auto& b) { return a.episodes > b.episodes; });
  }
  return out;
}

std::pair<double, double> bootstrap_mean_ci(std::span<const double> values) {
  const auto n = values.size();
  if (n == 0) return {0.0, 0.0};
  constexpr int resamples = 10000;
  std::mt19937_64 rng(0);
  std::vector<double> means(resamples);
  for (auto& m : means) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      s += values[static_cast<std::size_t>(((rng() >> 32) * static_cast<std::uint64_t>(n)) >> 32)];
    m = s / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  return {means[resamples / 40], means[resamples - 1 - resamples / 40]};
}

std::vector<PairedSpl> paired_spl(const std::vector<EpisodeResult>& results) {
  // SPL per policy (in order of appearance) and episode.
  std::vector<std::string> policies;
  std::map<std::string, std::map<std::size_t, double>> spl;
  for (const auto& r : results) {
    if (!spl.count(r.policy)) policies.push_back(r.policy);
    spl[r.policy][r.episode] = r.spl;
  }
  std::vector<PairedSpl> out;
  if (policies.size() < 2) return out;
  const auto& first = spl[policies[0]];
  for (std::size_t k = 1; k < policies.size(); ++k) {
    PairedSpl p;
    p.first = policies[0];
    p.other = policies[k];
    std::vector<double> d;
    for (const auto& [episode, v] : spl[policies[k]])
      if (auto it = first.find(episode); it != first.end()) d.push_back(it->second - v);
    p.episodes = d.size();
    if (d.empty()) {
      out.push_back(p);
      continue;
    }
    double sum = 0.0;
    for (double x : d) {
      sum += x;
      p.better += x > 1e-9;
      p.worse += x < -1e-9;
    }
    p.mean_diff = sum / static_cast<double>(d.size());
    std::tie(p.ci_low, p.ci_high) = bootstrap_mean_ci(d);
    out.push_back(p);
  }
  return out;
}

Result<void> write_summaries(const std::vector<PolicySummary>& summary, const fs::path& dir,
                             const std::string& command, const std::vector<PairedSpl>& paired) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  nlohmann::ordered_json j;
  j["command"] = command;
  j["policies"] = nlohmann::ordered_json::array();
  for (const auto& s : summary) {
    auto failures = nlohmann::ordered_json::array();
    for (const auto& f : s.failures)
      failures.push_back({{"status", f.status}, {"reason", f.reason}, {"episodes", f.episodes}});
    j["policies"].push_back({{"policy", s.policy},
                             {"episodes", s.episodes},
                             {"sr", s.sr},
                             {"spl", s.spl},
                             {"avg_map", s.avg_map},
                             {"decision_ms", s.decision_ms},
                             {"path_length_m", s.path_length_m},
                             {"collisions", s.collisions},
                             {"crowd_contacts", s.crowd_contacts},
                             {"failures", failures}});
  }
  if (!paired.empty()) {
    j["paired_spl"] = nlohmann::ordered_json::array();
    for (const auto& p : paired)
      j["paired_spl"].push_back({{"first", p.first},
                                 {"other", p.other},
                                 {"episodes", p.episodes},
                                 {"mean_diff", p.mean_diff},
                                 {"ci95", {p.ci_low, p.ci_high}},
                                 {"better", p.better},
                                 {"worse", p.worse}});
  }
  if (auto w = files::write_atomically(dir / "summary.json", j.dump(2) + "\n"); !w) return w;
  std::ostringstream md;
  md << "| Policy | Episodes | SR | SPL | Avg Map* | Decision (ms) | Path (m) | Collisions | "
        "Crowd contacts** |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary)
    md << fmt::format("| {} | {} | {:.2f} | {:.3f} | {:.1f} | {:.3f} | {:.1f} | {} | {} |\n",
                      s.policy, s.episodes, s.sr, s.spl, s.avg_map, s.decision_ms,
                      s.path_length_m, s.collisions, s.crowd_contacts);
  md << "\n\\* Avg Map: mean policy-input size, over the succeeded episodes. \\*\\* A moving "
        "disc walked into the robot (not counted as the robot's collision).\n";
  if (std::any_of(summary.begin(), summary.end(),
                  [](const auto& s) { return !s.failures.empty(); })) {
    md << "\nEpisodes that did not succeed, by status and reason:\n\n"
          "| Policy | Status | Reason | Episodes |\n|---|---|---|---|\n";
    for (const auto& s : summary)
      for (const auto& f : s.failures) {
        std::string reason = f.reason;
        for (auto& ch : reason)
          if (ch == '\n' || ch == '\r') ch = ' ';
        std::string escaped;
        for (char ch : reason) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
        md << fmt::format("| {} | {} | {} | {} |\n", s.policy, f.status, escaped, f.episodes);
      }
  }
  if (!paired.empty()) {
    md << "\nPaired SPL difference of " << paired.front().first
       << " against each policy on the same episodes (95 % bootstrap interval; better / worse: "
          "episodes where "
       << paired.front().first << " is ahead / behind):\n\n"
       << "| Against | Episodes | SPL difference | 95 % interval | Better | Worse |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& p : paired)
      md << fmt::format("| {} | {} | {:+.4f} | [{:+.4f}, {:+.4f}] | {} | {} |\n", p.other,
                        p.episodes, p.mean_diff, p.ci_low, p.ci_high, p.better, p.worse);
  }
  md << "\nCommand: `" << command << "`\n";
  return files::write_atomically(dir / "summary.md", md.str());
}

}  // namespace pegnav
