#!/usr/bin/env bash
# Levelled messages: --quiet leaves stderr empty on success (errors still shown), --verbose adds
# the debug lines, on every subcommand and before or after the subcommand's name.
# Usage: logging_test.sh <path to pegnav>
set -u
pegnav="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

cat > "$tmp/room.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  map_source:        {plugin: test_room, width: 12, height: 8}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: waypoint}
YAML

# stderr of `pegnav <args>` (exit status must be <want>)
err_of() {
  local want="$1"
  shift
  "$pegnav" "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "pegnav $* -> exit $rc, want $want: $(cat "$tmp/err")"
  cat "$tmp/err"
}

runs=(
  "plugins"
  "plugins --all --params"
  "config --config $tmp/room.yaml"
  "config --all --config $tmp/room.yaml"
  "run --config $tmp/room.yaml --goal 10,6 --out $tmp/run"
  "eval --config $tmp/room.yaml --difficulty easy --episodes 2 --jobs 2 --out $tmp/eval"
  "maps generate --difficulty easy --count 1 --seed 2 --out $tmp/maps"
  "maps stats --difficulty easy --count 1 --seed 2"
)
for args in "${runs[@]}"; do
  # shellcheck disable=SC2086
  e="$(err_of 0 --quiet $args)"
  [ -z "$e" ] || fail "pegnav --quiet $args printed on stderr: $e"
  # shellcheck disable=SC2086
  e="$(err_of 0 $args --quiet)"
  [ -z "$e" ] || fail "pegnav $args --quiet printed on stderr: $e"
  # shellcheck disable=SC2086
  normal="$(err_of 0 $args)"
  # shellcheck disable=SC2086
  verbose="$(err_of 0 $args --verbose)"
  [ "${#verbose}" -ge "${#normal}" ] || fail "pegnav $args --verbose printed less than without"
done

# What the default level shows, and what --verbose adds.
e="$(err_of 0 config --config "$tmp/room.yaml")"
[[ "$e" == *"pegnav: note: $tmp/room.yaml: ok"* ]] || fail "config: no ok note: $e"
[[ "$e" != *"debug:"* ]] || fail "config: debug lines without --verbose: $e"
e="$(err_of 0 config --config "$tmp/room.yaml" --verbose)"
[[ "$e" == *"pegnav: debug: frontier_policy: nearest_to_goal"* ]] || fail "config --verbose: no composed plugins: $e"
e="$(err_of 0 -v run --config "$tmp/room.yaml" --goal 10,6 --out "$tmp/run")"
[[ "$e" == *"pegnav: debug: motion_controller: waypoint"* ]] || fail "run -v: no composed plugins: $e"
e="$(err_of 0 eval --config "$tmp/room.yaml" --difficulty easy --episodes 2 --out "$tmp/eval2" --verbose)"
[[ "$e" == *"pegnav: debug: $tmp/room.yaml: path_extended, nearest_to_goal"* ]] || fail "eval --verbose: no composed plugins: $e"
[[ "$e" == *"2/2 episodes  success"* ]] || fail "eval: no progress bar without --quiet: $e"
e="$(err_of 0 plugins)"
[[ "$e" == *"pegnav: note: host ABI"* ]] || fail "plugins: no summary note: $e"

# Errors are printed whatever the level.
e="$(err_of 2 --quiet config --config "$tmp/absent.yaml")"
[[ "$e" == *"pegnav: error: "*"absent.yaml"* ]] || fail "--quiet hid an error: $e"
e="$(err_of 2 --quiet --verbose plugins)"
[[ "$e" == *"excludes"* ]] || fail "--quiet with --verbose not refused: $e"

echo "$failures failed"
[ "$failures" -eq 0 ]
