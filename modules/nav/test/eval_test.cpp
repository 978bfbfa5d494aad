// The evaluation harness: identical tasks for every config, results independent of --jobs.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/core.h>
#include <unistd.h>

#include "pegnav/nav/eval.hpp"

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

/// The CSV without the wall-clock columns (wall_ms, decision_ms_mean).
std::vector<std::string> stable_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == 20);
    cells.erase(cells.begin() + 17, cells.begin() + 19);
    std::string joined;
    for (const auto& c : cells) {
      joined += c;
      joined += ',';
    }
    rows.push_back(joined);
  }
  return rows;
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
      CHECK(header == episodes_csv_header);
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
