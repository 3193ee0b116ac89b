#!/bin/sh
# CLI contract tests (spec/cli.md): exit codes and one-line errors on bad input.
# Usage: cli_test.sh TIPPICK_BINARY SOURCE_DIR
set -u
TIPPICK=$1
SRC=$2
cd "$SRC"
failures=0
tmp=$(mktemp -d)
mounts=""  # small file systems mounted for the output tests, unmounted at the end
trap 'for m in $mounts; do umount "$m"; done; rm -rf "$tmp"' EXIT

# expect CODE KEYWORD -- ARGS...: runs tippick, checks the exit code and, for errors,
# that stderr is one line starting with "tippick: error:" and containing KEYWORD.
expect() {
  code=$1; keyword=$2; shift 3
  timeout 60 "$TIPPICK" "$@" >"$tmp/out" 2>"$tmp/err"
  got=$?
  if [ "$got" != "$code" ]; then
    echo "FAIL: tippick $* -> exit $got, expected $code"; sed 's/^/  stderr: /' "$tmp/err" | head -5
    failures=$((failures + 1)); return
  fi
  if [ "$code" -ge 64 ]; then
    lines=$(wc -l <"$tmp/err")
    if [ "$lines" != 1 ] || ! grep -q '^tippick: error: ' "$tmp/err"; then
      echo "FAIL: tippick $*: stderr is not one 'tippick: error:' line:"; sed 's/^/  /' "$tmp/err" | head -5
      failures=$((failures + 1)); return
    fi
    old_ifs=$IFS; IFS=,
    for word in $keyword; do
      if ! grep -qiF -- "$word" "$tmp/err"; then
        echo "FAIL: tippick $*: error does not mention '$word':"; sed 's/^/  /' "$tmp/err"
        failures=$((failures + 1)); IFS=$old_ifs; return
      fi
    done
    IFS=$old_ifs
  fi
}

expect 0 "" -- --version
expect 0 "" -- --help
expect 0 "" -- inspect --help
expect 64 "" -- frobnicate
expect 64 "" -- inspect
expect 64 "" -- inspect data/objects/beverage_container.yaml --no-such-option
expect 64 "" -- inspect data/objects/beverage_container.yaml --delta
expect 66 "no such file" -- inspect does/not/exist.yaml
expect 66 "" -- inspect /dev/null/x.yaml
expect 66 "directory" -- inspect data
expect 65 "delta" -- inspect data/objects/beverage_container.yaml --delta -0.01
expect 65 "delta" -- inspect data/objects/beverage_container.yaml --delta nan
expect 65 "mu-finger" -- inspect data/objects/beverage_container.yaml --delta 0.06 --mu-finger -1

