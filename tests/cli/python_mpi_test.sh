#!/usr/bin/env bash
# examples/python/mpi_eval.py under a real mpirun with 2 ranks: its evaluation lines equal the
# single-rank run's, and both ranks report their rollouts.
# Usage: python_mpi_test.sh PYTHON MPIRUN EXAMPLE (PYTHONPATH set to build/python)
set -uo pipefail
python="$1"; mpirun="$2"; example="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
# Under ASan (scripts/test-asan) the ranks run without leak detection: Open MPI keeps allocations
# of MPI_Init in components it unloads at MPI_Finalize, which LeakSanitizer can neither free nor
# name. Memory errors and undefined behaviour are still reported.
rank_env=(-x "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0")
export OMPI_MCA_rmaps_base_oversubscribe=1
one=$("$python" "$example" --episodes 5 --decisions 20) || { echo "FAIL: one rank: $one"; exit 1; }
two=$(timeout 300 "$mpirun" "${rank_env[@]}" -n 2 "$python" "$example" --episodes 5 --decisions 20 2>&1) ||
  { echo "FAIL: mpirun -n 2: $two"; exit 1; }
fail=0
[ "$(grep '^episode ' <<< "$one")" = "$(grep '^episode ' <<< "$two")" ] ||
  { echo "FAIL: the evaluation differs between 1 and 2 ranks"; echo "$one"; echo "$two"; fail=1; }
[ "$(grep -c '^episode ' <<< "$two")" -eq 5 ] || { echo "FAIL: not 5 episodes: $two"; fail=1; }
grep -q 'evaluation: 5 episodes on 2 rank(s)' <<< "$two" || { echo "FAIL: no summary: $two"; fail=1; }
grep -q 'rollouts, rank 1: 40 decisions' <<< "$two" || { echo "FAIL: rank 1's rollouts: $two"; fail=1; }
[ "$fail" -eq 0 ] && echo "$two"
exit "$fail"
