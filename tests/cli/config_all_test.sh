#!/usr/bin/env bash
# `pegnav config --all`: every key the pipeline reads, with its value in effect and a comment,
# as YAML that `pegnav config/run --config` accepts back unchanged.
# Usage: config_all_test.sh <path to pegnav>
set -u
pegnav="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {  # check <description> <command...>
  local what="$1"
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}

cat > "$tmp/base.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  goal_tolerance: 0.75
  roadmap: {node_density: 2.5}
  map_source:        {plugin: test_room}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal, goal_weight: 2}
  motion_controller: {plugin: waypoint}
YAML

"$pegnav" config --all --config "$tmp/base.yaml" --set frontier_policy.goal_weight=3 \
  > "$tmp/all.yaml" 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
cat "$tmp/all.yaml"
has() { grep -qE "$1" "$tmp/all.yaml"; }
# Navigator and roadmap keys with defaults, set values marked, a comment on each key.
check "a navigator default" has '^  lidar_range: 16  # \(number, default 16, range \[0.5, 100\]\): LiDAR range'
check "a navigator key the file sets" has '^  goal_tolerance: 0.75  # .*\[set\]$'
check "a roadmap default" has '^    connection_radius: 3  # \(number, default 3'
check "a roadmap key the file sets" has '^    node_density: 2.5  # .*\[set\]$'
check "a --set value" has '^    goal_weight: 3  # \(number, default 1.*\[set\]$'
check "a string default, with its allowed values" has '^  fidelity: waypoint  # \(string, default "kinematic", one of: kinematic, waypoint\)'
check "the default global planner" has '^  global_planner:$'
check "its plugin" has '^    plugin: roadmap_lazy_astar'
check "every key has a comment" bash -c "! grep -vE '^#|^navigator:$|^  [a-z_]+:$|^  roadmap:  #|  # ' '$tmp/all.yaml'"
# Every parameter `pegnav plugins --params` lists for the chosen frontier policy.
names=$("$pegnav" plugins --params --kind frontier_policy 2>/dev/null |
  awk '/^[a-z]/ {on = ($1 == "nearest_to_goal")} on && /^    [a-z_]+ \(/ {print $1}')
check "nearest_to_goal documents parameters" [ -n "$names" ]
for k in $names; do check "frontier_policy key $k" has "^    $k: "; done

# The round trip: the printed file, read back, prints the same keys and values.
"$pegnav" config --all --config "$tmp/all.yaml" > "$tmp/again.yaml" 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
strip() { sed -e 's/  #.*//' "$1" | grep -v '^#'; }
check "round trip through --config" diff <(strip "$tmp/all.yaml") <(strip "$tmp/again.yaml")
check "every key is set in the round trip" bash -c "! grep -E '  # \(' '$tmp/again.yaml' | grep -v '\[set\]$'"
# Without --all only what the file sets is printed.
"$pegnav" config --config "$tmp/base.yaml" > "$tmp/plain.yaml" 2>/dev/null
check "without --all: only the keys set" bash -c "! grep -q lidar_range '$tmp/plain.yaml'"

echo "$failures failed"
[ "$failures" -eq 0 ]
