#pragma once
/// A plugin in two halves. The registered shared object — the one the registry scans on every
/// pegnav command — carries the entry, the parameter description and the capabilities; the
/// heavy half (the same type registered with PEGNAV_PLUGIN, built with
/// `pegnav_add_plugin(... BACKEND)` into lib/pegnav/backends/pegnav_<name>.so) is loaded when
/// the first instance is created. The learned policy is split so: a command that never creates
/// it does not load LibTorch (0.9 s and 165 MB per process otherwise).
///
/// In the registration file of the light half (which must not link the heavy dependencies):
///   PEGNAV_PLUGIN_WITH_BACKEND(Type);

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "pegnav/plugin/plugin.hpp"
#include "pegnav/plugin/abi.hpp"

namespace pegnav::detail {

struct Backend {
  const pegnav_plugin_entry_t* entry = nullptr;
  std::string error;  ///< why `entry` is null
};

/// Loads `<folder of the object holding anchor>/../backends/pegnav_<name>.so` and checks that
/// its entry is the same plugin for the same host (ABI, entry size, type layout, kind, name).
/// The object stays loaded: instances may outlive any handle, and LibTorch cannot be unloaded.
inline Backend load_backend(const void* anchor, const char* name, std::uint32_t kind) {
  Backend b;
  Dl_info info{};
  if (dladdr(anchor, &info) == 0 || !info.dli_fname) {
    b.error = "cannot locate its own shared object to find the backend";
    return b;
  }
  const auto file = std::filesystem::path(info.dli_fname).parent_path().parent_path() /
                    "backends" / (std::string("pegnav_") + name + ".so");
  dlerror();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    b.error = "backend " + file.string() + " cannot be loaded: " + (why ? why : "dlopen failed");
    return b;
  }
  const auto* e =
      static_cast<const pegnav_plugin_entry_t*>(dlsym(handle, PEGNAV_PLUGIN_ENTRY_SYMBOL));
  if (!e || e->abi_major != PEGNAV_ABI_MAJOR || e->abi_minor != PEGNAV_ABI_MINOR ||
      e->entry_size != sizeof(pegnav_plugin_entry_t) || e->layout != layout_fingerprint() ||
      e->kind != kind || !e->name || std::strcmp(e->name, name) != 0 || !e->create ||
      !e->destroy) {
    dlclose(handle);
    b.error = "backend " + file.string() +
              " is not this plugin's backend for this pegnav (rebuild the two together)";
    return b;
  }
  b.entry = e;
  return b;
}

}  // namespace pegnav::detail

#define PEGNAV_PLUGIN_WITH_BACKEND(Type)                                                      \
  static_assert(::pegnav::kind_of<Type>() == ::pegnav::PluginKind::PEGNAV_PLUGIN_KIND,         \
                "manifest.yaml names another kind than the concept this type models");         \
  namespace {                                                                                  \
  const char pegnav_backend_anchor = 0;                                                        \
  const ::pegnav::detail::Backend& pegnav_backend() {                                          \
    static const ::pegnav::detail::Backend b = ::pegnav::detail::load_backend(                 \
        &pegnav_backend_anchor, PEGNAV_PLUGIN_NAME,                                            \
        static_cast<std::uint32_t>(::pegnav::kind_of<Type>()));                               \
    return b;                                                                                  \
  }                                                                                            \
  void* pegnav_backend_create(const void* params, char* error, size_t error_size,             \
                              int* error_code) noexcept {                                      \
    try {                                                                                      \
      const auto& b = pegnav_backend();                                                        \
      if (!b.entry) {                                                                          \
        ::pegnav::detail::write_error(error, error_size, b.error);                             \
        if (error_code) *error_code = static_cast<int>(::pegnav::Errc::plugin);                \
        return nullptr;                                                                        \
      }                                                                                        \
      return b.entry->create(params, error, error_size, error_code);                           \
    } catch (...) {                                                                            \
      ::pegnav::detail::write_error(error, error_size, "cannot load the plugin's backend");   \
      if (error_code) *error_code = static_cast<int>(::pegnav::Errc::plugin);                  \
      return nullptr;                                                                          \
    }                                                                                          \
  }                                                                                            \
  void pegnav_backend_destroy(void* instance) noexcept {                                       \
    /* Only instances the backend created exist, so it is loaded here. */                     \
    if (const auto* e = pegnav_backend().entry) e->destroy(instance);                          \
  }                                                                                            \
  }                                                                                            \
  PEGNAV_PLUGIN_ENTRY(Type, PEGNAV_PLUGIN_NAME, PEGNAV_PLUGIN_VERSION, &pegnav_backend_create, \
                      &pegnav_backend_destroy)
