// The evaluation harness: identical tasks for every config, results independent of --jobs.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include <fmt/core.h>
#include <unistd.h>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/nav/eval.hpp"
#include "pegnav/nav/files.hpp"
#include "pegnav/world/map_io.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

const Registry& registry() { return testing::built_plugins(); }

struct Dir {
  // One folder per process: ctest runs the test cases of this file in parallel processes.
  fs::path path = fs::temp_directory_path() / fmt::format("pegnav_eval_test_{}", ::getpid());
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return path / name;
  }
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The CSV's rows without the wall-clock columns (wall_ms, decision_ms_mean).
std::vector<std::string> stable_rows(const fs::path& csv) {
  auto parsed = parse_episodes_csv(slurp(csv));
  if (!parsed) FAIL(parsed.error().message);
  CHECK_FALSE(parsed->torn);
  std::vector<std::string> rows;
  for (auto r : parsed->rows) {
    r.wall_ms = r.decision_ms_mean = 0.0;
    rows.push_back(episodes_csv_row(r));
  }
  return rows;
}

/// DIR/greedy.yaml: nearest_to_goal in waypoint fidelity, the config most cases run.
fs::path write_greedy(const Dir& dir) {
  return dir.write("greedy.yaml", "navigator:\n  fidelity: waypoint\n"
                                  "  frontier_policy: {plugin: nearest_to_goal}\n"
                                  "  graph_extractor: {plugin: path_extended}\n"
                                  "  motion_controller: {plugin: waypoint}\n");
}

}  // namespace

TEST_CASE("eval gives identical tasks to every config and ignores --jobs", "[nav][eval]") {
  Dir dir;
  const std::string body =
      "  graph_extractor: {plugin: path_extended}\n"
      "  motion_controller: {plugin: waypoint}\n";
  const auto a = dir.write("greedy.yaml", "navigator:\n  fidelity: waypoint\n"
                                          "  frontier_policy: {plugin: nearest_to_goal}\n" + body);
  const auto b = dir.write("dice.yaml", "navigator:\n  fidelity: waypoint\n"
                                        "  frontier_policy: {plugin: random}\n" + body);
  EvalOptions o;
  o.configs = {a, b};
  o.difficulty = "easy";
  o.episodes = 3;
  o.seed = 40;
  o.progress = false;
  std::vector<std::vector<std::string>> runs;
  for (int jobs : {1, 2}) {
    o.jobs = jobs;
    auto results = run_eval(o, registry());
    if (!results) FAIL(results.error().message);
    REQUIRE(results->size() == 6);
    for (std::size_t i = 0; i < 3; ++i) {  // same task for both policies
      const auto& x = (*results)[i];
      const auto& y = (*results)[i + 3];
      CHECK(x.policy == "greedy");
      CHECK(y.policy == "dice");
      CHECK(x.map == y.map);
      std::string expected = "generated:easy:";
      expected += std::to_string(40 + i);  // (not operator+: GCC 12's -Wrestrict false alarm)
      CHECK(x.map == expected);
      CHECK(x.start == y.start);
      CHECK(x.goals == y.goals);
      CHECK(x.shortest_length_m == y.shortest_length_m);
    }
    const auto csv = dir.path / fmt::format("episodes_{}.csv", jobs);
    REQUIRE(write_episodes_csv(*results, csv));
    {
      std::ifstream in(csv);
      std::string header;
      std::getline(in, header);
      CHECK(header.starts_with(episodes_csv_header));  // the pinned columns come first
      CHECK(header == std::string(episodes_csv_header) + "," + episodes_csv_status_columns);
    }
    runs.push_back(stable_rows(csv));
    auto summary = summarise(*results);
    REQUIRE(summary.size() == 2);
    CHECK(summary[0].episodes == 3);
    REQUIRE(write_summaries(summary, dir.path / "s", "test"));
    CHECK(fs::exists(dir.path / "s" / "summary.md"));
    CHECK(fs::exists(dir.path / "s" / "summary.json"));
  }
  CHECK(runs[0] == runs[1]);
}

