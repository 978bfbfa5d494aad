// pegnav-train: the trainer behind `pegnav train` (a separate executable so that `pegnav`
// itself does not load LibTorch).
#include <CLI/CLI.hpp>

#include <cstdio>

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
  bool quiet = false;
  auto* cfg = app.add_option("--config,-c", config, "training YAML file");
  app.add_option("--out", out, "run directory (checkpoints, model.pt, curves)")->required();
  app.add_option("--episodes", o.episodes, "training episodes (default: training.episodes)")
      ->check(CLI::PositiveNumber);
  app.add_option("--maps", maps, "training maps folder (default: training.maps, else the "
                                 "config's map source)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--resume", o.resume, "continue the run in --out from its checkpoint");
  app.add_option("--seed", o.seed, "training seed");
  app.add_option("--set", o.overrides, "override a config key, e.g. training.batch_size=32");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  auto* curves = app.add_option("--curves-of", curves_of,
                                "instead of training: mean ± std curves over these run "
                                "directories (seeds), written to --out")
                     ->excludes(cfg);
  app.add_option("--window", window, "with --curves-of: episodes per point")
      ->check(CLI::PositiveNumber)
      ->needs(curves);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!curves_of.empty()) {
    std::vector<std::filesystem::path> runs(curves_of.begin(), curves_of.end());
    if (auto r = train::write_curves(runs, out, window); !r) {
      std::fprintf(stderr, "pegnav: train: %s\n", r.error().message.c_str());
      return 2;
    }
    std::printf("wrote %s/curves.csv and %s/curves.png\n", out.c_str(), out.c_str());
    return 0;
  }
  if (config.empty()) {
    std::fprintf(stderr, "pegnav: train: --config is required\n");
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
    std::fprintf(stderr, "pegnav: train: %s\n", r.error().message.c_str());
    return r.error().code == Errc::failed || r.error().code == Errc::unreachable ? 1 : 2;
  }
  std::printf("trained %lld episodes, %lld updates, %lld transitions in %.0f s; best held-back "
              "SPL %.3f; model: %s\nthis run: %.0f environment steps/s (rollouts), %.2f "
              "updates/s\n",
              static_cast<long long>(r->progress.episodes),
              static_cast<long long>(r->progress.updates),
              static_cast<long long>(r->progress.transitions), r->progress.wall_s,
              r->best_eval_spl, r->model.c_str(), r->env_steps_per_s, r->updates_per_s);
  return 0;
}
