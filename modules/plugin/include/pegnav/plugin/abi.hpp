#pragma once
/// The dlopen boundary: one `extern "C"` data symbol per shared object (CLAP style).
///
/// The host reads `abi_major`, `abi_minor`, `entry_size` and `layout` first and refuses the
/// plugin on any mismatch before it calls anything in it. `create` never throws: on failure it
/// returns null and writes a message into `error`.

#include <stddef.h>
#include <stdint.h>

#include "pegnav/core/version.hpp"

#define PEGNAV_PLUGIN_ENTRY_SYMBOL "pegnav_plugin_entry"

extern "C" {

struct pegnav_plugin_entry_t {
  uint32_t abi_major;   ///< must equal the host's PEGNAV_ABI_MAJOR
  uint32_t abi_minor;   ///< must be <= the host's PEGNAV_ABI_MINOR
  uint32_t entry_size;  ///< sizeof(pegnav_plugin_entry_t) as the plugin saw it
  uint32_t kind;        ///< pegnav::PluginKind
  uint64_t layout;      ///< pegnav::layout_fingerprint() as the plugin saw it
  const char* name;     ///< unique within its kind, e.g. "utility"
  const char* version;  ///< the plugin's own version, e.g. "1.0.0"
  uint64_t capabilities;
  /// Creates an instance of the kind's runtime interface from a `const pegnav::ParamBlock*`.
  void* (*create)(const void* params, char* error, size_t error_size, int* error_code);
  /// Destroys what `create` returned.
  void (*destroy)(void* instance);
  /// Human-readable parameter list (one `name (type, default, range): doc` per line).
  const char* (*describe_params)();
};

}  // extern "C"
