#include "pegnav/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>
#include <utility>

namespace pegnav {

namespace fs = std::filesystem;

namespace {

struct Entry;

/// A YAML tree that remembers where every node was written (yaml-cpp's marks do not survive
/// merging files).
struct Node {
  enum class Kind { null, scalar, map, sequence } kind = Kind::null;
  std::string text;
  std::vector<Entry> entries;  // map, in file order
  std::vector<Node> items;     // sequence
  std::string file;
  int line = 0;

  Node* find(const std::string& key);
};

/// A map entry. Not a std::pair: clang (the fuzz build) cannot instantiate
/// std::pair<std::string, Node> inside Node.
struct Entry {
  std::string first;
  Node second;
};

Node* Node::find(const std::string& key) {
  for (auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

Error bad(const std::string& file, int line, const std::string& msg) {
  return make_error(Errc::invalid_input, where(file, line) + msg);
}

/// Keys are names (blocks, plugins' parameters): yaml-cpp's emitter cannot print every
/// string as a key that reads back (found by tests/fuzz/fuzz_navigator_config).
constexpr const char* key_rule = "a key holds only letters, digits, '_' and '-'";
bool is_key(std::string_view k) {
  return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
}

Result<Node> convert(const YAML::Node& y, const std::string& file) {
  Node n;
  n.file = file;
  n.line = y.Mark().line >= 0 ? y.Mark().line + 1 : 0;
  switch (y.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: n.kind = Node::Kind::null; break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::scalar;
      n.text = y.Scalar();
      break;
    case YAML::NodeType::Sequence:
      n.kind = Node::Kind::sequence;
      for (const auto& item : y) {
        auto c = convert(item, file);
        if (!c) return c;
        n.items.push_back(std::move(*c));
      }
      break;
    case YAML::NodeType::Map:
      n.kind = Node::Kind::map;
      for (const auto& kv : y) {
        if (!kv.first.IsScalar())
          return bad(file, kv.first.Mark().line + 1, "map keys must be plain strings");
        const std::string key = kv.first.Scalar();
        if (!is_key(key))
          return bad(file, kv.first.Mark().line + 1, "key '" + key + "': " + key_rule);
        for (const auto& [k, _] : n.entries)
          if (k == key) return bad(file, kv.first.Mark().line + 1, "duplicate key '" + key + "'");
        auto c = convert(kv.second, file);
        if (!c) return c;
        if (c->line == 0) c->line = kv.first.Mark().line + 1;
        n.entries.push_back({key, std::move(*c)});
      }
      break;
  }
  return n;
}

/// `over` wins; maps merge key by key.
void merge(Node& base, Node over) {
  if (base.kind != Node::Kind::map || over.kind != Node::Kind::map) {
    base = std::move(over);
    return;
  }
  for (auto& [k, v] : over.entries) {
    if (Node* b = base.find(k)) merge(*b, std::move(v));
    else base.entries.push_back({k, std::move(v)});
  }
  base.file = over.file;
  base.line = over.line;
}

/// The offset of the first byte that is not YAML text (YAML 1.2, 5.1: UTF-8 without control
/// characters but tab and line breaks, here LF and CRLF), npos when all of it is. yaml-cpp takes other bytes
/// as they come and prints them back otherwise, so `pegnav config` would print another
/// config (found by tests/fuzz/fuzz_navigator_config).
std::size_t not_text_at(std::string_view s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned c = b[i];
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return i;
      // A lone carriage return is a line break to YAML but not to yaml-cpp's emitter.
      if (c == '\r' && (i + 1 == s.size() || s[i + 1] != '\n')) return i;
      ++i;
      continue;
    }
    // Lead byte: length and the range of the first continuation byte (no overlong forms,
    // surrogates or code points beyond U+10FFFF).
    std::size_t n = 0;              // continuation bytes
    unsigned lo = 0x80, hi = 0xbf;  // range of the first one
    if (c >= 0xc2 && c <= 0xdf) {
      n = 1;
    } else if (c >= 0xe0 && c <= 0xef) {
      n = 2;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      n = 3;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    } else {
      return i;
    }
    if (i + n >= s.size() || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k <= n; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xbf) return i;
    if (c == 0xc2 && b[i + 1] < 0xa0 && b[i + 1] != 0x85) return i;  // C1 controls but NEL
    i += n + 1;
  }
  return std::string_view::npos;
}

Result<Node> parse_text(std::string_view text, const std::string& file) {
  if (const auto at = not_text_at(text); at != std::string_view::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    return bad(
        file, static_cast<int>(line),
        "not YAML text: byte " + std::to_string(at) + " is not UTF-8 or a control character");
  }
  YAML::Node y;
  try {
    y = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return bad(file, e.mark.line + 1, "malformed YAML: " + e.msg);
  }
  auto n = convert(y, file);
  if (!n) return n;
  if (n->kind == Node::Kind::null) return bad(file, 0, "empty configuration");
  if (n->kind != Node::Kind::map) return bad(file, n->line, "the top level must be a map");
  return n;
}

Result<Node> resolve_extends(Node root, const fs::path& dir, std::vector<fs::path>& chain);

Result<Node> load_file(const fs::path& path, std::vector<fs::path>& chain) {
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(path, ec);
  for (const auto& c : chain)
    if (c == canon)
      return make_error(Errc::invalid_input,
                        path.string() + ": 'extends' cycle through " + canon.string());
  std::ifstream in(path);
  if (!in) return make_error(Errc::io, path.string() + ": cannot read the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  auto root = parse_text(ss.str(), path.string());
  if (!root) return root;
  chain.push_back(canon);
  auto out = resolve_extends(std::move(*root), path.parent_path(), chain);
  chain.pop_back();
  return out;
}

Result<Node> resolve_extends(Node root, const fs::path& dir, std::vector<fs::path>& chain) {
  Node* ext = root.find("extends");
  if (!ext) return root;
  if (ext->kind != Node::Kind::scalar || ext->text.empty())
    return bad(ext->file, ext->line, "extends: expected a file name");
  auto base = load_file(dir / ext->text, chain);
  if (!base) return std::move(base).error().with_context(where(ext->file, ext->line) + "extends");
  std::erase_if(root.entries, [](const auto& kv) { return kv.first == "extends"; });
  merge(*base, std::move(root));
  return base;
}

Result<void> apply_override(Node& root, const std::string& text) {
  if (not_text_at(text) != std::string_view::npos)
    return make_error(Errc::invalid_input,
                      "--set: not text (a byte that is not UTF-8 or a control character)");
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    return make_error(Errc::invalid_input,
                      "--set '" + text + "': expected key.path=value, e.g. frontier_policy.greedy=true");
  std::string key = text.substr(0, eq);
  if (key.rfind("navigator.", 0) != 0 && key.rfind("training.", 0) != 0)
    key = "navigator." + key;
  Node* cur = &root;
  std::string_view rest(key);
  while (true) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    if (part.empty()) return make_error(Errc::invalid_input, "--set '" + text + "': empty key");
    if (!is_key(part))
      return make_error(Errc::invalid_input, "--set '" + text + "': " + key_rule);
    if (cur->kind == Node::Kind::null) cur->kind = Node::Kind::map;
    if (cur->kind != Node::Kind::map)
      return make_error(Errc::invalid_input,
                        "--set '" + text + "': '" + part + "' is below a scalar value");
    Node* next = cur->find(part);
    if (!next) {
      cur->entries.push_back({part, Node{}});
      next = &cur->entries.back().second;
    }
    cur = next;
    if (dot == std::string_view::npos) break;
    rest.remove_prefix(dot + 1);
  }
  if (cur->kind == Node::Kind::map)
    return make_error(Errc::invalid_input,
                      "--set '" + text + "': replaces a whole block; set its keys one by one");
  *cur = Node{};
  cur->kind = Node::Kind::scalar;
  cur->text = text.substr(eq + 1);
  return ok();
}

/// A `plugin:` value that names a shared object (a '/' or a `.so` ending, as the registry reads
/// it) is relative to the file that wrote it, like `extends:`; from `--set`, to the current
/// directory. Either way it is made absolute here, so that the printed config (`to_yaml`) names
/// the same file wherever it is read from (found by tests/fuzz/fuzz_navigator_config).
std::string plugin_value(const Node& v) {
  const std::string_view text = v.text;
  const bool names_file = text.find('/') != std::string_view::npos || text.ends_with(".so");
  if (!names_file || std::filesystem::path(v.text).is_absolute()) return v.text;
  const fs::path base = v.file.empty() ? fs::path{} : fs::path(v.file).parent_path();
  std::error_code ec;
  const fs::path full = fs::absolute(base / v.text, ec);
  return (ec ? base / v.text : full).lexically_normal().string();
}

Result<ParamBlock> to_block(const Node& n, const std::string& path, bool plugin_block) {
  ParamBlock b;
  b.path = path;
  b.file = n.file;
  b.line = n.line;
  if (n.kind != Node::Kind::map)
    return bad(n.file, n.line, path + ": expected a map" +
                                   std::string(plugin_block ? " such as {plugin: NAME}" : ""));
  for (const auto& [k, v] : n.entries) {
    if (v.kind == Node::Kind::map && !plugin_block) continue;  // sub-blocks handled by caller
    if (v.kind != Node::Kind::scalar)
      return bad(v.file, v.line, path + "." + k + ": expected a scalar value");
    if (plugin_block && k == "plugin") {
      b.plugin = plugin_value(v);
      b.plugin_file = v.file;
      continue;
    }
    b.values[k] = ParamValue{v.text, v.file, v.line};
  }
  if (plugin_block && b.plugin.empty())
    return bad(n.file, n.line, path + ": missing 'plugin: NAME'");
  return b;
}

Result<NavigatorConfig> build(Node root, const std::string& label,
                              const std::vector<std::string>& overrides) {
  for (const auto& o : overrides)
    if (auto r = apply_override(root, o); !r) return std::move(r).error();
  for (const auto& [k, v] : root.entries)
    if (k != "navigator" && k != "training")
      return bad(v.file, v.line,
                 "unknown top-level key '" + k + "' (expected: navigator, training, extends)");
  const Node* nav = root.find("navigator");
  if (!nav) return bad(label, 0, "missing the 'navigator:' block");

  NavigatorConfig cfg;
  cfg.file = label;
  cfg.name = fs::path(label).stem().string();
  auto top = to_block(*nav, "navigator", false);
  if (!top) return std::move(top).error();
  cfg.navigator = std::move(*top);
  for (const auto& [k, v] : nav->entries) {
    if (v.kind != Node::Kind::map) continue;
    if (k == "roadmap") {
      auto b = to_block(v, "navigator.roadmap", false);
      if (!b) return std::move(b).error();
      for (const auto& [sk, sv] : v.entries)
        if (sv.kind == Node::Kind::map)
          return bad(sv.file, sv.line, "navigator.roadmap." + sk + ": expected a scalar value");
      cfg.roadmap = std::move(*b);
      continue;
    }
    bool known = false;
    for (auto kind : all_kinds) {
      if (k != to_string(kind)) continue;
      known = true;
      auto b = to_block(v, "navigator." + k, true);
      if (!b) return std::move(b).error();
      cfg.block(kind) = std::move(*b);
    }
    if (!known)
      return bad(v.file, v.line,
                 "navigator." + k + ": unknown block (expected: roadmap, map_source, "
                                    "graph_extractor, frontier_policy, global_planner, "
                                    "motion_controller)");
  }
  if (const Node* tr = root.find("training")) {
    auto b = to_block(*tr, "training", false);
    if (!b) return std::move(b).error();
    for (const auto& [sk, sv] : tr->entries)
      if (sv.kind == Node::Kind::map)
        return bad(sv.file, sv.line, "training." + sk + ": expected a scalar value");
    cfg.training = std::move(*b);
  }
  if (cfg.training.path.empty()) {
    cfg.training.path = "training";
    cfg.training.file = nav->file;
    cfg.training.line = 0;
  }
  if (cfg.roadmap.path.empty()) {
    cfg.roadmap.path = "navigator.roadmap";
    cfg.roadmap.file = nav->file;
    cfg.roadmap.line = nav->line;
  }
  for (auto kind : all_kinds) {
    auto& b = cfg.block(kind);
    if (b.path.empty()) {
      b.path = "navigator." + std::string(to_string(kind));
      b.file = nav->file;
      b.line = nav->line;
    }
  }
  return cfg;
}

}  // namespace

const ParamBlock& NavigatorConfig::block(PluginKind kind) const {
  switch (kind) {
    case PluginKind::map_source: return map_source;
    case PluginKind::graph_extractor: return graph_extractor;
    case PluginKind::frontier_policy: return frontier_policy;
    case PluginKind::motion_controller: return motion_controller;
    case PluginKind::global_planner: return global_planner;
  }
  return map_source;
}

ParamBlock& NavigatorConfig::block(PluginKind kind) {
  return const_cast<ParamBlock&>(std::as_const(*this).block(kind));
}

Result<NavigatorConfig> load_navigator_config(const fs::path& file,
                                              const std::vector<std::string>& overrides) {
  std::vector<fs::path> chain;
  auto root = load_file(file, chain);
  if (!root) return std::move(root).error();
  return build(std::move(*root), file.string(), overrides);
}

Result<NavigatorConfig> parse_navigator_config(std::string_view yaml, const std::string& label,
                                               const std::vector<std::string>& overrides) {
  auto root = parse_text(yaml, label);
  if (!root) return std::move(root).error();
  std::vector<fs::path> chain;
  auto resolved = resolve_extends(std::move(*root), fs::current_path(), chain);
  if (!resolved) return std::move(resolved).error();
  return build(std::move(*resolved), label, overrides);
}

std::string to_yaml(const NavigatorConfig& cfg) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "navigator" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : cfg.navigator.values) out << YAML::Key << k << YAML::Value << v.text;
  if (!cfg.roadmap.values.empty()) {
    out << YAML::Key << "roadmap" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : cfg.roadmap.values) out << YAML::Key << k << YAML::Value << v.text;
    out << YAML::EndMap;
  }
  for (auto kind : all_kinds) {
    const auto& b = cfg.block(kind);
    if (b.plugin.empty()) continue;
    out << YAML::Key << std::string(to_string(kind)) << YAML::Value << YAML::Flow
        << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << b.plugin;
    for (const auto& [k, v] : b.values) out << YAML::Key << k << YAML::Value << v.text;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!cfg.training.values.empty()) {
    out << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : cfg.training.values) out << YAML::Key << k << YAML::Value << v.text;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace pegnav
