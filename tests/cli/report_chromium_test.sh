#!/usr/bin/env bash
# report.html in a real browser: `pegnav eval` on two generated maps with two policies, then
# headless Chromium loads the page (file://, no network) and dumps the DOM after its load event.
# Checked: the page's script ran to its end, every picture decoded, the charts and tables are
# in the DOM, and the browser logged no console message at all (the page logs none when it
# works). Also checked: this harness fails on a page with a script error.
# Usage: report_chromium_test.sh PEGNAV CHROMIUM
set -euo pipefail
pegnav="$1"
chromium="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/greedy.yaml" <<'YAML'
navigator:
  fidelity: waypoint
  frontier_policy: {plugin: nearest_to_goal}
  graph_extractor: {plugin: path_extended}
  motion_controller: {plugin: waypoint}
YAML
cat > "$dir/dice.yaml" <<'YAML'
extends: greedy.yaml
navigator:
  frontier_policy: {plugin: random}
YAML

# Loads $1 in Chromium; the DOM goes to $1.dom, the browser's log to $1.log.
load() {
  # A profile of its own (removed with $dir); no sandbox: the tests run as root in CI.
  timeout 120 "$chromium" --headless=new --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$dir/profile" --enable-logging=stderr --v=0 \
    --dump-dom "file://$1" > "$1.dom" 2> "$1.log"
}

# The harness itself: a page with a script error must be caught.
printf '<!DOCTYPE html><html><body><script>undefinedFunction();</script></body></html>\n' \
  > "$dir/broken.html"
load "$dir/broken.html"
grep -q 'CONSOLE' "$dir/broken.html.log" || { echo "FAIL: the harness missed a script error"; exit 1; }

"$pegnav" --quiet eval --config "$dir/greedy.yaml" --config "$dir/dice.yaml" --difficulty easy \
  --episodes 2 --seed 3 --jobs 2 --out "$dir/run" > "$dir/eval.out"
page="$dir/run/report.html"
[ -s "$page" ] || { echo "FAIL: no report.html"; exit 1; }
load "$page"
fail=0
if grep 'CONSOLE' "$page.log"; then echo "FAIL: console messages (above)"; fail=1; fi
grep -q 'data-ready="1"' "$page.dom" || { echo "FAIL: the page's script did not finish"; fail=1; }
pictures=$(grep -o 'data-pictures="[0-9]*/[0-9]*"' "$page.dom" | head -1)
[ "$pictures" = 'data-pictures="4/4"' ] || { echo "FAIL: pictures decoded: '$pictures', want 4/4"; fail=1; }
for id in summary spl-bars spl-scatter paired; do
  grep -q "id=\"$id\"" "$page.dom" || { echo "FAIL: no #$id in the rendered page"; fail=1; }
done
# One point per episode in the scatter, each with its tooltip.
points=$(grep -o '<circle cx="[^"]*" cy="[^"]*" r="3.5"' "$page.dom" | wc -l)
[ "$points" -eq 4 ] || { echo "FAIL: $points points in the scatter, want 4"; fail=1; }
[ "$fail" -eq 0 ] && echo "report.html renders in $("$chromium" --version 2>/dev/null | head -1)"
exit "$fail"