# Every bundled object inspects, in text and JSON, and the JSON parses.
for object in data/objects/*.yaml; do
  expect 0 "" -- inspect "$object" --delta 0.06
  expect 0 "" -- inspect "$object" --delta 0.06 --json
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert {"name","mass","polygon","hull","com","resting_edges","antipodal_pairs"} <= set(d)' "$tmp/out" \
    || { echo "FAIL: inspect $object --json output is not the documented JSON"; failures=$((failures + 1)); }
done

# plan, verify, render, trajectory on the quick-start object.
BC=data/objects/beverage_container.yaml
expect 0 "" -- plan "$BC" --delta 0.06 -o "$tmp/plan.json" --svg "$tmp/plan.svg"
expect 0 "" -- plan --list-planners
grep -qx analytic "$tmp/out" || { echo "FAIL: --list-planners does not list analytic"; failures=$((failures + 1)); }
expect 64 "delta" -- plan "$BC"
expect 64 "planner" -- plan "$BC" --delta 0.06 --planner nonsense
expect 0 "" -- plan --list-planners
[ "$(grep -c '^ompl:' "$tmp/out")" -ge 4 ] || { echo "FAIL: --list-planners lists fewer than 4 OMPL planners"; failures=$((failures + 1)); }
expect 64 "planner" -- plan "$BC" --delta 0.06 --planner ompl:RRTConnect
expect 64 "time" -- plan "$BC" --delta 0.06 --planner ompl:RRT --time 0
expect 0 "" -- plan "$BC" --delta 0.06 --planner ompl:RRT --seed 5 -o "$tmp/ompl.json"
grep -q '"planner": "ompl:RRT"' "$tmp/ompl.json" || { echo "FAIL: the OMPL plan does not name its planner"; failures=$((failures + 1)); }
expect 0 "" -- verify "$tmp/ompl.json"
# bench: usage and suite errors
printf 'name: bad\nplanners: [ompl:NOPE]\ncases: [{object: x.yaml, delta: 0.06}]\n' > "$tmp/bad_suite.yaml"
expect 65 "unknown planner" -- bench "$tmp/bad_suite.yaml" -o "$tmp/bench"
expect 66 "no such file" -- bench "$tmp/no_suite.yaml" -o "$tmp/bench"
expect 64 "shard" -- bench data/benchmarks/smoke.yaml -o "$tmp/bench" --shard 0/2
expect 64 "" -- bench data/benchmarks/smoke.yaml
expect 65 "delta" -- plan "$BC" --delta -1
expect 65 "mu-ground" -- plan "$BC" --delta 0.06 --mu-ground -0.5
expect 66 "" -- plan no/such/object.yaml --delta 0.06
expect 1 "" -- plan "$BC" --delta 0.2 -o "$tmp/none.json"
grep -q '"status": "infeasible"' "$tmp/none.json" || { echo "FAIL: infeasible plan file lacks its status"; failures=$((failures + 1)); }
expect 0 "" -- verify "$tmp/plan.json"
expect 0 "" -- plan "$BC" --delta 0.06 --scene data/scenes/wall_left.yaml -o "$tmp/wall.json"
grep -q '"direction": "cw"' "$tmp/wall.json" || { echo "FAIL: a wall on the left should make the pick tip clockwise"; failures=$((failures + 1)); }
expect 1 "" -- plan "$BC" --delta 0.06 --scene data/scenes/bin.yaml
printf 'obstacles:\n  - name: inside\n    polygon: [[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]]\n' >"$tmp/overlap.yaml"
expect 65 "overlap.yaml,obstacles,inside,overlaps" -- plan "$BC" --delta 0.06 --scene "$tmp/overlap.yaml"
expect 66 "" -- plan "$BC" --delta 0.06 --scene no/such/scene.yaml
expect 1 "" -- verify "$tmp/none.json"
expect 0 "" -- verify "$tmp/plan.json" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["valid"] is True and d["waypoints"] > 0' "$tmp/out" \
  || { echo "FAIL: verify --json output"; failures=$((failures + 1)); }
printf '{"format": "tippick-plan"' >"$tmp/truncated.json"
expect 65 "truncated.json" -- verify "$tmp/truncated.json"
expect 66 "" -- verify no/such/plan.json
expect 0 "" -- render "$tmp/plan.json" -o "$tmp/story.svg"
expect 0 "" -- render "$tmp/plan.json" -o "$tmp/anim.svg" --animate
python3 -c 'import sys, xml.etree.ElementTree as E; [E.parse(f) for f in sys.argv[1:]]' "$tmp/story.svg" "$tmp/anim.svg" "$tmp/plan.svg" \
  || { echo "FAIL: rendered SVG is not well-formed XML"; failures=$((failures + 1)); }
expect 0 "" -- trajectory "$tmp/plan.json" -o "$tmp/traj.csv"
head -1 "$tmp/traj.csv" | grep -q '^time_s,' || { echo "FAIL: trajectory CSV header"; failures=$((failures + 1)); }
expect 1 "reach" -- trajectory "$tmp/plan.json" --arm data/arms/dd_arm.yaml -o "$tmp/arm.csv"
expect 1 "" -- trajectory "$tmp/none.json" -o "$tmp/none.csv"

# plan --arm: the OMPL planners plan within the arm's reach (trajectory --arm takes
# the plan); the analytic planner says why the arm cannot execute its plan.
CYL=data/objects/cylinder.yaml
expect 0 "" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm data/arms/dd_arm.yaml -o "$tmp/arm_plan.json"
expect 0 "" -- verify "$tmp/arm_plan.json"
expect 0 "" -- trajectory "$tmp/arm_plan.json" --arm data/arms/dd_arm.yaml -o "$tmp/arm_plan.csv"
grep -q "intervals stretched for the arm's joint limits\|the plan's times, none stretched" "$tmp/out" \
  || { echo "FAIL: trajectory --arm does not say what it stretched"; cat "$tmp/out"; failures=$((failures + 1)); }
# The arm's trajectory replays: the fingers follow the arm's samples (docs/simulation.md).
expect 0 "" -- simulate "$tmp/arm_plan.json" --trajectory "$tmp/arm_plan.csv" --noise none
grep -q "along .*arm_plan.csv: 1/1 trials succeeded (100.0 %; open loop;" "$tmp/out" \
  || { echo "FAIL: simulate --trajectory line"; cat "$tmp/out"; failures=$((failures + 1)); }
expect 1 "" -- plan "$CYL" --delta 0.0505 --arm data/arms/dd_arm.yaml
grep -q "not one the arm can execute" "$tmp/out" || { echo "FAIL: analytic plan --arm does not say why"; failures=$((failures + 1)); }
expect 66 "no/such/arm.yaml" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm no/such/arm.yaml
printf 'name: bad\nlink_a: -1\n' > "$tmp/bad_arm.yaml"
expect 65 "link_a" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/bad_arm.yaml"
# Joint torques: the CSV's columns; an arm whose motors are too weak for the plan is
# refused by plan (infeasible, the waypoint, step, motor and figure named) and by
# trajectory (no file written: a slower timing cannot lower a static load).
head -1 "$tmp/arm_plan.csv" | grep -q ',theta2_rad_s,tau1_nm,tau2_nm,plan_time_s,step_index,step_kind$' \
  || { echo "FAIL: trajectory --arm CSV lacks the torque and step columns"; failures=$((failures + 1)); }
expect 0 "" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm data/arms/dd_arm.yaml --json
python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["peak_torque_nm"]; assert len(t) == 2 and 0 < max(t) < 0.5' "$tmp/out" \
  || { echo "FAIL: plan --arm --json lacks peak_torque_nm within the limit"; failures=$((failures + 1)); }
sed 's/torque_limit: 0.5 /torque_limit: 0.02 /' data/arms/dd_arm.yaml >"$tmp/weak_arm.yaml"
expect 1 "" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/weak_arm.yaml" -o "$tmp/weak_plan.json"
grep -q "infeasible: the arm's motors cannot hold the plan: waypoint [0-9]* (step [0-9]*, [a-z]*): M[12] needs [0-9.]* N m, over the arm's 0.02 N m limit" "$tmp/out" \
  || { echo "FAIL: plan --arm does not refuse a plan over the torque limit:"; cat "$tmp/out"; failures=$((failures + 1)); }
grep -q '"status": "infeasible"' "$tmp/weak_plan.json" || { echo "FAIL: the torque-refused plan file is not infeasible"; failures=$((failures + 1)); }
expect 1 "" -- trajectory "$tmp/arm_plan.json" --arm "$tmp/weak_arm.yaml" -o "$tmp/weak.csv"
grep -q "no trajectory: the arm's motors cannot hold the plan: waypoint [0-9]* (step [0-9]*, [a-z]*): M[12] needs .* over the arm's 0.02 N m limit.*a slower timing cannot lower it" "$tmp/out" \
  || { echo "FAIL: trajectory --arm does not refuse a plan over the torque limit:"; cat "$tmp/out"; failures=$((failures + 1)); }
[ "$(wc -l <"$tmp/out")" = 1 ] || { echo "FAIL: the torque refusal is not one line"; failures=$((failures + 1)); }
[ ! -e "$tmp/weak.csv" ] || { echo "FAIL: trajectory over the torque limit wrote its output"; failures=$((failures + 1)); }
sed 's/^modules: .*/modules: {m1: 3, m2: 3}/' data/arms/dd_arm.yaml >"$tmp/same_modules.yaml"
expect 65 "same_modules.yaml,modules.m2,distinct" -- trajectory "$tmp/arm_plan.json" --arm "$tmp/same_modules.yaml" -o "$tmp/m.csv"
sed 's/^serial: .*/serial: {baud: 12.5}/' data/arms/dd_arm.yaml >"$tmp/bad_baud.yaml"
expect 65 "bad_baud.yaml,serial.baud,whole baud rate" -- trajectory "$tmp/arm_plan.json" --arm "$tmp/bad_baud.yaml" -o "$tmp/m.csv"
sed 's/^end_effector: {mass: 0.030/end_effector: {mass: -1/' data/arms/dd_arm.yaml >"$tmp/bad_mass.yaml"
expect 65 "bad_mass.yaml,end_effector.mass,kg" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/bad_mass.yaml"

