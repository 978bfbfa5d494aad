#include "pegnav/train/sac.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "learned/network.hpp"

namespace pegnav::train {

using learned::Actor;
using learned::Critic;
using learned::GraphBatch;

void set_torch_threads(int n) { torch::set_num_threads(std::max(1, n)); }

struct SacAgent::Impl {
  learned::NetworkConfig config;
  SacParams params;
  Actor actor{nullptr};
  Critic q1{nullptr}, q2{nullptr}, t1{nullptr}, t2{nullptr};
  torch::Tensor log_alpha;
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt, alpha_opt;

  Impl(const learned::NetworkConfig& c, const SacParams& p, std::uint64_t seed)
      : config(c), params(p) {
    torch::manual_seed(seed);
    actor = Actor(c);
    q1 = Critic(c);
    q2 = Critic(c);
    t1 = Critic(c);
    t2 = Critic(c);
    learned::soft_update(*t1, *q1, 1.0);
    learned::soft_update(*t2, *q2, 1.0);
    for (auto& t : {t1, t2})
      for (auto& param : t->parameters()) param.set_requires_grad(false);
    log_alpha = torch::full({1}, std::log(p.initial_alpha), torch::requires_grad());
    actor_opt = std::make_unique<torch::optim::Adam>(actor->parameters(),
                                                     torch::optim::AdamOptions(p.lr_actor));
    auto critic_params = q1->parameters();
    for (auto& x : q2->parameters()) critic_params.push_back(x);
    critic_opt = std::make_unique<torch::optim::Adam>(critic_params,
                                                      torch::optim::AdamOptions(p.lr_critic));
    alpha_opt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha},
                                                     torch::optim::AdamOptions(p.lr_alpha));
  }

  GraphBatch batch_of(std::span<const PolicyInput* const> graphs) const {
    return learned::make_batch(graphs, config);
  }
};

SacAgent::SacAgent(const learned::NetworkConfig& network, const SacParams& params,
                   std::uint64_t seed)
    : impl_(std::make_unique<Impl>(network, params, seed)) {}
SacAgent::SacAgent(SacAgent&&) noexcept = default;
SacAgent& SacAgent::operator=(SacAgent&&) noexcept = default;
SacAgent::~SacAgent() = default;

std::vector<double> SacAgent::probabilities(const PolicyInput& state) const {
  return learned::action_probabilities(impl_->actor, state);
}

std::vector<double> SacAgent::q_values(const PolicyInput& state) const {
  c10::InferenceMode guard;
  const PolicyInput* g[] = {&state};
  const auto b = impl_->batch_of(g);
  return learned::action_values(torch::min(impl_->q1->forward(b), impl_->q2->forward(b))[0],
                                state);
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// One chunk of a batch: graphs of similar sizes padded together.
struct Chunk {
  GraphBatch s, n;
  torch::Tensor r, nd, a;
  torch::Tensor teacher;  ///< [B, N] the teacher's targets (teacher_rows); undefined without
  torch::Tensor taught;   ///< [B, N] 1 at the action nodes of transitions with a teacher
  double weight = 0.0;  ///< share of the batch
};

/// The teacher's rows from each transition's `oracle_cost` y, at its action nodes (0 elsewhere):
/// the distribution softmax(-(y - min y) / T) (choice), or the logit targets
/// -min((y - min y) / T, 10) (cost). `taught` marks the action nodes of rows with usable costs.
void teacher_rows(std::span<const Transition* const> ts, Chunk& c, const SacParams& p) {
  const auto B = static_cast<std::int64_t>(ts.size());
  const std::int64_t N = c.s.action_mask.size(1);
  const auto cells = static_cast<std::size_t>(B * N);
  std::vector<float> target(cells, 0.0f), taught(cells, 0.0f);
  const bool choice = p.oracle_target == SacParams::OracleTarget::choice;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const auto& y = ts[i]->oracle_cost;
    const auto& nodes = c.s.action_nodes[i];
    if (y.size() != nodes.size()) continue;
    const float best = *std::min_element(y.begin(), y.end());
    if (!std::isfinite(best)) continue;
    std::vector<double> v(y.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < y.size(); ++k) {
      const double excess = std::isfinite(y[k]) ? (y[k] - best) / p.oracle_temperature : inf;
      v[k] = choice ? std::exp(-excess) : -std::min(excess, 10.0);
      if (choice) sum += v[k];
    }
    const std::size_t row = i * static_cast<std::size_t>(N);
    for (std::size_t k = 0; k < y.size(); ++k) {
      const auto at = row + static_cast<std::size_t>(nodes[k]);
      target[at] = static_cast<float>(choice ? v[k] / sum : v[k]);
      taught[at] = 1.0f;
    }
  }
  c.teacher = torch::from_blob(target.data(), {B, N}, torch::kFloat32).clone();
  c.taught = torch::from_blob(taught.data(), {B, N}, torch::kFloat32).clone();
}

}  // namespace

