// episodes.csv: one line per episode, RFC 4180 quoting (nav/csv.hpp), and a reader that
// tells a torn last line (an append cut short by a kill) from a damaged file.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include <fmt/core.h>

#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/eval.hpp"

namespace pegnav {

namespace {

constexpr std::size_t pinned_columns = 20, status_columns = 22, all_columns = 23;

Result<EpisodeResult> to_result(const std::vector<std::string>& f, std::size_t line) {
  // clang-format off
  static constexpr std::array<std::string_view, all_columns> names = {
      "episode", "map", "seed", "policy", "resolution_m", "start_x", "start_y", "goal_x",
      "goal_y", "success", "steps", "decisions", "path_length_m", "shortest_length_m", "spl",
      "avg_map_nodes", "explored_area_m2", "wall_ms", "decision_ms_mean", "collisions",
      "status", "reason", "crowd_contacts"};
  // clang-format on
  EpisodeResult r;
  Point2 goal;
  int success = 0;
  std::size_t bad = all_columns;
  auto u = [&](std::size_t i, auto& v) {
    if (!csv::number(f[i], v) && bad == all_columns) bad = i;
  };
  auto d = [&](std::size_t i, double& v) {
    if ((!csv::number(f[i], v) || !std::isfinite(v)) && bad == all_columns) bad = i;
  };
  u(0, r.episode);
  r.map = f[1];
  u(2, r.seed);
  r.policy = f[3];
  d(4, r.resolution_m);
  d(5, r.start.x);
  d(6, r.start.y);
  d(7, goal.x);
  d(8, goal.y);
  u(9, success);
  u(10, r.steps);
  u(11, r.decisions);
  d(12, r.path_length_m);
  d(13, r.shortest_length_m);
  d(14, r.spl);
  d(15, r.avg_map_nodes);
  d(16, r.explored_area_m2);
  d(17, r.wall_ms);
  d(18, r.decision_ms_mean);
  u(19, r.collisions);
  if (bad == all_columns && success != 0 && success != 1) bad = 9;
  if (f.size() >= status_columns) {
    bool known = false;
    for (auto s : {EpisodeStatus::reached, EpisodeStatus::timeout, EpisodeStatus::unreachable,
                   EpisodeStatus::stuck, EpisodeStatus::error})
      if (f[20] == to_string(s)) {
        r.status = s;
        known = true;
      }
    if (!known && bad == all_columns) bad = 20;
    r.reason = f[21];
  }
  if (f.size() == all_columns) u(22, r.crowd_contacts);
  if (bad != all_columns)
    return make_error(Errc::invalid_input,
                      fmt::format("line {}: {} '{}' is not valid", line, names[bad], f[bad]));
  r.success = success == 1;
  r.goals = {goal};
  return r;
}

}  // namespace

std::string episodes_csv_row(const EpisodeResult& r) {
  const Point2 goal = r.goals.empty() ? Point2{} : r.goals.back();
  return fmt::format(
      "{},{},{},{},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},{:.3f},{:.3f},{:.4f},{:.2f},{:.2f},"
      "{:.1f},{:.3f},{},{},{},{}\n",
      r.episode, csv::field(r.map), r.seed, csv::field(r.policy), r.resolution_m, r.start.x,
      r.start.y, goal.x, goal.y, r.success ? 1 : 0, r.steps, r.decisions, r.path_length_m,
      r.shortest_length_m, r.spl, r.avg_map_nodes, r.explored_area_m2, r.wall_ms,
      r.decision_ms_mean, r.collisions, to_string(r.status), csv::field(r.reason),
      r.crowd_contacts);
}

std::string legs_csv_rows(const EpisodeResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const LegResult& L = r.legs[i];
    out += fmt::format("{},{},{},{},{},{:.3f},{:.3f},{},{:.3f},{:.3f},{:.3f},{},{:.2f}\n",
                       r.episode, csv::field(r.map), r.seed, csv::field(r.policy), i + 1,
                       L.goal.x, L.goal.y, L.reached ? 1 : 0, L.shortest_length_m,
                       L.path_length_m, L.time_s, L.steps, L.explored_area_m2);
  }
  return out;
}

Result<EpisodesCsv> parse_episodes_csv(std::string_view text) {
  EpisodesCsv out;
  const std::string pinned = episodes_csv_header;
  const std::string full = pinned + "," + episodes_csv_status_columns;
  const std::string older = pinned + ",status,reason";  // before crowd_contacts
  const auto eol = text.find('\n');
  if (eol == std::string_view::npos) {
    // Nothing but (part of) a header, without its line end: torn.
    if (!full.starts_with(text) && !older.starts_with(text) && !pinned.starts_with(text))
      return make_error(Errc::invalid_input, "line 1: not the episodes.csv header");
    out.torn = !text.empty();
    return out;
  }
  const std::string_view header = text.substr(0, eol);
  if (header != pinned && header != older && header != full)
    return make_error(Errc::invalid_input,
                      "line 1: not the episodes.csv header (want '" + full + "')");
  const std::size_t columns = header == full    ? all_columns
                              : header == older ? status_columns
                                                : pinned_columns;
  out.current_header = header == full;
  std::size_t pos = eol + 1, line = 2;
  out.complete_bytes = pos;
  std::vector<std::string> fields;
  for (; pos < text.size(); ++line) {
    std::size_t next = pos;
    const auto read = csv::next_record(text, next, fields);
    if (read == csv::Read::unfinished) {
      out.torn = true;
      break;
    }
    if (read == csv::Read::bad_quote)
      return make_error(Errc::invalid_input, fmt::format("line {}: misplaced quote", line));
    if (fields.size() != columns)
      return make_error(Errc::invalid_input,
                        fmt::format("line {}: {} columns, want {}", line, fields.size(), columns));
    auto r = to_result(fields, line);
    if (!r) return std::move(r).error();
    out.rows.push_back(std::move(*r));
    // A record may span lines (a quoted line break): count them.
    line += static_cast<std::size_t>(
        std::count(text.begin() + static_cast<std::ptrdiff_t>(pos),
                   text.begin() + static_cast<std::ptrdiff_t>(next) - 1, '\n'));
    pos = out.complete_bytes = next;
  }
  return out;
}

}  // namespace pegnav