# simulate: a noise-free replay of a verified plan succeeds, with the JSON contract;
# bad noise specs and options are errors; a suite writes its three reports.
expect 0 "" -- plan "$BC" --delta 0.059 -o "$tmp/sim_plan.json"
expect 0 "" -- simulate "$tmp/sim_plan.json" --noise none --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["trials"] == 1 and d["successes"] == 1 and d["failures"] == [], d' "$tmp/out" \
  || { echo "FAIL: simulate --json output"; failures=$((failures + 1)); }
# --threads: the same JSON on one thread and on two (the aluminium foil carton, seeded
# paper noise: two of these four trials fail, so the failures' order, times and messages
# are compared too).
expect 0 "" -- plan data/objects/aluminum_foil_carton.yaml --delta 0.0455 --surface carpet -o "$tmp/sim_foil.json"
expect 1 "" -- simulate "$tmp/sim_foil.json" --trials 4 --seed 7 --threads 1 --json
cp "$tmp/out" "$tmp/threads1.json"
grep -q '"successes":2,' "$tmp/threads1.json" \
  || { echo "FAIL: the foil carton's seeded trials: expected 2 of 4"; cat "$tmp/threads1.json"; failures=$((failures + 1)); }
expect 1 "" -- simulate "$tmp/sim_foil.json" --trials 4 --seed 7 --threads 2 --json
cmp -s "$tmp/threads1.json" "$tmp/out" \
  || { echo "FAIL: simulate --threads 1 and --threads 2 differ"; diff "$tmp/threads1.json" "$tmp/out"; failures=$((failures + 1)); }
expect 64 "threads" -- simulate "$tmp/sim_plan.json" --threads -1
expect 65 "wind" -- simulate "$tmp/sim_plan.json" --noise wind=3
expect 65 "mass" -- simulate "$tmp/sim_plan.json" --noise mass=1.5
expect 64 "trials" -- simulate "$tmp/sim_plan.json" --trials 0
expect 64 "mount-stiffness" -- simulate "$tmp/sim_plan.json" --mount-stiffness 0
expect 64 "mount-rotation-stiffness" -- simulate "$tmp/sim_plan.json" --mount-rotation-stiffness -1
expect 64 "mount-rotation-stiffness" -- simulate "$tmp/sim_plan.json" --mount-rotation-stiffness 1000
expect 0 "" -- simulate "$tmp/sim_plan.json" --noise none --mount-stiffness 5000 --mount-rotation-stiffness 10
# Open loop by default, guarded on request; every line says which. A trajectory file
# of the plan (its own times: none stretched) replays as the plan does.
expect 0 "" -- simulate "$tmp/sim_plan.json" --noise none
grep -q "(100.0 %; open loop; noise none" "$tmp/out" || { echo "FAIL: simulate does not say open loop"; failures=$((failures + 1)); }
expect 0 "" -- simulate "$tmp/sim_plan.json" --noise none --guarded --json
grep -q '"replay":"guarded"' "$tmp/out" || { echo "FAIL: simulate --guarded --json"; failures=$((failures + 1)); }
expect 0 "" -- trajectory "$tmp/sim_plan.json" -o "$tmp/sim_traj.csv"
grep -q "the plan's times, none stretched" "$tmp/out" || { echo "FAIL: trajectory stretched a plan without limits"; failures=$((failures + 1)); }
expect 0 "" -- simulate "$tmp/sim_plan.json" --trajectory "$tmp/sim_traj.csv" --noise none
expect 66 "no/such/traj.csv" -- simulate "$tmp/sim_plan.json" --trajectory no/such/traj.csv
printf 'time_s,finger1_x_m\n0,0\n' > "$tmp/bad_traj.csv"
expect 65 "bad_traj.csv,plan_time_s" -- simulate "$tmp/sim_plan.json" --trajectory "$tmp/bad_traj.csv"
expect 65 "sim_traj.csv,plan" -- simulate "$tmp/sim_foil.json" --trajectory "$tmp/sim_traj.csv" --noise none
expect 64 "trajectory" -- simulate --suite data/benchmarks/table1.yaml --trajectory "$tmp/sim_traj.csv" -o "$tmp/x"
expect 65 "max-speed" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-speed 0
expect 64 "suite" -- simulate
expect 66 "" -- simulate no/such/plan.json
expect 65 "status" -- simulate "$tmp/none.json"
printf 'name: one\nplanners: [analytic]\ncases: [{object: %s/data/objects/beverage_container.yaml, delta: 0.059, surface: rubber}]\n' "$SRC" > "$tmp/one.yaml"
expect 0 "" -- simulate --suite "$tmp/one.yaml" --noise none -o "$tmp/sim_suite"
for f in one_simulation.csv one_simulation.md one_simulation.svg; do
  [ -s "$tmp/sim_suite/$f" ] || { echo "FAIL: simulate --suite did not write $f"; failures=$((failures + 1)); }
done
python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' "$tmp/sim_suite/one_simulation.svg" \
  || { echo "FAIL: the suite SVG is not well-formed"; failures=$((failures + 1)); }
grep -q '^beverage_container,pick,rubber,,,,,solved,analytic,1,1,100.0,$' "$tmp/sim_suite/one_simulation.csv" \
  || { echo "FAIL: suite CSV row"; cat "$tmp/sim_suite/one_simulation.csv"; failures=$((failures + 1)); }
printf 'name: two\nplanners: [ompl:RRT, analytic]\ncases: [{object: %s/data/objects/beverage_container.yaml, delta: 0.059, surface: rubber}]\n' "$SRC" > "$tmp/two.yaml"
expect 0 "" -- simulate --suite "$tmp/two.yaml" --screen 1 --trials 1 --noise none -o "$tmp/sim_screen"
grep -Eq '^beverage_container,pick,rubber,,,,,solved,(ompl:RRT|analytic),1,' "$tmp/sim_screen/two_simulation.csv" \
  || { echo "FAIL: screened suite CSV row"; cat "$tmp/sim_screen/two_simulation.csv"; failures=$((failures + 1)); }
