#!/bin/sh
# Golden plans: every case of tests/golden/cases.txt is planned with `tippick plan` and
# the plan file, its planning_time_s line aside, must hash (SHA-256) to the value in
# tests/golden/plans.sha256, so that any change to what the planners write is seen.
# A change of behaviour that is meant regenerates the hashes in its own commit:
#   tests/golden/golden_plans_test.sh build/tippick . --update
# Usage: golden_plans_test.sh TIPPICK_BINARY SOURCE_DIR [--update]
set -eu
tippick=$1
src=$2
update=${3:-}
cd "$src"
manifest=tests/golden/plans.sha256
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
: >"$out/manifest"
grep -v '^#' tests/golden/cases.txt | while IFS='|' read -r name args; do
  name=$(echo "$name" | tr -d ' ')
  [ -n "$name" ] || continue
  # shellcheck disable=SC2086
  code=0
  "$tippick" plan $args -o "$out/$name.plan.json" >/dev/null 2>"$out/$name.err" || code=$?
  if [ "$code" -gt 1 ]; then
    echo "golden: $name: tippick plan exited $code: $(cat "$out/$name.err")"
    echo "$name error-$code" >>"$out/manifest"
    continue
  fi
  grep -v '"planning_time_s":' "$out/$name.plan.json" >"$out/$name.norm"
  sum=$(sha256sum "$out/$name.norm" | cut -d' ' -f1)
  summary=$(python3 -c 'import json,sys; p=json.load(open(sys.argv[1])); w=p["waypoints"]; print(p["status"], len(p["steps"]), len(w), "%.6f" % (w[-1]["t"] if w else 0))' "$out/$name.plan.json")
  echo "$name $sum $summary" >>"$out/manifest"
done
if [ "$update" = "--update" ]; then
  cp "$out/manifest" "$manifest"
  echo "golden: wrote $manifest ($(wc -l <"$manifest") plans)"
  exit 0
fi
if ! diff -u "$manifest" "$out/manifest"; then
  echo "golden: plans differ from $manifest (lines: name sha256 status steps waypoints last_t)"
  fail=1
fi
[ "$fail" -eq 0 ] && echo "golden: $(wc -l <"$manifest") plans identical"
exit "$fail"
