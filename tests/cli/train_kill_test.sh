#!/usr/bin/env bash
# `pegnav train` SIGKILLed at random moments, checkpointing after every episode: each time the
# run left a checkpoint, `--resume` must load it (a kill in the middle of writing one leaves
# the previous one), and the run ends with one complete curves.csv row per episode.
# Usage: train_kill_test.sh <path to pegnav-train> [seed for the kill times]
set -u
trainer="$1"
RANDOM="${2:-$$}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
bad() { echo "FAIL: $*"; failures=$((failures + 1)); }

cat > "$tmp/train.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  max_steps: 300
  map_source: {plugin: dungeon_generator, difficulty: easy}
  graph_extractor: {plugin: path_extended}
  motion_controller: {plugin: waypoint}
training:
  threads: 1
  torch_threads: 1
  batch_size: 8
  warmup_transitions: 4
  updates_per_transition: 0.5
  eval_every: 0
  checkpoint_every: 1
  embedding: 16
  heads: 2
  encoder_layers: 1
YAML
args=(--config "$tmp/train.yaml" --episodes 4 --seed 2 --out "$tmp/run")
rows() { [ -f "$tmp/run/curves.csv" ] && echo $(($(wc -l < "$tmp/run/curves.csv") - 1)) || echo 0; }

# Each try waits for one more episode to be logged (its checkpoint is written right after),
# then kills within the next 0-300 ms: in the middle of a checkpoint or of the next episode.
kills=0
for attempt in 1 2 3; do
  resume=()
  [ -f "$tmp/run/checkpoint.pt" ] && resume=(--resume)
  target=$(($(rows) + 1))
  "$trainer" "${args[@]}" "${resume[@]}" > "$tmp/log" 2>&1 &
  pid=$!
  for _ in $(seq 3000); do
    { [ "$(rows)" -ge "$target" ] || ! kill -0 "$pid" 2> /dev/null; } && break
    sleep 0.02
  done
  sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.3f", (r % 300) / 1000 }')"
  if kill -KILL "$pid" 2> /dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2> /dev/null
  rc=$?
  # Killed (137) or finished (0); anything else is a checkpoint it could not resume from.
  if [ "$rc" -ne 137 ] && [ "$rc" -ne 0 ]; then bad "try $attempt exit $rc: $(cat "$tmp/log")"; fi
  echo "try $attempt: exit $rc after $(rows) logged episodes"
done
resume=()
[ -f "$tmp/run/checkpoint.pt" ] && resume=(--resume)
"$trainer" "${args[@]}" "${resume[@]}" > "$tmp/log" 2>&1 || bad "last run: $(cat "$tmp/log")"
echo "$kills kills"
[ "$kills" -ge 2 ] || bad "fewer than 2 kills landed (the test proves too little)"
complete="$(tail -n +2 "$tmp/run/curves.csv" | awk -F, 'NF == 12' | wc -l)"
[ "$complete" -eq 4 ] && [ "$(wc -l < "$tmp/run/curves.csv")" -eq 5 ] || bad "curves.csv: $(cat "$tmp/run/curves.csv")"
[ -s "$tmp/run/model.pt" ] || bad "no model.pt"

echo "$failures failed"
[ "$failures" -eq 0 ]
