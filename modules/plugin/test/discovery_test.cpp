// Where the registry looks for plugins: next to its own library (so a moved prefix still
// works), PEGNAV_PLUGIN_PATH, and a `.so` path named by a config block.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <thread>
#include <vector>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/plugin/registry.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {
const fs::path plugin_dir = PEGNAV_PLUGIN_DIR;
const fs::path test_dir = PEGNAV_TEST_PLUGIN_DIR;

ParamBlock policy_block(const std::string& plugin) {
  ParamBlock b;
  b.plugin = plugin;
  b.path = "navigator.frontier_policy";
  b.file = "nav.yaml";
  b.line = 7;
  return b;
}
}  // namespace

TEST_CASE("the installed plugin folder is found next to libpegnav_plugin", "[discovery]") {
  // The build tree has the install layout: build/lib/libpegnav_plugin.so*, build/lib/pegnav/plugins.
  const auto dir = Registry::installed_plugin_dir();
  REQUIRE_FALSE(dir.empty());
  CHECK(dir.is_absolute());
  CHECK(fs::equivalent(dir, plugin_dir));
}

TEST_CASE("PEGNAV_PLUGIN_PATH adds directories after the built-in one", "[discovery]") {
  ::setenv("PEGNAV_PLUGIN_PATH", "/tmp/a::/tmp/b:", 1);
  auto dirs = Registry::default_search_path();
  ::unsetenv("PEGNAV_PLUGIN_PATH");
  REQUIRE(dirs.size() == 3);
  CHECK(fs::equivalent(dirs[0], plugin_dir));
  CHECK(dirs[1] == "/tmp/a");
  CHECK(dirs[2] == "/tmp/b");
  CHECK(Registry::default_search_path().size() == 1);
}

TEST_CASE("a folder named twice is scanned once", "[discovery]") {
  Registry reg;
  reg.scan({plugin_dir, plugin_dir / ".", plugin_dir / "nowhere"});
  CHECK(reg.problems().empty());  // a second scan would refuse every plugin as a duplicate
  CHECK_FALSE(reg.plugins().empty());
  REQUIRE(reg.searched().size() == 2);
  CHECK(reg.searched()[0] == plugin_dir);
  CHECK(reg.searched()[1] == plugin_dir / "nowhere");
}

TEST_CASE("an unknown plugin names the folders searched", "[discovery]") {
  Registry reg;
  reg.scan({plugin_dir, "/tmp/pegnav_no_such_folder"});
  auto p = reg.create<FrontierPolicyInterface>(policy_block("no_such_policy"));
  REQUIRE_FALSE(p);
  CHECK(p.error().code == Errc::invalid_input);
  CHECK_THAT(p.error().message,
             Catch::Contains("nav.yaml:7: navigator.frontier_policy: unknown frontier_policy "
                             "plugin 'no_such_policy'; available: ") &&
                 Catch::Contains("random") &&
                 Catch::Contains("; searched: " + plugin_dir.string() +
                                 ", /tmp/pegnav_no_such_folder (PEGNAV_PLUGIN_PATH"));
  Registry empty;
  auto none = empty.create<FrontierPolicyInterface>(policy_block("random"));
  REQUIRE_FALSE(none);
  CHECK_THAT(none.error().message,
             Catch::Contains("available: (none); searched: (no folder)"));
}

TEST_CASE("which plugin values name a file", "[discovery]") {
  CHECK(Registry::names_file("/opt/p/pegnav_x.so"));
  CHECK(Registry::names_file("./pegnav_x"));
  CHECK(Registry::names_file("pegnav_x.so"));
  CHECK_FALSE(Registry::names_file("random"));
  CHECK_FALSE(Registry::names_file("so"));
}

TEST_CASE("a config block can name a plugin by its .so path", "[discovery]") {
  Registry reg;  // nothing scanned
  const auto file = (plugin_dir / "pegnav_random.so").string();
  auto p = reg.create<FrontierPolicyInterface>(policy_block(file));
  REQUIRE(p);
  CHECK(*p);
  const auto* info = reg.find(PluginKind::frontier_policy, file);
  REQUIRE(info);
  CHECK(info->name == "random");
  CHECK(info->file == fs::path(file));
  CHECK_FALSE(info->params_doc.empty());
  CHECK(reg.plugins().empty());  // not a scanned plugin
  CHECK(reg.find(PluginKind::frontier_policy, "random") == nullptr);
  CHECK(reg.find(PluginKind::map_source, file) == nullptr);

  // The same file from several threads (eval jobs) is loaded once.
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (std::size_t i = 0; i < ok.size(); ++i)
    threads.emplace_back([&, i] {
      ok[i] = static_cast<bool>(reg.create<FrontierPolicyInterface>(policy_block(file)));
    });
  for (auto& t : threads) t.join();
  CHECK(ok == std::vector<int>(4, 1));
  CHECK(reg.find(PluginKind::frontier_policy, file) == info);
}

TEST_CASE("a .so path of another kind or a broken one is refused with the block", "[discovery]") {
  Registry reg;
  const auto room = (plugin_dir / "pegnav_test_room.so").string();
  auto wrong = reg.create<FrontierPolicyInterface>(policy_block(room));
  REQUIRE_FALSE(wrong);
  CHECK(wrong.error().code == Errc::invalid_input);
  CHECK_THAT(wrong.error().message,
             Catch::Contains("nav.yaml:7: navigator.frontier_policy: " + room +
                             " is a map_source plugin ('test_room'), not a frontier_policy"));

  const auto bad = (test_dir / "pegnav_bad_abi.so").string();
  auto broken = reg.create<FrontierPolicyInterface>(policy_block(bad));
  REQUIRE_FALSE(broken);
  CHECK_THAT(broken.error().message,
             Catch::Contains("nav.yaml:7: navigator.frontier_policy: plugin " + bad +
                             ": ABI mismatch"));

  auto missing = reg.create<FrontierPolicyInterface>(policy_block("/nonexistent/pegnav_x.so"));
  REQUIRE_FALSE(missing);
  CHECK_THAT(missing.error().message,
             Catch::Contains("plugin /nonexistent/pegnav_x.so: cannot be loaded"));
}
