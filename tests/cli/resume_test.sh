#!/usr/bin/env bash
# `pegnav eval --resume` after SIGKILL at random moments: the resumed run ends with the same
# episodes.csv, legs.csv, summaries and trajectories as an uninterrupted one (wall-clock columns aside),
# and no finished episode is run again (its line, wall-clock columns included, survives as it was).
# Usage: resume_test.sh <path to pegnav> [seed for the kill times]
set -u
pegnav="$(realpath "$1")"
RANDOM="${2:-$$}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {  # check <description> <command...>
  local what="$1"
  shift
  if "$@"; then :; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}

cat > "$tmp/greedy.yaml" <<'YAML'
navigator:
  graph_extractor:   {plugin: path_extended}
  frontier_policy:   {plugin: nearest_to_goal}
  motion_controller: {plugin: roadmap_astar}
YAML
# Both runs are started from a folder of their own with the same relative paths, so that the
# command recorded in summary.* is the same.
mkdir -p "$tmp/whole" "$tmp/killed"
cp "$tmp/greedy.yaml" "$tmp/whole/" && cp "$tmp/greedy.yaml" "$tmp/killed/"
args=(eval --config greedy.yaml --difficulty easy --episodes 30 --seed 21 --jobs 1 --trajectories
      --set fidelity=waypoint --set motion_controller.plugin=waypoint --out out)

start=$(date +%s%N)
(cd "$tmp/whole" && "$pegnav" "${args[@]}" > log 2>&1) || { echo "FAIL: the uninterrupted run"; cat "$tmp/whole/log"; exit 1; }
whole_ms=$(( ($(date +%s%N) - start) / 1000000 ))

# Kill it at random moments within the first half of what is left of the run (the uninterrupted
# run's duration times the share of episodes still to run, halved: a resumed run is mostly
# episodes, and a kill after the last one proves nothing), resuming each time, until 5 kills
# have landed in the middle of a run (at most 15 tries).
cd "$tmp/killed"
kills=0 rows=0 resume=()
: > seen_lines
for attempt in $(seq 15); do
  [ "$kills" -ge 5 ] && break
  "$pegnav" "${args[@]}" "${resume[@]}" > log 2>&1 &
  pid=$!
  sleep "$(awk -v r=$RANDOM -v ms="$whole_ms" -v left=$((30 - rows)) \
             'BEGIN { printf "%.3f", (20 + (r % 100) * ms * left / 6000) / 1000 }')"
  killed=0
  if kill -KILL "$pid" 2> /dev/null; then killed=1; fi
  wait "$pid" 2> /dev/null
  resume=(--resume)
  rows=0
  if [ -f out/episodes.csv ]; then
    rows=$(($(grep -c . out/episodes.csv) - 1))
    # Complete lines so far (the last one may be torn) must all be in the final file.
    head -n -1 out/episodes.csv | tail -n +2 >> seen_lines
  fi
  if [ "$killed" -eq 1 ] && [ "$rows" -lt 30 ]; then kills=$((kills + 1)); fi
  echo "try $attempt: killed $killed, $rows lines in episodes.csv"
done
"$pegnav" "${args[@]}" --resume > log 2>&1 || { echo "FAIL: the last resume"; cat log; exit 1; }
cd "$tmp"
echo "uninterrupted run ${whole_ms} ms; $kills kills in the middle of a run"
check "fewer than 3 kills landed in the middle of a run (the test proves too little)" [ "$kills" -ge 3 ]

stable_csv() { cut -d, -f1-17,20- "$1"; }  # the test's maps and labels hold no comma
stable_md() { awk -F'|' -v OFS='|' 'NF == 11 { $7 = "" } { print }' "$1"; }
check "episodes.csv differs" diff <(stable_csv whole/out/episodes.csv) <(stable_csv killed/out/episodes.csv)
check "episodes.csv has not 30 rows" [ "$(wc -l < killed/out/episodes.csv)" -eq 31 ]
check "legs.csv differs" diff whole/out/legs.csv killed/out/legs.csv
check "legs.csv has not one leg per episode" [ "$(wc -l < killed/out/legs.csv)" -eq 31 ]
check "summary.json differs" diff <(grep -v '"decision_ms"' whole/out/summary.json) <(grep -v '"decision_ms"' killed/out/summary.json)
check "summary.md differs" diff <(stable_md whole/out/summary.md) <(stable_md killed/out/summary.md)
check "trajectories differ" diff -r whole/out/trajectories killed/out/trajectories
while IFS= read -r line; do
  check "a finished episode was run again or lost: $line" grep -qxF -- "$line" killed/out/episodes.csv
done < <(sort -u killed/seen_lines)
check "a temporary file is left" [ -z "$(find killed/out -name '*.tmp')" ]

# A resume with other arguments is refused, naming the difference.
cd "$tmp/killed"
out="$("$pegnav" "${args[@]/21/22}" --resume 2>&1)"
rc=$?
check "resume with another seed: exit $rc (want 2)" [ "$rc" -eq 2 ]
[[ "$out" == *"--seed was 21 and is now 22"* ]] || { echo "FAIL: mismatch message: $out"; failures=$((failures + 1)); }

echo "$failures failed"
[ "$failures" -eq 0 ]
