// Shared objects that must be refused before anything in them is called. BROKEN_KIND selects
// which entry this translation unit defines.
#include "pegnav/plugin/plugin.hpp"

namespace {
struct Dummy {
  using concept_tag = pegnav::frontier_policy_tag;
  using Params = pegnav::NoParams;
  explicit Dummy(const Params&) {}
  pegnav::Result<std::size_t> select(const pegnav::PolicyInput&, const pegnav::PolicyContext&) {
    return std::size_t{0};
  }
  void reset(std::uint64_t) {}
};
}  // namespace

#if BROKEN_KIND == 1  // another ABI major version
extern "C" PEGNAV_EXPORT const pegnav_plugin_entry_t pegnav_plugin_entry = {
    PEGNAV_ABI_MAJOR + 1, 0, sizeof(pegnav_plugin_entry_t), 3, 0, "future", "9.0.0", 0,
    nullptr, nullptr, nullptr};
#elif BROKEN_KIND == 2  // built against other type layouts
extern "C" PEGNAV_EXPORT const pegnav_plugin_entry_t pegnav_plugin_entry = {
    PEGNAV_ABI_MAJOR, PEGNAV_ABI_MINOR, sizeof(pegnav_plugin_entry_t), 3,
    ::pegnav::layout_fingerprint() ^ 1u, "skewed", "1.0.0", 0,
    &::pegnav::detail::plugin_create<Dummy>, &::pegnav::detail::plugin_destroy<Dummy>,
    &::pegnav::detail::plugin_describe<Dummy>};
#elif BROKEN_KIND == 3  // a newer minor version than the host
extern "C" PEGNAV_EXPORT const pegnav_plugin_entry_t pegnav_plugin_entry = {
    PEGNAV_ABI_MAJOR, PEGNAV_ABI_MINOR + 1, sizeof(pegnav_plugin_entry_t), 3,
    ::pegnav::layout_fingerprint(), "newer", "1.0.0", 0,
    &::pegnav::detail::plugin_create<Dummy>, &::pegnav::detail::plugin_destroy<Dummy>,
    &::pegnav::detail::plugin_describe<Dummy>};
#else  // no entry symbol at all
extern "C" PEGNAV_EXPORT int pegnav_not_an_entry() { return 42; }
#endif
