// Error paths of the registry: each broken shared object is refused with a message naming the
// file and the reason, and the host keeps running.
#include <catch2/catch.hpp>

#include <filesystem>

#include "pegnav/core/frontier_policy.hpp"
#include "pegnav/core/version.hpp"
#include "pegnav/plugin/registry.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {
const fs::path test_dir = PEGNAV_TEST_PLUGIN_DIR;

std::string refusal(const std::string& file) {
  Registry reg;
  auto r = reg.load(test_dir / file);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::plugin);
  CHECK_THAT(r.error().message, Catch::Contains((test_dir / file).string()));
  return r.error().message;
}
}  // namespace

TEST_CASE("a shared object without the entry symbol is refused", "[registry]") {
  CHECK_THAT(refusal("pegnav_no_entry.so"), Catch::Contains("no 'pegnav_plugin_entry' symbol"));
}

TEST_CASE("an ABI major mismatch is refused before anything is called", "[registry]") {
  // The entry has null function pointers: calling anything would crash the test.
  CHECK_THAT(refusal("pegnav_bad_abi.so"),
             Catch::Contains("ABI mismatch: plugin ABI 2.0, host ABI 1." +
                             std::to_string(PEGNAV_ABI_MINOR)));
}

TEST_CASE("a newer ABI minor version is refused", "[registry]") {
  CHECK_THAT(refusal("pegnav_newer_minor.so"),
             Catch::Contains("plugin needs ABI 1." + std::to_string(PEGNAV_ABI_MINOR + 1)));
}

TEST_CASE("a type-layout mismatch is refused", "[registry]") {
  CHECK_THAT(refusal("pegnav_bad_layout.so"), Catch::Contains("type layout mismatch"));
}

TEST_CASE("a file that is not a shared object is refused", "[registry]") {
  CHECK_THAT(refusal("garbage.so"), Catch::Contains("cannot be loaded"));
}

TEST_CASE("a missing file is refused", "[registry]") {
  CHECK_THAT(refusal("does_not_exist.so"), Catch::Contains("cannot be loaded"));
}

TEST_CASE("scan records every refusal and keeps the good plugins", "[registry]") {
  Registry reg;
  reg.scan({test_dir, test_dir / "missing_subdir"});
  CHECK(reg.problems().size() == 5);  // no_entry, bad_abi, bad_layout, newer_minor, garbage
  REQUIRE(reg.plugins().size() == 2);
  CHECK(reg.find(PluginKind::frontier_policy, "throwing_factory"));
  CHECK(reg.find(PluginKind::frontier_policy, "orphan_backend"));
}

TEST_CASE("a split plugin without its backend lists, but creating it names the backend",
          "[registry]") {
  Registry reg;
  REQUIRE(reg.load(test_dir / "pegnav_orphan_backend.so"));
  ParamBlock b;
  b.plugin = "orphan_backend";
  b.path = "navigator.frontier_policy";
  auto p = reg.create<FrontierPolicyInterface>(b);
  REQUIRE_FALSE(p);
  CHECK(p.error().code == Errc::plugin);
  CHECK_THAT(p.error().message, Catch::Contains("backends/pegnav_orphan_backend.so") &&
                                    Catch::Contains("cannot be loaded") &&
                                    Catch::Contains("pegnav_orphan_backend.so (orphan_backend)"));
}

TEST_CASE("a factory that throws reports an error and the host survives", "[registry]") {
  Registry reg;
  REQUIRE(reg.load(test_dir / "pegnav_throwing_factory.so"));
  ParamBlock b;
  b.plugin = "throwing_factory";
  b.path = "navigator.frontier_policy";
  auto p = reg.create<FrontierPolicyInterface>(b);
  REQUIRE_FALSE(p);
  CHECK_THAT(p.error().message, Catch::Contains("constructor failed on purpose") &&
                                    Catch::Contains("pegnav_throwing_factory.so"));
  // Still usable afterwards.
  CHECK(reg.find(PluginKind::frontier_policy, "throwing_factory") != nullptr);
}

TEST_CASE("unknown plugin names list the available ones", "[registry]") {
  Registry reg;
  reg.scan({PEGNAV_PLUGIN_DIR});
  ParamBlock b;
  b.plugin = "no_such_policy";
  b.path = "navigator.frontier_policy";
  b.file = "nav.yaml";
  b.line = 5;
  auto p = reg.create<FrontierPolicyInterface>(b);
  REQUIRE_FALSE(p);
  CHECK(p.error().code == Errc::invalid_input);
  CHECK_THAT(p.error().message,
             Catch::Contains("nav.yaml:5: navigator.frontier_policy: unknown frontier_policy "
                             "plugin 'no_such_policy'; available: ") &&
                 Catch::Contains("nearest_to_goal") && Catch::Contains("random"));
}

TEST_CASE("a second plugin with the same kind and name is refused", "[registry]") {
  Registry reg;
  REQUIRE(reg.load(fs::path(PEGNAV_PLUGIN_DIR) / "pegnav_random.so"));
  auto again = reg.load(fs::path(PEGNAV_PLUGIN_DIR) / "pegnav_random.so");
  REQUIRE_FALSE(again);
  CHECK_THAT(again.error().message, Catch::Contains("already provided by"));
}
