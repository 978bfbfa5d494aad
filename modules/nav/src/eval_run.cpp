// `pegnav eval --out DIR [--resume]`: an evaluation that a kill at any moment does not lose.
#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/nav/files.hpp"

namespace pegnav {

namespace fs = std::filesystem;

namespace {

constexpr int manifest_format = 1;

/// What makes two runs the same run: everything but --jobs, --resume and the progress bar.
Result<nlohmann::ordered_json> manifest(const EvalOptions& o, const EvalRunOptions& run,
                                        const std::vector<EvalTask>& tasks) {
  nlohmann::ordered_json j;
  j["format"] = manifest_format;
  j["command"] = run.command;
  auto configs = nlohmann::ordered_json::array();
  for (const auto& c : o.configs) {
    auto cfg = eval_config(c, o);
    if (!cfg) return std::move(cfg).error();
    configs.push_back({{"file", c.string()}, {"resolved", to_yaml(*cfg)}});
  }
  j["config"] = configs;
  j["set"] = o.overrides;
  j["maps"] = o.maps_dir.string();
  j["offset"] = o.offset;
  j["limit"] = o.limit;
  j["difficulty"] = o.difficulty;
  j["episodes"] = o.episodes;
  j["seed"] = o.seed;
  j["trajectories"] = run.trajectories;
  auto maps = nlohmann::ordered_json::array();
  for (const auto& t : tasks) maps.push_back(t.map);
  j["tasks"] = maps;
  return j;
}

/// The first difference between the run in `dir` and this one, in the command's words.
std::optional<std::string> difference(const nlohmann::json& was, const nlohmann::json& now) {
  for (const char* key : {"format", "set", "maps", "offset", "limit", "difficulty", "episodes",
                          "seed", "trajectories"})
    if (was.value(key, nlohmann::json()) != now[key])
      return fmt::format("--{} was {} and is now {}", key, was.value(key, nlohmann::json()).dump(),
                         now[key].dump());
  const auto& wc = was.value("config", nlohmann::json::array());
  const auto& nc = now["config"];
  if (wc.size() != nc.size())
    return fmt::format("it had {} --config and now has {}", wc.size(), nc.size());
  for (std::size_t i = 0; i < nc.size(); ++i) {
    if (wc[i].value("file", "") != nc[i]["file"])
      return fmt::format("--config {} was {}", nc[i]["file"].get<std::string>(),
                         wc[i].value("file", ""));
    if (wc[i].value("resolved", "") != nc[i]["resolved"])
      return fmt::format("--config {} has changed since the run started (resolved config differs)",
                         nc[i]["file"].get<std::string>());
  }
  if (was.value("tasks", nlohmann::json()) != now["tasks"])
    return "the task list differs (the maps folder changed)";
  return std::nullopt;
}

/// One record of legs.csv: its key and its text (line end included).
struct LegLine {
  std::string policy;
  std::size_t episode = 0, leg = 0;
  std::string text;
};

std::optional<std::size_t> to_index(const std::string& s) {
  std::size_t v = 0;
  if (!csv::number(s, v)) return std::nullopt;
  return v;
}

/// The complete records of legs.csv after its header; an unfinished last one (an append cut
/// short by a kill) is left out. A record that is not one, or a leg twice, is refused.
Result<std::vector<LegLine>> read_legs(const fs::path& file) {
  auto text = files::read(file);
  if (!text) return std::move(text).error();
  const std::string_view header = legs_csv_header;
  const auto columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  std::vector<LegLine> out;
  std::set<std::tuple<std::string, std::size_t, std::size_t>> seen;
  std::vector<std::string> fields;
  std::size_t pos = 0, line = 0;
  auto bad = [&] {
    return make_error(Errc::invalid_input,
                      fmt::format("{}: line {}: not a legs.csv record, or a leg twice (cannot "
                                  "resume: fix or remove the file)",
                                  file.string(), line));
  };
  for (;;) {
    if (pos >= text->size()) break;
    const std::size_t begin = pos;
    const auto r = csv::next_record(*text, pos, fields);
    ++line;
    if (r == csv::Read::unfinished) break;
    const std::string_view record = std::string_view(*text).substr(begin, pos - begin);
    if (r == csv::Read::bad_quote || (line == 1 && !record.starts_with(legs_csv_header)))
      return bad();
    if (line == 1) continue;
    const auto episode = fields.size() == columns ? to_index(fields[0]) : std::nullopt;
    const auto leg = fields.size() == columns ? to_index(fields[4]) : std::nullopt;
    if (!episode || !leg || !seen.insert({fields[3], *episode, *leg}).second) return bad();
    out.push_back({fields[3], *episode, *leg, std::string(record)});
  }
  return out;
}

Result<void> write_legs(const fs::path& file, const std::vector<LegLine>& lines) {
  std::string text = std::string(legs_csv_header) + "\n";
  for (const auto& l : lines) text += l.text;
  return files::write_atomically(file, text);
}

fs::path trajectory_file(const fs::path& dir, const EpisodeResult& r) {
  return dir / "trajectories" / r.policy / (std::to_string(r.episode) + ".csv");
}

/// An `eval_record` taken apart: its episodes.csv line (and the row it reads as), its legs.csv
/// lines, its trajectory.csv text (empty when it has none).
struct RecordParts {
  std::string line, legs, trajectory;
  EpisodeResult row;
};

Result<RecordParts> split_record(std::string_view record, const std::string& header) {
  auto bad = [](const std::string& why) {
    return make_error(Errc::invalid_input, "an episode from another process: " + why);
  };
  const auto eol = record.find('\n');
  std::size_t n[3] = {};
  const std::string lengths(record.substr(0, std::min(eol, record.size())));
  if (eol == std::string_view::npos ||
      std::sscanf(lengths.c_str(), "%zu %zu %zu", &n[0], &n[1], &n[2]) != 3)
    return bad("no length line");
  if (eol + 1 + n[0] + n[1] + n[2] != record.size()) return bad("lengths do not add up");
  RecordParts p;
  p.line = std::string(record.substr(eol + 1, n[0]));
  p.legs = std::string(record.substr(eol + 1 + n[0], n[1]));
  p.trajectory = std::string(record.substr(eol + 1 + n[0] + n[1], n[2]));
  auto parsed = parse_episodes_csv(header + p.line);
  if (!parsed || parsed->rows.size() != 1 || parsed->torn)
    return bad(parsed ? "not one episodes.csv line" : parsed.error().message);
  p.row = std::move(parsed->rows[0]);
  return p;
}

}  // namespace

std::string eval_record(const EpisodeResult& r, bool trajectory) {
  const std::string line = episodes_csv_row(r), legs = legs_csv_rows(r),
                    path = trajectory ? trajectory_csv(r) : std::string();
  return fmt::format("{} {} {}\n", line.size(), legs.size(), path.size()) + line + legs + path;
}

Result<std::vector<EpisodeResult>> run_eval_in(const EvalOptions& options, const Registry& registry,
                                               const fs::path& dir, const EvalRunOptions& run) {
  auto tasks = eval_tasks(options);
  if (!tasks) return std::move(tasks).error();
  auto now = manifest(options, run, *tasks);
  if (!now) return std::move(now).error();
  const fs::path manifest_file = dir / "eval.json", csv = dir / "episodes.csv",
                 legs = dir / "legs.csv";
  const std::string header =
      fmt::format("{},{}\n", episodes_csv_header, episodes_csv_status_columns);
  EvalOptions o = options;
  std::string command = run.command;
  std::error_code ec;

  bool fresh = true;
  if (run.resume && fs::exists(manifest_file, ec)) {
    auto text = files::read(manifest_file);
    if (!text) return std::move(text).error();
    const auto was = nlohmann::json::parse(*text, nullptr, false);
    if (was.is_discarded() || !was.is_object())
      return make_error(Errc::invalid_input,
                        manifest_file.string() + ": not a pegnav eval manifest");
    if (auto d = difference(was, *now))
      return make_error(Errc::invalid_input,
                        fmt::format("--resume: {} is another run: {}", dir.string(), *d));
    command = was.value("command", command);
    (*now)["command"] = command;
    fresh = false;
  } else if (run.resume && fs::exists(csv, ec)) {
    return make_error(
        Errc::invalid_input,
        fmt::format("--resume: {} has no eval.json: not a run to resume", csv.string()));
  }

  if (fresh) {
    // The manifest comes first: an episodes.csv never exists without it.
    fs::remove(csv, ec);
    fs::remove(legs, ec);
    if (auto w = files::write_atomically(manifest_file, now->dump(2) + "\n"); !w) return w.error();
  } else if (fs::exists(csv, ec)) {
    auto text = files::read(csv);
    if (!text) return std::move(text).error();
    auto parsed = parse_episodes_csv(*text);
    if (!parsed)
      return make_error(Errc::invalid_input, csv.string() + ": " + parsed.error().message +
                                                 " (cannot resume: fix or remove the file)");
    if (parsed->complete_bytes == 0) {
      fs::remove(csv, ec);  // not even a complete header
    } else if (!parsed->current_header) {
      // An older run's columns: rewritten in this version's (its complete rows kept), so
      // that the lines appended below match the header.
      if (auto w = write_episodes_csv(parsed->rows, csv); !w) return w.error();
    } else if (parsed->torn) {
      fs::resize_file(csv, parsed->complete_bytes, ec);
      if (ec) return make_error(Errc::io, csv.string() + ": cannot drop its torn last line");
    }
    std::set<std::pair<std::string, std::size_t>> seen;
    for (auto& r : parsed->rows) {
      if (r.episode >= tasks->size() || r.map != (*tasks)[r.episode].map)
        return make_error(
            Errc::invalid_input,
            fmt::format("--resume: {}: episode {} ({}) is not in this run's task list",
                        csv.string(), r.episode, r.map));
      if (!seen.insert({r.policy, r.episode}).second)
        return make_error(Errc::invalid_input, fmt::format("--resume: {}: episode {} of {} twice",
                                                           csv.string(), r.episode, r.policy));
    }
    o.done = std::move(parsed->rows);
  }
  if (!fresh) {
    // The legs of the finished episodes stay; those of an episode whose line is not in
    // episodes.csv (killed in between) go, and it runs again.
    std::vector<LegLine> kept;
    if (fs::exists(legs, ec)) {
      auto lines = read_legs(legs);
      if (!lines) return std::move(lines).error();
      std::set<std::pair<std::string, std::size_t>> finished;
      for (const auto& r : o.done) finished.insert({r.policy, r.episode});
      for (auto& l : *lines)
        if (finished.contains({l.policy, l.episode})) kept.push_back(std::move(l));
    }
    if (auto w = write_legs(legs, kept); !w) return w.error();
  }
  if (!fs::exists(csv, ec))
    if (auto w = files::append(csv, header); !w) return w.error();
  if (!fs::exists(legs, ec))
    if (auto w = files::append(legs, std::string(legs_csv_header) + "\n"); !w) return w.error();

  // Each finished episode: its trajectory, its legs, then its line (so a line implies both),
  // one at a time whether it ran here or elsewhere.
  std::mutex writing;
  o.on_result = [&](const EpisodeResult& r) -> Result<void> {
    std::lock_guard lock(writing);
    if (run.trajectories)
      if (auto w = write_trajectory_csv(r, trajectory_file(dir, r)); !w) return w;
    if (const std::string rows = legs_csv_rows(r); !rows.empty())
      if (auto w = files::append(legs, rows); !w) return w;
    return files::append(csv, episodes_csv_row(r));
  };
  o.keep_trajectories = false;  // written above; the rows below come from the file
  std::optional<Result<void>> remote;
  std::jthread elsewhere;
  if (run.elsewhere) {
    const EvalRunOptions::Append append = [&](std::string_view record) -> Result<void> {
      auto parts = split_record(record, header);
      if (!parts) return std::move(parts).error();
      std::lock_guard lock(writing);
      if (run.trajectories && !parts->trajectory.empty())
        if (auto w = files::write_atomically(trajectory_file(dir, parts->row), parts->trajectory);
            !w)
          return w;
      if (!parts->legs.empty())
        if (auto w = files::append(legs, parts->legs); !w) return w;
      return files::append(csv, parts->line);
    };
    elsewhere = std::jthread([&, append](std::stop_token stop) {
      remote = run.elsewhere(stop, o.done, append);
    });
  }
  auto results = run_eval(o, registry);
  if (elsewhere.joinable()) {
    if (!results) elsewhere.request_stop();
    elsewhere.join();
  }
  if (!results) return results;
  if (remote && !*remote) return std::move(*remote).error();

  // The final form, from the file as written: the same for a resumed and an uninterrupted run.
  auto text = files::read(csv);
  if (!text) return std::move(text).error();
  auto parsed = parse_episodes_csv(*text);
  if (!parsed) return make_error(Errc::internal, csv.string() + ": " + parsed.error().message);
  std::map<std::string, std::size_t> config_index;
  for (std::size_t c = 0; c < o.configs.size(); ++c) config_index[o.configs[c].stem().string()] = c;
  auto& rows = parsed->rows;
  std::sort(rows.begin(), rows.end(), [&](const EpisodeResult& a, const EpisodeResult& b) {
    return std::pair(config_index[a.policy], a.episode) <
           std::pair(config_index[b.policy], b.episode);
  });
  if (rows.size() != results->size())
    return make_error(Errc::internal, fmt::format("{}: {} episodes written for {} run",
                                                  csv.string(), rows.size(), results->size()));
  if (auto w = write_episodes_csv(rows, csv); !w) return w.error();
  auto leg_lines = read_legs(legs);
  if (!leg_lines) return std::move(leg_lines).error();
  std::stable_sort(leg_lines->begin(), leg_lines->end(), [&](const LegLine& a, const LegLine& b) {
    return std::tuple(config_index[a.policy], a.episode, a.leg) <
           std::tuple(config_index[b.policy], b.episode, b.leg);
  });
  if (auto w = write_legs(legs, *leg_lines); !w) return w.error();
  if (auto w = write_summaries(summarise(rows), dir, command, paired_spl(rows)); !w)
    return w.error();
  return std::move(rows);
}

}  // namespace pegnav