TEST_CASE("an eval that does not keep trajectories drops each once it was seen",
          "[nav][eval]") {
  Dir dir;
  EvalOptions o;
  o.configs = {write_greedy(dir)};
  o.difficulty = "easy";
  o.episodes = 3;
  o.jobs = 2;
  std::vector<std::size_t> seen;
  std::mutex m;
  o.on_result = [&](const EpisodeResult& r) -> Result<void> {
    std::lock_guard lock(m);
    seen.push_back(r.trajectory.size());
    return ok();
  };
  auto kept = run_eval(o, registry());
  REQUIRE(kept);
  for (const auto& r : *kept) CHECK(r.trajectory.size() > 1);
  o.keep_trajectories = false;
  seen.clear();
  auto dropped = run_eval(o, registry());
  REQUIRE(dropped);
  REQUIRE(seen.size() == 3);
  for (std::size_t n : seen) CHECK(n > 1);
  for (std::size_t i = 0; i < dropped->size(); ++i) {
    CHECK((*dropped)[i].trajectory.empty());
    // Its memory is given back, not only emptied (`v = {}` would keep the capacity: the
    // soak's 23 KB per episode).
    CHECK((*dropped)[i].trajectory.capacity() == 0);
    CHECK((*dropped)[i].steps == (*kept)[i].steps);
  }
}

TEST_CASE("eval refuses an empty or missing maps folder", "[nav][eval]") {
  Dir dir;
  EvalOptions o;
  o.maps_dir = dir.path;
  auto t = eval_tasks(o);
  REQUIRE_FALSE(t);
  CHECK_THAT(t.error().message, Catch::Contains("no .png"));
  o.maps_dir = dir.path / "nope";
  t = eval_tasks(o);
  REQUIRE_FALSE(t);
  CHECK_THAT(t.error().message, Catch::Contains("not a directory"));
}

TEST_CASE("summaries follow the paper's definitions", "[nav][eval]") {
  std::vector<EpisodeResult> rs(4);
  for (auto& r : rs) r.policy.assign(1, 'p');
  rs[0].success = true, rs[0].spl = 0.9, rs[0].avg_map_nodes = 100;
  rs[1].success = true, rs[1].spl = 0.7, rs[1].avg_map_nodes = 300;
  rs[2].success = false, rs[2].spl = 0.0, rs[2].avg_map_nodes = 1000;
  rs[3].success = false, rs[3].spl = 0.0, rs[3].avg_map_nodes = 1000;
  auto s = summarise(rs);
  REQUIRE(s.size() == 1);
  CHECK(s[0].sr == Approx(0.5));
  CHECK(s[0].spl == Approx(0.4));
  CHECK(s[0].avg_map == Approx(200.0));  // over the succeeded runs only
}

TEST_CASE("the paired SPL comparison pairs episodes and brackets the mean", "[nav][eval]") {
  std::vector<EpisodeResult> rs;
  auto add = [&](const char* policy, std::size_t episode, double spl) {
    EpisodeResult r;
    r.policy = policy;
    r.episode = episode;
    r.spl = spl;
    rs.push_back(r);
  };
  const std::vector<double> a{0.9, 0.8, 0.7, 0.95, 0.6}, b{0.8, 0.8, 0.9, 0.85, 0.5};
  for (std::size_t i = 0; i < a.size(); ++i) add("a", i, a[i]);
  for (std::size_t i = 0; i < b.size(); ++i) add("b", b.size() - 1 - i, b[b.size() - 1 - i]);
  for (std::size_t i = 0; i < a.size(); ++i) add("c", i, a[i] - 0.1);  // a constant lead
  add("d", 7, 0.5);                                                    // no common episode
  const auto p = paired_spl(rs);
  REQUIRE(p.size() == 3);
  CHECK(p[0].first == "a");
  CHECK(p[0].other == "b");
  CHECK(p[0].episodes == 5);
  CHECK(p[0].mean_diff == Approx(0.02));  // (0.1 + 0 - 0.2 + 0.1 + 0.1) / 5
  CHECK(p[0].better == 3);
  CHECK(p[0].worse == 1);
  CHECK(p[0].ci_low < p[0].mean_diff);
  CHECK(p[0].ci_high > p[0].mean_diff);
  CHECK(p[0].ci_low >= -0.2 - 1e-12);  // resampled means stay within the differences
  CHECK(p[0].ci_high <= 0.1 + 1e-12);
  CHECK(p[1].mean_diff == Approx(0.1));
  CHECK(p[1].ci_low == Approx(0.1));
  CHECK(p[1].ci_high == Approx(0.1));
  CHECK(p[1].better == 5);
  CHECK(p[2].episodes == 0);
  CHECK(paired_spl(std::vector<EpisodeResult>(rs.begin(), rs.begin() + 5)).empty());
  // Deterministic: the same interval every time.
  CHECK(paired_spl(rs)[0].ci_low == p[0].ci_low);
}

