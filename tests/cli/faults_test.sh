#!/usr/bin/env bash
# Fault injection (tests/plugins/fault_*): a policy that throws, returns an out-of-range action
# or sleeps past decision_time_limit, an extractor returning NaN, a controller returning NaN or
# never arriving (stopped by episode_time_limit), a map that does not load. `pegnav eval`
# records each as a failed episode with its status and reason, runs the other episodes and
# counts the failures by reason in summary.*; `pegnav run` exits 1 with the reason.
# Usage: faults_test.sh <path to pegnav>
set -u
pegnav="$1"
faults="$(dirname "$pegnav")/../lib/pegnav/fault_plugins"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
passed=0
ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failures=$((failures + 1)); }

# config <name> <extractor> <policy> <controller> [navigator keys...]
config() {
  local name="$1" extractor="$2" policy="$3" controller="$4"
  shift 4
  {
    printf 'navigator:\n  fidelity: waypoint\n'
    for key in "$@"; do printf '  %s\n' "$key"; done
    printf '  map_source: {plugin: dungeon_generator}\n'
    printf '  graph_extractor: {plugin: %s}\n' "$extractor"
    printf '  frontier_policy: {plugin: %s}\n' "$policy"
    printf '  motion_controller: {plugin: %s}\n' "$controller"
  } > "$tmp/$name.yaml"
}
config healthy path_extended nearest_to_goal waypoint
config throws path_extended "fault_policy, fault: throw, seed: 31" waypoint
config out_of_range path_extended "fault_policy, fault: out_of_range, seed: 31" waypoint
config sleeps path_extended "fault_policy, fault: sleep, sleep_s: 0.5, seed: 31" waypoint \
  "decision_time_limit: 0.25"
config nan_graph fault_extractor nearest_to_goal waypoint
config nan_control path_extended nearest_to_goal "fault_controller, fault: nan"
config never_arrives path_extended nearest_to_goal "fault_controller, fault: never_arrives" \
  "episode_time_limit: 0.5" "max_steps: 100000000"

names=(healthy throws out_of_range sleeps nan_graph nan_control never_arrives)
cfgs=()
for n in "${names[@]}"; do cfgs+=(--config "$tmp/$n.yaml"); done
if "$pegnav" --plugin-path "$faults" eval "${cfgs[@]}" --difficulty easy --episodes 3 --seed 30 \
    --jobs 2 --out "$tmp/eval" > "$tmp/eval.log" 2>&1; then ok; else bad "eval exit $?: $(cat "$tmp/eval.log")"; fi
csv="$tmp/eval/episodes.csv"

# row <policy> <episode> <status> <reason part>
row() {
  local line
  line="$(grep "^$2,generated:easy:$((30 + $2)),$((30 + $2)),$1," "$csv")"
  if [[ "$line" == *",$3,"*"$4"* ]]; then ok; else bad "$1 episode $2: want $3 ($4), got: $line"; fi
}
for e in 0 1 2; do row healthy $e reached "goal reached"; done
row throws 1 error "frontier policy: exception: fault_policy: thrown on purpose"
row out_of_range 1 error "frontier policy: policy returned action"
row sleeps 1 timeout "decision over decision_time_limit 0.25 s"
for n in throws out_of_range sleeps; do row $n 0 reached "goal reached"; row $n 2 reached "goal reached"; done
for e in 0 1 2; do
  row nan_graph $e error "policy input: feature (0, 0) = nan outside [-1, 1]"
  row nan_control $e error "motion controller: non-finite output"
  row never_arrives $e timeout "episode over episode_time_limit 0.5 s"
done
md="$tmp/eval/summary.md"
for want in "| throws | error | frontier policy: exception: fault_policy: thrown on purpose | 1 |" \
            "| nan_control | error | motion controller: non-finite output | 3 |" \
            "| never_arrives | timeout | episode over episode_time_limit 0.5 s | 3 |"; do
  if grep -qF -- "$want" "$md"; then ok; else bad "summary.md lacks '$want'"; fi
done
if grep -q '"reason": "decision over decision_time_limit 0.25 s",' "$tmp/eval/summary.json"; then ok; else bad "summary.json lacks the sleeps failure"; fi

# A map that does not load is a failed episode too; the other maps still run.
"$pegnav" maps generate --difficulty easy --count 2 --seed 5 --out "$tmp/maps" > /dev/null
printf 'not a png' > "$tmp/maps/$(ls "$tmp/maps" | head -1 | sed 's/\.png$/_broken.png/')"
if "$pegnav" --plugin-path "$faults" eval --config "$tmp/healthy.yaml" --maps "$tmp/maps" \
    --out "$tmp/evalmaps" > "$tmp/maps.log" 2>&1; then ok; else bad "eval --maps exit $?: $(cat "$tmp/maps.log")"; fi
if [ "$(grep -c ',reached,goal reached,0$' "$tmp/evalmaps/episodes.csv")" -eq 2 ] &&
   grep -q '_broken.png,.*,error,map source: ' "$tmp/evalmaps/episodes.csv"; then ok; else
  bad "broken map: $(cat "$tmp/evalmaps/episodes.csv")"; fi

# pegnav run: exit 1 with the reason.
for n in throws out_of_range sleeps nan_graph nan_control never_arrives; do
  out="$("$pegnav" --plugin-path "$faults" run --config "$tmp/$n.yaml" --seed 31 --out "$tmp/run_$n" 2>&1)"
  rc=$?
  reason="$(grep -o '"reason": "[^"]*"' "$tmp/run_$n/episode.json" | cut -d'"' -f4)"
  if [ "$rc" -eq 1 ] && [ -n "$reason" ] && [[ "$out" == *"$reason"* ]]; then ok; else
    bad "run $n: exit $rc (want 1), reason '$reason', output: $out"; fi
done

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
