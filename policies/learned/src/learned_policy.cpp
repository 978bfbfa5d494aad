#include "learned/learned_policy.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <optional>

#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"

namespace pegnav::policies {

namespace fs = std::filesystem;

struct LearnedPolicy::Impl {
  learned::Actor actor{nullptr};
  std::string file;
  bool greedy = true;
  std::mt19937_64 rng;
  std::optional<learned::PlannerInputs> planner;  ///< when the model reads the planner inputs
};

void tune_allocator_for_torch() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, static_cast<int>(2u << 30));
  });
}

std::string shipped_weights_path(const std::string& plugin_file) {
  return (fs::path(plugin_file).parent_path().parent_path() / "models" / "learned.pt").string();
}

namespace {
std::string this_library() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&shipped_weights_path), &info) == 0 || !info.dli_fname)
    return {};
  return info.dli_fname;
}
}  // namespace

LearnedPolicy::LearnedPolicy(const Params& p) : impl_(std::make_unique<Impl>()) {
  tune_allocator_for_torch();
  torch::set_num_threads(static_cast<int>(p.threads));
  impl_->file = p.weights.empty() ? shipped_weights_path(this_library()) : p.weights;
  impl_->greedy = p.selection == "greedy";
  if (!fs::exists(impl_->file))
    throw ErrorException(make_error(
        Errc::invalid_input,
        "learned policy: weights file '" + impl_->file + "' does not exist" +
            (p.weights.empty() ? " (the shipped model is missing from this installation)" : "")));
  auto actor = learned::load_actor(impl_->file);
  if (!actor) throw ErrorException(make_error(Errc::invalid_input,
                                              "learned policy: " + actor.error().message));
  impl_->actor = *actor;
  if (impl_->actor->config.planner_inputs) impl_->planner.emplace();
}

LearnedPolicy::LearnedPolicy(LearnedPolicy&&) noexcept = default;
LearnedPolicy& LearnedPolicy::operator=(LearnedPolicy&&) noexcept = default;
LearnedPolicy::~LearnedPolicy() = default;

std::size_t choose_action(const std::vector<double>& p, bool greedy, std::mt19937_64& rng) {
  if (greedy) return static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
  std::discrete_distribution<std::size_t> pick(p.begin(), p.end());
  return pick(rng);
}

std::vector<double> LearnedPolicy::probabilities(const PolicyInput& input) const {
  return learned::action_probabilities(impl_->actor, input);
}

Result<std::size_t> LearnedPolicy::select(const PolicyInput& input, const PolicyContext& ctx) {
  if (!impl_->planner) return choose_action(probabilities(input), impl_->greedy, impl_->rng);
  if (!ctx.state) return make_error(Errc::internal, "learned policy: no navigation state");
  auto full = impl_->planner->augment(input, *ctx.state);
  if (!full) return std::move(full).error();
  return choose_action(probabilities(*full), impl_->greedy, impl_->rng);
}

void LearnedPolicy::reset(std::uint64_t seed) {
  impl_->rng.seed(seed);
  if (impl_->planner) impl_->planner->reset();
}

bool LearnedPolicy::reads_planner_inputs() const { return impl_->planner.has_value(); }

const std::string& LearnedPolicy::weights_file() const { return impl_->file; }

}  // namespace pegnav::policies
