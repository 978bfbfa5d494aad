#!/usr/bin/env bash
# The installed package, as a user gets it: `cmake --install` into a temporary prefix, the tree
# it leaves, the installed CLI (before and after moving the prefix), plugin discovery
# (PEGNAV_PLUGIN_PATH, a .so path in a config), pkg-config (C++ and C), and examples/consumer, a
# CMake project outside the repository that finds the package, drives the Navigator in C++
# (pegnav::nav) and in C (pegnav::c), and builds its own plugin.
# Usage: install_test.sh <cmake> <build dir> <consumer project dir> <with torch: ON|OFF> [python]
# The Python package, when built: imported from the prefix's site folder, plugins found there.
set -u
cmake="$1"
build="$(cd "$2" && pwd)"
consumer_src="$3"
with_torch="$4"
python="${5:-}"
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
passed=0
unset PEGNAV_PLUGIN_PATH LD_LIBRARY_PATH

pass() { passed=$((passed + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
check() {  # check <description> <command...>: the command must succeed
  local what="$1"
  shift
  if "$@" >/dev/null 2>&1; then pass; else fail "$what"; fi
}
# expect <exit code> <text the output must contain> -- <command...>
expect() {
  local code="$1" text="$2"
  shift 3
  local out rc
  out="$("$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$code" ] || [[ "$out" != *"$text"* ]]; then
    fail "$* -> exit $rc (want $code), output:"
    echo "$out" | sed 's/^/    /'
    echo "    (wanted to contain: $text)"
  else
    pass
  fi
}

prefix="$tmp/prefix"
if ! "$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1; then
  cat "$tmp/install.log"
  echo "cmake --install failed"
  exit 1
fi

# --- The installed tree.
for f in bin/pegnav include/pegnav/plugin/plugin.hpp include/pegnav/nav/compose.hpp \
         include/pegnav/pegnav.h lib/pkgconfig/pegnav_c.pc \
         include/pegnav/plugin/registry.hpp include/pegnav/config/config.hpp \
         lib/cmake/pegnav/pegnavConfig.cmake lib/cmake/pegnav/pegnavConfigVersion.cmake \
         lib/cmake/pegnav/pegnavTargets.cmake lib/cmake/pegnav/pegnav_plugin.cmake \
         lib/pkgconfig/pegnav.pc lib/pegnav/plugins/pegnav_path_extended.so \
         lib/pegnav/plugins/pegnav_nearest_to_goal.so lib/pegnav/plugins/pegnav_waypoint.so \
         lib/pegnav/plugins/pegnav_dungeon_png.so; do
  check "installed $f" test -s "$prefix/$f"
done
if [ "$with_torch" = ON ]; then
  for f in bin/pegnav-train lib/pegnav/models/learned.pt lib/pegnav/plugins/pegnav_learned.so \
           lib/pegnav/backends/pegnav_learned.so; do
    check "installed $f" test -s "$prefix/$f"
  done
fi
# Shared libraries with a versioned SONAME; nothing finds its libraries through a path of the
# build tree, everything through $ORIGIN.
for m in core world sim mapgen roadmap viz config plugin nav c; do
  lib="$prefix/lib/libpegnav_$m.so"
  check "libpegnav_$m.so.1.0.0" test -f "$lib.1.0.0"
  check "libpegnav_$m.so -> .so.1" test "$(readlink "$lib")" = "libpegnav_$m.so.1"
  check "libpegnav_$m.so.1 -> .so.1.0.0" test "$(readlink "$lib.1")" = "libpegnav_$m.so.1.0.0"
  check "SONAME of libpegnav_$m" grep -q "(SONAME).*\[libpegnav_$m.so.1\]" \
    <(readelf -d "$lib.1.0.0")
done
# The C library exports the C API and nothing of the C++ it is written in.
if nm -D --defined-only "$prefix/lib/libpegnav_c.so.1" | awk '$2 == "T" {print $3}' |
     grep -v '^pegnav_' | grep -q .; then
  fail "libpegnav_c exports more than pegnav_* functions:"
  nm -D --defined-only "$prefix/lib/libpegnav_c.so.1" | awk '$2 == "T" {print $3}' |
    grep -v '^pegnav_' | head -5
else
  pass
fi
check "libpegnav_c exports pegnav_navigator_step" grep -q " T pegnav_navigator_step$" \
  <(nm -D --defined-only "$prefix/lib/libpegnav_c.so.1")
check "no static pegnav library installed" test -z "$(find "$prefix" -name '*.a')"
rpath() { readelf -d "$1" | sed -n 's/.*(\(RPATH\|RUNPATH\)).*\[\(.*\)\]/\2/p'; }
check "bin/pegnav RUNPATH" test "$(rpath "$prefix/bin/pegnav")" = '$ORIGIN/../lib'
check "libpegnav_nav RUNPATH" test "$(rpath "$prefix/lib/libpegnav_nav.so.1.0.0")" = '$ORIGIN'
check "libpegnav_c RUNPATH" test "$(rpath "$prefix/lib/libpegnav_c.so.1.0.0")" = '$ORIGIN'
check "plugin RUNPATH" test "$(rpath "$prefix/lib/pegnav/plugins/pegnav_path_extended.so")" = \
  '$ORIGIN/../..'
check "bin/pegnav needs libpegnav_nav.so.1" grep -q "(NEEDED).*\[libpegnav_nav.so.1\]" \
  <(readelf -d "$prefix/bin/pegnav")
while IFS= read -r -d '' f; do
  if readelf -d "$f" 2>/dev/null | grep -E '(RPATH|RUNPATH)' | grep -qE "$build|$source_dir"; then
    fail "$f has an RPATH into the build or source tree"
  fi
done < <(find "$prefix" -type f \( -name '*.so*' -o -path '*/bin/*' \) -print0)
pass
# No test plugins: neither the broken ones' folder nor the well-behaved test_only ones.
check "no test_plugins folder" test ! -e "$prefix/lib/pegnav/test_plugins"
check "no test plugin installed" test -z "$(find "$prefix" -name 'pegnav_test_*' -o -name 'pegnav_throwing_factory*' -o -name 'pegnav_orphan*')"
# The package files name no path of this machine's trees (relocatable).
if grep -rqE "$build|$source_dir" "$prefix/lib/cmake" "$prefix/lib/pkgconfig"; then
  fail "package files name the build or source tree:"
  grep -rnE "$build|$source_dir" "$prefix/lib/cmake" "$prefix/lib/pkgconfig" | head -5
else
  pass
fi
check "pegnav::nav exported" grep -q "add_library(pegnav::nav SHARED IMPORTED)" \
  "$prefix/lib/cmake/pegnav/pegnavTargets.cmake"
check "pegnav::core exported" grep -q "add_library(pegnav::core SHARED IMPORTED)" \
  "$prefix/lib/cmake/pegnav/pegnavTargets.cmake"
check "pegnav::c exported" grep -q "add_library(pegnav::c SHARED IMPORTED)" \
  "$prefix/lib/cmake/pegnav/pegnavTargets.cmake"
check "include directory is the prefix's" grep -q 'INTERFACE_INCLUDE_DIRECTORIES "${_IMPORT_PREFIX}/include"' \
  "$prefix/lib/cmake/pegnav/pegnavTargets.cmake"

# --- The installed CLI, in place and after moving the prefix.
"$prefix/bin/pegnav" maps generate --difficulty easy --count 1 --seed 7 --out "$tmp/maps" \
  >/dev/null 2>&1
map="$tmp/maps/easy_000007.png"
check "generated $map" test -s "$map"
cat > "$tmp/nav.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  map_source:        {plugin: dungeon_png}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: waypoint}
YAML
run_installed() {  # run_installed <prefix> <label>
  local p="$1" label="$2"
  expect 0 "path_extended        graph_extractor" -- "$p/bin/pegnav" plugins
  expect 0 "searched: $p/lib/pegnav/plugins" -- "$p/bin/pegnav" plugins
  if "$p/bin/pegnav" plugins --all 2>/dev/null | grep -q test_only; then
    fail "$label: an installed plugin is test_only"
  else
    pass
  fi
  expect 0 "reached" -- "$p/bin/pegnav" run --config "$tmp/nav.yaml" --map "$map" \
    --out "$tmp/run_$label"
  check "$label: episode.json" test -s "$tmp/run_$label/episode.json"
  expect 2 "searched: $p/lib/pegnav/plugins" -- "$p/bin/pegnav" config --config "$tmp/nav.yaml" \
    --set frontier_policy.plugin=no_such_policy
  if [ "$with_torch" = ON ]; then  # the split plugin finds its backend and model, the CLI its trainer
    expect 0 "reached" -- "$p/bin/pegnav" run --config "$tmp/nav.yaml" --map "$map" \
      --set frontier_policy.plugin=learned --out "$tmp/run_learned_$label"
    expect 0 "--resume" -- "$p/bin/pegnav" train --help
  fi
  if [ -n "$python" ]; then  # the Python package: its extension, libraries and plugins
    local init site
    init="$(find "$p/lib" -path '*/pegnav/__init__.py' | head -1)"
    check "$label: pegnav/__init__.py installed" test -n "$init"
    site="$(dirname "$(dirname "$init")")"
    expect 0 "python: reached" -- env PYTHONPATH="$site" "$python" -c "
import pegnav
assert pegnav.__file__.startswith('$p/'), pegnav.__file__
assert '$p/lib/pegnav/plugins' in [str(d) for d in pegnav.plugin_search_path()]
env = pegnav.Env('$tmp/nav.yaml', difficulty='easy')
env.reset(seed=1)
while True:
    _, _, terminated, truncated, info = env.step(env.policy_action())
    if terminated or truncated:
        break
print('python:', info['status'])"
  fi
}
run_installed "$prefix" installed
mkdir -p "$tmp/moved"
mv "$prefix" "$tmp/moved/"
prefix="$tmp/moved/prefix"
run_installed "$prefix" moved

# --- examples/consumer: a CMake project outside the repository, against the moved prefix only.
cp -r "$consumer_src" "$tmp/consumer"
if ! "$cmake" -S "$tmp/consumer" -B "$tmp/consumer-build" -DCMAKE_BUILD_TYPE=Release \
       -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
       >"$tmp/consumer.log" 2>&1 ||
   ! "$cmake" --build "$tmp/consumer-build" -j2 >>"$tmp/consumer.log" 2>&1; then
  cat "$tmp/consumer.log"
  fail "the consumer project does not configure or build"
else
  pass
  check "consumer found the moved prefix" grep -q "pegnav_DIR:PATH=$prefix/lib/cmake/pegnav" \
    "$tmp/consumer-build/CMakeCache.txt"
  if grep -rqE "$build|$source_dir" "$tmp/consumer-build/CMakeCache.txt" \
       "$tmp/consumer-build/CMakeFiles/pegnav_consumer.dir/flags.make" \
       "$tmp/consumer-build/CMakeFiles/pegnav_consumer.dir/link.txt"; then
    fail "the consumer build uses a path of pegnav's build or source tree"
  else
    pass
  fi
  consumer="$tmp/consumer-build/pegnav_consumer"
  own="$tmp/consumer-build/lib/pegnav/plugins"
  check "out-of-tree plugin built" test -s "$own/pegnav_goal_greedy.so"
  # Its Navigator loops, C++ and C, with the installed plugins and with its own (by config).
  for prog in navigator_loop c_navigator_loop; do
    for cfg in navigator.yaml goal_greedy.yaml; do
      expect 0 "goal reached" -- env -C "$tmp/consumer-build" "./$prog" "$cfg"
    done
    expect 2 "unknown frontier_policy plugin 'no_such'" -- env -C "$tmp/consumer-build" \
      "./$prog" navigator.yaml frontier_policy.plugin=no_such
  done
  expect 0 "goal reached" -- "$tmp/consumer-build/c_navigator_loop" "$tmp/nav.yaml" \
    fidelity=kinematic motion_controller.plugin=carrot_dwa
  expect 0 "frontier_policy: nearest_to_goal 1.0.0 ($prefix/lib/pegnav/plugins/pegnav_nearest_to_goal.so)" \
    -- "$consumer" "$tmp/nav.yaml"
  expect 0 "graph_extractor: path_extended" -- "$consumer" "$tmp/nav.yaml"
  # The out-of-tree plugin: unknown by default (the message names the folders searched), found
  # through PEGNAV_PLUGIN_PATH or by its path.
  expect 2 "unknown frontier_policy plugin 'goal_greedy'; available: " -- \
    "$consumer" "$tmp/nav.yaml" frontier_policy.plugin=goal_greedy
  expect 2 "searched: $prefix/lib/pegnav/plugins, $own (PEGNAV_PLUGIN_PATH" -- \
    env PEGNAV_PLUGIN_PATH="$own" "$consumer" "$tmp/nav.yaml" frontier_policy.plugin=no_such
  expect 0 "frontier_policy: goal_greedy 0.0.1 ($own/pegnav_goal_greedy.so)" -- \
    env PEGNAV_PLUGIN_PATH="/nonexistent:$own" "$consumer" "$tmp/nav.yaml" \
    frontier_policy.plugin=goal_greedy
  expect 0 "frontier_policy: goal_greedy 0.0.1 ($own/pegnav_goal_greedy.so)" -- \
    "$consumer" "$tmp/nav.yaml" frontier_policy.plugin="$own/pegnav_goal_greedy.so"
  expect 2 "is a frontier_policy plugin ('goal_greedy'), not a graph_extractor" -- \
    "$consumer" "$tmp/nav.yaml" graph_extractor.plugin="$own/pegnav_goal_greedy.so"
  # The installed CLI with the out-of-tree plugin, both ways; a relative path in a config is
  # relative to the config's folder.
  expect 0 "goal_greedy          frontier_policy" -- env PEGNAV_PLUGIN_PATH="$own" \
    "$prefix/bin/pegnav" plugins
  expect 0 "reached" -- env PEGNAV_PLUGIN_PATH="$own" "$prefix/bin/pegnav" run \
    --config "$tmp/nav.yaml" --map "$map" --set frontier_policy.plugin=goal_greedy --out "$tmp/run_own"
  sed 's|{plugin: nearest_to_goal}|{plugin: consumer-build/lib/pegnav/plugins/pegnav_goal_greedy.so}|' \
    "$tmp/nav.yaml" > "$tmp/own.yaml"
  expect 0 "reached" -- "$prefix/bin/pegnav" run --config "$tmp/own.yaml" --map "$map" \
    --out "$tmp/run_own_path"
fi

# --- pkg-config: a program built with its flags alone runs and finds the moved plugins.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
expect 0 "1.0.0" -- pkg-config --modversion pegnav
expect 0 "1.0.0" -- pkg-config --modversion pegnav_c
expect 0 "-std=c++20" -- pkg-config --cflags pegnav
check "pkg-config's includedir is the prefix's" \
  test "$(realpath "$(pkg-config --variable=includedir pegnav)")" = "$prefix/include"
expect 0 "-lpegnav_nav" -- pkg-config --libs pegnav
cat > "$tmp/pc.cpp" <<'CPP'
#include <iostream>
#include "pegnav/plugin/registry.hpp"
int main() {
  pegnav::Registry reg;
  reg.scan(pegnav::Registry::default_search_path());
  std::cout << pegnav::Registry::installed_plugin_dir().string() << " "
            << reg.plugins().size() << " plugins\n";
  return reg.plugins().empty() ? 1 : 0;
}
CPP
# shellcheck disable=SC2046
if c++ -o "$tmp/pc" "$tmp/pc.cpp" $(pkg-config --cflags --libs pegnav) >"$tmp/pc.log" 2>&1; then
  pass
  expect 0 "$prefix/lib/pegnav/plugins " -- "$tmp/pc"
else
  cat "$tmp/pc.log"
  fail "a program does not build with pkg-config's flags"
fi

# The C program of examples/consumer with pegnav_c.pc's flags alone, as docs/embedding.md shows.
cd "$tmp/consumer"
# shellcheck disable=SC2046
if cc -std=c99 -Wall -Wextra -pedantic -Werror c_navigator_loop.c -o my_robot \
     $(pkg-config --cflags --libs pegnav_c) -lm >"$tmp/pc_c.log" 2>&1; then
  pass
  expect 0 "goal reached" -- ./my_robot navigator.yaml
else
  cat "$tmp/pc_c.log"
  fail "the C program does not build with pkg-config's flags (pegnav_c)"
fi
cd - >/dev/null

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