TEST_CASE("limit keeps the first maps in natural order", "[nav][eval]") {
  Dir dir;
  for (const char* f : {"img_10.png", "img_2.png", "img_1.png", "notes.txt"}) dir.write(f, "x");
  EvalOptions o;
  o.maps_dir = dir.path;
  o.limit = 2;
  auto t = eval_tasks(o);
  REQUIRE(t);
  REQUIRE(t->size() == 2);
  CHECK(fs::path((*t)[0].map).filename() == "img_1.png");
  CHECK(fs::path((*t)[1].map).filename() == "img_2.png");
  o.limit = 0;
  CHECK(eval_tasks(o)->size() == 3);
}

TEST_CASE("offset skips the first maps, then limit applies", "[nav][eval]") {
  Dir dir;
  for (const char* f : {"img_10.png", "img_2.png", "img_1.png", "img_3.png"}) dir.write(f, "x");
  EvalOptions o;
  o.maps_dir = dir.path;
  o.offset = 1;
  o.limit = 2;
  auto t = eval_tasks(o);
  REQUIRE(t);
  REQUIRE(t->size() == 2);
  CHECK(fs::path((*t)[0].map).filename() == "img_2.png");
  CHECK(fs::path((*t)[1].map).filename() == "img_3.png");
  o.limit = 0;
  CHECK(eval_tasks(o)->size() == 3);
  o.offset = 4;
  auto none = eval_tasks(o);
  REQUIRE_FALSE(none);
  CHECK_THAT(none.error().message, Catch::Contains("--offset 4 skips all 4 maps"));
}

TEST_CASE("episodes.csv quotes awkward fields and reads them back", "[nav][eval][csv]") {
  EpisodeResult r;
  r.episode = 7;
  r.map = "maps/a,b \"quoted\"\nnext line.png";
  r.seed = 12;
  r.policy = "p,1";
  r.goals = {{1.5, -2.25}};
  r.start = Pose2{0.125, 3.0, 0.0};
  r.status = EpisodeStatus::error;
  r.reason = "frontier policy: exception: \"boom\", twice\r\nreally";
  r.steps = 3;
  r.spl = 0.12345;
  const std::string row = episodes_csv_row(r);
  const std::string text =
      std::string(episodes_csv_header) + "," + episodes_csv_status_columns + "\n" + row + row;
  auto parsed = parse_episodes_csv(text);
  if (!parsed) FAIL(parsed.error().message);
  CHECK_FALSE(parsed->torn);
  CHECK(parsed->complete_bytes == text.size());
  REQUIRE(parsed->rows.size() == 2);
  const auto& b = parsed->rows[1];
  CHECK(b.episode == 7);
  CHECK(b.map == r.map);
  CHECK(b.policy == r.policy);
  CHECK(b.reason == r.reason);
  CHECK(b.status == EpisodeStatus::error);
  CHECK(b.goals == r.goals);
  CHECK(b.spl == 0.1235);  // as written: four decimals
  CHECK(episodes_csv_row(b) == row);
}

TEST_CASE("legs.csv: one row per leg, numbered from 1, none without legs", "[nav][eval][csv]") {
  EpisodeResult r;
  r.episode = 4;
  r.map = "maps/a,b.png";
  r.seed = 9;
  r.policy = "utility";
  CHECK(legs_csv_rows(r).empty());  // ended before its legs were set up
  LegResult a;
  a.goal = {10.0, 2.5};
  a.reached = true;
  a.shortest_length_m = 12.3456;
  a.path_length_m = 14.0;
  a.time_s = 15.25;
  a.steps = 153;
  a.explored_area_m2 = 321.126;
  LegResult b;
  b.goal = {-3.0, 7.0};
  b.shortest_length_m = 20.0;
  r.legs = {a, b};
  CHECK(legs_csv_rows(r) ==
        "4,\"maps/a,b.png\",9,utility,1,10.000,2.500,1,12.346,14.000,15.250,153,321.13\n"
        "4,\"maps/a,b.png\",9,utility,2,-3.000,7.000,0,20.000,0.000,0.000,0,0.00\n");
  // Every row has the header's columns (the map is one quoted field).
  const std::string header = legs_csv_header;
  CHECK(std::count(header.begin(), header.end(), ',') == 12);
}

