// `pegnav maps`: map tools (generation and the statistics used to calibrate the generator).
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <system_error>

#include "commands.hpp"
#include "pegnav/mapgen/generator.hpp"
#include "pegnav/mapgen/stats.hpp"
#include "pegnav/nav/csv.hpp"
#include "pegnav/world/map_io.hpp"

namespace pegnav::cli {

namespace {

namespace fs = std::filesystem;

struct GenerateOpts {
  std::string difficulty, out;
  int count = 0;
  std::uint64_t seed = 0;
  int width = GeneratorParams{}.width;
  int height = GeneratorParams{}.height;
};

struct StatsOpts {
  std::string maps, difficulty, csv;
  int count = 0;
  std::uint64_t seed = 0, goal_seed = 0;
  bool as_csv = false;
};

/// `<difficulty>_<seed>.png`, the seed zero-padded so that names sort in seed order.
std::string map_file_name(Difficulty d, std::uint64_t seed) {
  return fmt::format("{}_{:06d}.png", to_string(d), seed);
}

int run_generate(const GenerateOpts& o) {
  auto difficulty = parse_difficulty(o.difficulty);
  if (!difficulty) return fail(difficulty.error());
  GeneratorParams params;
  params.width = o.width;
  params.height = o.height;
  if (auto v = params.validate(); !v) return fail(v.error());
  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    return fail(make_error(Errc::io, "--out " + o.out + ": cannot create the directory (" +
                                         (ec ? ec.message() : "not a directory") + ")"));
  for (int i = 0; i < o.count; ++i) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i);
    auto s = generate_dungeon(*difficulty, seed, params);
    if (!s) return fail(s.error());
    const fs::path file = out / map_file_name(*difficulty, seed);
    const std::optional<Point2> goal =
        s->goals.empty() ? std::nullopt : std::optional<Point2>(s->goals.front());
    if (auto w = write_dungeon_png(file, s->ground_truth, s->start.position(), goal); !w)
      return fail(make_error(w.error().code, "--out " + o.out + ": " + w.error().message));
  }
  fmt::print("wrote {} {} map(s) to {}\n", o.count, o.difficulty, o.out);
  return 0;
}

void print_summary(const std::string& source, const StatsSummary& s, bool as_csv) {
  const std::pair<const char*, const Moments*> rows[] = {
      {"free_fraction", &s.free_fraction},
      {"geodesic_start_goal_m", &s.geodesic_start_goal_m},
      {"geodesic_over_euclidean", &s.geodesic_over_euclidean},
      {"dead_ends", &s.dead_ends}};
  if (as_csv) {
    fmt::print("source,maps,statistic,mean,std\n");
    for (const auto& [name, m] : rows)
      fmt::print("{},{},{},{:.4f},{:.4f}\n", csv::field(source), s.count, name, m->mean,
                 m->stddev);
    return;
  }
  fmt::print("{} ({} maps)\n{:<26}{:>10}{:>10}\n", source, s.count, "statistic", "mean", "std");
  for (const auto& [name, m] : rows)
    fmt::print("{:<26}{:>10.4f}{:>10.4f}\n", name, m->mean, m->stddev);
}

