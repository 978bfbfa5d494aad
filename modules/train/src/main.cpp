// pegnav-train: the trainer behind `pegnav train` (a separate executable so that `pegnav`
// itself does not load LibTorch).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "pegnav/core/log.hpp"
#include "pegnav/plugin/registry.hpp"
#include "pegnav/train/trainer.hpp"

using namespace pegnav;

int main(int argc, char** argv) {
  CLI::App app{"pegnav train: train the learned frontier policy with discrete SAC"};
  app.name("pegnav train");
  train::TrainOptions o;
  std::string config, out, maps;
  std::vector<std::string> curves_of;
  std::int64_t window = 50;
  bool quiet = false, verbose = false;
  auto* cfg = app.add_option("--config,-c", config, "training YAML file");
  auto* out_opt = app.add_option("--out", out, "run directory (checkpoints, model.pt, curves)");
  app.add_option("--episodes", o.episodes, "training episodes (default: training.episodes)")
      ->check(CLI::PositiveNumber);
  app.add_option("--maps", maps, "training maps folder (default: training.maps, else the "
                                 "config's map source)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--resume", o.resume, "continue the run in --out from its checkpoint");
  app.add_flag("--mpi", o.mpi,
               "rollouts on every rank of an MPI job (mpirun -n K pegnav train --mpi ...), the "
               "learner on rank 0, which writes --out (training.mpi_mode: sync or async)");
  app.add_option("--seed", o.seed, "training seed");
  app.add_option("--set", o.overrides, "override a config key, e.g. training.batch_size=32");
  auto* quiet_flag =
      app.add_flag("--quiet,-q", quiet, "print nothing on stderr but errors (no progress)");
  app.add_flag("--verbose,-v", verbose, "also print details (the plugins composed)")
      ->excludes(quiet_flag);
  auto* curves = app.add_option("--curves-of", curves_of,
                                "instead of training: mean ± std curves over these run "
                                "directories (seeds), written to --out; LABEL=DIR,DIR,... "
                                "per method puts several methods in one figure")
                     ->excludes(cfg);
  std::string check_predictor, samples;
  auto* check = app.add_option("--check-predictor", check_predictor,
                               "instead of training: how well this learned_subgoal predictor "
                               "file estimates the labels of --samples")
                    ->excludes(cfg)
                    ->excludes(curves);
  app.add_option("--samples", samples,
                 "with --check-predictor: the replay.bin of a subgoal training run")
      ->needs(check);
  app.add_option("--window", window, "with --curves-of: episodes per point")
      ->check(CLI::PositiveNumber)
      ->needs(curves);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  log::set_sink(log::stderr_sink());
  log::set_level(quiet ? log::Level::error : verbose ? log::Level::debug : log::Level::note);
  if (!check_predictor.empty()) {
    if (samples.empty()) {
      log::error("train: --check-predictor needs --samples FILE");
      return 2;
    }
    auto r = train::subgoal_predictor_report(check_predictor, samples);
    if (!r) {
      log::error("train: " + r.error().message);
      return 2;
    }
    std::fputs(r->c_str(), stdout);
    return 0;
  }
  if (out_opt->count() == 0) {
    log::error("train: --out is required");
    return 2;
  }
  if (!curves_of.empty()) {
    // LABEL=DIR,DIR,... names a method's runs (several methods: one figure); plain DIRs are
    // the runs of one.
    std::vector<train::CurveGroup> groups;
    std::vector<std::filesystem::path> runs;
    for (const auto& c : curves_of) {
      const auto eq = c.find('=');
      if (eq == std::string::npos) {
        runs.emplace_back(c);
        continue;
      }
      train::CurveGroup g{c.substr(0, eq), {}};
      for (std::size_t pos = eq + 1; pos <= c.size();) {
        const auto comma = std::min(c.find(',', pos), c.size());
        if (comma > pos) g.runs.emplace_back(c.substr(pos, comma - pos));
        pos = comma + 1;
      }
      groups.push_back(std::move(g));
    }
    if (!groups.empty() && !runs.empty()) {
      log::error("train: --curves-of: give every run as LABEL=DIR,... or none (mixed: " +
                 runs.front().string() + ")");
      return 2;
    }
    if (auto r = groups.empty() ? train::write_curves(runs, out, window)
                                : train::write_curves(groups, out, window);
        !r) {
      log::error("train: " + r.error().message);
      return 2;
    }
    std::printf("wrote %s/curves.csv and %s/curves.png\n", out.c_str(), out.c_str());
    return 0;
  }
  if (config.empty()) {
    log::error("train: --config is required");
    return 2;
  }
  o.config = config;
  o.out = out;
  o.maps = maps;
  o.progress = !quiet;
  Registry registry;
  registry.scan(Registry::default_search_path());
  auto r = train::run_training(o, registry);
  if (!r) {
    log::error("train: " + r.error().message);
    return r.error().code == Errc::failed || r.error().code == Errc::unreachable ? 1 : 2;
  }
  if (!r->writes) return 0;  // another rank of an MPI job: rank 0 reports
  std::printf("trained %lld episodes, %lld updates, %lld transitions in %.0f s; best held-back "
              "SPL %.3f; model: %s\nthis run: %.0f environment steps/s (rollouts), %.2f "
              "updates/s\n",
              static_cast<long long>(r->progress.episodes),
              static_cast<long long>(r->progress.updates),
              static_cast<long long>(r->progress.transitions), r->progress.wall_s,
              r->best_eval_spl, r->model.c_str(), r->env_steps_per_s, r->updates_per_s);
  std::printf("over the wall time: %.0f environment steps/s, %.2f updates/s\n",
              r->env_steps_per_wall_s, r->updates_per_wall_s);
  if (!r->traffic.empty()) std::printf("%s\n", r->traffic.c_str());
  return 0;
}
