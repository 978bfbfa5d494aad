#!/usr/bin/env bash
# `pegnav eval --mpi` under a real mpirun (Open MPI, this machine only, shared memory):
#  1. 3 ranks (oversubscribed) write what one process writes for the same arguments
#     (episodes.csv and summary.json but the timing columns, legs.csv, summary.md's table);
#  2. a rank killed (SIGKILL) mid-run ends the job; `--resume` without MPI completes it, equal
#     to the uninterrupted run;
#  3. a rank that cannot read its maps fails the run with its message on rank 0, no hang;
#  4. --mpi without a launcher runs as one rank and says so.
# Usage: mpi_eval_test.sh PEGNAV MPIRUN
set -uo pipefail
pegnav=$(realpath "$1")
mpirun="$2"
dir=$(mktemp -d)
trap 'pkill -KILL -f "$dir/" 2>/dev/null; rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
# Under ASan (scripts/test-asan) the ranks run without leak detection: Open MPI keeps allocations
# of MPI_Init in components it unloads at MPI_Finalize, which LeakSanitizer can neither free nor
# name. Memory errors and undefined behaviour are still reported.
rank_env=(-x "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0")
export OMPI_MCA_btl=self,vader OMPI_MCA_rmaps_base_oversubscribe=1
fail=0
bad() { echo "FAIL: $*"; fail=1; }
cat > "$dir/greedy.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  frontier_policy: {plugin: nearest_to_goal}
  graph_extractor: {plugin: path_extended}
  motion_controller: {plugin: waypoint}
YAML
printf 'extends: greedy.yaml\nnavigator:\n  frontier_policy: {plugin: random}\n' > "$dir/dice.yaml"
"$pegnav" --quiet maps generate --difficulty easy --count 12 --seed 5 --out "$dir/maps" > /dev/null ||
  { echo "FAIL: maps generate"; exit 1; }
args=(eval --config "$dir/greedy.yaml" --config "$dir/dice.yaml" --maps "$dir/maps" --seed 1
      --jobs 1 --report-pictures 0 --out out)
mpiargs=(eval --mpi "${args[@]:1}")
stable_csv() { cut -d, -f1-17,20- "$1"; }  # the maps' paths hold no comma
stable_json() { grep -v '"decision_ms"' "$1"; }
stable_md() { awk -F'|' -v OFS='|' 'NF == 11 { $7 = "" } { print }' "$1"; }
same() {  # same RUN_A RUN_B WHAT
  diff <(stable_csv "$1/episodes.csv") <(stable_csv "$2/episodes.csv") > /dev/null || bad "$3: episodes.csv differs"
  diff "$1/legs.csv" "$2/legs.csv" > /dev/null || bad "$3: legs.csv differs"
  diff <(stable_json "$1/summary.json") <(stable_json "$2/summary.json") > /dev/null || bad "$3: summary.json differs"
  diff <(stable_md "$1/summary.md") <(stable_md "$2/summary.md") > /dev/null || bad "$3: summary.md differs"
}

# 1. One process, then 3 ranks; the same relative --out, so the recorded commands agree.
mkdir -p "$dir/one" "$dir/three" "$dir/killed"
(cd "$dir/one" && "$pegnav" --quiet "${args[@]}" > log 2>&1) || bad "the single run failed: $(cat "$dir/one/log")"
(cd "$dir/three" && timeout 300 "$mpirun" "${rank_env[@]}" -n 3 "$pegnav" --quiet "${mpiargs[@]}" > log 2>&1) ||
  bad "mpirun -n 3 failed: $(cat "$dir/three/log")"
[ "$(wc -l < "$dir/one/out/episodes.csv")" -eq 25 ] || bad "the single run has not 24 episodes"
same "$dir/one/out" "$dir/three/out" "3 ranks"

# 2. Kill rank 1 once a few episodes are written; the job ends; --resume (one process) completes.
(cd "$dir/killed" && exec timeout 300 "$mpirun" "${rank_env[@]}" -n 3 "$pegnav" --quiet "${mpiargs[@]}" > log 2>&1) &
job=$!
victim=""
for _ in $(seq 1 600); do
  rows=0
  [ -f "$dir/killed/out/episodes.csv" ] && rows=$(($(wc -l < "$dir/killed/out/episodes.csv") - 1))
  if [ "$rows" -ge 3 ]; then
    for p in $(pgrep -f "$dir/greedy.yaml"); do
      tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && victim=$p
    done
    if [ -n "$victim" ]; then kill -KILL "$victim" 2>/dev/null || victim=""; break; fi
  fi
  sleep 0.05
done
wait "$job"; rc=$?
echo "killed rank 1 (pid ${victim:-none}) after $rows episodes; mpirun exit $rc"
if [ -z "$victim" ]; then
  echo "note: the run ended before rank 1 could be killed (rows: $rows); the resume checks only"
elif [ "$rc" -eq 0 ]; then
  bad "mpirun exited 0 after rank 1 was killed"
fi
written=$(($(wc -l < "$dir/killed/out/episodes.csv") - 1))
(cd "$dir/killed" && "$pegnav" --quiet "${args[@]}" --resume > resume.log 2>&1) ||
  bad "--resume after the kill failed: $(cat "$dir/killed/resume.log")"
same "$dir/one/out" "$dir/killed/out" "killed rank 1 at $written episodes, then --resume"

# 3. Rank 1 reads another, missing maps folder (an MPMD launch): its message on rank 0.
start=$(date +%s)
out=$(cd "$dir" && timeout 120 "$mpirun" "${rank_env[@]}" -n 1 "$pegnav" "${mpiargs[@]}" : \
        -n 1 "$pegnav" eval --mpi --config "$dir/greedy.yaml" --config "$dir/dice.yaml" \
        --maps "$dir/no_such_maps" --seed 1 --jobs 1 --out out2 2>&1)
rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || bad "a rank without its maps: exit $rc (124: a hang)"
[[ "$out" == *"rank 1: "*"no_such_maps"* ]] || bad "rank 0 did not report rank 1's message: $out"
echo "a rank without its maps: exit $rc after $(( $(date +%s) - start )) s"

# 4. No launcher: one rank, said so.
mkdir -p "$dir/four"
out=$(cd "$dir/four" && "$pegnav" "${mpiargs[@]}" 2>&1) || bad "--mpi without mpirun failed: $out"
[[ "$out" == *"not started by an MPI launcher"* ]] || bad "--mpi without mpirun did not say so: $out"
# (without --quiet, to see the note: so the recorded commands differ, and only the rows compare)
diff <(stable_csv "$dir/one/out/episodes.csv") <(stable_csv "$dir/four/out/episodes.csv") > /dev/null ||
  bad "--mpi without a launcher: episodes.csv differs"
diff "$dir/one/out/legs.csv" "$dir/four/out/legs.csv" > /dev/null || bad "--mpi without a launcher: legs.csv differs"

[ "$fail" -eq 0 ] && echo "pegnav eval --mpi: 3 ranks = 1 process; killed + resumed = uninterrupted; failures reported"
exit "$fail"
