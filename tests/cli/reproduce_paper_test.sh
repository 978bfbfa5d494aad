#!/usr/bin/env bash
# scripts/reproduce-paper --quick end to end (two generated maps per level, one tunnel task): the
# five tables and the README are written, every split has a row per method of each table, the
# rows without a model are listed as such, and a second run keeps the finished splits.
# Usage: reproduce_paper_test.sh PEGNAV SOURCE_DIR
set -euo pipefail
export PEGNAV_BIN="$1"
src="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$src/scripts/reproduce-paper" --quick --out "$dir/paper" --jobs 2 > "$dir/log" 2>&1 ||
  { cat "$dir/log"; echo "FAIL: reproduce-paper --quick exited non-zero"; exit 1; }
fail=0
for f in table1.md table2.md table3.md table4.md table5.md README.md fig4.png; do
  [ -s "$dir/paper/$f" ] || { echo "FAIL: no $f"; fail=1; }
done
# Rows per table: methods x 3 levels (Table I: 3, II: 4, III: 3, IV: 8 methods).
for t in "table1.md 9" "table2.md 12" "table3.md 9" "table4.md 24"; do
  set -- $t
  n=$(grep -cE '^\| (Easy|Medium|Complex) \|' "$dir/paper/$1" || true)
  [ "$n" -eq "$2" ] || { echo "FAIL: $1 has $n rows, want $2"; fail=1; }
done
# Table V: 3 legs x 3 methods, each with its reached count.
n=$(grep -cE '^\| [123] → [123] \| .* \| [01]/1 \|' "$dir/paper/table5.md" || true)
[ "$n" -eq 9 ] || { echo "FAIL: table5.md has $n leg rows, want 9"; cat "$dir/paper/table5.md"; fail=1; }
# Ours is the reference of every Δ column, and has figures of its own.
grep -qE '^\| Easy \| Ours \| [01]\.[0-9]{2} \| [01]\.[0-9]{3} \|.*\| — \|$' "$dir/paper/table1.md" ||
  { echo "FAIL: no Ours row with figures in table1.md"; fail=1; }
# A row whose config does not exist is reported, not invented.
if [ ! -f "$src/examples/configs/pointnet.yaml" ]; then
  grep -q 'Ours-PointNet | not run (no model yet)' "$dir/paper/table3.md" ||
    { echo "FAIL: the missing PointNet row is not marked"; fail=1; }
  grep -q 'pointnet (no config)' "$dir/paper/README.md" ||
    { echo "FAIL: README does not list the missing PointNet row"; fail=1; }
fi
# A second run finds every split done and only rewrites the tables.
"$src/scripts/reproduce-paper" --quick --out "$dir/paper" --jobs 2 > "$dir/log2" 2>&1
[ "$(grep -c ' done (' "$dir/log2")" -eq 4 ] || { cat "$dir/log2"; echo "FAIL: the rerun ran again"; fail=1; }
[ "$fail" -eq 0 ] && echo "reproduce-paper --quick: tables and README written, rerun kept the splits"
exit "$fail"
