#include "learned/subgoal_policy.hpp"

#include <filesystem>
#include <optional>

#include "learned/learned_policy.hpp"
#include "learned/subgoal_net.hpp"

namespace pegnav::policies {

struct SubgoalPolicy::Impl {
  learned::SubgoalNet net{nullptr};
  std::string file;
  std::size_t max_frontiers = 8;
  std::optional<learned::PlannerInputs> planner;  ///< when the predictor reads them
  DecisionHold hold;
  learned::SubgoalEstimates use = learned::SubgoalEstimates::learned;
};

SubgoalPolicy::SubgoalPolicy(const Params& p) : impl_(std::make_unique<Impl>()) {
  tune_allocator_for_torch();
  torch::set_num_threads(static_cast<int>(p.threads));
  auto file = resolve_weights(p.weights, p.model, "learned_subgoal");
  if (!file) throw ErrorException(std::move(file).error());
  impl_->file = *file;
  auto net = learned::load_subgoal_net(impl_->file);
  if (!net)
    throw ErrorException(make_error(Errc::invalid_input, "learned_subgoal: " + net.error().message));
  impl_->net = *net;
  impl_->max_frontiers = static_cast<std::size_t>(p.max_frontiers);
  impl_->hold = DecisionHold(p.decision_interval);
  impl_->use = p.estimates == "sure_success" ? learned::SubgoalEstimates::sure_success
               : p.estimates == "no_excess"  ? learned::SubgoalEstimates::no_excess
                                             : learned::SubgoalEstimates::learned;
  if (impl_->net->config.planner_inputs) impl_->planner.emplace(impl_->net->config.planner_inputs);
}

SubgoalPolicy::SubgoalPolicy(SubgoalPolicy&&) noexcept = default;
SubgoalPolicy& SubgoalPolicy::operator=(SubgoalPolicy&&) noexcept = default;
SubgoalPolicy::~SubgoalPolicy() = default;

Result<std::size_t> SubgoalPolicy::select(const PolicyInput& input, const PolicyContext& ctx) {
  if (!ctx.state) return make_error(Errc::internal, "learned_subgoal: no navigation state");
  if (const auto kept = impl_->hold.kept(input, ctx.state)) return *kept;
  auto d = learned::subgoal_decide(impl_->net, input, *ctx.state,
                                   impl_->planner ? &*impl_->planner : nullptr,
                                   impl_->max_frontiers, impl_->use);
  if (!d) return std::move(d).error();
  impl_->hold.chose(input, d->action, ctx.state);
  return d->action;
}

void SubgoalPolicy::reset(std::uint64_t) {
  impl_->hold.reset();
  if (impl_->planner) impl_->planner->reset();
}

const std::string& SubgoalPolicy::weights_file() const { return impl_->file; }

}  // namespace pegnav::policies