expect 64 "screen" -- simulate "$tmp/sim_plan.json" --screen 2
# The grip force bound: the container's only lifts need 8.9 N between the fingers.
expect 0 "" -- plan data/objects/beverage_container.yaml --delta 0.059 --surface rubber --max-grip-force 20
expect 1 "" -- plan data/objects/beverage_container.yaml --delta 0.059 --surface rubber --max-grip-force 5
expect 65 "max-grip-force" -- plan data/objects/beverage_container.yaml --delta 0.059 --max-grip-force 0
expect 65 "tip-clearance" -- plan data/objects/beverage_container.yaml --delta 0.059 --tip-clearance -0.001
expect 65 "tip-clearance" -- plan data/objects/beverage_container.yaml --delta 0.059 --tip-clearance nan
expect 65 "lift-height" -- plan data/objects/beverage_container.yaml --delta 0.059 --lift-height 0.001
expect 65 "hold-stiffness" -- plan data/objects/beverage_container.yaml --delta 0.059 --hold-stiffness 0
expect 65 "hold-stiffness" -- plan data/objects/beverage_container.yaml --delta 0.059 --hold-stiffness nan
expect 0 "" -- plan data/objects/beverage_container.yaml --delta 0.059 --surface rubber --hold-stiffness inf -o "$tmp/rigid_hold.json"
expect 0 "" -- plan data/objects/milk_carton.yaml --delta 0.0705 --surface rubber --tip-clearance 0 -o "$tmp/milk_touching.json"
expect 0 "" -- plan data/objects/milk_carton.yaml --delta 0.0705 --surface rubber -o "$tmp/milk_standoff.json"
# The standoff plan lists one finger at most tip waypoints, the touching plan both at every one.
[ "$(grep -c '"finger2"' "$tmp/milk_touching.json")" -gt "$(grep -c '"finger2"' "$tmp/milk_standoff.json")" ] ||
  { echo "FAIL: --tip-clearance 0 should keep finger 2 on the carton while it tips"; failures=$((failures + 1)); }
# Squeeze-free plans only, unless the paper's model is allowed: the ABS cone has none.
expect 1 "" -- plan data/objects/abs_cone.yaml --delta 0.0345 --surface carpet
grep -q 'infeasible: .*--allow-squeeze also tries the paper' "$tmp/out" \
  || { echo "FAIL: the cone's refusal does not point at --allow-squeeze"; cat "$tmp/out"; failures=$((failures + 1)); }
expect 1 "" -- plan data/objects/beverage_container.yaml --delta 0.2
! grep -q 'allow-squeeze' "$tmp/out" \
  || { echo "FAIL: no antipodal pair, yet the refusal points at --allow-squeeze"; cat "$tmp/out"; failures=$((failures + 1)); }
expect 0 "" -- plan data/objects/abs_cone.yaml --delta 0.0345 --surface carpet --allow-squeeze
grep -q "solved, .*NOTE: relies on the fingers squeezing (the paper's model)" "$tmp/out" \
  || { echo "FAIL: the cone's squeezing plan is not marked"; cat "$tmp/out"; failures=$((failures + 1)); }
expect 64 "allow-squeeze" -- simulate "$tmp/sim_plan.json" --allow-squeeze
expect 64 "max-grip-force" -- simulate "$tmp/sim_plan.json" --max-grip-force 5
expect 0 "" -- simulate --suite "$tmp/one.yaml" --noise none --max-grip-force 5 -o "$tmp/sim_grip"
grep -q 'not in the simulation.s rates: 1 picking and 0 placing cases' "$tmp/sim_grip/one_simulation.md" \
  || { echo "FAIL: the suite report does not count the case without a plan"; failures=$((failures + 1)); }

# Outputs (spec/cli.md, "Outputs"): written atomically, never over an input; a
# write error on stdout is exit 74; SIGINT and SIGTERM end a command cleanly.
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# no_leftovers DIR WHAT: DIR holds no temporary file of tippick's.
no_leftovers() {
  left=$(find "$1" -name '.*.tmp' 2>/dev/null)
  [ -z "$left" ] || fail "$2 left temporary files: $left"
}
# expect_stdout_error ARGS...: tippick ARGS with stdout on a full device: exit 74 and
# one 'tippick: error: stdout' line.
expect_stdout_error() {
  "$TIPPICK" "$@" >/dev/full 2>"$tmp/err"
  got=$?
  if [ "$got" != 74 ] || [ "$(wc -l <"$tmp/err")" != 1 ] || ! grep -q '^tippick: error: stdout: write error' "$tmp/err"; then
    fail "tippick $* >/dev/full -> exit $got, expected 74 and one stdout error line"; sed 's/^/  stderr: /' "$tmp/err" | head -3
  fi
}
if [ -w /dev/full ]; then
  expect_stdout_error inspect "$BC" --delta 0.06
  expect_stdout_error --help
  expect_stdout_error plan "$BC" --delta 0.06 --json -o "$tmp/full_stdout.json"
  expect 0 "" -- verify "$tmp/full_stdout.json"  # the plan file is written whole all the same
  expect_stdout_error plan "$BC" --delta 0.2
else
  echo "SKIP: no writable /dev/full: the stdout write error checks"
