// Broken on purpose: the constructor throws. The registration's factory must turn that into
// an error message instead of letting the exception cross the dlopen boundary.
#include <stdexcept>

#include "pegnav/plugin/plugin.hpp"

namespace {

struct Throwing {
  using concept_tag = pegnav::frontier_policy_tag;
  using Params = pegnav::NoParams;
  explicit Throwing(const Params&) { throw std::runtime_error("constructor failed on purpose"); }
  pegnav::Result<std::size_t> select(const pegnav::PolicyInput&, const pegnav::PolicyContext&) {
    return std::size_t{0};
  }
  void reset(std::uint64_t) {}
};

}  // namespace

PEGNAV_PLUGIN(Throwing);
