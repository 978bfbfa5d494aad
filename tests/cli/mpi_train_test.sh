#!/usr/bin/env bash
# `pegnav train --mpi` under a real mpirun (Open MPI, this machine only, shared memory):
#  1. synchronous: 3 ranks with 1 thread each write the curves.csv (but wall_s) and eval.csv of
#     the threaded trainer with 3 threads and the same seed (7 episodes: the last batch partial);
#  2. asynchronous: 3 ranks train the whole budget, checkpoint, and report their traffic;
#  3. rank 1 SIGKILLed mid-run ends the job; `--resume` (under MPI, then without) completes it;
#  4. a rank whose maps folder holds no map fails the run with its message on rank 0, no hang;
#  5. --mpi without a launcher runs as one rank and says so.
# Usage: mpi_train_test.sh PEGNAV MPIRUN
set -uo pipefail
pegnav=$(realpath "$1")
mpirun="$2"
dir=$(mktemp -d)
trap 'pkill -KILL -f "$dir/" 2>/dev/null; rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
# Under ASan the ranks run without leak detection (see mpi_eval_test.sh).
rank_env=(-x "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0")
export OMPI_MCA_btl=self,vader OMPI_MCA_rmaps_base_oversubscribe=1
fail=0
bad() { echo "FAIL: $*"; fail=1; }
cat > "$dir/train.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  max_steps: 200
  map_source: {plugin: dungeon_generator, difficulty: easy}
  graph_extractor: {plugin: path_extended}
  motion_controller: {plugin: waypoint}
training:
  torch_threads: 1
  batch_size: 8
  warmup_transitions: 4
  updates_per_transition: 0.5
  eval_every: 3
  eval_episodes: 2
  checkpoint_every: 3
  embedding: 16
  heads: 2
  encoder_layers: 1
YAML
train=(train --config "$dir/train.yaml" --seed 4 --quiet)
stable() { cut -d, -f1-11 "$1"; }  # curves.csv without wall_s
rows() { [ -f "$1/curves.csv" ] && echo $(($(wc -l < "$1/curves.csv") - 1)) || echo 0; }

# 1. Threaded with 3 threads, then 3 ranks of 1 thread (7 episodes: the last batch is partial).
"$pegnav" "${train[@]}" --episodes 7 --set training.threads=3 --out "$dir/threaded" > "$dir/threaded.log" 2>&1 ||
  bad "the threaded run failed: $(cat "$dir/threaded.log")"
timeout 600 "$mpirun" "${rank_env[@]}" -n 3 "$pegnav" "${train[@]}" --mpi --episodes 7 \
  --set training.threads=1 --out "$dir/sync" > "$dir/sync.log" 2>&1 ||
  bad "mpirun -n 3 (sync) failed: $(cat "$dir/sync.log")"
[ "$(rows "$dir/threaded")" -eq 7 ] || bad "the threaded run has not 7 curves rows"
diff <(stable "$dir/threaded/curves.csv") <(stable "$dir/sync/curves.csv") > /dev/null ||
  bad "sync: curves.csv differs from the threaded run's"
diff "$dir/threaded/eval.csv" "$dir/sync/eval.csv" > /dev/null || bad "sync: eval.csv differs"
grep -q '^MPI, 3 ranks: ' "$dir/sync.log" || bad "sync: no traffic line: $(cat "$dir/sync.log")"

# 2. Asynchronous.
timeout 600 "$mpirun" "${rank_env[@]}" -n 3 "$pegnav" "${train[@]}" --mpi --episodes 6 \
  --set training.threads=1 --set training.mpi_mode=async --out "$dir/async" > "$dir/async.log" 2>&1 ||
  bad "mpirun -n 3 (async) failed: $(cat "$dir/async.log")"
[ "$(rows "$dir/async")" -eq 6 ] || bad "async: $(rows "$dir/async") curves rows, not 6"
[ "$(($(wc -l < "$dir/async/eval.csv") - 1))" -eq 2 ] || bad "async: not 2 held-back evaluations"
for f in checkpoint.pt replay.bin model.pt best.pt curves.png; do
  [ -s "$dir/async/$f" ] || bad "async: no $f"