TEST_CASE("eval writes legs.csv in (config, episode, leg) order", "[nav][eval][csv]") {
  Dir dir;
  EvalOptions o;
  o.configs = {write_greedy(dir)};
  o.overrides = {"map_source.plugin=dungeon_generator",
                 "map_source.family=tunnel"};  // three targets per task
  o.difficulty = "easy";
  o.episodes = 2;
  o.jobs = 2;
  o.progress = false;
  auto results = run_eval_in(o, registry(), dir.path / "out", EvalRunOptions{});
  if (!results) FAIL(results.error().message);
  auto text = files::read(dir.path / "out" / "legs.csv");
  REQUIRE(text);
  std::string want = std::string(legs_csv_header) + "\n";
  auto direct = run_eval(o, registry());
  REQUIRE(direct);
  std::size_t legs = 0;
  for (const auto& r : *direct) {
    want += legs_csv_rows(r);
    legs += r.legs.size();
  }
  CHECK(legs == 6);  // two tunnel tasks of three targets
  CHECK(*text == want);
}

TEST_CASE("episodes.csv of older runs (without crowd_contacts, or status) still reads",
          "[nav][eval][csv]") {
  EpisodeResult r;
  r.episode = 0;
  r.map = "generated:easy:0";
  r.policy = "p";
  r.status = EpisodeStatus::reached;
  r.reason = "goal reached";
  r.crowd_contacts = 3;
  const std::string row = episodes_csv_row(r);
  REQUIRE(row.ends_with(",reached,goal reached,3\n"));
  const std::string full = std::string(episodes_csv_header) + "," + episodes_csv_status_columns;
  auto now = parse_episodes_csv(full + "\n" + row);
  if (!now) FAIL(now.error().message);
  CHECK(now->current_header);
  REQUIRE(now->rows.size() == 1);
  CHECK(now->rows[0].crowd_contacts == 3);
  CHECK(now->rows[0].reason == "goal reached");
  // The run before crowd_contacts: 22 columns.
  const std::string older = row.substr(0, row.rfind(',')) + "\n";
  auto before = parse_episodes_csv(std::string(episodes_csv_header) + ",status,reason\n" + older);
  if (!before) FAIL(before.error().message);
  CHECK_FALSE(before->current_header);
  REQUIRE(before->rows.size() == 1);
  CHECK(before->rows[0].crowd_contacts == 0);
  CHECK(before->rows[0].status == EpisodeStatus::reached);
  // A 22-column row under the current header is refused, naming the line.
  auto mixed = parse_episodes_csv(full + "\n" + older);
  REQUIRE_FALSE(mixed);
  CHECK_THAT(mixed.error().message, Catch::Contains("line 2"));
}

TEST_CASE("episodes.csv: a torn last line is dropped, damage elsewhere refused",
          "[nav][eval][csv]") {
  std::string text = std::string(episodes_csv_header) + "," + episodes_csv_status_columns + "\n";
  const std::size_t header = text.size();
  std::vector<std::size_t> ends;
  for (std::size_t i = 0; i < 3; ++i) {
    EpisodeResult r;
    r.episode = i;
    r.map = "generated:easy:" + std::to_string(i);
    r.policy = "p";
    r.status = EpisodeStatus::unreachable;
    r.reason = "goal (1.0, 2.0) is not\nreachable";
    text += episodes_csv_row(r);
    ends.push_back(text.size());
  }
  // Every prefix is what a kill during an append can leave.
  for (std::size_t n = 0; n <= text.size(); ++n) {
    auto parsed = parse_episodes_csv(std::string_view(text).substr(0, n));
    if (!parsed) FAIL(n << ": " << parsed.error().message);
    const auto complete = static_cast<std::size_t>(
        std::count_if(ends.begin(), ends.end(), [&](std::size_t e) { return e <= n; }));
    CHECK(parsed->rows.size() == complete);
    const std::size_t boundary = complete ? ends[complete - 1] : (n >= header ? header : 0);
    CHECK(parsed->complete_bytes == boundary);
    CHECK(parsed->torn == (n != boundary));
  }
  std::string damaged = text;
  damaged.replace(damaged.find("generated:easy:1"), 9, "\"bad\"x,yz");
  auto bad = parse_episodes_csv(damaged);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("line 4"));
  auto wrong = parse_episodes_csv("episode,map\n0,x\n");
  REQUIRE_FALSE(wrong);
  CHECK_THAT(wrong.error().message, Catch::Contains("line 1: not the episodes.csv header"));
  damaged = text;
  damaged.replace(damaged.find(",unreachable,"), 13, ",lost,");
  bad = parse_episodes_csv(damaged);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("line 2: status 'lost'"));
}

