// Fault injection: picks the action nearest to the goal, except in the episode whose seed is
// `seed` (every episode when -1), where each decision throws, returns an action index past
// the end, or sleeps `sleep_s` before answering (past a `decision_time_limit`).
#include <chrono>
#include <stdexcept>
#include <thread>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct FaultPolicy {
  using concept_tag = pegnav::frontier_policy_tag;
  static constexpr std::uint64_t capabilities = pegnav::capability::test_only;

  struct Params {
    std::string fault = "throw";
    std::int64_t seed = -1;
    double sleep_s = 0.3;
    static auto fields() {
      using pegnav::param;
      return std::tuple{
          param("fault", &Params::fault, "what goes wrong")
              .one_of({"throw", "out_of_range", "sleep"}),
          param("seed", &Params::seed, "the episode seed it goes wrong in (-1: every episode)")
              .in(-1, 1e18),
          param("sleep_s", &Params::sleep_s, "sleep: seconds per decision").in(0.0, 60.0)};
    }
  };
  explicit FaultPolicy(const Params& p) : p_(p) {}

  pegnav::Result<std::size_t> select(const pegnav::PolicyInput& in, const pegnav::PolicyContext&) {
    using namespace pegnav;
    if (faulty_) {
      if (p_.fault == "throw") throw std::runtime_error("fault_policy: thrown on purpose");
      if (p_.fault == "out_of_range") return in.action_indices.size();
      std::this_thread::sleep_for(std::chrono::duration<double>(p_.sleep_s));
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < in.action_indices.size(); ++i)
      if (in.features(in.action_indices[i], feature::goal_distance) <
          in.features(in.action_indices[best], feature::goal_distance))
        best = i;
    return best;
  }
  void reset(std::uint64_t seed) {
    faulty_ = p_.seed < 0 || static_cast<std::uint64_t>(p_.seed) == seed;
  }

  Params p_;
  bool faulty_ = false;
};

}  // namespace

PEGNAV_PLUGIN(FaultPolicy);
