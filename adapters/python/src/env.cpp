#include "env.hpp"

#include <fmt/core.h>

#include "pegnav/config/config.hpp"
#include "pegnav/nav/eval.hpp"

namespace pegnav::python {

namespace fs = std::filesystem;

/// The frontier policy the navigator asks inside an Env: it hands the decision to the caller
/// and waits for its action. The configured policy (`inner`) is reset with it, so that
/// `policy_action` asks it in the same state as an episode would.
class Env::ExternalPolicy final : public FrontierPolicyInterface {
 public:
  ExternalPolicy(Env& env, PluginHandle<FrontierPolicyInterface> inner)
      : env_(env), inner_(std::move(inner)) {}

  Result<std::size_t> select(const PolicyInput& input,
                             const PolicyContext& context) noexcept override {
    if (passthrough) {  // Env::run_policy: the configured policy decides, in this thread
      ++passthrough_calls;
      return inner_->select(input, context);
    }
    std::unique_lock lock(env_.mutex_);
    if (env_.abort_) return abandoned();
    env_.pending_input_ = &input;
    env_.pending_context_ = &context;
    env_.phase_ = Phase::deciding;
    env_.cv_.notify_all();
    env_.cv_.wait(lock, [&] { return env_.action_.has_value() || env_.abort_; });
    env_.pending_input_ = nullptr;
    env_.pending_context_ = nullptr;
    if (env_.abort_) return abandoned();
    const std::size_t a = *env_.action_;
    env_.action_.reset();
    return a;
  }
  Result<void> reset(std::uint64_t seed) noexcept override {
    if (inner_) return inner_->reset(seed);
    return ok();
  }
  FrontierPolicyInterface* inner() const noexcept { return inner_.get(); }

  bool passthrough = false;
  std::uint64_t passthrough_calls = 0;

