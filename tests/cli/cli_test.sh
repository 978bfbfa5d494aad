#!/usr/bin/env bash
# End-to-end checks of the pegnav executable: exit codes and messages for good and bad input.
# Usage: cli_test.sh <path to pegnav> <examples/configs dir>
set -u
pegnav="$1"
configs="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
passed=0

# expect <exit code> <text the output must contain> -- <args...>
expect() {
  local code="$1" text="$2"
  shift 3
  local out rc
  out="$("$pegnav" "$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$code" ] || [[ "$out" != *"$text"* ]]; then
    echo "FAIL: pegnav $* -> exit $rc (want $code), output:"
    echo "$out" | sed 's/^/    /'
    echo "    (wanted to contain: $text)"
    failures=$((failures + 1))
  else
    passed=$((passed + 1))
  fi
}

cat > "$tmp/base.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  map_source:        {plugin: test_room}
  graph_extractor:   {plugin: test_star}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: test_straight}
YAML
printf 'extends: base.yaml\nnavigator:\n  frontier_policy: {plugin: random, seed_offset: 2}\n' > "$tmp/child.yaml"
printf 'navigator:\n  frontier_policy: {plugin: utility\n' > "$tmp/malformed.yaml"
printf 'extends: base.yaml\nnavigator:\n  frontier_policy: {plugin: nearest_to_goal, goal_wieght: 2}\n' > "$tmp/unknown_key.yaml"
printf 'extends: base.yaml\nnavigator:\n  motion_controller: {plugin: test_straight, step: 50}\n' > "$tmp/range.yaml"
printf 'extends: base.yaml\nnavigator:\n  frontier_policy: {plugin: oracle_typo}\n' > "$tmp/unknown_plugin.yaml"
printf 'extends: base.yaml\nnavigator:\n  motion_controller: {plugin: test_straight, step: fast}\n' > "$tmp/type.yaml"

