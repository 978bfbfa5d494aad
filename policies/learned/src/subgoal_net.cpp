#include "learned/subgoal_net.hpp"

#include <algorithm>
#include <numeric>
#include <cmath>
#include <stdexcept>

#include "pegnav/geodesic/geodesic_cost.hpp"

namespace pegnav::learned {

SubgoalNetImpl::SubgoalNetImpl(const NetworkConfig& c)
    : config(c),
      trunk(register_module("trunk", GraphTrunk(c))),
      hidden(register_module("hidden", torch::nn::Linear(c.embedding, c.embedding))),
      out(register_module("out", torch::nn::Linear(c.embedding, 3))) {}

torch::Tensor SubgoalNetImpl::forward(const GraphBatch& batch) {
  const auto y = out(torch::relu(hidden(trunk(batch))));  // [B, N, 3]
  return y.masked_fill(batch.action_mask.logical_not().unsqueeze(-1), 0.0);
}

std::vector<subgoal::FrontierEstimate> subgoal_estimates(SubgoalNet& net, const PolicyInput& input,
                                                         std::span<const double> optimistic) {
  c10::InferenceMode guard;
  const PolicyInput* graphs[] = {&input};
  const auto y = net->forward(make_batch(graphs, net->config))[0];  // [N, 3]
  const auto acc = y.accessor<float, 2>();
  std::vector<subgoal::FrontierEstimate> out;
  out.reserve(input.action_indices.size());
  auto cost = [](float v) { return std::max(0.0, subgoal_cost_scale * std::expm1(double(v))); };
  for (std::size_t i = 0; i < input.action_indices.size(); ++i) {
    const auto a = input.action_indices[i];
    const double base = i < optimistic.size() && std::isfinite(optimistic[i]) ? optimistic[i] : 0.0;
    out.push_back({1.0 / (1.0 + std::exp(-double(acc[a][0]))), base + cost(acc[a][1]),
                   cost(acc[a][2])});
  }
  return out;
}

Result<SubgoalDecision> subgoal_decide(SubgoalNet& net, const PolicyInput& input,
                                       const NavState& state, PlannerInputs* planner,
                                       std::size_t max_frontiers, SubgoalEstimates use) {
  if (!state.roadmap)
    return make_error(Errc::invalid_input, "learned_subgoal: the navigation state has no roadmap");
  if (input.action_indices.empty())
    return make_error(Errc::invalid_input, "learned_subgoal: the policy graph has no action");
  SubgoalDecision d;
  if (planner) {
    auto full = planner->augment(input, state);
    if (!full) return std::move(full).error();
    std::vector<double> optimistic;
    for (const auto node : input.action_indices)
      optimistic.push_back(planner->last_costs()[static_cast<std::size_t>(node)].to_goal);
    d.estimates = subgoal_estimates(net, *full, optimistic);
    if (use == SubgoalEstimates::no_excess)
      for (std::size_t i = 0; i < optimistic.size(); ++i)
        d.estimates[i].success_cost = std::isfinite(optimistic[i]) ? optimistic[i] : 0.0;
  } else {
    d.estimates = subgoal_estimates(net, input);
    if (use == SubgoalEstimates::no_excess)
      for (auto& e : d.estimates) e.success_cost = 0.0;
  }
  if (use == SubgoalEstimates::sure_success)
    for (auto& e : d.estimates) e.p_success = 1.0;
  const Roadmap& g = *state.roadmap;
  const std::size_t n = input.action_indices.size();
  auto vertex_of = [&](std::size_t a) {
    const auto node = static_cast<std::size_t>(input.action_indices[a]);
    const RoadmapVertex v = node < input.vertices.size() ? input.vertices[node] : no_vertex;
    return v < boost::num_vertices(g) ? v : no_vertex;
  };
  auto position = [&](std::size_t a) {
    return input.positions[static_cast<std::size_t>(input.action_indices[a])];
  };
  const Point2 robot = state.robot.position();
  const auto from_robot = roadmap_distances(g, state.robot_vertex);
  std::vector<double> to(n);
  bool any = false;
  for (std::size_t a = 0; a < n; ++a) {
    const RoadmapVertex v = vertex_of(a);
    to[a] = v != no_vertex ? from_robot[v] : distance(robot, position(a));
    any = any || std::isfinite(to[a]);
  }
  // No frontier reachable on the roadmap (the robot off it): straight distances, so the robot
  // still moves, as the optimistic planner does.
  const bool straight = !any;
  if (straight)
    for (std::size_t a = 0; a < n; ++a) to[a] = distance(robot, position(a));
  // The frontiers of the orderings: the max_frontiers of lowest one-step cost.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto one_step = [&](std::size_t a) {
    const auto& e = d.estimates[a];
    return to[a] + e.p_success * e.success_cost + (1.0 - e.p_success) * e.explore_cost;
  };
  const std::size_t k = std::min(n, std::clamp<std::size_t>(max_frontiers, 1, 16));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return one_step(a) < one_step(b); });
  order.resize(k);
  std::vector<double> sub_to(k), between(k * k, 0.0);
  std::vector<subgoal::FrontierEstimate> sub_est(k);
  for (std::size_t i = 0; i < k; ++i) {
    sub_to[i] = to[order[i]];
    sub_est[i] = d.estimates[order[i]];
    const RoadmapVertex vi = vertex_of(order[i]);
    const auto from_i = (!straight && vi != no_vertex) ? roadmap_distances(g, vi)
                                                       : std::vector<double>{};
    for (std::size_t j = 0; j < k; ++j) {
      if (i == j) continue;
      const RoadmapVertex vj = vertex_of(order[j]);
      between[i * k + j] = (!from_i.empty() && vj != no_vertex)
                               ? from_i[vj]
                               : distance(position(order[i]), position(order[j]));
    }
  }
  auto choice = subgoal::best_ordering(sub_to, between, sub_est, k);
  if (!choice) return std::move(choice).error();
  d.action = order[choice->first];
  d.cost = choice->cost;
  return d;
}

