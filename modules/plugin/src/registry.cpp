#include "pegnav/plugin/registry.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <system_error>

#include "pegnav/plugin/layout.hpp"
#include "pegnav/plugin/abi.hpp"
#include "pegnav/core/version.hpp"

namespace pegnav {

namespace fs = std::filesystem;

/// RAII dlopen handle.
class Library {
 public:
  explicit Library(void* handle) : handle_(handle) {}
  ~Library() {
    if (handle_) dlclose(handle_);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  void* symbol(const char* name) const { return dlsym(handle_, name); }

 private:
  void* handle_;
};

/// A checked plugin entry and the library that holds it.
struct LoadedPlugin {
  PluginInfo info;
  const pegnav_plugin_entry_t* entry = nullptr;
  std::shared_ptr<Library> library;
};

struct Registry::Impl {
  std::vector<LoadedPlugin> loaded;
  std::vector<PluginInfo> infos;
  std::vector<LoadProblem> problems;
  std::vector<fs::path> searched;
  /// Plugins a config block named by file. `create` is const and may run on several threads
  /// (eval jobs), hence the lock; a deque keeps `find`'s pointers valid as it grows.
  std::mutex by_file_mutex;
  std::deque<LoadedPlugin> by_file;
};

Registry::Registry() : impl_(std::make_unique<Impl>()) {}
Registry::~Registry() = default;
Registry::Registry(Registry&&) noexcept = default;
Registry& Registry::operator=(Registry&&) noexcept = default;

namespace {
/// Any object of libpegnav_plugin: dladdr on it names the library's own file.
const char library_anchor = 0;

/// Dropped when a directory has been scanned already, so that a folder named twice (the
/// built-in one again in PEGNAV_PLUGIN_PATH) does not refuse every plugin as a duplicate.
fs::path folder_key(const fs::path& dir) {
  std::error_code ec;
  auto key = fs::weakly_canonical(dir, ec);
  return ec ? dir.lexically_normal() : key;
}
}  // namespace

fs::path Registry::installed_plugin_dir() {
  Dl_info info{};
  if (dladdr(&library_anchor, &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path lib = fs::absolute(info.dli_fname, ec);
  if (ec) return {};
  return (lib.parent_path() / "pegnav" / "plugins").lexically_normal();
}

std::vector<fs::path> Registry::default_search_path() {
  std::vector<fs::path> dirs;
  if (auto dir = installed_plugin_dir(); !dir.empty()) dirs.push_back(std::move(dir));
  if (const char* env = std::getenv("PEGNAV_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      const auto part = rest.substr(0, colon);
      if (!part.empty()) dirs.emplace_back(std::string(part));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return dirs;
}

bool Registry::names_file(std::string_view plugin) noexcept {
  return plugin.find('/') != std::string_view::npos || plugin.ends_with(".so");
}

void Registry::scan(const std::vector<fs::path>& directories) {
  for (const auto& dir : directories) {
    const auto key = folder_key(dir);
    if (std::any_of(impl_->searched.begin(), impl_->searched.end(),
                    [&](const fs::path& d) { return folder_key(d) == key; }))
      continue;
    impl_->searched.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".so") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (auto r = load(f); !r) impl_->problems.push_back({f, r.error().message});
    }
  }
}

static bool valid_string(const char* s) { return s != nullptr && s[0] != '\0'; }

namespace {

/// Opens `file` and checks its entry; the ABI comes first, nothing else of the entry is read
/// before it matches.
Result<LoadedPlugin> open_plugin(const fs::path& file) {
  auto refuse = [&](const std::string& why) {
    return make_error(Errc::plugin, "plugin " + file.string() + ": " + why);
  };
  dlerror();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    return refuse(std::string("cannot be loaded: ") + (why ? why : "dlopen failed"));
  }
  auto lib = std::make_shared<Library>(handle);
  const auto* entry =
      static_cast<const pegnav_plugin_entry_t*>(lib->symbol(PEGNAV_PLUGIN_ENTRY_SYMBOL));
  if (!entry)
    return refuse("no '" PEGNAV_PLUGIN_ENTRY_SYMBOL
                  "' symbol: not a pegnav plugin (register it with PEGNAV_PLUGIN)");
  if (entry->abi_major != PEGNAV_ABI_MAJOR)
    return refuse("ABI mismatch: plugin ABI " + std::to_string(entry->abi_major) + "." +
                  std::to_string(entry->abi_minor) + ", host ABI " +
                  std::to_string(PEGNAV_ABI_MAJOR) + "." + std::to_string(PEGNAV_ABI_MINOR) +
                  " (rebuild the plugin against this pegnav)");
  if (entry->abi_minor > PEGNAV_ABI_MINOR)
    return refuse("ABI mismatch: plugin needs ABI " + std::to_string(entry->abi_major) + "." +
                  std::to_string(entry->abi_minor) + ", host provides " +
                  std::to_string(PEGNAV_ABI_MAJOR) + "." + std::to_string(PEGNAV_ABI_MINOR));
  if (entry->entry_size != sizeof(pegnav_plugin_entry_t))
    return refuse("entry size " + std::to_string(entry->entry_size) + " differs from the host's " +
                  std::to_string(sizeof(pegnav_plugin_entry_t)));
  if (entry->layout != layout_fingerprint())
    return refuse(
        "type layout mismatch: built against other pegnav headers or another C++ standard "
        "library (rebuild the plugin against this pegnav)");
  auto kind = static_cast<PluginKind>(entry->kind);
  if (to_string(kind) == "unknown")
    return refuse("unknown plugin kind " + std::to_string(entry->kind));
  if (!valid_string(entry->name) || !valid_string(entry->version))
    return refuse("entry has an empty name or version");
  if (!entry->create || !entry->destroy || !entry->describe_params)
    return refuse("entry lacks its create/destroy/describe_params functions");

  PluginInfo info;
  info.name = entry->name;
  info.kind = kind;
  info.version = entry->version;
  info.abi_major = entry->abi_major;
  info.abi_minor = entry->abi_minor;
  info.capabilities = entry->capabilities;
  info.file = file;
  return LoadedPlugin{std::move(info), entry, std::move(lib)};
}

std::string joined(const std::vector<std::string>& items, std::string_view none) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out.empty() ? std::string(none) : out;
}

}  // namespace

Result<PluginInfo> Registry::load(const fs::path& file) {
  auto opened = open_plugin(file);
  if (!opened) return std::move(opened).error();
  if (const auto* other = find(opened->info.kind, opened->info.name))
    return make_error(Errc::plugin, "plugin " + file.string() + ": " +
                                        std::string(to_string(opened->info.kind)) + " '" +
                                        opened->info.name + "' is already provided by " +
                                        other->file.string());
  const char* doc = opened->entry->describe_params();
  opened->info.params_doc = doc ? doc : "";
  impl_->infos.push_back(opened->info);
  impl_->loaded.push_back(std::move(*opened));
  return impl_->infos.back();
}

const std::vector<PluginInfo>& Registry::plugins() const noexcept { return impl_->infos; }
const std::vector<LoadProblem>& Registry::problems() const noexcept { return impl_->problems; }
const std::vector<fs::path>& Registry::searched() const noexcept { return impl_->searched; }

const PluginInfo* Registry::find(PluginKind kind, std::string_view name) const noexcept {
  if (names_file(name)) {
    std::error_code ec;
    const auto file = fs::absolute(fs::path(name), ec).lexically_normal();
    const std::lock_guard lock(impl_->by_file_mutex);
    for (const auto& l : impl_->by_file)
      if (l.info.kind == kind && l.info.file == file) return &l.info;
    return nullptr;
  }
  for (const auto& p : impl_->infos)
    if (p.kind == kind && p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> Registry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto& p : impl_->infos)
    if (p.kind == kind) out.push_back(p.name);
  std::sort(out.begin(), out.end());
  return out;
}

Result<const LoadedPlugin*> Registry::load_named_file(PluginKind kind, const ParamBlock& block) const {
  const std::string loc = where(block.file, block.line) + block.path;
  std::error_code ec;
  const auto file = fs::absolute(fs::path(block.plugin), ec).lexically_normal();
  if (ec) return make_error(Errc::invalid_input, loc + ": plugin '" + block.plugin + "': " + ec.message());
  const std::lock_guard lock(impl_->by_file_mutex);
  const LoadedPlugin* hit = nullptr;
  for (const auto& l : impl_->by_file)
    if (l.info.file == file) hit = &l;
  if (!hit) {
    auto opened = open_plugin(file);
    if (!opened) return make_error(Errc::invalid_input, loc + ": " + opened.error().message);
    const char* doc = opened->entry->describe_params();
    opened->info.params_doc = doc ? doc : "";
    hit = &impl_->by_file.emplace_back(std::move(*opened));
  }
  if (hit->info.kind != kind)
    return make_error(Errc::invalid_input,
                      loc + ": " + file.string() + " is a " +
                          std::string(to_string(hit->info.kind)) + " plugin ('" +
                          hit->info.name + "'), not a " + std::string(to_string(kind)));
  return hit;
}

Result<Registry::Raw> Registry::create_raw(PluginKind kind, const ParamBlock& block) const {
  const std::string loc = where(block.file, block.line) + block.path;
  const LoadedPlugin* hit = nullptr;
  if (names_file(block.plugin)) {
    auto named = load_named_file(kind, block);
    if (!named) return std::move(named).error();
    hit = *named;
  } else {
    for (const auto& l : impl_->loaded)
      if (l.info.kind == kind && l.info.name == block.plugin) hit = &l;
  }
  if (!hit) {
    std::vector<std::string> folders;
    for (const auto& d : impl_->searched) folders.push_back(d.string());
    return make_error(Errc::invalid_input,
                      loc + ": unknown " + std::string(to_string(kind)) + " plugin '" +
                          block.plugin + "'; available: " + joined(names(kind), "(none)") +
                          "; searched: " + joined(folders, "(no folder)") +
                          " (PEGNAV_PLUGIN_PATH adds folders; 'plugin: /path/to/file.so' "
                          "loads one file)");
  }
  std::array<char, 2048> err{};
  int code = static_cast<int>(Errc::plugin);
  void* instance = hit->entry->create(&block, err.data(), err.size(), &code);
  if (!instance) {
    std::string msg = err[0] ? err.data() : "factory returned no instance";
    auto errc = static_cast<Errc>(code);
    if (code < 0 || code > static_cast<int>(Errc::internal)) errc = Errc::plugin;
    // Parameter errors already name file, line and key; others name the plugin file.
    if (errc == Errc::invalid_input) return make_error(errc, msg);
    return make_error(errc, "plugin " + hit->info.file.string() + " (" + block.plugin +
                                "): " + msg);
  }
  return Raw{instance, hit->entry->destroy, hit->library};
}

Result<PluginKind> parse_kind(std::string_view text) {
  std::string names;
  for (auto k : all_kinds) {
    if (to_string(k) == text) return k;
    names += (names.empty() ? "" : ", ") + std::string(to_string(k));
  }
  return make_error(Errc::invalid_input,
                    "unknown plugin kind '" + std::string(text) + "' (" + names + ")");
}

}  // namespace pegnav
