#!/usr/bin/env python3
"""The OMPL planners on held-out objects and walled scenes, judged from outside.

For each held-out object (tests/data/objects/*.yaml) at the smallest finger distance
(10..150 mm, 0.5 mm steps) at which the analytic planner solves it without relying on
the fingers squeezing, three scenes: the bare table, a wall close on the left and a
wall close on the right (10 mm thick, 300 mm high, GAP beyond the object's extent at
its start pose, computed here from `tippick inspect --json`). Every OMPL planner
(`tippick plan --list-planners`) plans each with --seed 1; every solved plan must pass
`tippick verify` and the independent checker check_plan.py, and stay clear of the
wall (checked here: no finger inside it). Each case must be solved by at least
MIN_PLANNERS planners. One plan per planner is made twice and must be byte-identical
apart from planning_time_s.

Usage: ompl_plans_test.py TIPPICK_BINARY SOURCE_DIR
Prints one line per case; exit 0 when everything holds.
"""

import glob
import json
import math
import os
import subprocess
import sys
import tempfile

MIN_PLANNERS = 4
TIME_LIMIT = "15"   # s; the searches stop at their first plan, so this only bounds failures
GAP = 0.03          # m between the object at its start and a wall
DELTAS = ["%.4f" % (0.010 + i * 0.0005) for i in range(281)]


def run(args, timeout=300):
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def start_extent(tippick, obj):
    """x range of the object at the planners' default start: resting on its own bottom
    (the stable edge running most nearly along +x), CoM at x = 0."""
    code, out, err = run([tippick, "inspect", obj, "--json"])
    if code != 0:
        raise RuntimeError("inspect %s: %s" % (obj, err.strip()))
    info = json.loads(out)
    poly, com, n = info["polygon"], info["com"], len(info["polygon"])
    hull = info["hull"]
    best, best_cos = None, -2.0
    for i in info["resting_edges"]:
        # resting edge i runs from polygon vertex i to the next hull vertex
        a = poly[i]
        k = hull.index(a) if a in hull else None
        if k is None:
            continue
        b = hull[(k + 1) % len(hull)]
        d = (b[0] - a[0], b[1] - a[1])
        c = d[0] / math.hypot(*d)
        if c > best_cos + 1e-12:
            best, best_cos = (a, b), c
    (a, b) = best
    theta = -math.atan2(b[1] - a[1], b[0] - a[0])
    ct, st = math.cos(theta), math.sin(theta)
    xs = [ct * (p[0] - com[0]) - st * (p[1] - com[1]) for p in poly]
    return min(xs), max(xs)


def smallest_delta(tippick, obj, tmp):
    for d in DELTAS:
        code, out, _ = run([tippick, "plan", obj, "--delta", d, "-o", os.path.join(tmp, "a.json")])
        if code == 0 and "squeezing" not in out:
            return d
    return None


def wall_scene(path, x0, x1):
    with open(path, "w") as f:
        f.write("start_x: 0.0\nobstacles:\n  - name: wall\n")
        f.write("    polygon: [[%.6f, 0], [%.6f, 0], [%.6f, 0.3], [%.6f, 0.3]]\n" % (x0, x1, x1, x0))


def untimed(path):
    with open(path) as f:
        plan = json.load(f)
    plan.pop("planning_time_s", None)
    return json.dumps(plan, sort_keys=True)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 64
    tippick, src = sys.argv[1], sys.argv[2]
    checker = os.path.join(src, "tests", "tools", "check_plan.py")
    code, out, _ = run([tippick, "plan", "--list-planners"])
    planners = [p for p in out.split() if p.startswith("ompl:")]
    if len(planners) < MIN_PLANNERS:
        print("FAIL: only %d OMPL planners listed: %s" % (len(planners), planners))
        return 1
    failures = []
    twice_done = set()
    with tempfile.TemporaryDirectory() as tmp:
        for obj in sorted(glob.glob(os.path.join(src, "tests", "data", "objects", "*.yaml"))):
            name = os.path.splitext(os.path.basename(obj))[0]
            delta = smallest_delta(tippick, obj, tmp)
            if delta is None:
                print("%-24s no squeeze-free analytic plan at any delta: skipped" % name)
                continue
            lo, hi = start_extent(tippick, obj)
            scenes = {"bare": None}
            for side, (x0, x1) in {"wall_left": (lo - GAP - 0.01, lo - GAP),
                                   "wall_right": (hi + GAP, hi + GAP + 0.01)}.items():
                path = os.path.join(tmp, "%s_%s.yaml" % (name, side))
                wall_scene(path, x0, x1)
                scenes[side] = (path, x0, x1)
            for scene, wall in scenes.items():
                solved = []
                cells = []
                for planner in planners:
                    plan_path = os.path.join(tmp, "p.json")
                    args = [tippick, "plan", obj, "--delta", delta, "--planner", planner, "--seed", "1",
                            "--time", TIME_LIMIT, "-o", plan_path, "--json"]
                    if wall:
                        args += ["--scene", wall[0]]
                    code, out, err = run(args)
                    if code not in (0, 1):
                        failures.append("%s %s %s: exit %d: %s" % (name, scene, planner, code, err.strip()))
                        cells.append("%s ERR" % planner[5:])
                        continue
                    summary = json.loads(out.strip().splitlines()[-1])
                    if summary["status"] != "solved":
                        cells.append("%s %s" % (planner[5:], summary["status"]))
                        continue
                    vcode, _, verr = run([tippick, "verify", plan_path])
                    ccode, cout, cerr = run([sys.executable, checker, plan_path])
                    ok = vcode == 0 and ccode == 0
                    if wall:
                        with open(plan_path) as f:
                            plan = json.load(f)
                        r = plan["gripper"]["finger_radius"]
                        for w in plan["waypoints"]:
                            for fx, fy in w["fingers"]:
                                if wall[1] - r < fx < wall[2] + r and fy < 0.3 + r:
                                    ok = False
                    if not ok:
                        failures.append("%s %s %s: solved but rejected: verify %d, check_plan %d %s" %
                                        (name, scene, planner, vcode, ccode, (cout + cerr).strip()[-200:]))
                        cells.append("%s REJECTED" % planner[5:])
                        continue
                    solved.append(planner)
                    cells.append("%s ok %.0f ms" % (planner[5:], 1000 * summary["planning_time_s"]))
                    if planner not in twice_done:
                        twice_done.add(planner)
                        again = os.path.join(tmp, "again.json")
                        run(args[:args.index("-o") + 1] + [again] + args[args.index("-o") + 2:])
                        if untimed(plan_path) != untimed(again):
                            failures.append("%s %s %s: the same seed gave another plan" % (name, scene, planner))
                print("%-24s d=%s %-10s %d/%d | %s" % (name, delta, scene, len(solved), len(planners),
                                                     " | ".join(cells)), flush=True)
                if len(solved) < MIN_PLANNERS:
                    failures.append("%s %s: only %d planners solved it" % (name, scene, len(solved)))
    for f in failures:
        print("FAIL:", f)
    print("%d failures; determinism checked for %d planners" % (len(failures), len(twice_done)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