SubgoalTargets subgoal_targets(const GraphBatch& batch,
                               const std::vector<std::vector<subgoal::FrontierLabel>>& labels,
                               const std::vector<std::vector<double>>& optimistic) {
  const auto B = batch.x.size(0), N = batch.x.size(1);
  if (static_cast<std::int64_t>(labels.size()) != B)
    throw std::invalid_argument("subgoal targets: " + std::to_string(labels.size()) +
                                " label lists for " + std::to_string(B) + " graphs");
  SubgoalTargets t{torch::zeros({B, N}), torch::zeros({B, N}), torch::zeros({B, N})};
  auto r = t.reaches.accessor<float, 2>(), s = t.success.accessor<float, 2>(),
       e = t.explore.accessor<float, 2>();
  for (std::int64_t b = 0; b < B; ++b) {
    const auto& nodes = batch.action_nodes[static_cast<std::size_t>(b)];
    const auto& l = labels[static_cast<std::size_t>(b)];
    if (l.size() != nodes.size())
      throw std::invalid_argument("subgoal targets: graph " + std::to_string(b) + " has " +
                                  std::to_string(nodes.size()) + " actions and " +
                                  std::to_string(l.size()) + " labels");
    if (!optimistic.empty() && (optimistic.size() != labels.size() ||
                                optimistic[static_cast<std::size_t>(b)].size() != nodes.size()))
      throw std::invalid_argument("subgoal targets: graph " + std::to_string(b) + " has " +
                                  std::to_string(nodes.size()) +
                                  " actions and another number of optimistic distances");
    const std::vector<double>* base =
        optimistic.empty() ? nullptr : &optimistic[static_cast<std::size_t>(b)];
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const auto a = nodes[i];
      if (l[i].reaches_goal) {
        const double o = base && std::isfinite((*base)[i]) ? (*base)[i] : 0.0;
        r[b][a] = 1.0f;
        s[b][a] = static_cast<float>(
            std::log1p(std::max(0.0, l[i].success_cost - o) / subgoal_cost_scale));
      } else {
        e[b][a] = static_cast<float>(std::log1p(l[i].explore_cost / subgoal_cost_scale));
      }
    }
  }
  return t;
}

torch::Tensor subgoal_loss(const torch::Tensor& y, const GraphBatch& batch,
                           const SubgoalTargets& t) {
  const auto mask = batch.action_mask.to(torch::kFloat32);
  const auto count = mask.sum().clamp_min(1.0);
  const auto p = y.select(-1, 0), rs = y.select(-1, 1), re = y.select(-1, 2);
  const auto bce = torch::binary_cross_entropy_with_logits(
      p, t.reaches, {}, {}, at::Reduction::None);
  const auto ls = (rs - t.success).abs() * t.reaches;
  const auto le = (re - t.explore).abs() * (1.0 - t.reaches);
  return ((bce + ls + le) * mask).sum() / count;
}

namespace {
constexpr const char* subgoal_key = "subgoal_format";
}

Result<void> save_subgoal_net(const SubgoalNet& net, const std::string& file) {
  try {
    torch::serialize::OutputArchive archive;
    write_config(archive, net->config);
    archive.write(subgoal_key, c10::IValue(std::string(subgoal_format)));
    write_module(archive, "subgoal", *net);
    archive.save_to(file);
    return ok();
  } catch (const std::exception& e) {
    return make_error(Errc::io, file + ": cannot write the predictor: " + e.what());
  }
}

Result<SubgoalNet> load_subgoal_net(const std::string& file) {
  torch::serialize::InputArchive archive;
  if (auto r = load_archive(archive, file, "predictor file"); !r) return std::move(r).error();
  try {
    c10::IValue tag;
    if (!archive.try_read(subgoal_key, tag) || !tag.isString() ||
        tag.toStringRef() != subgoal_format)
      return make_error(Errc::invalid_input,
                        file + ": not a subgoal predictor file (format tag '" +
                            std::string(subgoal_format) + "' missing; a policy's weights file?)");
    auto config = read_config(archive, file);
    if (!config) return std::move(config).error();
    SubgoalNet net(*config);
    if (auto r = read_module(archive, "subgoal", *net, file); !r) return std::move(r).error();
    net->eval();
    return net;
  } catch (const std::exception& e) {
    std::string what = e.what();
    return make_error(Errc::invalid_input,
                      file + ": corrupt predictor file: " + what.substr(0, what.find('\n')));
  }
}

}  // namespace pegnav::learned
