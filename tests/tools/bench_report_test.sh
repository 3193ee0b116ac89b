#!/bin/sh
# scripts/bench_report.py on the fixture logs of tests/data/bench/ (two OMPL
# benchmark logs, see the README there): loads them with ompl_benchmark_statistics,
# writes the report and checks that it names every case and planner, that the
# success and verified rates it shows equal those computed here with SQL, that it
# is self-contained, byte-identical when made twice and that its SVGs render; and
# the exit codes and one-line errors for bad input. Given a tippick binary too, it
# also runs `tippick bench` on data/benchmarks/smoke.yaml (about 15 to 25 s of
# planning on one core) and checks the report of those logs the same way.
# Usage: bench_report_test.sh SOURCE_DIR [TIPPICK_BINARY]
# Exit 0 passed, 1 failed, 64 usage, 77 skipped (ompl_benchmark_statistics missing).
set -u
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 SOURCE_DIR [TIPPICK_BINARY]" >&2
  exit 64
fi
src=$1
tippick=${2:-}
report="$src/scripts/bench_report.py"
if ! command -v ompl_benchmark_statistics >/dev/null 2>&1; then
  echo "SKIP: ompl_benchmark_statistics not found (Debian package ompl-demos)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }

echo "== load the fixture logs"
if ! ompl_benchmark_statistics "$src"/tests/data/bench/*.log -d "$tmp/bench.db" >"$tmp/load.out" 2>&1; then
  cat "$tmp/load.out"
  echo "FAIL: ompl_benchmark_statistics could not load tests/data/bench/*.log"
  exit 1
fi

echo "== report"
python3 "$report" "$tmp/bench.db" -o "$tmp/a.html" 2>"$tmp/err" || fail "exit $? on the fixture database: $(cat "$tmp/err")"
[ -s "$tmp/err" ] && fail "stderr not empty: $(cat "$tmp/err")"
python3 "$report" "$tmp/bench.db" -o "$tmp/b.html" || fail "second run"
cmp -s "$tmp/a.html" "$tmp/b.html" || fail "two runs on the same database differ"
python3 "$report" "$tmp/bench.db" -o "$tmp/t.html" --title "Table <I>" || fail "--title"
grep -q '<h1>Table &lt;I&gt;</h1>' "$tmp/t.html" || fail "--title not shown, or not escaped"

# check_against_sql DB HTML MIN: every expected fragment, computed from the database
# with SQL alone, is in the report: the case headings, the planner names as shown
# (control_X / geometric_X -> ompl:X, but analytic), and each solved and verified
# cell, per case and planner and in the summary, as "k/n (p%)"; at least MIN of them.
check_against_sql() {
  python3 - "$1" >"$tmp/expected" <<'EOF' || fail "SQL queries on $1"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def shown(name):
    for prefix in ("control_", "geometric_"):
        if name.startswith(prefix):
            name = name[len(prefix):]
    return name if name == "analytic" else "ompl:" + name
def rate(k, n):
    return "%d/%d (%.0f%%)" % (k, n, 100.0 * k / n)
for (name,) in db.execute("SELECT DISTINCT name FROM experiments ORDER BY name"):
    print('>%s</h3>' % name)
for (name,) in db.execute("SELECT DISTINCT name FROM plannerConfigs ORDER BY name"):
    print('<td class="planner">%s</td>' % shown(name))
q = """SELECT e.name, p.name, SUM(r.solved), SUM(r.verified), COUNT(*)
       FROM runs r JOIN experiments e ON r.experimentid = e.id
       JOIN plannerConfigs p ON r.plannerid = p.id GROUP BY e.name, p.name"""
for case, planner, solved, verified, n in db.execute(q):
    a = 'data-case="%s" data-planner="%s">' % (case, shown(planner))
    print('<td class="num solved" %s%s</td>' % (a, rate(solved, n)))
    print('<td class="num verified" %s%s</td>' % (a, rate(verified, n)))
q = """SELECT p.name, SUM(r.solved), SUM(r.verified), COUNT(*)
       FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id GROUP BY p.name"""
for planner, solved, verified, n in db.execute(q):
    a = 'data-planner="%s">' % shown(planner)
    print('<td class="num summary-solved" %s%s</td>' % (a, rate(solved, n)))
    print('<td class="num summary-verified" %s%s</td>' % (a, rate(verified, n)))
EOF
  n=0
  while IFS= read -r line; do
    n=$((n + 1))
    grep -qF -- "$line" "$2" || fail "$(basename "$2") lacks: $line"
  done <"$tmp/expected"
  [ "$n" -ge "$3" ] || fail "only $n expected fragments from SQL in $1, expected $3 or more"
}

echo "== names and rates against SQL"
check_against_sql "$tmp/bench.db" "$tmp/a.html" 20
for planner in analytic ompl:RRT ompl:KPIECE1 ompl:Fail; do
  grep -qF "<td class=\"planner\">$planner</td>" "$tmp/a.html" || fail "planner $planner missing"
done
for case in smoke/beverage_container smoke/wall_left; do
  grep -qF ">$case</h3>" "$tmp/a.html" || fail "case $case missing"
done
# the fixtures' one approximate solution (KPIECE1, wall_left) counts as unsolved
grep -qF 'data-case="smoke/wall_left" data-planner="ompl:KPIECE1">2/3 (67%)' "$tmp/a.html" \
  || fail "fixture's KPIECE1 solved 2/3 on smoke/wall_left not shown"

echo "== self-contained, SVG renders"
grep -qi '<script' "$tmp/a.html" && fail "report has a script"
grep -Eiq '(src|href)="(https?:)?//' "$tmp/a.html" && fail "report links an external resource"
nsvg=$(grep -c '^<svg ' "$tmp/a.html")
[ "$nsvg" -eq 2 ] || fail "expected 2 SVG plots (one per case), found $nsvg"
if command -v rsvg-convert >/dev/null 2>&1; then
  python3 - "$tmp/a.html" "$tmp" <<'EOF' || fail "extracting the SVGs"
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
for i, svg in enumerate(re.findall(r"<svg .*?</svg>", text, re.S)):
    open("%s/plot%d.svg" % (sys.argv[2], i), "w", encoding="utf-8").write(svg)
EOF
  for f in "$tmp"/plot*.svg; do
    rsvg-convert "$f" -o "${f%.svg}.png" 2>"$tmp/rsvg.err" || fail "rsvg-convert $(basename "$f"): $(cat "$tmp/rsvg.err")"
  done
else
  echo "(rsvg-convert not found: SVGs not rendered)"
fi

echo "== errors"
# expect CODE FILE ARGS...: exit code CODE, exactly one stderr line, no report written
expect() {
  code=$1
  shift
  rm -f "$tmp/out.html"
  python3 "$report" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  got=$?
  [ "$got" -eq "$code" ] || fail "$*: exit $got, expected $code ($(cat "$tmp/stderr"))"
  lines=$(wc -l <"$tmp/stderr")
  [ "$lines" -eq 1 ] || fail "$*: $lines lines on stderr, expected 1"
  grep -q '^bench_report.py: error: ' "$tmp/stderr" || fail "$*: stderr is not 'bench_report.py: error: ...'"
  [ -e "$tmp/out.html" ] && fail "$*: wrote a report"
  return 0
}
# corrupt: the real header, the rest of the file overwritten
python3 - "$tmp/bench.db" "$tmp/corrupt.db" <<'EOF'
import sys
data = bytearray(open(sys.argv[1], "rb").read())
for i in range(100, len(data)):
    data[i] = (i * 7919) % 251
open(sys.argv[2], "wb").write(data)
EOF
expect 65 "$tmp/corrupt.db" -o "$tmp/out.html"
head -c 4096 "$tmp/bench.db" >"$tmp/truncated.db"
expect 65 "$tmp/truncated.db" -o "$tmp/out.html"
echo "not a database" >"$tmp/text.db"
expect 65 "$tmp/text.db" -o "$tmp/out.html"
: >"$tmp/empty.db"
expect 65 "$tmp/empty.db" -o "$tmp/out.html"
python3 -c "import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute('CREATE TABLE t (a)'); c.commit()" "$tmp/other.db"
expect 65 "$tmp/other.db" -o "$tmp/out.html"
expect 66 "$tmp/no-such.db" -o "$tmp/out.html"
expect 66 "$tmp" -o "$tmp/out.html"
expect 64 "$tmp/bench.db"
expect 64 "$tmp/bench.db" -o "$tmp/out.html" --no-such-option
expect 73 "$tmp/bench.db" -o "$tmp/no-such-dir/out.html"

if [ -n "$tippick" ]; then
  echo "== tippick bench data/benchmarks/smoke.yaml"
  if "$tippick" bench "$src/data/benchmarks/smoke.yaml" -o "$tmp/smoke" >"$tmp/bench.out" 2>"$tmp/bench.err"; then
    ls "$tmp"/smoke/*.log >/dev/null 2>&1 || fail "tippick bench wrote no logs"
    if ompl_benchmark_statistics "$tmp"/smoke/*.log -d "$tmp/smoke.db" >"$tmp/load.out" 2>&1; then
      python3 "$report" "$tmp/smoke.db" -o "$tmp/smoke.html" || fail "report of the smoke logs"
      check_against_sql "$tmp/smoke.db" "$tmp/smoke.html" 3
      for case in beverage_container cylinder wall_left; do
        grep -qF ">smoke/$case</h3>" "$tmp/smoke.html" || fail "smoke case $case missing"
        # the analytic planner solves every smoke case, in milliseconds
        cells=$(grep -oF "data-case=\"smoke/$case\" data-planner=\"analytic\">3/3 (100%)" "$tmp/smoke.html" | wc -l)
        [ "$cells" -eq 2 ] || fail "analytic not solved and verified 3/3 on smoke/$case"
      done
      for planner in analytic ompl:RRT ompl:KPIECE1 ompl:EST ompl:PDST ompl:SST; do
        grep -qF "<td class=\"planner\">$planner</td>" "$tmp/smoke.html" || fail "smoke: planner $planner missing"
      done
    else
      cat "$tmp/load.out"
      fail "ompl_benchmark_statistics could not load the smoke logs"
    fi
  else
    fail "tippick bench smoke.yaml: exit $?: $(tail -c 300 "$tmp/bench.err")"
  fi
fi

[ $status -eq 0 ] && echo "bench_report_test: all passed"
exit $status
