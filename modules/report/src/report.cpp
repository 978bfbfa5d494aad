// report.html: the page itself (tables, two inline SVG charts, the thumbnails, a sortable
// summary table) and the choice of the episodes to picture.
#include "pegnav/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/core.h>

#include "pegnav/nav/files.hpp"

namespace pegnav {

namespace {

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char digits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto v = (std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16) |
                   (std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8) |
                   static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += digits[(v >> (6 * k)) & 63];
  }
  if (const auto rest = bytes.size() - i; rest > 0) {
    std::uint32_t v = std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16;
    if (rest == 2) v |= std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8;
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += rest == 2 ? digits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// Colours of the policies in the charts (Okabe-Ito, readable for colour-blind readers).
constexpr const char* palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                   "#E69F00", "#56B4E9", "#000000", "#F0E442"};
const char* colour(std::size_t i) {
  return palette[i % std::size(palette)];
}

/// A round axis maximum at or above `v` (1, 2 or 5 times a power of ten).
double nice_max(double v) {
  if (!(v > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10.0 * p;
}

struct PolicyRows {
  std::string policy;
  std::vector<const EpisodeResult*> rows;
};

std::vector<PolicyRows> by_policy(const std::vector<EpisodeResult>& results) {
  std::vector<PolicyRows> out;
  std::map<std::string, std::size_t> index;
  for (const auto& r : results) {
    auto [it, fresh] = index.try_emplace(r.policy, out.size());
    if (fresh) out.push_back({r.policy, {}});
    out[it->second].rows.push_back(&r);
  }
  return out;
}

constexpr const char* style = R"(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; color: #222; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
code { background: #f3f3f3; padding: 0.1em 0.3em; word-break: break-all; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { padding: 0.25em 0.7em; border-bottom: 1px solid #e2e2e2; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f6f6f6; cursor: pointer; user-select: none; }
th.sorted-up::after { content: " \25B2"; } th.sorted-down::after { content: " \25BC"; }
.swatch { display: inline-block; width: 0.8em; height: 0.8em; margin-right: 0.4em; vertical-align: -0.05em; }
svg text { font-size: 12px; fill: #222; }
.thumbs { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; max-width: 380px; } figcaption { font-size: 0.85em; }
.note { color: #666; font-size: 0.9em; }
)";

// Sortable tables (click a header), then a mark that the script ran to its end; once the page
// has loaded, a count of the pictures that decoded (a broken one is also a console error).
constexpr const char* script = R"(
document.querySelectorAll("table.sortable").forEach(function (table) {
  var heads = table.querySelectorAll("th");
  heads.forEach(function (th, col) {
    th.addEventListener("click", function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var up = !th.classList.contains("sorted-up");
      heads.forEach(function (h) { h.classList.remove("sorted-up", "sorted-down"); });
      th.classList.add(up ? "sorted-up" : "sorted-down");
      rows.sort(function (a, b) {
        var x = a.cells[col].dataset.value || a.cells[col].textContent;
        var y = b.cells[col].dataset.value || b.cells[col].textContent;
        var nx = parseFloat(x), ny = parseFloat(y);
        var c = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
        return up ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
window.addEventListener("load", function () {
  var images = document.images, good = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].naturalWidth > 0) ++good;
    else console.error("picture '" + images[i].alt + "' did not decode");
  }
  document.body.dataset.pictures = good + "/" + images.length;
});
document.body.dataset.ready = "1";
)";

void summary_table(std::string& h, const std::vector<PolicySummary>& summary,
                   const std::vector<std::pair<double, double>>& ci) {
  h += "<table id=\"summary\" class=\"sortable\"><thead><tr><th>policy</th><th>episodes</th>"
       "<th>SR</th><th>SPL</th><th>SPL 95 % interval</th><th>Avg Map</th>"
       "<th>path m (mean)</th><th>decision ms</th><th>collisions</th><th>crowd contacts</th>"
       "</tr></thead><tbody>\n";
  for (std::size_t i = 0; i < summary.size(); ++i) {
    const auto& s = summary[i];
    h += fmt::format(
        "<tr><td><span class=\"swatch\" style=\"background:{}\"></span>{}</td><td>{}</td>"
        "<td>{:.2f}</td><td>{:.3f}</td><td data-value=\"{:.4f}\">[{:.3f}, {:.3f}]</td>"
        "<td>{:.1f}</td><td>{:.1f}</td><td>{:.3f}</td><td>{}</td><td>{}</td></tr>\n",
        colour(i), escape(s.policy), s.episodes, s.sr, s.spl, ci[i].first, ci[i].first,
        ci[i].second, s.avg_map, s.path_length_m, s.decision_ms, s.collisions, s.crowd_contacts);
  }
  h += "</tbody></table>\n";
  bool any = false;
  for (const auto& s : summary) any = any || !s.failures.empty();
  if (!any) return;
  h += "<h3>Episodes that did not succeed</h3><table id=\"failures\"><thead><tr><th>policy</th>"
       "<th>status</th><th>reason</th><th>episodes</th></tr></thead><tbody>\n";
  for (const auto& s : summary)
    for (const auto& f : s.failures)
      h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", escape(s.policy),
                       escape(f.status), escape(f.reason), f.episodes);
  h += "</tbody></table>\n";
}

void bar_chart(std::string& h, const std::vector<PolicySummary>& summary,
               const std::vector<std::pair<double, double>>& ci) {
  const double left = 170, width = 420, row = 28, top = 10;
  const double height = top + row * static_cast<double>(summary.size()) + 34;
  h += fmt::format(
      "<svg id=\"spl-bars\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" "
      "height=\"{:.0f}\" role=\"img\" aria-label=\"SPL per policy\">\n",
      left + width + 70, height);
  const double axis_y = top + row * static_cast<double>(summary.size());
  for (int k = 0; k <= 5; ++k) {
    const double x = left + width * k / 5.0;
    h += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" "
        "stroke=\"#ddd\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
        "text-anchor=\"middle\">{4:.1f}</text>\n",
        x, top, axis_y, axis_y + 16, k / 5.0);
  }
  h += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">SPL (bars: mean; "
      "lines: 95 % bootstrap interval)</text>\n",
      left + width / 2, axis_y + 31);
  for (std::size_t i = 0; i < summary.size(); ++i) {
    const auto& s = summary[i];
    const double y = top + row * static_cast<double>(i);
    const double x0 = left + width * std::clamp(ci[i].first, 0.0, 1.0);
    const double x1 = left + width * std::clamp(ci[i].second, 0.0, 1.0);
    h += fmt::format(
        "<g><title>{0}: SPL {1:.3f} [{2:.3f}, {3:.3f}], SR {4:.2f}, {5} episodes</title>"
        "<text x=\"{6:.1f}\" y=\"{7:.1f}\" text-anchor=\"end\">{0}</text>"
        "<rect x=\"{8:.1f}\" y=\"{9:.1f}\" width=\"{10:.1f}\" height=\"18\" fill=\"{11}\" "
        "opacity=\"0.85\"/>"
        "<line x1=\"{12:.1f}\" y1=\"{13:.1f}\" x2=\"{14:.1f}\" y2=\"{13:.1f}\" stroke=\"#222\" "
        "stroke-width=\"2\"/>"
        "<text x=\"{15:.1f}\" y=\"{7:.1f}\">{1:.3f}</text></g>\n",
        escape(s.policy), s.spl, ci[i].first, ci[i].second, s.sr, s.episodes, left - 8, y + 14,
        left, y + 2, width * std::clamp(s.spl, 0.0, 1.0), colour(i), x0, y + 11, x1,
        left + width + 8);
  }
  h += "</svg>\n";
}

void scatter(std::string& h, const std::vector<PolicyRows>& groups) {
  const double left = 50, top = 10, width = 560, height = 300;
  double longest = 0.0;
  for (const auto& g : groups)
    for (const auto* r : g.rows) longest = std::max(longest, r->shortest_length_m);
  const double x_max = nice_max(longest);
  const double legend = 18.0 * static_cast<double>(groups.size());
  h += fmt::format(
      "<svg id=\"spl-scatter\" xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"{:.0f}\" height=\"{:.0f}\" role=\"img\" "
      "aria-label=\"SPL against shortest length\">\n",
      left + width + 190, std::max(top + height + 40, legend + 20));
  for (int k = 0; k <= 5; ++k) {
    const double y = top + height - height * k / 5.0;
    const double x = left + width * k / 5.0;
    h += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" "
        "stroke=\"#e4e4e4\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" "
        "text-anchor=\"end\">{5:.1f}</text>\n",
        left, y, left + width, left - 6, y + 4, k / 5.0);
    h += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" "
        "stroke=\"#e4e4e4\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
        "text-anchor=\"middle\">{4:g}</text>\n",
        x, top, top + height, top + height + 16, x_max * k / 5.0);
  }
  h += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">shortest length (m)"
      "</text><text x=\"12\" y=\"{:.1f}\" transform=\"rotate(-90 12 {:.1f})\" "
      "text-anchor=\"middle\">SPL</text>\n",
      left + width / 2, top + height + 34, top + height / 2, top + height / 2);
  for (std::size_t i = 0; i < groups.size(); ++i) {
    h += fmt::format("<g fill=\"{}\" fill-opacity=\"0.7\">\n", colour(i));
    for (const auto* r : groups[i].rows) {
      const double x = left + width * std::clamp(r->shortest_length_m / x_max, 0.0, 1.0);
      const double y = top + height - height * std::clamp(r->spl, 0.0, 1.0);
      h += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\"><title>{}, episode {}: "
          "{} - SPL {:.3f}, shortest {:.1f} m, path {:.1f} m</title></circle>\n",
          x, y, escape(r->policy), r->episode, escape(r->map), r->spl, r->shortest_length_m,
          r->path_length_m);
    }
    h += "</g>\n";
    const double ly = top + 8 + 18.0 * static_cast<double>(i);
    h += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"{}\"/><text x=\"{:.1f}\" "
        "y=\"{:.1f}\">{}</text>\n",
        left + width + 20, ly, colour(i), left + width + 30, ly + 4, escape(groups[i].policy));
  }
  h += "</svg>\n";
}

}  // namespace