fi
# An output into a missing folder: exit 66 naming it, nothing created.
expect 66 "$tmp/missing/plan.json,no such file" -- plan "$BC" --delta 0.06 -o "$tmp/missing/plan.json"
expect 66 "missing/story.svg" -- render "$tmp/plan.json" -o "$tmp/missing/story.svg"
expect 66 "missing/t.csv" -- trajectory "$tmp/plan.json" -o "$tmp/missing/t.csv"
printf 'name: quick\ntime: 0.1\nruns: 1\nplanners: [analytic]\ncases: [{object: %s/data/objects/beverage_container.yaml, delta: 0.059, surface: rubber}]\n' "$SRC" > "$tmp/quick.yaml"
expect 66 "missing/logs,no such file" -- bench "$tmp/quick.yaml" -o "$tmp/missing/logs"
expect 66 "missing/reports,no such file" -- simulate --suite "$tmp/one.yaml" --noise none -o "$tmp/missing/reports"
[ ! -e "$tmp/missing" ] || fail "outputs into a missing folder created something"
# An output that is an input, or another output, is refused before any work; the
# input is untouched.
cp "$BC" "$tmp/object.yaml"
cp "$tmp/plan.json" "$tmp/plan_copy.json"
sum_object=$(cksum <"$tmp/object.yaml")
sum_plan=$(cksum <"$tmp/plan_copy.json")
expect 64 "object.yaml,input OBJECT" -- plan "$tmp/object.yaml" --delta 0.06 -o "$tmp/object.yaml"
expect 64 "object.yaml,input OBJECT" -- plan "$tmp/object.yaml" --delta 0.06 --svg "$tmp/../$(basename "$tmp")/object.yaml"
cp data/scenes/wall_left.yaml "$tmp/scene.yaml"
sum_scene=$(cksum <"$tmp/scene.yaml")
expect 64 "input --scene" -- plan "$BC" --delta 0.06 --scene "$tmp/scene.yaml" -o "$tmp/scene.yaml"
[ "$(cksum <"$tmp/scene.yaml")" = "$sum_scene" ] || fail "plan -o SCENE changed the scene file"
expect 64 "one file" -- plan "$BC" --delta 0.06 -o "$tmp/both.out" --svg "$tmp/./both.out"
[ ! -e "$tmp/both.out" ] || fail "plan -o X --svg X wrote X"
expect 64 "plan_copy.json,input PLAN" -- render "$tmp/plan_copy.json" -o "$tmp/plan_copy.json"
ln -s "$tmp/plan_copy.json" "$tmp/plan_link.json"
expect 64 "input PLAN" -- trajectory "$tmp/plan_copy.json" -o "$tmp/plan_link.json"
[ "$(cksum <"$tmp/object.yaml")" = "$sum_object" ] || fail "plan -o OBJECT changed the object file"
[ "$(cksum <"$tmp/plan_copy.json")" = "$sum_plan" ] || fail "render/trajectory -o PLAN changed the plan file"
printf 'name: self\nplanners: [analytic]\ncases: [{object: %s/data/objects/beverage_container.yaml, delta: 0.059, surface: rubber}]\n' "$SRC" > "$tmp/self.yaml"
mkdir -p "$tmp/selfdir" && cp "$tmp/self.yaml" "$tmp/selfdir/beverage_container.log"
sum_suite=$(cksum <"$tmp/selfdir/beverage_container.log")
expect 64 "input SUITE" -- bench "$tmp/selfdir/beverage_container.log" -o "$tmp/selfdir"
[ "$(cksum <"$tmp/selfdir/beverage_container.log")" = "$sum_suite" ] || fail "bench -o over its suite changed it"
no_leftovers "$tmp" "the refused outputs"

# A read-only folder and a full disk, on small file systems of their own (root only).
mkdir "$tmp/ro" "$tmp/full"
if mount -t tmpfs -o ro,size=64k tmpfs "$tmp/ro" 2>/dev/null; then
  mounts="$mounts $tmp/ro"
  expect 66 "ro/plan.json,read-only" -- plan "$BC" --delta 0.06 -o "$tmp/ro/plan.json"
  expect 66 "ro/bench,read-only" -- bench "$tmp/quick.yaml" -o "$tmp/ro/bench"
  expect 66 "ro/sim,read-only" -- simulate --suite "$tmp/one.yaml" --noise none -o "$tmp/ro/sim"
  [ -z "$(ls -A "$tmp/ro")" ] || fail "outputs into a read-only folder left files"
else
  echo "SKIP: cannot mount a read-only tmpfs (not root?): the read-only folder check"
fi
if mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  mounts="$mounts $tmp/full"
  mkdir "$tmp/full/bench" "$tmp/full/sim"
  printf 'old trajectory\n' >"$tmp/full/traj.csv"
  cp "$tmp/full/traj.csv" "$tmp/old_traj.csv"
  dd if=/dev/zero of="$tmp/full/filler" bs=1k 2>/dev/null  # until the disk is full
  expect 66 "full/traj.csv,no space left" -- trajectory "$tmp/plan.json" -o "$tmp/full/traj.csv"
  cmp -s "$tmp/full/traj.csv" "$tmp/old_traj.csv" || fail "a failed trajectory -o changed the old file"
  expect 66 "full/none.json,no space left" -- plan "$BC" --delta 0.2 -o "$tmp/full/none.json"
  [ ! -e "$tmp/full/none.json" ] || fail "plan -o on a full disk left a file"
  expect 66 "beverage_container.log,no space left" -- bench "$tmp/quick.yaml" -o "$tmp/full/bench"
  [ -z "$(ls -A "$tmp/full/bench")" ] || fail "bench on a full disk left files: $(ls -A "$tmp/full/bench")"
  # (its progress lines come first on stderr; the error is the last line)
  "$TIPPICK" simulate --suite "$tmp/one.yaml" --noise none -o "$tmp/full/sim" >/dev/null 2>"$tmp/err"
  got=$?
  [ "$got" = 66 ] && tail -n 1 "$tmp/err" | grep -q '^tippick: error: .*one_simulation\..*: cannot write: No space left on device$' \
    || { fail "simulate --suite -o on a full disk -> exit $got, expected 66 and the error last"; tail -n 2 "$tmp/err"; }
  [ -z "$(ls -A "$tmp/full/sim")" ] || fail "simulate --suite on a full disk left files: $(ls -A "$tmp/full/sim")"
  no_leftovers "$tmp/full" "writes to a full disk"
  rm -f "$tmp/full/filler"
  expect 0 "" -- bench "$tmp/quick.yaml" -o "$tmp/full/bench"
  [ -s "$tmp/full/bench/beverage_container.log" ] || fail "bench wrote no log once the disk had room"
else
  echo "SKIP: cannot mount a 64 KiB tmpfs (not root?): the full-disk checks"
fi

