// Broken on purpose: the light half of a split plugin (plugin/backend.hpp) whose backend
// lib/pegnav/backends/pegnav_orphan_backend.so does not exist. Loading and listing it work;
// creating an instance must fail with a message naming the missing backend.
#include "pegnav/plugin/backend.hpp"

namespace {

struct Orphan {
  using concept_tag = pegnav::frontier_policy_tag;
  using Params = pegnav::NoParams;
  explicit Orphan(const Params&) {}
  pegnav::Result<std::size_t> select(const pegnav::PolicyInput&, const pegnav::PolicyContext&) {
    return std::size_t{0};
  }
  void reset(std::uint64_t) {}
};

}  // namespace

PEGNAV_PLUGIN_WITH_BACKEND(Orphan);
