#pragma once
/// Writing a plugin: include this header in the plugin's one registration file and write
///
///   PEGNAV_PLUGIN(my_ns::MyPolicy);
///
/// The kind is deduced from the concept the type models; capabilities come from
/// `MyPolicy::capabilities`. The entry's factory is core/runtime.hpp's `make_runtime<P>`, the
/// same adapter an in-process user gets.

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "pegnav/core/params.hpp"
#include "pegnav/core/runtime.hpp"
#include "pegnav/plugin/abi.hpp"
#include "pegnav/plugin/layout.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

namespace detail {
inline void write_error(char* buf, size_t size, const std::string& msg) {
  if (!buf || size == 0) return;
  std::snprintf(buf, size, "%s", msg.c_str());
}

template <class T>
void* plugin_create(const void* params, char* error, size_t error_size, int* error_code) noexcept {
  try {
    auto r = make_runtime<T>(*static_cast<const ParamBlock*>(params));
    if (!r) {
      write_error(error, error_size, r.error().message);
      if (error_code) *error_code = static_cast<int>(r.error().code);
      return nullptr;
    }
    return static_cast<void*>(r.value().release());
  } catch (...) {
    write_error(error, error_size, "unknown exception while creating the plugin");
    if (error_code) *error_code = static_cast<int>(Errc::internal);
    return nullptr;
  }
}

template <class T>
void plugin_destroy(void* instance) noexcept {
  delete static_cast<typename extension_traits<T>::interface*>(instance);
}

template <class T>
const char* plugin_describe() noexcept {
  static const std::string text = [] {
    try {
      return describe_params<typename T::Params>();
    } catch (...) {
      return std::string();
    }
  }();
  return text.c_str();
}
}  // namespace detail

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav

#if defined(__GNUC__)
#define PEGNAV_EXPORT __attribute__((visibility("default")))
#else
#define PEGNAV_EXPORT
#endif

/// Name, version and kind come from the plugin folder's manifest.yaml (passed by CMake's
/// pegnav_add_plugin); a build without it can use PEGNAV_PLUGIN_AS.
#define PEGNAV_PLUGIN(Type)                                                                 \
  static_assert(::pegnav::kind_of<Type>() == ::pegnav::PluginKind::PEGNAV_PLUGIN_KIND,       \
                "manifest.yaml names another kind than the concept this type models");       \
  PEGNAV_PLUGIN_AS(Type, PEGNAV_PLUGIN_NAME, PEGNAV_PLUGIN_VERSION)

#define PEGNAV_PLUGIN_AS(Type, Name, Version)                                               \
  PEGNAV_PLUGIN_ENTRY(Type, Name, Version, &::pegnav::detail::plugin_create<Type>,            \
                      &::pegnav::detail::plugin_destroy<Type>)

/// The entry symbol itself, with the given factory pair (plugin/backend.hpp passes one
/// that forwards to a backend).
#define PEGNAV_PLUGIN_ENTRY(Type, Name, Version, Create, Destroy)                           \
  static_assert(sizeof(Name) > 1, "plugin name must not be empty");                          \
  extern "C" PEGNAV_EXPORT const pegnav_plugin_entry_t pegnav_plugin_entry = {              \
      PEGNAV_ABI_MAJOR,                                                                      \
      PEGNAV_ABI_MINOR,                                                                      \
      static_cast<uint32_t>(sizeof(pegnav_plugin_entry_t)),                                  \
      static_cast<uint32_t>(::pegnav::kind_of<Type>()),                                      \
      ::pegnav::layout_fingerprint(),                                                        \
      Name,                                                                                  \
      Version,                                                                               \
      ::pegnav::capabilities_of<Type>(),                                                     \
      Create,                                                                                \
      Destroy,                                                                               \
      &::pegnav::detail::plugin_describe<Type>,                                              \
  }