int run_stats(const StatsOpts& o) {
  StatsOptions options;
  options.goal_seed = o.goal_seed;
  std::vector<MapStats> all;
  std::vector<std::string> names;
  std::string source;
  if (!o.maps.empty()) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (fs::directory_iterator it(o.maps, ec), end; !ec && it != end; it.increment(ec)) {
      std::string ext = it->path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext == ".png") files.push_back(it->path());
    }
    if (ec) return fail(make_error(Errc::io, "--maps " + o.maps + ": " + ec.message()));
    if (files.empty())
      return fail(make_error(Errc::invalid_input, "--maps " + o.maps + ": no .png file"));
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      auto s = load_dungeon_png(f);
      if (!s) return fail(s.error());
      auto st = compute_stats(*s, options);
      if (!st) return fail(st.error());
      all.push_back(*st);
      names.push_back(f.filename().string());
    }
    source = o.maps;
  } else {
    auto difficulty = parse_difficulty(o.difficulty);
    if (!difficulty) return fail(difficulty.error());
    for (int i = 0; i < o.count; ++i) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i);
      auto s = generate_dungeon(*difficulty, seed);
      if (!s) return fail(s.error());
      auto st = compute_stats(*s, options);
      if (!st) return fail(st.error());
      all.push_back(*st);
      names.push_back(s->map_id);
    }
    source = fmt::format("generated:{}:{}..{}", o.difficulty, o.seed,
                         o.seed + static_cast<std::uint64_t>(o.count) - 1);
  }
  if (!o.csv.empty()) {
    std::ofstream f(o.csv);
    f << "map,free_fraction,geodesic_start_goal_m,geodesic_over_euclidean,dead_ends\n";
    for (std::size_t i = 0; i < all.size(); ++i)
      f << fmt::format("{},{:.6f},{:.4f},{:.6f},{}\n", csv::field(names[i]),
                       all[i].free_fraction, all[i].geodesic_start_goal_m,
                       all[i].geodesic_over_euclidean, all[i].dead_ends);
    if (!f) return fail(make_error(Errc::io, "--csv " + o.csv + ": cannot write the file"));
  }
  print_summary(source, summarize(all), o.as_csv);
  return 0;
}

}  // namespace

void add_maps_command(CLI::App& app, Common& /*common*/, Action& action) {
  auto* maps = app.add_subcommand("maps", "map tools");
  maps->require_subcommand(1);
  {
    auto o = std::make_shared<GenerateOpts>();
    auto* gen =
        maps->add_subcommand("generate", "write procedurally generated dungeon maps as PNG");
    gen->add_option("--difficulty", o->difficulty, "level")
        ->check(CLI::IsMember({"easy", "medium", "complex"}))
        ->required();
    gen->add_option("--count", o->count, "number of maps")->check(CLI::PositiveNumber)->required();
    gen->add_option("--seed", o->seed, "first seed (map i uses seed + i)");
    gen->add_option("--out", o->out, "output directory (created if missing)")->required();
    gen->add_option("--width", o->width, "map width, pixels")->capture_default_str();
    gen->add_option("--height", o->height, "map height, pixels")->capture_default_str();
    gen->callback([&action, o] { action = [o] { return run_generate(*o); }; });
  }
  {
    auto o = std::make_shared<StatsOpts>();
    auto* st = maps->add_subcommand(
        "stats",
        "mean and std of the calibration statistics (free fraction, start-goal "
        "geodesic, geodesic / Euclidean, dead ends) of a folder of dungeon PNGs or of "
        "generated maps");
    auto* dir = st->add_option("--maps", o->maps, "every .png in this folder")
                    ->check(CLI::ExistingDirectory);
    auto* diff = st->add_option("--difficulty", o->difficulty, "generated maps of this level")
                     ->check(CLI::IsMember({"easy", "medium", "complex"}))
                     ->excludes(dir);
    auto* count = st->add_option("--count", o->count, "number of generated maps")
                      ->check(CLI::PositiveNumber)
                      ->needs(diff);
    st->add_option("--seed", o->seed, "first seed of the generated maps")->needs(diff);
    diff->needs(count);
    st->add_option("--goal-seed", o->goal_seed, "seed of sample_goal for maps without a target")
        ->capture_default_str();
    st->add_option("--csv", o->csv, "also write one line per map to this CSV file");
    st->add_flag("--summary-csv", o->as_csv, "print the summary as CSV instead of a table");
    st->callback([&action, o, dir, diff] {
      action = [o, dir, diff] {
        if (dir->count() == 0 && diff->count() == 0)
          return fail(make_error(Errc::invalid_input,
                                 "maps stats: give --maps DIR or --difficulty D --count N"));
        return run_stats(*o);
      };
    });
  }
}

}  // namespace pegnav::cli
