#pragma once
/// Sanity-check frontier policy: a uniformly random action node. The generator is reseeded by
/// `reset(seed)` (episode seed mixed with `seed_offset`), so episodes are reproducible.

#include <random>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/core/random.hpp"

namespace pegnav::policies {

class RandomPolicy {
 public:
  using concept_tag = frontier_policy_tag;

  struct Params {
    std::uint64_t seed_offset = 0;
    static auto fields() {
      return std::tuple{param("seed_offset", &Params::seed_offset,
                              "added to the episode seed, to draw another random sequence")};
    }
  };

  explicit RandomPolicy(const Params& p) : p_(p), rng_(p.seed_offset) {}

  Result<std::size_t> select(const PolicyInput& in, const PolicyContext&) {
    return uniform_index(rng_, in.action_indices.size());
  }
  void reset(std::uint64_t seed) { rng_.seed(seed + p_.seed_offset); }

 private:
  Params p_;
  std::mt19937_64 rng_;
};

static_assert(FrontierPolicy<RandomPolicy>);

}  // namespace pegnav::policies