UpdateStats SacAgent::update(std::span<const Transition* const> batch_in) {
  Impl& m = *impl_;
  // Sort by graph size and cut into chunks of at most `chunk` transitions, so that a large
  // graph pads only its neighbours in size (attention costs N^2 per graph).
  std::vector<const Transition*> batch(batch_in.begin(), batch_in.end());
  std::sort(batch.begin(), batch.end(), [](const Transition* x, const Transition* y) {
    return std::max(x->state->node_count(), x->next ? x->next->node_count() : 0) <
           std::max(y->state->node_count(), y->next ? y->next->node_count() : 0);
  });
  constexpr std::size_t chunk = 16;
  std::vector<Chunk> chunks;
  for (std::size_t lo = 0; lo < batch.size(); lo += chunk) {
    const std::size_t hi = std::min(batch.size(), lo + chunk);
    std::vector<const PolicyInput*> states, nexts;
    std::vector<float> reward, not_done;
    std::vector<std::int64_t> action;
    for (std::size_t i = lo; i < hi; ++i) {
      const Transition* t = batch[i];
      states.push_back(t->state.get());
      nexts.push_back(t->done || !t->next ? t->state.get() : t->next.get());
      reward.push_back(static_cast<float>(t->reward));
      not_done.push_back(t->done ? 0.0f : 1.0f);
    }
    Chunk c;
    c.s = m.batch_of(states);
    c.n = m.batch_of(nexts);
    const auto B = static_cast<std::int64_t>(hi - lo);
    for (std::size_t i = lo; i < hi; ++i) action.push_back(c.s.action_nodes[i - lo][batch[i]->action]);
    c.r = torch::from_blob(reward.data(), {B}, torch::kFloat32).clone();
    c.nd = torch::from_blob(not_done.data(), {B}, torch::kFloat32).clone();
    c.a = torch::from_blob(action.data(), {B, 1}, torch::kInt64).clone();
    c.weight = static_cast<double>(B) / static_cast<double>(batch.size());
    if (m.params.oracle_weight > 0.0)
      teacher_rows(std::span(batch).subspan(lo, hi - lo), c, m.params);
    chunks.push_back(std::move(c));
  }
  const double alpha = m.log_alpha.exp().item<double>();
  UpdateStats st;

  // Critics: y = r + gamma (1 - done) sum_a' pi(a'|s') [min Q'(s', a') - alpha log pi(a'|s')].
  std::vector<torch::Tensor> q_min(chunks.size());
  m.critic_opt->zero_grad();
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    const Chunk& c = chunks[k];
    torch::Tensor y;
    {
      torch::NoGradGuard ng;
      const auto logp_n = learned::masked_log_softmax(m.actor(c.n), c.n.action_mask);
      const auto p_n = logp_n.exp() * c.n.action_mask.to(torch::kFloat32);
      const auto q_n = torch::min(m.t1(c.n), m.t2(c.n));
      y = c.r + m.params.gamma * c.nd * (p_n * (q_n - alpha * logp_n)).sum(-1);
    }
    const auto q1_all = m.q1(c.s), q2_all = m.q2(c.s);
    const auto q1 = q1_all.gather(1, c.a).squeeze(1), q2 = q2_all.gather(1, c.a).squeeze(1);
    const auto loss = (torch::mse_loss(q1, y) + torch::mse_loss(q2, y)) * c.weight;
    loss.backward();
    q_min[k] = torch::min(q1_all, q2_all).detach();
    st.critic_loss += loss.item<double>();
    st.q_mean += q1.mean().item<double>() * c.weight;
  }
  torch::nn::utils::clip_grad_norm_(m.critic_opt->param_groups()[0].params(),
                                    m.params.max_grad_norm);
  m.critic_opt->step();

  // Actor: minimise sum_a pi(a|s) [alpha log pi(a|s) - min Q(s, a)]; temperature: keep each
  // state's entropy near ratio * log |A(s)|.
  m.actor_opt->zero_grad();
  torch::Tensor alpha_term = torch::zeros({1});
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    const Chunk& c = chunks[k];
    const auto mask = c.s.action_mask.to(torch::kFloat32);
    const auto logits = m.actor(c.s);
    const auto logp = learned::masked_log_softmax(logits, c.s.action_mask);
    const auto p = logp.exp() * mask;
    auto loss = (p * (alpha * logp - q_min[k])).sum(-1).mean() * c.weight;
    st.actor_loss += loss.item<double>();
    if (c.teacher.defined()) {
      // Per transition: the cross-entropy to the teacher (logp is 0 off the action nodes), or
      // the mean squared error of the logits at the taught nodes (elsewhere the logit is
      // zeroed and the teacher is 0). Rows without costs have a zero teacher and no taught
      // node, so both terms are 0 there.
      const auto per =
          m.params.oracle_target == SacParams::OracleTarget::choice
              ? -(c.teacher * logp).sum(-1)
              : (logits.masked_fill(c.taught == 0, 0.0) - c.teacher).square().sum(-1) /
                    c.taught.sum(-1).clamp_min(1.0);
      const auto aux = per.mean() * c.weight;
      st.oracle_loss += aux.item<double>();
      loss = loss + m.params.oracle_weight * aux;
    }
    loss.backward();
    const auto entropy = -(p * logp).sum(-1).detach();
    const auto target = m.params.target_entropy_ratio * mask.sum(-1).log();
    alpha_term = alpha_term + (entropy - target).mean() * c.weight;
    st.entropy += entropy.mean().item<double>() * c.weight;
  }
  torch::nn::utils::clip_grad_norm_(m.actor->parameters(), m.params.max_grad_norm);
  m.actor_opt->step();
  m.alpha_opt->zero_grad();
  (m.log_alpha * alpha_term.detach()).sum().backward();
  m.alpha_opt->step();

  learned::soft_update(*m.t1, *m.q1, m.params.tau);
  learned::soft_update(*m.t2, *m.q2, m.params.tau);
  st.alpha = m.log_alpha.exp().item<double>();
  return st;
}