TEST_CASE("a resumed eval equals an uninterrupted one and refuses other arguments",
          "[nav][eval][resume]") {
  Dir dir;
  const auto cfg = dir.write("greedy.yaml",
                             "navigator:\n  fidelity: waypoint\n"
                             "  graph_extractor: {plugin: path_extended}\n"
                             "  frontier_policy: {plugin: nearest_to_goal}\n"
                             "  motion_controller: {plugin: waypoint}\n");
  EvalOptions o;
  o.configs = {cfg};
  o.difficulty = "easy";
  o.episodes = 3;
  o.seed = 5;
  o.jobs = 1;
  o.progress = false;
  EvalRunOptions run{"pegnav eval test", false, true, {}};
  auto whole = run_eval_in(o, registry(), dir.path / "whole", run);
  if (!whole) FAIL(whole.error().message);
  REQUIRE(whole->size() == 3);

  // A run killed after one episode and in the middle of the second one's line.
  auto part = run_eval_in(o, registry(), dir.path / "part", run);
  if (!part) FAIL(part.error().message);
  const auto csv = dir.path / "part" / "episodes.csv";
  const std::string text = slurp(csv);
  const auto first_row = text.find('\n', text.find('\n') + 1) + 1;
  std::ofstream(csv, std::ios::trunc) << text.substr(0, first_row + 20);
  // legs.csv as the kill left it: the three episodes' legs, the last one cut short.
  const auto legs = dir.path / "part" / "legs.csv";
  const std::string legs_text = slurp(legs);
  std::ofstream(legs, std::ios::trunc) << legs_text.substr(0, legs_text.size() - 10);
  fs::remove(dir.path / "part" / "summary.json");
  run.resume = true;
  auto resumed = run_eval_in(o, registry(), dir.path / "part", run);
  if (!resumed) FAIL(resumed.error().message);
  CHECK(stable_rows(dir.path / "part" / "episodes.csv") ==
        stable_rows(dir.path / "whole" / "episodes.csv"));
  // The legs of episodes without their line went and came back with their episodes.
  CHECK(slurp(legs) == slurp(dir.path / "whole" / "legs.csv"));
  CHECK(fs::exists(dir.path / "part" / "summary.json"));
  CHECK(fs::exists(dir.path / "part" / "trajectories" / "greedy" / "2.csv"));

  // Damage before the last line is not a kill: refused, not dropped.
  const std::string good = slurp(csv);
  std::ofstream(csv, std::ios::trunc)
      << std::string(good).replace(good.find(",greedy,"), 8, ",gr\"eedy,");
  auto damaged = run_eval_in(o, registry(), dir.path / "part", run);
  REQUIRE_FALSE(damaged);
  CHECK_THAT(damaged.error().message, Catch::Contains("episodes.csv: line 2: misplaced quote") &&
                                          Catch::Contains("cannot resume"));
  std::ofstream(csv, std::ios::trunc) << good;
  const std::string good_legs = slurp(legs);
  std::ofstream(legs, std::ios::trunc)
      << std::string(good_legs).replace(good_legs.find(",greedy,1,"), 10, ",greedy,x,");
  damaged = run_eval_in(o, registry(), dir.path / "part", run);
  REQUIRE_FALSE(damaged);
  CHECK_THAT(damaged.error().message, Catch::Contains("legs.csv: line 2: not a legs.csv record") &&
                                          Catch::Contains("cannot resume"));
  // A leg twice.
  const std::string first_leg = good_legs.substr(good_legs.find('\n') + 1,
                                                 good_legs.find('\n', good_legs.find('\n') + 1) -
                                                     good_legs.find('\n'));
  std::ofstream(legs, std::ios::trunc) << good_legs << first_leg;
  damaged = run_eval_in(o, registry(), dir.path / "part", run);
  REQUIRE_FALSE(damaged);
  CHECK_THAT(damaged.error().message, Catch::Contains("legs.csv: line 5: not a legs.csv record, or a leg twice"));
  std::ofstream(legs, std::ios::trunc) << good_legs;

  o.seed = 6;
  auto other = run_eval_in(o, registry(), dir.path / "part", run);
  REQUIRE_FALSE(other);
  CHECK_THAT(other.error().message, Catch::Contains("--seed was 5 and is now 6"));
  o.seed = 5;
  dir.write("greedy.yaml",
            "navigator:\n  fidelity: waypoint\n  max_steps: 10\n"
            "  graph_extractor: {plugin: path_extended}\n"
            "  frontier_policy: {plugin: nearest_to_goal}\n"
            "  motion_controller: {plugin: waypoint}\n");
  other = run_eval_in(o, registry(), dir.path / "part", run);
  REQUIRE_FALSE(other);
  CHECK_THAT(other.error().message, Catch::Contains("has changed since the run started"));
}

