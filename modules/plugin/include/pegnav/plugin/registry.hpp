#pragma once
/// Runtime plugin registry: scans plugin directories, checks each shared object's entry and
/// ABI before calling into it, and creates instances by kind and name.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pegnav/core/extension.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/core/result.hpp"

namespace pegnav {

class Library;        // a dlopen'ed shared object (private)
struct LoadedPlugin;  // a checked entry and its library (private)

struct PluginInfo {
  std::string name;
  PluginKind kind{};
  std::string version;
  unsigned abi_major = 0;
  unsigned abi_minor = 0;
  std::uint64_t capabilities = 0;
  std::filesystem::path file;
  std::string params_doc;  ///< one line per parameter
};

/// A shared object that was refused, and why.
struct LoadProblem {
  std::filesystem::path file;
  std::string reason;
};

/// Owns a plugin instance; keeps its shared object loaded for as long as it lives.
template <class I>
class PluginHandle {
 public:
  PluginHandle() = default;
  PluginHandle(I* p, void (*destroy)(void*), std::shared_ptr<void> keepalive)
      : ptr_(p, Deleter{destroy, std::move(keepalive)}) {}
  I* operator->() const noexcept { return ptr_.get(); }
  I& operator*() const noexcept { return *ptr_; }
  I* get() const noexcept { return ptr_.get(); }
  explicit operator bool() const noexcept { return static_cast<bool>(ptr_); }

 private:
  struct Deleter {
    void (*destroy)(void*) = nullptr;
    std::shared_ptr<void> keepalive;
    void operator()(I* p) const noexcept {
      if (p && destroy) destroy(static_cast<void*>(p));
    }
  };
  std::unique_ptr<I, Deleter> ptr_;
};

class Registry {
 public:
  Registry();
  ~Registry();
  Registry(Registry&&) noexcept;
  Registry& operator=(Registry&&) noexcept;

  /// The plugins installed with this library: `pegnav/plugins` next to the file that holds
  /// libpegnav_plugin (found with dladdr), i.e. `<prefix>/lib/pegnav/plugins` in the build and
  /// install trees alike, wherever the prefix was moved. Empty if it cannot be located.
  static std::filesystem::path installed_plugin_dir();

  /// `installed_plugin_dir()` followed by every directory of `PEGNAV_PLUGIN_PATH`
  /// (colon-separated, empty parts skipped).
  static std::vector<std::filesystem::path> default_search_path();

  /// Whether a config block's `plugin:` value names a shared object rather than a plugin: it
  /// contains a '/' or ends in `.so`.
  static bool names_file(std::string_view plugin) noexcept;

  /// Loads every `*.so` in each directory (non-recursive, sorted by name). Refused files are
  /// recorded in `problems()`; a missing directory is skipped silently, and a directory that
  /// was scanned already is skipped. Every directory is remembered in `searched()`.
  void scan(const std::vector<std::filesystem::path>& directories);

  /// Loads one shared object; the error names the file and the reason.
  Result<PluginInfo> load(const std::filesystem::path& file);

  const std::vector<PluginInfo>& plugins() const noexcept;
  const std::vector<LoadProblem>& problems() const noexcept;
  /// The directories `scan` was given, in order, without repeats (named in "unknown plugin").
  const std::vector<std::filesystem::path>& searched() const noexcept;
  /// A scanned plugin by name, or one that `create` loaded from a file by that path.
  const PluginInfo* find(PluginKind kind, std::string_view name) const noexcept;
  std::vector<std::string> names(PluginKind kind) const;

  /// Creates an instance of `block.plugin` of interface `I`'s kind with `block`'s params.
  /// Unknown names list the available plugins of that kind and the directories searched. A
  /// value that `names_file` is loaded from that file (relative: to the current directory;
  /// once per file, thread-safe; not listed in `plugins()`), and its kind must be `I`'s.
  template <class I>
  Result<PluginHandle<I>> create(const ParamBlock& block) const {
    auto raw = create_raw(I::kind, block);
    if (!raw) return std::move(raw).error();
    return PluginHandle<I>(static_cast<I*>(raw->instance), raw->destroy,
                           std::move(raw->keepalive));
  }

 private:
  struct Raw {
    void* instance = nullptr;
    void (*destroy)(void*) = nullptr;
    std::shared_ptr<void> keepalive;
  };
  Result<Raw> create_raw(PluginKind kind, const ParamBlock& block) const;
  Result<const LoadedPlugin*> load_named_file(PluginKind kind, const ParamBlock& block) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Parses "map_source" etc.
Result<PluginKind> parse_kind(std::string_view text);

}  // namespace pegnav