double SacAgent::alpha() const { return impl_->log_alpha.exp().item<double>(); }
const learned::NetworkConfig& SacAgent::network() const { return impl_->config; }

namespace {
constexpr const char* checkpoint_tag = "pegnav-sac-checkpoint-v1";
}

Result<void> SacAgent::save_checkpoint(const std::string& file, const Progress& progress) const {
  const Impl& m = *impl_;
  const std::string tmp = file + ".tmp";
  try {
    torch::serialize::OutputArchive ar;
    learned::write_config(ar, m.config);
    ar.write("checkpoint", c10::IValue(std::string(checkpoint_tag)));
    learned::write_module(ar, "actor", *m.actor);
    learned::write_module(ar, "q1", *m.q1);
    learned::write_module(ar, "q2", *m.q2);
    learned::write_module(ar, "t1", *m.t1);
    learned::write_module(ar, "t2", *m.t2);
    ar.write("log_alpha", m.log_alpha.detach());
    ar.write("progress", torch::tensor({progress.episodes, progress.updates,
                                        progress.transitions},
                                       torch::kInt64));
    ar.write("wall_s", torch::tensor({progress.wall_s}, torch::kDouble));
    for (auto [name, opt] : {std::pair{"opt_actor", m.actor_opt.get()},
                             std::pair{"opt_critic", m.critic_opt.get()},
                             std::pair{"opt_alpha", m.alpha_opt.get()}}) {
      torch::serialize::OutputArchive sub;
      opt->save(sub);
      ar.write(name, sub);
    }
    ar.save_to(tmp);
    std::filesystem::rename(tmp, file);
    return ok();
  } catch (const std::exception& e) {
    return make_error(Errc::io, file + ": cannot write the checkpoint: " + e.what());
  }
}