TEST_CASE("csv fields round-trip commas, quotes and line breaks", "[nav][csv]") {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "two\nlines",
                                           "crlf\r\nend", "", "\"", ","};
  std::string text;
  for (int copy = 0; copy < 2; ++copy) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) text += ',';
      text += csv::field(fields[i]);
    }
    text += copy ? "\r\n" : "\n";  // both line ends are read
  }
  CHECK(csv::field("plain") == "plain");
  CHECK(csv::field("a,b") == "\"a,b\"");
  CHECK(csv::field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  std::size_t pos = 0;
  std::vector<std::string> got;
  for (int copy = 0; copy < 2; ++copy) {
    REQUIRE(csv::next_record(text, pos, got) == csv::Read::record);
    CHECK(got == fields);
  }
  CHECK(pos == text.size());
  std::size_t at = 0;
  CHECK(csv::next_record("\"open,field\n", at, got) == csv::Read::unfinished);
  CHECK(at == 0);
  CHECK(csv::next_record("a\"b,c\n", at, got) == csv::Read::bad_quote);
  at = 0;
  CHECK(csv::next_record("\"a\"b,c\n", at, got) == csv::Read::bad_quote);
}

TEST_CASE("an eval over a maps folder whose name holds a comma and a quote resumes",
          "[nav][eval][resume][csv]") {
  Dir dir;
  const fs::path maps = dir.path / "maps, \"set 2\"";
  fs::create_directories(maps);
  for (std::uint64_t seed : {3, 4}) {
    auto s = generate_dungeon(Difficulty::easy, seed);
    REQUIRE(s);
    REQUIRE(write_dungeon_png(maps / fmt::format("m,{}.png", seed), s->ground_truth,
                              s->start.position(), s->goals.front()));
  }
  const auto cfg = dir.write("greedy.yaml",
                             "navigator:\n  fidelity: waypoint\n"
                             "  graph_extractor: {plugin: path_extended}\n"
                             "  frontier_policy: {plugin: nearest_to_goal}\n"
                             "  motion_controller: {plugin: waypoint}\n");
  EvalOptions o;
  o.configs = {cfg};
  o.maps_dir = maps;
  o.jobs = 1;
  o.progress = false;
  EvalRunOptions run{"pegnav eval test", false, false, {}};
  auto whole = run_eval_in(o, registry(), dir.path / "whole", run);
  if (!whole) FAIL(whole.error().message);
  REQUIRE(whole->size() == 2);
  CHECK_THAT((*whole)[0].map, Catch::Contains("maps, \"set 2\"/m,3.png"));
  const std::string text = slurp(dir.path / "whole" / "episodes.csv");
  CHECK_THAT(text, Catch::Contains("\"set 2\"\"/m,3.png\","));

  // Killed after the first episode: the resumed run keeps it and adds the second.
  fs::create_directories(dir.path / "part");
  fs::copy(dir.path / "whole" / "eval.json", dir.path / "part" / "eval.json");
  const auto first_row = text.find('\n', text.find('\n') + 1) + 1;
  std::ofstream(dir.path / "part" / "episodes.csv") << text.substr(0, first_row);
  run.resume = true;
  auto resumed = run_eval_in(o, registry(), dir.path / "part", run);
  if (!resumed) FAIL(resumed.error().message);
  REQUIRE(resumed->size() == 2);
  CHECK((*resumed)[0].map == (*whole)[0].map);
  CHECK((*resumed)[1].map == (*whole)[1].map);
  CHECK(stable_rows(dir.path / "part" / "episodes.csv") ==
        stable_rows(dir.path / "whole" / "episodes.csv"));
}