 private:
  static Error abandoned() {
    return make_error(Errc::failed, "pegnav.Env: the episode was abandoned (reset or close)");
  }
  Env& env_;
  PluginHandle<FrontierPolicyInterface> inner_;
};

Result<std::unique_ptr<Env>> Env::create(const EnvOptions& o, const Registry& registry) {
  std::unique_ptr<Env> env(new Env());
  env->options_ = o;
  if (!o.maps.empty() && !o.difficulty.empty())
    return make_error(Errc::invalid_input, "give maps or difficulty, not both");
  for (const auto& m : o.maps) {
    std::error_code ec;
    if (fs::is_directory(m, ec)) {
      EvalOptions eo;
      eo.maps_dir = m;
      auto tasks = eval_tasks(eo);
      if (!tasks) return std::move(tasks).error();
      for (const auto& t : *tasks) env->map_files_.push_back(t.map_path);
    } else if (fs::is_regular_file(m, ec)) {
      env->map_files_.push_back(m);
    } else {
      return make_error(Errc::invalid_input, "maps: " + m.string() + ": no such file or folder");
    }
  }
  Result<NavigatorConfig> cfg = make_error(Errc::internal, "");
  if (!o.maps.empty() || !o.difficulty.empty()) {
    EvalOptions eo;
    eo.overrides = o.overrides;
    if (!o.maps.empty()) eo.maps_dir = o.maps.front();
    eo.difficulty = o.difficulty;
    cfg = eval_config(o.config, eo);
  } else {
    cfg = load_navigator_config(o.config, o.overrides);
  }
  if (!cfg) return std::move(cfg).error();
  if (cfg->map_source.plugin.empty())
    return make_error(Errc::invalid_input,
                      o.config.string() +
                          ": the config names no map_source; give maps= or difficulty=");
  auto reward = pegnav::reward_params(cfg->training);
  if (!reward) return std::move(reward).error();
  env->reward_ = *reward;
  ComposeOptions co;
  co.create_frontier_policy = !cfg->frontier_policy.plugin.empty();
  auto pipeline = compose(*cfg, registry, co);
  if (!pipeline) return std::move(pipeline).error();
  env->pipeline_ = std::move(*pipeline);
  env->policy_name_ = env->pipeline_.frontier_policy_info.name;
  auto* external = new ExternalPolicy(*env, std::move(env->pipeline_.frontier_policy));
  env->external_ = external;
  env->pipeline_.frontier_policy = PluginHandle<FrontierPolicyInterface>(
      external, [](void* p) { delete static_cast<FrontierPolicyInterface*>(p); }, nullptr);
  // The capabilities stay the configured policy's: it sees what it would see in an episode.
  if (!co.create_frontier_policy) {
    env->pipeline_.frontier_policy_info.name = "external (pegnav.Env)";
    env->pipeline_.frontier_policy_info.kind = PluginKind::frontier_policy;
  }
  env->next_seed_ = o.seed;
  return env;
}

Env::~Env() { close(); }

void Env::close() noexcept {
  {
    std::lock_guard lock(mutex_);
    abort_ = true;
    cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  phase_ = Phase::idle;
  abort_ = false;
  began_reset_ = began_step_ = false;
}

bool Env::awaiting_action() const noexcept {
  std::lock_guard lock(const_cast<std::mutex&>(mutex_));
  return phase_ == Phase::deciding;
}

Result<std::uint64_t> Env::load_next() {
  const std::uint64_t seed = next_seed_;
  next_seed_ += options_.seed_stride;
  EpisodeRequest req;
  req.seed = seed;
  if (!map_files_.empty()) req.map_path = map_files_[seed % map_files_.size()].string();
  auto scenario = pipeline_.map_source->load(req);
  if (!scenario) return std::move(scenario).error();
  scenario_ = std::move(*scenario);
  return seed;
}

Result<Env::PolicyRun> Env::run_policy(std::optional<std::uint64_t> seed) {
  close();
  if (!external_->inner())
    return make_error(Errc::invalid_input, "run_policy: the config names no frontier_policy");
  if (seed) next_seed_ = *seed;
  auto s = load_next();
  if (!s) return std::move(s).error();
  external_->passthrough = true;
  external_->passthrough_calls = 0;
  PolicyRun out{run_episode(pipeline_, scenario_, *s), 0};
  external_->passthrough = false;
  out.policy_decisions = external_->passthrough_calls;
  return out;
}

Result<void> Env::start_episode() {
  if (thread_.joinable()) thread_.join();
  auto loaded = load_next();
  if (!loaded) return std::move(loaded).error();
  const std::uint64_t seed = *loaded;
  state_.input = PolicyInput{};
  state_.decision = 0;
  state_.travelled = 0.0;
  state_.robot = scenario_.start;
  state_.goal = scenario_.goals.empty() ? Point2{} : scenario_.goals.front();
  state_.seed = seed;
  state_.map = scenario_.map_id;
  state_.result.reset();
  {
    std::lock_guard lock(mutex_);
    phase_ = Phase::running;
    abort_ = false;
    action_.reset();
    finished_.reset();
  }
  thread_ = std::thread([this, seed] {
    EpisodeResult r = run_episode(pipeline_, scenario_, seed);
    std::lock_guard lock(mutex_);
    finished_ = std::move(r);
    phase_ = Phase::finished;
    cv_.notify_all();
  });
  return ok();
}

void Env::wait_locked(std::unique_lock<std::mutex>& lock) {
  cv_.wait(lock, [&] { return phase_ != Phase::running; });
}

void Env::capture_decision() {
  state_.input = *pending_input_;
  if (const NavState* s = pending_context_->state) {
    state_.goal = s->goal;
    state_.robot = s->robot;
    state_.travelled = s->travelled;
  }
  ++state_.decision;
}

Result<void> Env::begin_reset(std::optional<std::uint64_t> seed) {
  close();
  if (seed) next_seed_ = *seed;
  state_.skipped = 0;
  state_.reward = 0.0;
  state_.terminated = state_.truncated = false;
  if (auto r = start_episode(); !r) return r;
  began_reset_ = true;
  return ok();
}

Result<void> Env::finish_reset() {
  if (!began_reset_) return make_error(Errc::internal, "finish_reset without begin_reset");
  began_reset_ = false;
  constexpr std::uint64_t max_skips = 1000;
  for (;;) {
    std::unique_lock lock(mutex_);
    wait_locked(lock);
    if (phase_ == Phase::deciding) {
      capture_decision();
      return ok();
    }
    // Ended before its first decision: skip it, unless it is an error (a bad config or map).
    EpisodeResult r = std::move(*finished_);
    lock.unlock();
    if (thread_.joinable()) thread_.join();
    if (r.status == EpisodeStatus::error)
      return make_error(Errc::failed, r.map + " (seed " + std::to_string(r.seed) + "): " + r.reason);
    if (++state_.skipped >= max_skips)
      return make_error(Errc::failed,
                        fmt::format("{} episodes in a row ended before their first decision "
                                    "(the last: {}: {})", max_skips, r.map, r.reason));
    if (auto s = start_episode(); !s) return s;
  }
}

Result<void> Env::reset(std::optional<std::uint64_t> seed) {
  if (auto r = begin_reset(seed); !r) return r;
  return finish_reset();
}

Result<void> Env::begin_step(std::size_t action) {
  std::lock_guard lock(mutex_);
  if (phase_ != Phase::deciding)
    return make_error(Errc::invalid_input,
                      phase_ == Phase::finished || phase_ == Phase::idle
                          ? "step: the episode has ended or not begun; call reset()"
                          : "step: no decision is pending");
  if (action >= state_.input.action_count())
    return make_error(Errc::invalid_input,
                      fmt::format("step: action {} out of range: {} frontier(s) to choose from",
                                  action, state_.input.action_count()));
  action_ = action;
  phase_ = Phase::running;
  cv_.notify_all();
  began_step_ = true;
  return ok();
}

Result<void> Env::finish_step() {
  if (!began_step_) return make_error(Errc::internal, "finish_step without begin_step");
  began_step_ = false;
  const double before = state_.travelled;
  std::unique_lock lock(mutex_);
  wait_locked(lock);
  if (phase_ == Phase::deciding) {
    capture_decision();
    state_.reward = decision_reward(reward_, before, state_.travelled, false);
    state_.terminated = state_.truncated = false;
    return ok();
  }
  EpisodeResult r = std::move(*finished_);
  finished_.reset();
  lock.unlock();
  if (thread_.joinable()) thread_.join();
  state_.reward = decision_reward(reward_, before, r.path_length_m, r.success);
  state_.terminated = r.success;
  state_.truncated = !r.success;
  state_.result = std::move(r);
  return ok();
}

Result<void> Env::step(std::size_t action) {
  if (auto r = begin_step(action); !r) return r;
  return finish_step();
}

Result<std::size_t> Env::policy_action() {
  std::lock_guard lock(mutex_);
  if (phase_ != Phase::deciding)
    return make_error(Errc::invalid_input, "policy_action: no decision is pending; call reset()");
  FrontierPolicyInterface* inner = external_->inner();
  if (!inner)
    return make_error(Errc::invalid_input, "policy_action: the config names no frontier_policy");
  auto a = inner->select(*pending_input_, *pending_context_);
  if (!a) return std::move(a).error();
  if (*a >= pending_input_->action_count())
    return make_error(Errc::failed, fmt::format("policy_action: {} returned action {} of {}",
                                                policy_name_, *a,
                                                pending_input_->action_count()));
  return *a;
}

Result<std::unique_ptr<VectorEnv>> VectorEnv::create(std::size_t n, const EnvOptions& options,
                                                     const Registry& registry) {
  if (n == 0) return make_error(Errc::invalid_input, "VectorEnv: n must be at least 1");
  auto v = std::make_unique<VectorEnv>();
  for (std::size_t i = 0; i < n; ++i) {
    EnvOptions o = options;
    o.seed = options.seed + i * options.seed_stride;
    o.seed_stride = options.seed_stride * n;
    auto e = Env::create(o, registry);
    if (!e) return std::move(e).error();
    v->envs_.push_back(std::move(*e));
  }
  v->outcomes_.resize(n);
  return v;
}

Result<void> VectorEnv::reset(std::optional<std::uint64_t> seed) {
  const std::size_t n = envs_.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::optional<std::uint64_t> s;
    if (seed) s = *seed + i;
    if (auto r = envs_[i]->begin_reset(s); !r) return r;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (auto r = envs_[i]->finish_reset(); !r) return r;
    outcomes_[i] = Outcome{};
  }
  return ok();
}

Result<void> VectorEnv::step(const std::vector<std::size_t>& actions) {
  const std::size_t n = envs_.size();
  if (actions.size() != n)
    return make_error(Errc::invalid_input,
                      fmt::format("actions: expected {} actions, got {}", n, actions.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (auto r = envs_[i]->begin_step(actions[i]); !r)
      return make_error(r.error().code, fmt::format("env {}: {}", i, r.error().message));
  std::vector<std::size_t> ended;
  for (std::size_t i = 0; i < n; ++i) {
    if (auto r = envs_[i]->finish_step(); !r) return r;
    const EnvState& s = envs_[i]->state();
    Outcome& o = outcomes_[i];
    o.reward = s.reward;
    o.terminated = s.terminated;
    o.truncated = s.truncated;
    o.result = s.result;
    if (s.result) {
      o.final_input = s.input;
      ended.push_back(i);
    } else {
      o.final_input = PolicyInput{};
    }
  }
  for (auto i : ended)
    if (auto r = envs_[i]->begin_reset(std::nullopt); !r) return r;
  for (auto i : ended)
    if (auto r = envs_[i]->finish_reset(); !r) return r;
  return ok();
}

void VectorEnv::close() noexcept {
  for (auto& e : envs_) e->close();
}

}  // namespace pegnav::python