# SIGINT and SIGTERM: exit 130 and 143, one line on stderr, no temporary or partial file.
# expect_signal SIG CODE READY ARGS...: runs tippick ARGS, waits until the path READY
# exists (the output folder, made once every input is checked and the work begins),
# then sends SIG. A command that ends before that is a visible SKIP, never a pass.
# (timeout runs it: a shell's background job would have SIGINT ignored; timeout
# passes the signal it gets on to the command, and --preserve-status its exit.)
running() { state=$(ps -o stat= -p "$1" 2>/dev/null); [ -n "$state" ] && [ "${state#Z}" = "$state" ]; }
expect_signal() {
  sig=$1; code=$2; ready=$3; shift 3
  timeout --preserve-status -s KILL 600 "$TIPPICK" "$@" >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  waited=0
  while [ ! -e "$ready" ] && running "$pid" && [ "$waited" -lt 600 ]; do
    sleep 0.1; waited=$((waited + 1))
  done
  if ! running "$pid" || ! kill -s "$sig" "$pid" 2>/dev/null; then
    wait "$pid"
    echo "SKIP: tippick $* ended (exit $?) before SIG$sig could be sent: the signal check did not run"
    return
  fi
  wait "$pid"
  got=$?
  if [ "$got" != "$code" ] || ! grep -q "^tippick: interrupted (SIG$sig)$" "$tmp/err"; then
    fail "tippick $* sent SIG$sig -> exit $got, expected $code and 'tippick: interrupted (SIG$sig)'"
    sed 's/^/  stderr: /' "$tmp/err" | tail -3
  fi
}
# (A trajectory is not interrupted here: with --rate capped at 1e4 Hz a bundled plan's
# CSV is written in well under the 2 s the signal waits; that an interrupted or failed
# trajectory -o keeps the old file is checked on the full disk above.)
# A bench whose searches cannot succeed (a wall on each side) runs its full time per run.
printf 'name: slow\ntime: 5\nruns: 20\nplanners: [ompl:RRT]\ncases: [{object: %s/data/objects/beverage_container.yaml, delta: 0.06, scene: %s/data/scenes/bin.yaml}]\n' "$SRC" "$SRC" > "$tmp/slow.yaml"
for sig in INT TERM; do
  expect_signal "$sig" "$([ $sig = INT ] && echo 130 || echo 143)" "$tmp/bench_$sig" bench "$tmp/slow.yaml" -o "$tmp/bench_$sig"
  [ -z "$(ls -A "$tmp/bench_$sig")" ] || fail "an interrupted bench left files: $(ls -A "$tmp/bench_$sig")"
done
expect_signal INT 130 "$tmp/sim_int" simulate --suite "$tmp/one.yaml" --trials 100000 --threads 2 -o "$tmp/sim_int"
[ -z "$(ls -A "$tmp/sim_int")" ] || fail "an interrupted simulate --suite left files: $(ls -A "$tmp/sim_int")"
# Limits (docs/spec/cli.md, "Limits"): flags out of range are refused before any work,
# naming the flag; the bounds themselves are accepted.
expect 64 "--time,1e+06" -- plan "$BC" --delta 0.06 --planner ompl:RRT --time 9.3e9
expect 64 "--time" -- plan "$BC" --delta 0.06 --planner ompl:RRT --time 1000001
expect 0 "" -- plan "$BC" --delta 0.06 --planner ompl:RRT --time 1e6
expect 64 "--scene,file name" -- plan "$BC" --delta 0.06 --scene ''
expect 64 "--arm,file name" -- plan "$BC" --delta 0.06 --planner ompl:RRT --arm ''
expect 64 "--arm,file name" -- trajectory "$tmp/plan.json" --arm '' -o "$tmp/empty_arm.csv"
[ ! -e "$tmp/empty_arm.csv" ] || { echo "FAIL: trajectory --arm '' wrote its output"; failures=$((failures + 1)); }
expect 65 "--rest-edge,-2" -- plan "$BC" --delta 0.06 --rest-edge -2
expect 65 "--rest-edge,edge 9,stable" -- plan "$BC" --delta 0.06 --rest-edge 9
expect 64 "--shard,1000000,1/99999999999" -- bench data/benchmarks/smoke.yaml -o "$tmp/bench_shard" --shard 1/99999999999
expect 64 "--shard" -- bench data/benchmarks/smoke.yaml -o "$tmp/bench_shard" --shard 1/2x
expect 64 "--shard" -- bench data/benchmarks/smoke.yaml -o "$tmp/bench_shard" --shard -1/2
[ ! -e "$tmp/bench_shard" ] || { echo "FAIL: a bad --shard created the output folder"; failures=$((failures + 1)); }
printf 'name: quick\nruns: 1\nplanners: [analytic]\ncases: [{object: %s/data/objects/cylinder.yaml, delta: 0.0505, surface: rubber}]\n' "$SRC" >"$tmp/quick.yaml"
# Shard 1000000 of 1000000 holds no case of a one-case suite: it runs nothing.
expect 0 "" -- bench "$tmp/quick.yaml" -o "$tmp/bench_last_shard" --shard 1000000/1000000
[ ! -s "$tmp/out" ] && [ -z "$(ls "$tmp/bench_last_shard")" ] \
  || { echo "FAIL: shard 1000000/1000000 of one case ran something"; failures=$((failures + 1)); }
expect 64 "--trials,1000000" -- simulate "$tmp/sim_plan.json" --trials 1000000000
expect 64 "--trials,1000000" -- simulate "$tmp/sim_plan.json" --trials 1000001
printf 'name: twice\nplanners: [analytic]\ncases: [{object: %s/data/objects/cylinder.yaml, delta: 0.0505}, {name: again, object: %s/data/objects/cylinder.yaml, delta: 0.0505}]\n' "$SRC" "$SRC" >"$tmp/twice.yaml"
expect 64 "--trials,2 cases,1000000" -- simulate --suite "$tmp/twice.yaml" --trials 600000 -o "$tmp/sim_twice"
[ ! -e "$tmp/sim_twice" ] || { echo "FAIL: simulate --suite planned before refusing its trials"; failures=$((failures + 1)); }
expect 64 "--screen,1000000" -- simulate --suite "$tmp/twice.yaml" --screen 1000001 -o "$tmp/sim_twice"
expect 65 "--noise,com,0.05 m" -- simulate "$tmp/sim_plan.json" --noise com=1e300
expect 65 "--noise,finger,0.05 m" -- simulate "$tmp/sim_plan.json" --noise paper,finger=0.051
expect 0 "" -- simulate "$tmp/sim_plan.json" --noise com=0,finger=0.0 --trials 1
expect 64 "--threads,256" -- simulate "$tmp/sim_plan.json" --threads 257 --noise none
expect 0 "" -- simulate "$tmp/sim_plan.json" --threads 256 --noise none
expect 65 "--rate,10000" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --rate 1e9
expect 65 "--rate" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --rate 0.5
expect 0 "" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --rate 10000
expect 65 "--max-speed,0.0001" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-speed 1e-300
expect 65 "--max-accel,0.0001" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-accel 1e-300
expect 65 "--max-angular-speed,0.001" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-angular-speed 1e-300
expect 65 "--max-angular-accel,0.001" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-angular-accel -1
expect 0 "" -- trajectory "$tmp/sim_plan.json" -o "$tmp/t.csv" --max-speed 0.001 --rate 1

