#include "pegnav/nav/reward.hpp"

#include <algorithm>

namespace pegnav {

double decision_reward(const RewardParams& p, double travelled_at, double travelled_until,
                       bool arrived) noexcept {
  double r = p.w_path * std::max(0.0, travelled_until - travelled_at);
  if (arrived) r += p.r_arrival;
  return r;
}

Result<RewardParams> reward_params(const ParamBlock& training) {
  ParamBlock mine = training;
  mine.values.clear();
  for (const char* key : {"r_arrival", "w_path"})
    if (auto it = training.values.find(key); it != training.values.end())
      mine.values.insert(*it);
  return parse_params<RewardParams>(mine);
}

}  // namespace pegnav
