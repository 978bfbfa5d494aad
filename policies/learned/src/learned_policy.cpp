#include "learned/learned_policy.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <optional>

#include "learned/network.hpp"
#include "learned/planner_inputs.hpp"
#include "pegnav/core/random.hpp"

namespace pegnav::policies {

namespace fs = std::filesystem;

struct LearnedPolicy::Impl {
  learned::Actor actor{nullptr};
  std::string file;
  bool greedy = true;
  std::mt19937_64 rng;
  std::optional<learned::PlannerInputs> planner;  ///< when the model reads the planner inputs
  DecisionHold hold;
};

void tune_allocator_for_torch() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, static_cast<int>(2u << 30));
  });
}

std::string shipped_weights_path(const std::string& library_file, const std::string& model) {
  const fs::path dir = fs::path(library_file).parent_path();
  const fs::path pegnav_dir = dir.filename() == "plugins" || dir.filename() == "backends"
                                  ? dir.parent_path()
                                  : dir / "pegnav";
  return (pegnav_dir / "models" / (model + ".pt")).string();
}

namespace {
std::string this_library() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&shipped_weights_path), &info) == 0 || !info.dli_fname)
    return {};
  return info.dli_fname;
}
}  // namespace

Result<std::string> resolve_weights(const std::string& weights, const std::string& model,
                                    const std::string& policy) {
  if (weights.empty() &&
      (model.empty() || model.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                            std::string::npos))
    return make_error(Errc::invalid_input,
                      policy + " policy: model '" + model +
                          "': not a shipped model's name (letters, digits, _ and -); set weights "
                          "to a file instead");
  std::string file = weights.empty() ? shipped_weights_path(this_library(), model) : weights;
  if (!fs::exists(file))
    return make_error(Errc::invalid_input,
                      policy + " policy: weights file '" + file + "' does not exist" +
                          (weights.empty() ? " (no shipped model '" + model +
                                                 "' in this installation)"
                                           : ""));
  return file;
}

LearnedPolicy::LearnedPolicy(const Params& p) : impl_(std::make_unique<Impl>()) {
  tune_allocator_for_torch();
  torch::set_num_threads(static_cast<int>(p.threads));
  auto file = resolve_weights(p.weights, p.model, "learned");
  if (!file) throw ErrorException(std::move(file).error());
  impl_->file = *file;
  impl_->greedy = p.selection == "greedy";
  impl_->hold = DecisionHold(p.decision_interval);
  auto actor = learned::load_actor(impl_->file);
  if (!actor) throw ErrorException(make_error(Errc::invalid_input,
                                              "learned policy: " + actor.error().message));
  impl_->actor = *actor;
  if (impl_->actor->config.planner_inputs)
    impl_->planner.emplace(impl_->actor->config.planner_inputs);
}

LearnedPolicy::LearnedPolicy(LearnedPolicy&&) noexcept = default;
LearnedPolicy& LearnedPolicy::operator=(LearnedPolicy&&) noexcept = default;
LearnedPolicy::~LearnedPolicy() = default;

std::optional<std::size_t> DecisionHold::kept(const PolicyInput& input, const NavState* state) {
  const double travelled = state ? state->travelled : 0.0;
  const bool moved = travelled > asked_at_ + 1e-6;
  asked_at_ = travelled;
  if (interval_ <= 0.0 || !state || target_ == no_vertex || !moved ||
      travelled - chosen_at_ >= interval_)
    return std::nullopt;
  for (std::size_t a = 0; a < input.action_indices.size(); ++a) {
    const auto node = static_cast<std::size_t>(input.action_indices[a]);
    if (node < input.vertices.size() && input.vertices[node] == target_) return a;
  }
  return std::nullopt;
}

void DecisionHold::chose(const PolicyInput& input, std::size_t action, const NavState* state) {
  const auto node = static_cast<std::size_t>(input.action_indices[action]);
  target_ = node < input.vertices.size() ? input.vertices[node] : no_vertex;
  chosen_at_ = state ? state->travelled : 0.0;
}

void DecisionHold::reset() {
  target_ = no_vertex;
  chosen_at_ = 0.0;
  asked_at_ = -1.0;
}

std::size_t choose_action(const std::vector<double>& p, bool greedy, std::mt19937_64& rng) {
  if (greedy) return static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
  return weighted_index(rng, p);
}

std::vector<double> LearnedPolicy::probabilities(const PolicyInput& input) const {
  return learned::action_probabilities(impl_->actor, input);
}

Result<std::size_t> LearnedPolicy::select(const PolicyInput& input, const PolicyContext& ctx) {
  Impl& m = *impl_;
  if (const auto kept = m.hold.kept(input, ctx.state)) return *kept;
  std::optional<PolicyInput> full;
  if (m.planner) {
    if (!ctx.state) return make_error(Errc::internal, "learned policy: no navigation state");
    auto r = m.planner->augment(input, *ctx.state);
    if (!r) return std::move(r).error();
    full = std::move(*r);
  }
  const std::size_t a = choose_action(probabilities(full ? *full : input), m.greedy, m.rng);
  m.hold.chose(input, a, ctx.state);
  return a;
}

void LearnedPolicy::reset(std::uint64_t seed) {
  impl_->rng.seed(seed);
  impl_->hold.reset();
  if (impl_->planner) impl_->planner->reset();
}

bool LearnedPolicy::reads_planner_inputs() const { return impl_->planner.has_value(); }

const std::string& LearnedPolicy::weights_file() const { return impl_->file; }

}  // namespace pegnav::policies
