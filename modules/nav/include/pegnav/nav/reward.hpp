#pragma once
/// The reward of one high-level decision (paper, section V-A), shared by the trainer
/// (`pegnav train`, LibTorch) and the Python environment (`pegnav.Env`, no LibTorch): both
/// compute it with this function, so that what Python code learns from is what the trainer
/// learns from.
///
/// R = R_g + R_p: R_g = r_arrival when the goal is reached while the decision is executed, and
/// R_p = w_path * (metres driven meanwhile), w_path < 0. A decision is executed from the moment
/// it is taken until the next decision of the frontier policy (or the end of the episode: then
/// "until" is the episode's path length). Decisions the navigator takes without the policy (the
/// goal once seen) belong to the policy decision before them.

#include <tuple>

#include "pegnav/core/params.hpp"
#include "pegnav/core/result.hpp"

namespace pegnav {

struct RewardParams {
  double r_arrival = 10.0;
  double w_path = -0.05;

  static auto fields() {
    using P = RewardParams;
    return std::tuple{
        param("r_arrival", &P::r_arrival, "reward for reaching the goal").in(0.0, 1e6),
        param("w_path", &P::w_path, "reward per metre driven (negative)").in(-1e3, 0.0)};
  }
};

/// R_g + R_p of a decision taken when the robot had driven `travelled_at` metres and executed
/// until it had driven `travelled_until`; `arrived`: the goal was reached meanwhile.
double decision_reward(const RewardParams& p, double travelled_at, double travelled_until,
                       bool arrived) noexcept;

/// The `r_arrival` and `w_path` keys of a config's `training:` block (the others are the
/// trainer's), checked like any params; absent keys keep their defaults.
Result<RewardParams> reward_params(const ParamBlock& training);

}  // namespace pegnav
