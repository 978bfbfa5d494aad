// pegnav plot: line charts of columns of a CSV file (a results table a script wrote), one panel
// per --panel, drawn by the viz module's plot (the training curves' renderer).
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/viz/plot.hpp"

namespace pegnav::cli {

namespace {

struct PlotOpts {
  std::string csv, x, x_label, out;
  std::vector<std::string> panels;
  bool log_x = false;
};

/// The columns of a CSV file by name, each cell as a number (NaN when empty).
Result<std::vector<std::pair<std::string, std::vector<double>>>> read_columns(
    const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(Errc::io, file + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  std::size_t pos = 0;
  std::vector<std::string> fields;
  if (csv::next_record(text, pos, fields) != csv::Read::record || fields.empty())
    return make_error(Errc::invalid_input, file + ": no header line");
  std::vector<std::pair<std::string, std::vector<double>>> cols;
  for (auto& f : fields) cols.push_back({f, {}});
  for (int line = 2; pos < text.size(); ++line) {
    if (text[pos] == '\n' || text.compare(pos, 2, "\r\n") == 0) {  // an empty line
      pos = text.find('\n', pos) + 1;
      continue;
    }
    if (csv::next_record(text, pos, fields) != csv::Read::record)
      return make_error(Errc::invalid_input, fmt::format("{}:{}: not a CSV record", file, line));
    if (fields.size() != cols.size())
      return make_error(Errc::invalid_input,
                        fmt::format("{}:{}: {} fields, the header has {}", file, line,
                                    fields.size(), cols.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = std::nan("");
      if (!fields[i].empty() && !csv::number(fields[i], v))
        return make_error(Errc::invalid_input,
                          fmt::format("{}:{}: column '{}': '{}' is not a number", file, line,
                                      cols[i].first, fields[i]));
      cols[i].second.push_back(v);
    }
  }
  return cols;
}

int run_plot(const PlotOpts& o) {
  auto cols = read_columns(o.csv);
  if (!cols) return fail(cols.error());
  auto column = [&](const std::string& name) -> const std::vector<double>* {
    for (const auto& [n, v] : *cols)
      if (n == name) return &v;
    return nullptr;
  };
  const auto* x = column(o.x);
  if (!x) return fail(make_error(Errc::invalid_input, o.csv + ": no column '" + o.x + "' (--x)"));
  std::vector<viz::Panel> panels;
  for (const auto& spec : o.panels) {
    // TITLE=col,col,...
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq + 1 == spec.size())
      return fail(make_error(Errc::invalid_input,
                             "--panel '" + spec + "': expected TITLE=COLUMN[,COLUMN...]"));
    viz::Panel p{spec.substr(0, eq), o.x_label.empty() ? o.x : o.x_label, "", {}};
    if (o.log_x) p.x_label = "log10 " + p.x_label;
    for (std::size_t at = eq + 1; at <= spec.size();) {
      const auto comma = std::min(spec.find(',', at), spec.size());
      const std::string name = spec.substr(at, comma - at);
      at = comma + 1;
      const auto* y = column(name);
      if (!y)
        return fail(make_error(Errc::invalid_input,
                               o.csv + ": no column '" + name + "' (--panel '" + spec + "')"));
      viz::Series s{name, {}, {}, {}};
      for (std::size_t i = 0; i < x->size(); ++i) {
        const double xv = o.log_x ? std::log10((*x)[i]) : (*x)[i];
        if (std::isfinite(xv) && std::isfinite((*y)[i])) {
          s.x.push_back(xv);
          s.mean.push_back((*y)[i]);
        }
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    if (p.series.empty())
      return fail(make_error(Errc::invalid_input,
                             "--panel '" + spec + "': no point with finite x and y in " + o.csv));
    panels.push_back(std::move(p));
  }
  if (auto r = viz::write_plot_png(panels, o.out); !r) return fail(r.error());
  fmt::print("wrote {}\n", o.out);
  return 0;
}

}  // namespace

void add_plot_command(CLI::App& app, Common& /*common*/, Action& action) {
  auto o = std::make_shared<PlotOpts>();
  auto* cmd = app.add_subcommand(
      "plot", "line charts of a CSV file's columns, one panel per --panel, as a PNG");
  cmd->add_option("--csv", o->csv, "CSV file with a header line")
      ->check(CLI::ExistingFile)
      ->required();
  cmd->add_option("--x", o->x, "column of the x axis")->required();
  cmd->add_option("--x-label", o->x_label, "x axis label (default: the column's name)");
  cmd->add_flag("--log-x", o->log_x, "log10 of x");
  cmd->add_option("--panel", o->panels,
                  "TITLE=COLUMN[,COLUMN...]: one panel with a line per column (repeatable; "
                  "empty cells are left out)")
      ->required();
  cmd->add_option("--out", o->out, "PNG file")->required();
  cmd->callback([&action, o] { action = [o] { return run_plot(*o); }; });
}

}  // namespace pegnav::cli