expect 0 "nearest_to_goal      frontier_policy" -- plugins
expect 0 "map_source" -- plugins --kind map_source
expect 0 "goal_weight (number, default 1" -- plugins --params
expect 2 "" -- plugins --kind nonsense
expect 0 "test_room            map_source" -- plugins --all
expect 0 "test-only not listed (--all lists them)" -- plugins
if "$pegnav" plugins 2>/dev/null | grep -q test_room; then echo "FAIL: plugins lists test_room without --all"; failures=$((failures + 1)); else passed=$((passed + 1)); fi
expect 0 "plugin: random" -- config --config "$tmp/child.yaml"
expect 0 "seed_offset: 2" -- config --config "$tmp/child.yaml"
expect 0 "fidelity: kinematic" -- config --config "$tmp/base.yaml" --set fidelity=kinematic
expect 0 "plugin: optimistic" -- config --config "$configs/optimistic.yaml"
expect 0 "difficulty: complex" -- config --config "$configs/utility.yaml"
# Every runnable config that ships composes with its plugins and model (base.yaml and
# train*.yaml are bases that name no policy).
for c in "$configs"/*.yaml; do
  case "$(basename "$c")" in base.yaml | train.yaml | train_subgoal.yaml) continue ;; esac
  expect 0 "frontier_policy" -- config --config "$c"
done
expect 2 "malformed.yaml:3: malformed YAML" -- config --config "$tmp/malformed.yaml"
expect 2 "unknown_key.yaml:3: navigator.frontier_policy.goal_wieght: unknown key" -- config --config "$tmp/unknown_key.yaml"
expect 2 "range.yaml:3: navigator.motion_controller.step: value 50 out of range" -- config --config "$tmp/range.yaml"
expect 2 "type.yaml:3: navigator.motion_controller.step: expected number, got 'fast'" -- config --config "$tmp/type.yaml"
expect 2 "unknown frontier_policy plugin 'oracle_typo'; available: " -- config --config "$tmp/unknown_plugin.yaml"
expect 2 "nearest_to_goal, optimistic, oracle, random, utility" -- config --config "$tmp/unknown_plugin.yaml"
expect 2 "; searched: $(cd "$(dirname "$pegnav")/.." && pwd)/lib/pegnav/plugins" -- config --config "$tmp/unknown_plugin.yaml"
plugin_dir="$(cd "$(dirname "$pegnav")/../lib/pegnav/plugins" && pwd)"
expect 0 "plugin: $plugin_dir/pegnav_random.so" -- config --config "$tmp/base.yaml" --set frontier_policy.plugin="$plugin_dir/pegnav_random.so"
expect 2 "pegnav_test_room.so is a map_source plugin ('test_room'), not a frontier_policy" -- config --config "$tmp/base.yaml" --set frontier_policy.plugin="$plugin_dir/pegnav_test_room.so"
expect 2 "nothing.so: cannot be loaded" -- config --config "$tmp/base.yaml" --set frontier_policy.plugin=nothing.so
expect 2 "cannot read the configuration file" -- config --config "$tmp/absent.yaml"
expect 2 "command line (--set): navigator.frontier_policy.goal_weight: expected number" -- config --config "$tmp/base.yaml" --set frontier_policy.goal_weight=x
expect 2 "navigator.fidelity: 'fast' is not one of" -- config --config "$tmp/base.yaml" --set fidelity=fast
expect 2 "" -- no-such-command
expect 0 "--config" -- run --help
expect 0 "--trajectories" -- eval --help
expect 0 "--resume" -- train --help
expect 0 "--difficulty" -- maps generate --help
expect 2 "unknown key" -- run --config "$tmp/unknown_key.yaml" --out "$tmp/o"

# Episodes: a multi-target task with frames, and bad input.
cat > "$tmp/room.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  map_source:        {plugin: test_room, width: 12, height: 8}
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: waypoint}
YAML
expect 0 "reached" -- run --config "$tmp/room.yaml" --goal 10,6 --goal 2,6 --frames --out "$tmp/run"
for f in episode.json trajectory.csv trajectory.png frames/frame_000000.png; do
  if [ -s "$tmp/run/$f" ]; then passed=$((passed + 1)); else echo "FAIL: missing $tmp/run/$f"; failures=$((failures + 1)); fi
done
if [ "$(grep -c '"reached": true' "$tmp/run/episode.json")" -eq 2 ]; then passed=$((passed + 1)); else echo "FAIL: two legs not reached"; failures=$((failures + 1)); fi
if [ "$(head -1 "$tmp/run/trajectory.csv")" = "t,x,y,theta" ]; then passed=$((passed + 1)); else echo "FAIL: trajectory.csv header"; failures=$((failures + 1)); fi
expect 2 "--goal 'x': expected x,y in metres" -- run --config "$tmp/room.yaml" --goal x --out "$tmp/bad"
expect 2 "start inside a wall" -- run --config "$tmp/room.yaml" --start 0.1,0.1 --out "$tmp/bad"
printf 'not a png' > "$tmp/broken.png"
expect 2 "broken.png" -- run --config "$tmp/room.yaml" --map "$tmp/broken.png" --out "$tmp/bad"
expect 2 "" -- run --config "$tmp/room.yaml" --map "$tmp/absent.png" --out "$tmp/bad"

# Evaluation: two configs side by side on one generated map, with trajectories.
cp "$tmp/room.yaml" "$tmp/other.yaml"
sed -i 's/nearest_to_goal/random/' "$tmp/other.yaml"
expect 0 "wrote" -- eval --config "$tmp/room.yaml" --config "$tmp/other.yaml" --difficulty easy --episodes 1 --seed 4 --jobs 2 --trajectories --out "$tmp/eval"
for f in episodes.csv summary.json summary.md trajectories/room/0.csv trajectories/other/0.csv; do
  if [ -s "$tmp/eval/$f" ]; then passed=$((passed + 1)); else echo "FAIL: missing $tmp/eval/$f"; failures=$((failures + 1)); fi
done
if [ "$(head -1 "$tmp/eval/episodes.csv")" = "episode,map,seed,policy,resolution_m,start_x,start_y,goal_x,goal_y,success,steps,decisions,path_length_m,shortest_length_m,spl,avg_map_nodes,explored_area_m2,wall_ms,decision_ms_mean,collisions,status,reason,crowd_contacts" ] && [ "$(wc -l < "$tmp/eval/episodes.csv")" -eq 3 ]; then passed=$((passed + 1)); else echo "FAIL: episodes.csv header or rows"; failures=$((failures + 1)); fi
expect 2 "share the label" -- eval --config "$tmp/room.yaml" --config "$tmp/room.yaml" --difficulty easy --episodes 1 --out "$tmp/eval2"
expect 2 "not a directory" -- eval --config "$tmp/room.yaml" --maps "$tmp/nowhere" --out "$tmp/eval3"

# A broken plugin directory is reported, never fatal.
expect 0 "refused" -- --plugin-path "$(dirname "$pegnav")/../lib/pegnav/test_plugins" plugins

# The learned policy and the trainer (builds with LibTorch only).
if [ -x "$(dirname "$pegnav")/pegnav-train" ]; then
  expect 2 "--config is required" -- train --out "$tmp/t"
  expect 2 "nope.yaml" -- train --config "$tmp/nope.yaml" --out "$tmp/t"
  printf 'extends: base.yaml\ntraining:\n  episodes: 2\n  bogus: 1\n' > "$tmp/train_bad.yaml"
  expect 2 "train_bad.yaml:4" -- train --config "$tmp/train_bad.yaml" --out "$tmp/t"
  expect 2 "no checkpoint.pt" -- train --config "$tmp/base.yaml" --out "$tmp/t2" --resume
  printf 'extends: base.yaml\nnavigator:\n  frontier_policy: {plugin: learned}\n' > "$tmp/learned.yaml"
  expect 0 "reached" -- run --config "$tmp/learned.yaml" --out "$tmp/l"
  expect 2 "missing.pt' does not exist" -- run --config "$tmp/learned.yaml" --set frontier_policy.weights="$tmp/missing.pt" --out "$tmp/l"
  printf 'garbage' > "$tmp/garbage.pt"
  expect 2 "garbage.pt: cannot read the weights file" -- run --config "$tmp/learned.yaml" --set frontier_policy.weights="$tmp/garbage.pt" --out "$tmp/l"
  expect 2 "is not one of: greedy, stochastic" -- run --config "$tmp/learned.yaml" --set frontier_policy.selection=best --out "$tmp/l"
fi

# figure: one task, several configs, one picture.
expect 0 "wrote $tmp/fig.png" -- figure --config "$tmp/base.yaml" --config "$tmp/base.yaml" \
  --difficulty easy --seed 2 --side 200 --out "$tmp/fig.png"
if [ "$(head -c 8 "$tmp/fig.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; then
  passed=$((passed + 1)); else echo "FAIL: figure wrote no PNG"; failures=$((failures + 1)); fi
expect 2 "--map or --difficulty is required" -- figure --config "$tmp/base.yaml" --out "$tmp/f.png"
expect 2 "nope.yaml" -- figure --config "$tmp/nope.yaml" --difficulty easy --out "$tmp/f.png"
expect 2 "cannot write PNG" -- figure --config "$tmp/base.yaml" --difficulty easy --side 100 \
  --out "$tmp/no/such/dir/f.png"

# pegnav plot: columns of a CSV file as line charts; bad columns and cells are named.
printf 'layouts,spl,oracle\n1000,0.9,0.96\n5000,,0.96\n20000,0.93,0.96' > "$tmp/scaling.csv"
expect 0 "wrote $tmp/scaling.png" -- plot --csv "$tmp/scaling.csv" --x layouts --log-x \
  --panel "SPL=spl,oracle" --panel "oracle=oracle" --out "$tmp/scaling.png"
[ -s "$tmp/scaling.png" ] || { echo "FAIL: plot wrote no PNG"; failures=$((failures + 1)); }
expect 2 "no column 'gap' (--panel 'SPL=gap')" -- plot --csv "$tmp/scaling.csv" --x layouts \
  --panel "SPL=gap" --out "$tmp/x.png"
expect 2 "no column 'n' (--x)" -- plot --csv "$tmp/scaling.csv" --x n --panel "SPL=spl" \
  --out "$tmp/x.png"
expect 2 "expected TITLE=COLUMN" -- plot --csv "$tmp/scaling.csv" --x layouts --panel spl \
  --out "$tmp/x.png"
printf 'layouts,spl\n1000,high\n' > "$tmp/bad.csv"
expect 2 "bad.csv:2: column 'spl': 'high' is not a number" -- plot --csv "$tmp/bad.csv" \
  --x layouts --panel "SPL=spl" --out "$tmp/x.png"
printf 'layouts,spl\n1000\n' > "$tmp/short.csv"
expect 2 "short.csv:2: 1 fields, the header has 2" -- plot --csv "$tmp/short.csv" \
  --x layouts --panel "SPL=spl" --out "$tmp/x.png"

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
