#pragma once
/// What the five extension points have in common: kinds, capability flags, opt-in tags, the
/// runtime base interface and the exception guard used by every adapter.

#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "pegnav/core/result.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

enum class PluginKind : std::uint32_t {
  map_source = 1,
  graph_extractor = 2,
  frontier_policy = 3,
  motion_controller = 4,
  global_planner = 5,
};

/// Every kind, in the order of the pipeline.
inline constexpr PluginKind all_kinds[] = {PluginKind::map_source, PluginKind::graph_extractor,
                                           PluginKind::frontier_policy, PluginKind::global_planner,
                                           PluginKind::motion_controller};

constexpr std::string_view to_string(PluginKind k) {
  switch (k) {
    case PluginKind::map_source: return "map_source";
    case PluginKind::graph_extractor: return "graph_extractor";
    case PluginKind::frontier_policy: return "frontier_policy";
    case PluginKind::motion_controller: return "motion_controller";
    case PluginKind::global_planner: return "global_planner";
  }
  return "unknown";
}

/// Capability flags (OMPL's PlannerSpecs): what a plugin needs and what it can do. The host
/// checks every one before anything runs (nav/compose) and hands a plugin only what its flags
/// grant: a policy sees the roadmap only with `needs_full_roadmap`, the belief only with
/// `needs_belief_map`, the ground truth only with `privileged`.
namespace capability {
inline constexpr std::uint64_t none = 0;
inline constexpr std::uint64_t deterministic = 1u << 0;       ///< same input, same output
inline constexpr std::uint64_t needs_belief_map = 1u << 1;    ///< reads the belief grid
inline constexpr std::uint64_t needs_full_roadmap = 1u << 2;  ///< reads all of G_r each call
inline constexpr std::uint64_t privileged = 1u << 3;          ///< reads the ground truth
inline constexpr std::uint64_t kinematic_mode = 1u << 6;      ///< controller for (v, omega)
inline constexpr std::uint64_t waypoint_mode = 1u << 7;       ///< controller for discrete steps
inline constexpr std::uint64_t dynamic_obstacles = 1u << 8;   ///< handles moving obstacles
inline constexpr std::uint64_t test_only = 1u << 10;          ///< exists for the test suite
/// Extractor: every action node is a roadmap vertex (`PolicyInput::vertices`), so a roadmap
/// planner can reach it. Global planner: needs such action nodes.
inline constexpr std::uint64_t roadmap_actions = 1u << 11;

struct Named {
  std::uint64_t bit;
  std::string_view name;
};
inline constexpr Named all[] = {
    {deterministic, "deterministic"},   {needs_belief_map, "needs_belief_map"},
    {needs_full_roadmap, "needs_full_roadmap"}, {privileged, "privileged"},
    {kinematic_mode, "kinematic_mode"}, {waypoint_mode, "waypoint_mode"},
    {dynamic_obstacles, "dynamic_obstacles"}, {test_only, "test_only"},
    {roadmap_actions, "roadmap_actions"},
};

/// Comma-separated names of the set bits ("-" when none).
inline std::string names(std::uint64_t caps) {
  std::string out;
  for (const auto& n : all)
    if (caps & n.bit) out += (out.empty() ? "" : ",") + std::string(n.name);
  return out.empty() ? "-" : out;
}
}  // namespace capability

/// Opt-in tags: a type models an extension point only if it says so (stdexec style).
struct map_source_tag {};
struct graph_extractor_tag {};
struct frontier_policy_tag {};
struct motion_controller_tag {};
struct global_planner_tag {};

template <class T, class Tag>
concept Tagged = requires { typename T::concept_tag; } &&
                 std::is_base_of_v<Tag, typename T::concept_tag>;

template <class T>
concept HasParams = requires { typename T::Params; } &&
                    std::is_constructible_v<T, const typename T::Params&>;

/// Capabilities a model declares with `static constexpr std::uint64_t capabilities`.
template <class T>
constexpr std::uint64_t capabilities_of() {
  if constexpr (requires { T::capabilities; }) return T::capabilities;
  else return capability::none;
}

/// Base of every runtime interface.
class PluginInterface {
 public:
  virtual ~PluginInterface() = default;
  /// Room to grow without breaking the ABI: ask for an extra interface by id.
  virtual void* query(std::string_view /*interface_id*/) noexcept { return nullptr; }

 protected:
  PluginInterface() = default;
  PluginInterface(const PluginInterface&) = default;
  PluginInterface& operator=(const PluginInterface&) = default;
};

/// An `Error` thrown by a constructor that cannot report through a `Result` (e.g. a policy
/// whose weights file is missing); `guarded` returns it unchanged, code and message.
class ErrorException : public std::runtime_error {
 public:
  explicit ErrorException(Error error)
      : std::runtime_error(error.message), error_(std::move(error)) {}
  const Error& error() const noexcept { return error_; }

 private:
  Error error_;
};

/// Runs `f` and turns any exception into an `Errc::internal` error (an `ErrorException` into
/// its own error), so that no exception crosses a runtime (or dlopen) boundary.
template <class F>
auto guarded(F&& f) noexcept -> decltype(f()) {
  try {
    return f();
  } catch (const ErrorException& e) {
    return e.error();
  } catch (const std::exception& e) {
    return make_error(Errc::internal, std::string("exception: ") + e.what());
  } catch (...) {
    return make_error(Errc::internal, "unknown exception");
  }
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