std::string report_html(const ReportInput& in) {
  const auto summary = summarise(in.results);
  const auto groups = by_policy(in.results);
  std::vector<std::pair<double, double>> ci;
  for (const auto& g : groups) {
    std::vector<double> spl;
    for (const auto* r : g.rows) spl.push_back(r->spl);
    ci.push_back(bootstrap_mean_ci(spl));
  }
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>pegnav eval report</title>\n<style>";
  h += style;
  h += "</style>\n</head>\n<body>\n<h1>pegnav eval report</h1>\n";
  h += fmt::format("<p>{} episodes of {} policies. Command: <code>{}</code></p>\n",
                   in.results.size(), summary.size(), escape(in.command));
  h += "<h2>Summary</h2>\n";
  summary_table(h, summary, ci);
  h += "<p class=\"note\">SR: success rate. SPL: success weighted by path length (Anderson et "
       "al. 2018). Avg Map: mean policy-graph nodes over the succeeded episodes. Collisions: moves "
       "the simulator refused (the robot's own); crowd contacts: a moving disc walked into the "
       "robot. Intervals: 95 % "
       "bootstrap of the mean (10,000 resamples). Click a column to sort.</p>\n";
  h += "<h2>SPL per policy</h2>\n";
  bar_chart(h, summary, ci);
  const auto paired = paired_spl(in.results);
  if (!paired.empty()) {
    h += "<h2>Paired against the first policy</h2>\n<table id=\"paired\"><thead><tr><th>"
         "comparison</th><th>episodes</th><th>mean SPL difference</th><th>95 % interval</th>"
         "<th>ahead / behind</th></tr></thead><tbody>\n";
    for (const auto& p : paired)
      h += fmt::format(
          "<tr><td>{} − {}</td><td>{}</td><td>{:+.4f}</td><td>[{:+.4f}, {:+.4f}]"
          "</td><td>{} / {}</td></tr>\n",
          escape(p.first), escape(p.other), p.episodes, p.mean_diff, p.ci_low, p.ci_high, p.better,
          p.worse);
    h += "</tbody></table>\n";
  }
  h += "<h2>SPL against shortest length</h2>\n";
  scatter(h, groups);
  h += "<p class=\"note\">One point per episode; hover for its map and figures.</p>\n";
  h += "<h2>Worst episodes</h2>\n";
  if (in.thumbnails.empty()) {
    h += "<p class=\"note\">No pictures in this report.</p>\n";
  } else {
    h += "<div class=\"thumbs\">\n";
    for (const auto& t : in.thumbnails) {
      h += "<figure>";
      if (!t.png.empty())
        h += fmt::format(
            "<img alt=\"{}, episode {}\" src=\"data:image/png;base64,{}\" "
            "width=\"100%\">",
            escape(t.policy), t.episode, base64(t.png));
      h += fmt::format("<figcaption>{}</figcaption></figure>\n", escape(t.caption));
    }
    h += "</div>\n";
  }
  h += "<script>";
  h += script;
  h += "</script>\n</body>\n</html>\n";
  return h;
}

Result<void> write_report(const ReportInput& input, const std::filesystem::path& file) {
  return files::write_atomically(file, report_html(input));
}

std::vector<EpisodeRef> worst_episodes(const std::vector<EpisodeResult>& results,
                                       std::size_t per_policy) {
  std::vector<EpisodeRef> out;
  for (auto& g : by_policy(results)) {
    std::sort(g.rows.begin(), g.rows.end(), [](const EpisodeResult* a, const EpisodeResult* b) {
      if (a->success != b->success) return !a->success;
      if (a->spl != b->spl) return a->spl < b->spl;
      if (a->path_length_m != b->path_length_m) return a->path_length_m > b->path_length_m;
      return a->episode < b->episode;
    });
    for (std::size_t i = 0; i < std::min(per_policy, g.rows.size()); ++i)
      out.push_back({g.policy, g.rows[i]->episode});
  }
  return out;
}

}  // namespace pegnav