Result<Progress> SacAgent::load_checkpoint(const std::string& file) {
  Impl& m = *impl_;
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(file);
  } catch (const std::exception& e) {
    std::string what = e.what();
    return make_error(Errc::invalid_input, file + ": cannot read the checkpoint: " +
                                               what.substr(0, what.find('\n')));
  }
  try {
    c10::IValue tag;
    if (!ar.try_read("checkpoint", tag) || !tag.isString() || tag.toStringRef() != checkpoint_tag)
      return make_error(Errc::invalid_input, file + ": not a pegnav training checkpoint");
    auto config = learned::read_config(ar, file);
    if (!config) return std::move(config).error();
    if (!(*config == m.config))
      return make_error(Errc::invalid_input,
                        file + ": the checkpoint was made with other network sizes than the "
                               "training config (embedding " +
                            std::to_string(config->embedding) + " vs " +
                            std::to_string(m.config.embedding) + ", ...)");
    for (auto [name, mod] : {std::pair<const char*, torch::nn::Module*>{"actor", m.actor.get()},
                             {"q1", m.q1.get()}, {"q2", m.q2.get()}, {"t1", m.t1.get()},
                             {"t2", m.t2.get()}})
      if (auto r = learned::read_module(ar, name, *mod, file); !r) return std::move(r).error();
    torch::Tensor la, prog, wall;
    if (!ar.try_read("log_alpha", la) || !ar.try_read("progress", prog) ||
        !ar.try_read("wall_s", wall) || prog.numel() != 3)
      return make_error(Errc::invalid_input, file + ": the checkpoint misses its counters");
    {
      torch::NoGradGuard ng;
      m.log_alpha.copy_(la);
    }
    for (auto [name, opt] : {std::pair{"opt_actor", m.actor_opt.get()},
                             std::pair{"opt_critic", m.critic_opt.get()},
                             std::pair{"opt_alpha", m.alpha_opt.get()}}) {
      torch::serialize::InputArchive sub;
      ar.read(name, sub);
      opt->load(sub);
    }
    const auto v = prog.accessor<std::int64_t, 1>();
    return Progress{v[0], v[1], v[2], wall.item<double>()};
  } catch (const std::exception& e) {
    std::string what = e.what();
    return make_error(Errc::invalid_input,
                      file + ": corrupt checkpoint: " + what.substr(0, what.find('\n')));
  }
}

Result<void> SacAgent::export_actor(const std::string& file) const {
  const std::string tmp = file + ".tmp";
  if (auto r = learned::save_actor(impl_->actor, tmp); !r) return r;
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return make_error(Errc::io, file + ": " + ec.message());
  return ok();
}

namespace {

/// The actor's parameters and buffers, in the module's order.
std::vector<torch::Tensor> actor_tensors(const Actor& actor) {
  auto t = actor->parameters();
  for (auto& b : actor->buffers()) t.push_back(b);
  return t;
}

}  // namespace

std::string SacAgent::actor_weights() const {
  std::string bytes;
  for (const auto& t : actor_tensors(impl_->actor)) {
    const auto c = t.detach().to(torch::kFloat).contiguous();
    const auto n = static_cast<std::uint64_t>(c.numel());
    bytes.append(reinterpret_cast<const char*>(&n), sizeof n);
    bytes.append(reinterpret_cast<const char*>(c.data_ptr<float>()), n * sizeof(float));
  }
  return bytes;
}

Result<void> SacAgent::set_actor_weights(const std::string& bytes) {
  torch::NoGradGuard no_grad;
  std::size_t pos = 0;
  for (auto& t : actor_tensors(impl_->actor)) {
    std::uint64_t n = 0;
    if (bytes.size() - pos < sizeof n)
      return make_error(Errc::invalid_input, "actor weights: fewer tensors than this network has");
    std::memcpy(&n, bytes.data() + pos, sizeof n);
    pos += sizeof n;
    if (n != static_cast<std::uint64_t>(t.numel()) || (bytes.size() - pos) / sizeof(float) < n)
      return make_error(Errc::invalid_input,
                        "actor weights: a tensor's size differs from this network's (other "
                        "network sizes?)");
    t.copy_(torch::from_blob(const_cast<char*>(bytes.data() + pos), t.sizes(), torch::kFloat));
    pos += n * sizeof(float);
  }
  if (pos != bytes.size())
    return make_error(Errc::invalid_input, "actor weights: more tensors than this network has");
  return ok();
}

}  // namespace pegnav::train