# Scene, arm, suite and surface files: every error names the file and the field.
printf 'start_x: 1e16\n' >"$tmp/far_start.yaml"
expect 65 "far_start.yaml,start_x,10 m" -- plan "$BC" --delta 0.06 --planner ompl:RRT --scene "$tmp/far_start.yaml"
printf 'obstacles:\n  - name: far\n    polygon: [[0.1, 0], [0.2, 0], [0.2, 1e16]]\n' >"$tmp/far_vertex.yaml"
expect 65 "far_vertex.yaml,obstacles[0].polygon[2][1],10 m" -- plan "$BC" --delta 0.06 --scene "$tmp/far_vertex.yaml"
# circle_scene N: a scene of one round obstacle of N vertices, 0.3 m right of the object.
circle_scene() {
  python3 -c 'import math,sys; n=int(sys.argv[1]); print("obstacles:\n  - name: round\n    polygon: [%s]" % ", ".join("[%.6f, %.6f]" % (0.3 + 0.05 * math.cos(2 * math.pi * k / n), 0.05 + 0.05 * math.sin(2 * math.pi * k / n)) for k in range(n)))' "$1"
}
circle_scene 2001 >"$tmp/many_vertices.yaml"
expect 65 "many_vertices.yaml,obstacles[0].polygon,2001 vertices,2000" -- plan "$BC" --delta 0.06 --scene "$tmp/many_vertices.yaml"
circle_scene 2000 >"$tmp/cap_vertices.yaml"
expect 0 "" -- plan "$BC" --delta 0.06 --scene "$tmp/cap_vertices.yaml"
printf 'start_x: 0\nstart_x: 0.05\n' >"$tmp/dup_scene.yaml"
expect 65 "dup_scene.yaml,line 2,start_x,duplicate key" -- plan "$BC" --delta 0.06 --scene "$tmp/dup_scene.yaml"
printf 'obstacles:\n  - name: "wall \377"\n    polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1]]\n' >"$tmp/bytes_scene.yaml"
expect 65 "bytes_scene.yaml,obstacles[0].name,UTF-8" -- plan "$BC" --delta 0.06 --scene "$tmp/bytes_scene.yaml"
printf 'obstacles:\n  - name: "wall\\tleft"\n    polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1]]\n' >"$tmp/tab_scene.yaml"
expect 65 "tab_scene.yaml,obstacles[0].name,control" -- plan "$BC" --delta 0.06 --scene "$tmp/tab_scene.yaml"
mkfifo "$tmp/fifo.yaml"
expect 66 "fifo.yaml,not a regular file,FIFO" -- plan "$BC" --delta 0.06 --scene "$tmp/fifo.yaml"
expect 66 "fifo.yaml,not a regular file" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/fifo.yaml"
expect 66 "/dev/zero,not a regular file,device" -- plan "$BC" --delta 0.06 --scene /dev/zero
expect 66 "data/scenes,not a regular file,directory" -- plan "$BC" --delta 0.06 --scene data/scenes
expect 66 "/dev/zero,not a regular file" -- inspect /dev/zero
expect 66 "/dev/zero,not a regular file" -- bench /dev/zero -o "$tmp/bench_dev"
expect 66 "fifo.yaml,not a regular file" -- simulate "$tmp/sim_plan.json" --trajectory "$tmp/fifo.yaml"
sed 's/^link_a: .*/link_a: 0.05\nlink_a: 0.06/' data/arms/dd_arm.yaml >"$tmp/dup_arm.yaml"
expect 65 "dup_arm.yaml,link_a,duplicate key" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/dup_arm.yaml"
sed 's/^link_a: .*/link_a: 1e300/' data/arms/dd_arm.yaml >"$tmp/long_arm.yaml"
expect 65 "long_arm.yaml,link_a,10 m" -- plan "$CYL" --delta 0.0505 --planner ompl:RRT --arm "$tmp/long_arm.yaml"
sed 's/theta1: {min: 0.0, max: 3.141592653589793, max_speed: 1.0/theta1: {min: 0.0, max: 3.141592653589793, max_speed: 1e-300/' data/arms/dd_arm.yaml >"$tmp/slow_arm.yaml"
expect 65 "slow_arm.yaml,joints.theta1.max_speed,0.001" -- trajectory "$tmp/arm_plan.json" --arm "$tmp/slow_arm.yaml" -o "$tmp/slow.csv"
sed 's/theta2: {min: -3.141592653589793/theta2: {min: -1e300/' data/arms/dd_arm.yaml >"$tmp/wide_arm.yaml"
expect 65 "wide_arm.yaml,joints.theta2.min,rad" -- trajectory "$tmp/arm_plan.json" --arm "$tmp/wide_arm.yaml" -o "$tmp/wide.csv"
printf 'name: s\nname: t\nplanners: [analytic]\ncases: [{object: x.yaml, delta: 0.06}]\n' >"$tmp/dup_suite.yaml"
expect 65 "dup_suite.yaml,line 2,name,duplicate key" -- bench "$tmp/dup_suite.yaml" -o "$tmp/bench_dup"
sed 's/^runs: 1$/time: 1e10/' "$tmp/quick.yaml" >"$tmp/slow_suite.yaml"
expect 65 "slow_suite.yaml,time,1000000" -- bench "$tmp/slow_suite.yaml" -o "$tmp/bench_slow"
mkdir -p "$tmp/surfaces_dup"
printf 'surfaces:\n  rubber: {mu: 0.9}\n  rubber: {mu: 0.1}\n' >"$tmp/surfaces_dup/surfaces.yaml"
export TIPPICK_DATA_DIR="$tmp/surfaces_dup"
expect 65 "surfaces.yaml,surfaces.rubber,duplicate key" -- inspect "$BC" --delta 0.06
unset TIPPICK_DATA_DIR

# A suite is checked whole, every case's files too, before its first case runs: a bad
# last case fails at once, naming the suite, the case and the file; nothing is written.
{ printf 'name: late\nruns: 1\nplanners: [analytic]\ncases:\n'
  printf '  - {object: %s/data/objects/cylinder.yaml, delta: 0.0505, surface: rubber}\n' "$SRC"
  printf '  - {name: last_one, object: no_such_object.yaml, delta: 0.05}\n'; } >"$tmp/late.yaml"
