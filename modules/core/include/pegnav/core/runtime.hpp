#pragma once
/// The runtime object of an extension-point model, in process: `make_runtime<T>(params)` parses
/// the parameter block into `T::Params`, constructs `T` and wraps it in the adapter of the
/// concept it models. A plugin's dlopen factory (plugin/plugin.hpp) calls the same function.

#include <memory>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/global_planner.hpp"
#include "pegnav/core/graph_extractor.hpp"
#include "pegnav/core/map_source.hpp"
#include "pegnav/core/motion_controller.hpp"
#include "pegnav/core/params.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

template <class>
inline constexpr bool always_false = false;

/// Runtime interface and adapter for a model of one of the five concepts.
template <class T>
struct extension_traits {
  static_assert(always_false<T>, "type models none of the pegnav extension concepts");
};
template <class T>
  requires MapSource<T>
struct extension_traits<T> {
  using interface = MapSourceInterface;
  using adapter = MapSourceAdapter<T>;
};
template <class T>
  requires GraphExtractor<T>
struct extension_traits<T> {
  using interface = GraphExtractorInterface;
  using adapter = GraphExtractorAdapter<T>;
};
template <class T>
  requires FrontierPolicy<T>
struct extension_traits<T> {
  using interface = FrontierPolicyInterface;
  using adapter = FrontierPolicyAdapter<T>;
};
template <class T>
  requires MotionController<T>
struct extension_traits<T> {
  using interface = MotionControllerInterface;
  using adapter = MotionControllerAdapter<T>;
};

template <class T>
  requires GlobalPlanner<T>
struct extension_traits<T> {
  using interface = GlobalPlannerInterface;
  using adapter = GlobalPlannerAdapter<T>;
};

template <class T>
constexpr PluginKind kind_of() {
  return extension_traits<T>::interface::kind;
}

/// Builds the runtime object of a model from a parameter block (in-process use, and what the
/// dlopen factory calls).
template <class T>
Result<std::unique_ptr<typename extension_traits<T>::interface>> make_runtime(
    const ParamBlock& block) {
  using I = typename extension_traits<T>::interface;
  return guarded([&]() -> Result<std::unique_ptr<I>> {
    auto params = parse_params<typename T::Params>(block);
    if (!params) return std::move(params).error();
    return std::unique_ptr<I>(
        std::make_unique<typename extension_traits<T>::adapter>(T(*params)));
  });
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
