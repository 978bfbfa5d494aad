// report.html: its parts, escaping, the choice of the worst episodes and their pictures.
#include <catch2/catch.hpp>

#include "built_plugins.hpp"
#include "pegnav/report/report.hpp"
#include "temp_dir.hpp"

using namespace pegnav;

namespace {

EpisodeResult row(const std::string& policy, std::size_t episode, double spl, bool success,
                  double path = 10.0) {
  EpisodeResult r;
  r.policy = policy;
  r.episode = episode;
  r.map = "generated:easy:" + std::to_string(episode);
  r.spl = spl;
  r.success = success;
  r.status = success ? EpisodeStatus::reached : EpisodeStatus::timeout;
  r.reason = success ? "goal reached" : "step limit";
  r.path_length_m = path;
  r.shortest_length_m = 8.0 + static_cast<double>(episode);
  return r;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("report_html holds the tables, both charts and the pictures", "[report]") {
  ReportInput in;
  in.command = "pegnav eval --config a.yaml --out 'x<y>'";
  for (std::size_t e = 0; e < 4; ++e) in.results.push_back(row("alpha", e, 0.9 - 0.1 * e, true));
  for (std::size_t e = 0; e < 4; ++e)
    in.results.push_back(row("b<&>\"", e, e == 2 ? 0.0 : 0.5, e != 2));
  in.thumbnails.push_back({"alpha", 3, "alpha, episode 3 <worst>", "abc"});
  in.thumbnails.push_back({"alpha", 2, "two bytes", "ab"});
  in.thumbnails.push_back({"alpha", 1, "one byte", "a"});
  in.thumbnails.push_back({"alpha", 0, "no picture: map source: broken", ""});
  const std::string h = report_html(in);
  CHECK(h.starts_with("<!DOCTYPE html>"));
  for (const char* id : {"id=\"summary\"", "id=\"spl-bars\"", "id=\"spl-scatter\"", "id=\"paired\"",
                         "id=\"failures\""})
    CHECK(count(h, id) == 1);
  // Nothing from the run reaches the page unescaped.
  CHECK(count(h, "b<&>") == 0);
  CHECK(count(h, "b&lt;&amp;&gt;&quot;") > 0);
  CHECK(count(h, "x&lt;y&gt;") == 1);
  CHECK(count(h, "&lt;worst&gt;") == 1);
  // One point per episode in the scatter (the legend's circles have no title).
  CHECK(count(h, "<circle cx=") == in.results.size() + 2);
  CHECK(count(h, "</circle>") == in.results.size());
  // One bar per policy, the PNG bytes in base64 (with both paddings), a caption without one.
  CHECK(count(h, "<rect ") == 2);
  CHECK(count(h, "base64,YWJj\"") == 1);
  CHECK(count(h, "base64,YWI=\"") == 1);
  CHECK(count(h, "base64,YQ==\"") == 1);
  CHECK(count(h, "<img ") == 3);
  CHECK(count(h, "<figcaption>no picture: map source: broken</figcaption>") == 1);
  // No resource from elsewhere.
  CHECK(count(h, "http://") == count(h, "xmlns=\"http://www.w3.org/2000/svg\""));
  CHECK(count(h, "https://") == 0);
  CHECK(count(h, "src=\"http") == 0);
}

TEST_CASE("the worst episodes: failures first, then the lowest SPL, the longest path", "[report]") {
  std::vector<EpisodeResult> r{row("p", 0, 0.8, true),  row("p", 1, 0.3, true, 20.0),
                               row("p", 2, 0.0, false), row("p", 3, 0.3, true, 30.0),
                               row("q", 0, 0.9, true),  row("q", 1, 0.95, true)};
  const auto w = worst_episodes(r, 3);
  REQUIRE(w.size() == 5);
  CHECK(w[0].policy == "p");
  CHECK(w[0].episode == 2);
  CHECK(w[1].episode == 3);  // same SPL as episode 1, longer path
  CHECK(w[2].episode == 1);
  CHECK(w[3].policy == "q");
  CHECK(w[3].episode == 0);
  CHECK(w[4].episode == 1);
  CHECK(worst_episodes(r, 0).empty());
}

TEST_CASE("thumbnails re-run the episodes they show", "[report]") {
  testing::TempDir dir("report");
  const auto config = dir.write("greedy.yaml",
                                "navigator:\n  fidelity: waypoint\n"
                                "  frontier_policy: {plugin: nearest_to_goal}\n"
                                "  graph_extractor: {plugin: path_extended}\n"
                                "  motion_controller: {plugin: waypoint}\n");
  EvalOptions o;
  o.configs = {config};
  o.difficulty = "easy";
  o.episodes = 2;
  o.seed = 5;
  o.jobs = 2;
  auto results = run_eval(o, testing::built_plugins());
  if (!results) FAIL(results.error().message);
  const auto which = worst_episodes(*results, 2);
  REQUIRE(which.size() == 2);
  auto thumbs = render_thumbnails(o, testing::built_plugins(), *results, which, 200);
  if (!thumbs) FAIL(thumbs.error().message);
  REQUIRE(thumbs->size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& t = (*thumbs)[i];
    CHECK(t.policy == "greedy");
    CHECK(t.episode == which[i].episode);
    CHECK(t.png.starts_with("\x89PNG\r\n\x1a\n"));
    INFO(t.caption);
    // The re-run is the episode of the row: the caption says nothing of a difference.
    CHECK(t.caption.find("re-run for the picture") == std::string::npos);
    CHECK(t.caption.find("generated:easy:") != std::string::npos);
  }
  // A policy the configs do not have is an error naming it.
  auto bad = render_thumbnails(o, testing::built_plugins(), *results, {{"nobody", 0}}, 200);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().message.find("nobody") != std::string::npos);
}