expect 66 "late.yaml,cases[1],last_one,no_such_object.yaml,no such file" -- bench "$tmp/late.yaml" -o "$tmp/bench_late"
[ ! -s "$tmp/out" ] && [ ! -e "$tmp/bench_late" ] \
  || { echo "FAIL: bench ran or wrote something before finding the bad last case"; failures=$((failures + 1)); }
expect 66 "late.yaml,cases[1],last_one,no_such_object.yaml" -- simulate --suite "$tmp/late.yaml" --noise none -o "$tmp/sim_late"
[ ! -s "$tmp/out" ] && [ ! -e "$tmp/sim_late" ] \
  || { echo "FAIL: simulate --suite ran or wrote something before finding the bad last case"; failures=$((failures + 1)); }
sed 's/{name: last_one, object: no_such_object.yaml, delta: 0.05}/{name: icy, object: ..\/..\/cylinder.yaml, delta: 0.05, surface: ice_rink}/' "$tmp/late.yaml" | sed "s|\.\./\.\./cylinder.yaml|$SRC/data/objects/cylinder.yaml|" >"$tmp/icy.yaml"
expect 65 "icy.yaml,cases[1],icy,surface,ice_rink" -- bench "$tmp/icy.yaml" -o "$tmp/bench_icy"
[ ! -e "$tmp/bench_icy" ] || { echo "FAIL: bench wrote before finding the unknown surface"; failures=$((failures + 1)); }
sed 's/surface: ice_rink/rest_edge: 9999/' "$tmp/icy.yaml" >"$tmp/edge.yaml"
expect 65 "edge.yaml,cases[1],icy,rest_edge,9999" -- simulate --suite "$tmp/edge.yaml" --noise none -o "$tmp/sim_edge"
sed "s|rest_edge: 9999|scene: $tmp/overlap.yaml|" "$tmp/edge.yaml" >"$tmp/blocked.yaml"
expect 65 "blocked.yaml,cases[1],icy,overlap.yaml,obstacles,overlaps" -- bench "$tmp/blocked.yaml" -o "$tmp/bench_blocked"
[ ! -e "$tmp/bench_blocked" ] || { echo "FAIL: bench wrote before finding the blocked start"; failures=$((failures + 1)); }

# trajectory --cell: the tool's poses in a robot's base frame (docs/cell-format.md), for
# a bundled plan: one row per sample of the end-effector CSV, the same times, unit
# quaternions; --cell with --arm, an empty or missing cell, -o over the cell are refused.
CELL_PLAN=tests/data/plans/beverage_container_masking_tape_pick_lift.json
SAWYER=data/cells/sawyer_table.yaml
expect 0 "" -- trajectory "$CELL_PLAN" -o "$tmp/cell_ee.csv"
expect 0 "" -- trajectory "$CELL_PLAN" --cell "$SAWYER" -o "$tmp/cell.csv"
grep -q "samples over 11.220 s at 100.0 Hz, tool poses in the base frame of cell sawyer_table; the plan's times, none stretched" "$tmp/out" \
  || fail "trajectory --cell summary line: $(cat "$tmp/out")"
python3 - "$tmp/cell.csv" "$tmp/cell_ee.csv" <<'PY' || fail "trajectory --cell CSV"
import csv, math, sys
tool = list(csv.DictReader(open(sys.argv[1])))
ee = list(csv.DictReader(open(sys.argv[2])))
assert list(tool[0]) == ["time_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "plan_time_s"], list(tool[0])
assert len(tool) == len(ee) == 1123, (len(tool), len(ee))
for t, e in zip(tool, ee):
    assert t["time_s"] == e["time_s"] and t["plan_time_s"] == e["plan_time_s"]
    q = [float(t[k]) for k in ("qw", "qx", "qy", "qz")]
    assert abs(math.sqrt(sum(c * c for c in q)) - 1) < 2e-9, q
    # The plane is 0.65 m in front of the base; the tool centre point, the fingers'
    # midpoint, is on it: the plan's x is the base's -y, its y the base's z - (-0.12).
    mid_x = (float(e["finger1_x_m"]) + float(e["finger2_x_m"])) / 2
    mid_y = (float(e["finger1_y_m"]) + float(e["finger2_y_m"])) / 2
    assert abs(float(t["x_m"]) - 0.65) < 1e-9 and abs(float(t["y_m"]) + mid_x) < 2e-9 and abs(float(t["z_m"]) + 0.12 - mid_y) < 2e-9, (t, e)
assert float(tool[0]["qw"]) >= 0
PY
expect 64 "--arm,--cell" -- trajectory "$CELL_PLAN" --cell "$SAWYER" --arm data/arms/dd_arm.yaml -o "$tmp/cell_arm.csv"
expect 64 "--cell,file name" -- trajectory "$CELL_PLAN" --cell '' -o "$tmp/cell_empty.csv"
expect 66 "no/such/cell.yaml,no such file" -- trajectory "$CELL_PLAN" --cell no/such/cell.yaml -o "$tmp/cell_missing.csv"
[ ! -e "$tmp/cell_arm.csv" ] && [ ! -e "$tmp/cell_empty.csv" ] && [ ! -e "$tmp/cell_missing.csv" ] \
  || fail "a refused trajectory --cell wrote its output"
cp "$SAWYER" "$tmp/cell_copy.yaml"
expect 64 "cell_copy.yaml,input --cell" -- trajectory "$CELL_PLAN" --cell "$tmp/cell_copy.yaml" -o "$tmp/cell_copy.yaml"
cmp -s "$SAWYER" "$tmp/cell_copy.yaml" || fail "trajectory -o CELL changed the cell file"
expect 65 "cell.csv,finger1_x_m" -- simulate "$CELL_PLAN" --trajectory "$tmp/cell.csv" --noise none

# Bad inputs: tests/cli/bad_inputs.txt lists FILE CODE KEYWORD per line.
while read -r file code keyword; do
  # keywords may contain spaces: everything after the exit code

  case "$file" in
    ''|'#'*) continue ;;
    */cell_*)
      expect "$code" "$keyword" -- trajectory "$CELL_PLAN" --cell "$file" -o "$tmp/bad_cell.csv"
      [ ! -e "$tmp/bad_cell.csv" ] || fail "trajectory --cell $file wrote its output"
      ;;
    *) expect "$code" "$keyword" -- inspect "$file" --delta 0.06 ;;
  esac
done < tests/cli/bad_inputs.txt

if [ "$failures" -gt 0 ]; then echo "$failures CLI check(s) failed"; exit 1; fi
echo "all CLI checks passed"