done
grep -q '^MPI, 3 ranks: .* 6 episodes' "$dir/async.log" || bad "async: traffic line: $(cat "$dir/async.log")"

# 3. Kill rank 1 once a checkpoint is written (every episode) and two episodes are logged;
#    resume under MPI to 4 episodes, then without MPI to 5.
(exec timeout 600 "$mpirun" "${rank_env[@]}" -n 2 "$pegnav" "${train[@]}" --mpi --episodes 40 \
   --set training.threads=1 --set training.checkpoint_every=1 --out "$dir/killed" > "$dir/killed.log" 2>&1) &
job=$!
victim=""
for _ in $(seq 1 6000); do  # up to 5 min (the sanitizer build is slow)
  if [ "$(rows "$dir/killed")" -ge 2 ] && [ -f "$dir/killed/checkpoint.pt" ]; then
    for p in $(pgrep -f "$dir/killed"); do
      tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && victim=$p
    done
    if [ -n "$victim" ]; then kill -KILL "$victim" 2>/dev/null || victim=""; break; fi
  fi
  sleep 0.05
done
wait "$job"; rc=$?
echo "killed rank 1 (pid ${victim:-none}) after $(rows "$dir/killed") episodes; mpirun exit $rc"
[ -n "$victim" ] || bad "rank 1 could not be killed"
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || bad "mpirun after the kill: exit $rc (0: not noticed, 124: a hang)"
[ "$(rows "$dir/killed")" -lt 40 ] || bad "the killed run finished anyway"
timeout 600 "$mpirun" "${rank_env[@]}" -n 2 "$pegnav" "${train[@]}" --mpi --resume --episodes 4 \
  --set training.threads=1 --out "$dir/killed" > "$dir/resume.log" 2>&1 ||
  bad "--mpi --resume failed: $(cat "$dir/resume.log")"
[ "$(rows "$dir/killed")" -eq 4 ] || bad "--mpi --resume: $(rows "$dir/killed") rows, not 4"
"$pegnav" "${train[@]}" --resume --episodes 5 --set training.threads=1 --out "$dir/killed" \
  > "$dir/resume2.log" 2>&1 || bad "--resume without MPI failed: $(cat "$dir/resume2.log")"
[ "$(rows "$dir/killed")" -eq 5 ] || bad "--resume without MPI: $(rows "$dir/killed") rows, not 5"
awk -F, 'NR > 1 && $1 != NR - 1 { exit 1 }' "$dir/killed/curves.csv" ||
  bad "the resumed curves.csv does not number its episodes 1..5"

# 4. Rank 1 reads a maps folder without maps (an MPMD launch): its message on rank 0.
mkdir -p "$dir/empty_maps"
start=$(date +%s)
out=$(timeout 120 "$mpirun" "${rank_env[@]}" -n 1 "$pegnav" "${train[@]}" --mpi --episodes 4 \
        --out "$dir/bad" : -n 1 "$pegnav" "${train[@]}" --mpi --episodes 4 --out "$dir/bad" \
        --maps "$dir/empty_maps" 2>&1)
rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || bad "a rank without maps: exit $rc (124: a hang)"
[[ "$out" == *"rank 1: "*"empty_maps"* ]] || bad "rank 0 did not report rank 1's message: $out"
echo "a rank without maps: exit $rc after $(( $(date +%s) - start )) s"

# 5. No launcher: one rank, said so; the threaded run's results.
out=$("$pegnav" train --config "$dir/train.yaml" --seed 4 --mpi --episodes 7 \
        --set training.threads=3 --out "$dir/alone" 2>&1) || bad "--mpi without mpirun failed: $out"
[[ "$out" == *"not started by an MPI launcher"* ]] || bad "--mpi without mpirun did not say so: $out"
diff <(stable "$dir/threaded/curves.csv") <(stable "$dir/alone/curves.csv") > /dev/null ||
  bad "--mpi without a launcher: curves.csv differs from the threaded run's"

[ "$fail" -eq 0 ] && echo "pegnav train --mpi: sync 3 ranks = 3 threads; async completes; killed + resumed; failures reported"
exit "$fail"
