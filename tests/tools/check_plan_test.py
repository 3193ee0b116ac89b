#!/usr/bin/env python3
"""CLI-level plan tests: tippick's plans against the outside checker.

Usage: check_plan_test.py TIPPICK_BINARY SOURCE_DIR [--keep DIR] [--jobs N]

(a) every bundled object (data/objects/*.yaml): the smallest finger distance
    in 0.010..0.150 m (0.5 mm steps; distances without an antipodal pair, per
    `tippick inspect --json`, are skipped) at which a pick solves; then the
    place at that distance. Both plans must pass check_plan.py and
    `tippick verify`. An object with no solvable distance is a failure.
(b) the held-out objects (tests/data/objects/*.yaml) the same way, except
    that finding no solvable distance is allowed (counted and reported).
(c) corrupted copies of solved plans, one per forbidden change, must be
    rejected (exit 1) by check_plan.py and by `tippick verify`, whose --json
    must say {"valid": false, ...}.
(d) planning twice gives identical files except "planning_time_s".
(e) no antipodal pair (beverage_container at --delta 0.2): `tippick plan`
    exits 1, writes status "infeasible" with a reason, prints the summary JSON.

Wherever check_plan.py and `tippick verify` disagree on a plan, the plan is
kept in the --keep directory (default /tmp/check) and the test fails.
Exits non-zero on any failure.
"""

import copy
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "check_plan.py")
SUMMARY_KEYS = {"status", "reason", "planner", "seed", "planning_time_s", "steps", "waypoints"}
DELTAS = ["%.4f" % (0.010 + i * 0.0005) for i in range(281)]   # 0.0100 .. 0.1500
TIMEOUT = 120

lock = threading.Lock()
failures = []


def fail(msg):
    with lock:
        failures.append(msg)
        print("FAIL: " + msg, flush=True)


def run(cmd, timeout=TIMEOUT):
    try:
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=timeout)
        return r.returncode, r.stdout, r.stderr
    except subprocess.TimeoutExpired:
        return "timeout", "", ""


class Env:
    def __init__(self, tippick, src, tmp, keep):
        self.tippick, self.src, self.tmp, self.keep = tippick, src, tmp, keep

    def tp(self, *args):
        return run([self.tippick] + list(args))

    def check(self, path):
        code, out, err = run([sys.executable, CHECKER, path])
        return code, (out + err).strip().splitlines()[0] if (out + err).strip() else ""

    def verify(self, path):
        code, out, err = self.tp("verify", path)
        jcode, jout, jerr = self.tp("verify", path, "--json")
        try:
            j = json.loads(jout)
        except ValueError:
            j = None
        return code, (out + err).strip(), jcode, j

    def save(self, path, label):
        os.makedirs(self.keep, exist_ok=True)
        dest = os.path.join(self.keep, label + ".json")
        shutil.copyfile(path, dest)
        return dest


def pair_count(env, obj, delta):
    code, out, err = env.tp("inspect", obj, "--delta", delta, "--json")
    if code != 0:
        fail("tippick inspect %s --delta %s: exit %s: %s" % (obj, delta, code, err.strip()))
        return None
    try:
        return len(json.loads(out)["antipodal_pairs"])
    except (ValueError, KeyError, TypeError):
        fail("tippick inspect %s --delta %s --json: no antipodal_pairs in %r"
             % (obj, delta, out[:200]))
        return None


def plan(env, obj, delta, out, place=False, extra=()):
    """Returns (exit code, summary dict or None)."""
    args = ["plan", obj, "--delta", delta, "-o", out, "--json"] + (["--place"] if place else []) + list(extra)
    code, stdout, err = env.tp(*args)
    if code not in (0, 1):
        fail("tippick %s: exit %s: %s" % (" ".join(args), code, err.strip()))
        return code, None
    try:
        summary = json.loads(stdout)
    except ValueError:
        fail("tippick %s: stdout is not the summary JSON: %r" % (" ".join(args), stdout[:200]))
        return code, None
    if set(summary) != SUMMARY_KEYS:
        fail("tippick %s --json: summary keys %s" % (" ".join(args), sorted(summary)))
    return code, summary


def judge(env, path, label, summary):
    """Checker and tippick verify on a solved plan; both must accept it."""
    code, line = env.check(path)
    vcode, vout, jcode, j = env.verify(path)
    with open(path) as f:
        doc = json.load(f)
    if summary is not None and (summary.get("steps") != len(doc["steps"])
                                or summary.get("waypoints") != len(doc["waypoints"])):
        fail("%s: summary counts %s/%s, file has %d/%d" % (label, summary.get("steps"),
             summary.get("waypoints"), len(doc["steps"]), len(doc["waypoints"])))
    ok_checker = code == 0
    ok_verify = vcode == 0 and jcode == 0 and isinstance(j, dict) and j.get("valid") is True
    if ok_checker != ok_verify:
        kept = env.save(path, label)
        fail("DISAGREE %s: check_plan.py exit %s (%s); tippick verify exit %s (%s); kept %s"
             % (label, code, line, vcode, vout, kept))
    elif not ok_checker:
        kept = env.save(path, label)
        fail("%s: rejected by both: check_plan.py: %s; tippick verify: %s; kept %s"
             % (label, line, vout, kept))
    return line if code == 0 else "FAIL " + line, doc


def search(env, obj, extra=()):
    """Smallest delta at which a pick solves; then the place there. `extra`: more
    `tippick plan` options (["--allow-squeeze"])."""
    name = os.path.splitext(os.path.basename(obj))[0]
    pick = os.path.join(env.tmp, name + ".pick.json")
    row = {"object": name, "obj": obj, "delta": None, "inspected": 0, "planned": 0,
           "extra": list(extra)}
    for delta in DELTAS:
        row["inspected"] += 1
        n = pair_count(env, obj, delta)
        if not n:
            continue
        row["planned"] += 1
        code, summary = plan(env, obj, delta, pick, extra=extra)
        if code == 1:
            if summary is not None and summary.get("status") == "solved":
                fail("%s --delta %s: exit 1 but status solved" % (name, delta))
            continue
        if code != 0:
            return row
        row["delta"] = delta
        row["pick_path"] = pick
        row["pick_summary"] = summary
        row["pick_result"], row["pick_doc"] = judge(env, pick, "%s-%s-pick" % (name, delta), summary)
        place = os.path.join(env.tmp, name + ".place.json")
        pcode, psummary = plan(env, obj, delta, place, place=True, extra=extra)
        row["place_code"] = pcode
        if pcode == 0:
            row["place_summary"] = psummary
            row["place_result"], _ = judge(env, place, "%s-%s-place" % (name, delta), psummary)
        else:
            row["place_result"] = "no place (exit %s%s)" % (
                pcode, ": " + psummary.get("reason", "") if psummary else "")
            fail("%s --delta %s: the pick solves but the place does not (exit %s)"
                 % (name, delta, pcode))
        return row
    return row


# ----------------------------------------------------------------------------
# (c) corruptions
# ----------------------------------------------------------------------------

def to_world(pose, p):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return (c * p[0] - s * p[1] + pose[0], s * p[0] + c * p[1] + pose[1])


def corruptions(doc):
    """Yields (name, expected start of the checker's line, corrupted doc or None)."""
    wps = doc["waypoints"]
    kinds = [s["kind"] for s in doc["steps"]]
    tip = [k for k, w in enumerate(wps) if kinds[w["step"]] == "tip"]
    lift = [k for k, w in enumerate(wps) if kinds[w["step"]] == "lift"]

    # 1. fingers not delta apart: finger 2 (and its contact) 1 mm further out
    d = copy.deepcopy(doc)
    k = tip[len(tip) // 2] if tip else len(wps) // 2
    w = d["waypoints"][k]
    (x1, y1), (x2, y2) = w["fingers"]
    L = math.hypot(x2 - x1, y2 - y1)
    off = (0.001 * (x2 - x1) / L, 0.001 * (y2 - y1) / L)
    w["fingers"][1] = [x2 + off[0], y2 + off[1]]
    for c in w["contacts"]:
        if c["with"] == "finger2":
            c["point"] = list(w["fingers"][1])
    yield "fingers 1 mm too far apart (waypoint %d)" % k, "waypoint %d: rule 1" % k, d

    # 2. object 1 mm into the ground in a lift waypoint, fingers and contacts along
    d = copy.deepcopy(doc)
    cand = [k for k in lift if not any(c["with"] == "ground" for c in wps[k]["contacts"])]
    if cand:
        k = cand[0]
        w = d["waypoints"][k]
        low = min(to_world(w["object_pose"], v)[1] for v in d["object"]["polygon"])
        dy = -(low + 0.001)
        w["object_pose"][1] += dy
        for f in w["fingers"]:
            f[1] += dy
        for c in w["contacts"]:
            c["point"][1] += dy
        yield "object 1 mm into the ground (lift waypoint %d)" % k, "waypoint %d: rule 3" % k, d
    else:
        yield "object into the ground", None, None

    # 3. every contact frictionless
    d = copy.deepcopy(doc)
    for w in d["waypoints"]:
        for c in w["contacts"]:
            c["mu"] = 0.0
    yield "all contact mu = 0", "", d

    # 4. five waypoints deleted from the middle of the tip
    if len(tip) >= 7:
        d = copy.deepcopy(doc)
        mid = tip[len(tip) // 2]
        del d["waypoints"][mid - 2:mid + 3]
        yield ("waypoints %d..%d (tip) deleted" % (mid - 2, mid + 2),
               "waypoint %d: rule 5" % (mid - 2), d)
    else:
        yield "5 tip waypoints deleted", None, None

    # 5. finger contacts removed from the tip waypoint, on a single ground contact,
    #    whose CoM is farthest (horizontally) from it; a waypoint resting on two ground
    #    vertices (a pivot switch) can stand without fingers and is not a corruption
    if tip:
        def lever(k):
            w = wps[k]
            cx = to_world(w["object_pose"], doc["object"]["com"])[0]
            g = [c["point"][0] for c in w["contacts"] if c["with"] == "ground"]
            return abs(cx - g[0]) if len(g) == 1 else 0.0
        k = max(tip, key=lever)
        d = copy.deepcopy(doc)
        w = d["waypoints"][k]
        w["contacts"] = [c for c in w["contacts"] if c["with"] == "ground"]
        yield "finger contacts removed (tip waypoint %d)" % k, "waypoint %d: rule 4" % k, d
    else:
        yield "finger contacts removed", None, None

    # 6. the plan's friction below the contacts' mu
    d = copy.deepcopy(doc)
    mus = {"ground": 0.0, "finger": 0.0}
    for w in doc["waypoints"]:
        for c in w["contacts"]:
            kind = "ground" if c["with"] == "ground" else "finger"
            mus[kind] = max(mus[kind], c["mu"])
    d["friction"] = {"ground": 0.5 * mus["ground"], "finger": 0.5 * mus["finger"]}
    yield "plan friction halved below the contacts' mu", "rule 4: contact", d


def corruption_tests(env, label, doc):
    rows = []
    for i, (name, expect, bad) in enumerate(corruptions(doc)):
        if bad is None:
            fail("%s: cannot build the corruption '%s' from this plan" % (label, name))
            rows.append((name, "n/a", "n/a"))
            continue
        path = os.path.join(env.tmp, "%s.corrupt%d.json" % (label, i + 1))
        with open(path, "w") as f:
            json.dump(bad, f, indent=1)
        code, line = env.check(path)
        vcode, vout, jcode, j = env.verify(path)
        ok = True
        if code != 1 or (expect and not line.startswith(expect) and expect not in line):
            fail("%s / %s: check_plan.py exit %s, %r (expected exit 1, %r)"
                 % (label, name, code, line, expect))
            ok = False
        if vcode != 1 or jcode != 1:
            fail("%s / %s: tippick verify exit %s / --json exit %s (expected 1): %s"
                 % (label, name, vcode, jcode, vout))
            ok = False
        if not (isinstance(j, dict) and j.get("valid") is False
                and isinstance(j.get("violation"), str) and j["violation"]
                and isinstance(j.get("waypoints"), int)):
            fail("%s / %s: tippick verify --json printed %r" % (label, name, j))
            ok = False
        if not ok:
            env.save(path, "%s-corrupt%d" % (label, i + 1))
        rows.append((name, line, vout.replace(path + ": ", "")))
    return rows


# ----------------------------------------------------------------------------

def strip_time(text):
    return re.sub(r'"planning_time_s"\s*:\s*[-+0-9.eE]+', '"planning_time_s": X', text)


def determinism(env, obj, delta, place=False, extra=()):
    name = os.path.splitext(os.path.basename(obj))[0]
    texts = []
    for i in range(2):
        path = os.path.join(env.tmp, "%s.det%d.json" % (name, i))
        args = ["plan", obj, "--delta", delta, "-o", path] + (["--place"] if place else []) + list(extra)
        code, _, err = env.tp(*args)
        if code != 0:
            fail("determinism: tippick %s: exit %s %s" % (" ".join(args), code, err.strip()))
            return False
        with open(path) as f:
            texts.append(f.read())
    if "planning_time_s" not in texts[0]:
        fail("determinism: %s: no planning_time_s field" % name)
    if strip_time(texts[0]) != strip_time(texts[1]):
        fail("determinism: %s --delta %s%s: the two plan files differ beyond planning_time_s"
             % (name, delta, " --place" if place else ""))
        return False
    return True


def infeasible(env):
    obj = os.path.join(env.src, "data/objects/beverage_container.yaml")
    path = os.path.join(env.tmp, "infeasible.json")
    for args in (["plan", obj, "--delta", "0.2", "-o", path],
                 ["plan", obj, "--delta", "0.2", "-o", path, "--json"]):
        code, out, err = env.tp(*args)
        if code != 1:
            fail("tippick %s: exit %s, expected 1" % (" ".join(args), code))
        try:
            with open(path) as f:
                doc = json.load(f)
            if doc.get("status") != "infeasible" or not str(doc.get("reason", "")).strip():
                fail("infeasible plan file: status %r reason %r"
                     % (doc.get("status"), doc.get("reason")))
        except (OSError, ValueError) as e:
            fail("infeasible plan file unreadable: %s" % e)
            doc = {}
        if "--json" in args:
            try:
                s = json.loads(out)
                if (set(s) != SUMMARY_KEYS or s["status"] != "infeasible" or not s["reason"]
                        or s["steps"] != len(doc.get("steps", []))
                        or s["waypoints"] != len(doc.get("waypoints", []))):
                    fail("tippick plan --json (infeasible): summary %r" % s)
            except (ValueError, TypeError, KeyError):
                fail("tippick plan --json (infeasible): stdout %r" % out[:200])
        os.remove(path) if os.path.exists(path) else None
    # write it once more and check it with both tools: not a plan to execute
    env.tp("plan", obj, "--delta", "0.2", "-o", path)
    code, line = env.check(path)
    if code != 1 or not line.startswith("plan: status is 'infeasible'"):
        fail("check_plan.py on the infeasible plan: exit %s %r" % (code, line))
    vcode, vout, jcode, j = env.verify(path)
    if vcode != 1 or not (isinstance(j, dict) and j.get("valid") is False):
        fail("tippick verify on the infeasible plan: exit %s %r" % (vcode, j))


def main(argv):
    args = argv[1:]
    keep, jobs = "/tmp/check", 2
    if "--keep" in args:
        i = args.index("--keep")
        keep = args[i + 1]
        del args[i:i + 2]
    if "--jobs" in args:
        i = args.index("--jobs")
        jobs = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 64
    tippick, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    start = time.time()
    tmp = tempfile.mkdtemp(prefix="check_plan_test.")
    env = Env(tippick, src, tmp, keep)
    try:
        bundled = sorted(glob.glob(os.path.join(src, "data/objects/*.yaml")))
        heldout = sorted(glob.glob(os.path.join(src, "tests/data/objects/*.yaml")))
        if not bundled or not heldout:
            fail("no objects found under %s" % src)
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            rows = list(pool.map(lambda o: search(env, o), bundled + heldout))
        rows_b, rows_h = rows[:len(bundled)], rows[len(bundled):]
        t_search = time.time() - start

        # The planner plans squeeze-free only unless told otherwise. A bundled object
        # without such a plan must plan in the paper's model (--allow-squeeze), and
        # that plan must pass both checkers too: the plan format cannot tell them apart.
        squeeze_only = [r["object"] for r in rows_b if r["delta"] is None]
        if squeeze_only:
            again = {r["object"]: search(env, r["obj"], ["--allow-squeeze"]) for r in rows_b
                     if r["delta"] is None}
            rows_b = [again.get(r["object"], r) for r in rows_b]
        for r in rows_b:
            if r["delta"] is None:
                fail("bundled object %s: no pick solves at any delta in 0.010..0.150, not even "
                     "with --allow-squeeze (%d distances had antipodal pairs)" % (r["object"], r["planned"]))
        unsolved_h = [r["object"] for r in rows_h if r["delta"] is None]

        # (c) corruptions: beverage_container, and the solved pick with the most steps
        solved = [r for r in rows_b + rows_h if r["delta"] is not None]
        chosen = [r for r in solved if r["object"] == "beverage_container"]
        rest = sorted((r for r in solved if r not in chosen),
                      key=lambda r: (-len(r["pick_doc"]["steps"]), r["object"]))
        chosen += rest[:1]
        if not chosen:
            fail("no solved plan to corrupt")
        corrupt_rows = []
        for r in chosen:
            label = "%s-%s" % (r["object"], r["delta"])
            corrupt_rows.append((label, corruption_tests(env, label, r["pick_doc"])))

        # (d) determinism
        det = []
        for r in chosen:
            for place in (False, True):
                det.append(("%s %s%s" % (r["object"], r["delta"], " place" if place else ""),
                            determinism(env, r["obj"], r["delta"], place, r["extra"])))
        # (e) infeasible
        infeasible(env)

        # report
        print()
        print("%-28s %-7s %5s %5s  %-22s %-22s %s" % ("object", "delta", "steps", "wpts",
                                                      "pick check_plan", "place check_plan",
                                                      "scanned/planned"))
        for title, rows in (("bundled", rows_b), ("held-out", rows_h)):
            print("-- %s" % title)
            for r in rows:
                if r["delta"] is None:
                    print("%-28s %-7s %5s %5s  %-22s %-22s %d/%d" % (
                        r["object"], "-", "-", "-", "infeasible", "-", r["inspected"],
                        r["planned"]))
                    continue
                ps = r["pick_summary"] or {}
                pl = r.get("place_summary") or {}
                print("%-28s %-7s %5s %5s  %-22s %-22s %d/%d" % (
                    r["object"], r["delta"], "%s/%s" % (ps.get("steps"), pl.get("steps", "-")),
                    "%s/%s" % (ps.get("waypoints"), pl.get("waypoints", "-")),
                    r["pick_result"][:22], r.get("place_result", "-")[:22],
                    r["inspected"], r["planned"]))
        print("(steps and wpts are pick/place; scanned = distances inspected, planned = "
              "distances with antipodal pairs that were planned)")
        print("bundled objects that plan only with --allow-squeeze (the paper's model): %d of %d%s" % (
            len(squeeze_only), len(rows_b), (" (" + ", ".join(squeeze_only) + ")") if squeeze_only else ""))
        print("held-out objects with no solvable delta: %d of %d%s" % (
            len(unsolved_h), len(rows_h), (" (" + ", ".join(unsolved_h) + ")") if unsolved_h else ""))
        print()
        for label, rows in corrupt_rows:
            print("corruptions of %s pick:" % label)
            for name, line, vout in rows:
                print("  %-50s check_plan: %s" % (name, line))
                print("  %-50s verify:     %s" % ("", vout))
        print()
        for name, ok in det:
            print("determinism %-40s %s" % (name, "identical" if ok else "DIFFERENT"))
        print()
        print("search %.1f s, total %.1f s" % (t_search, time.time() - start))
        print("%d failure%s" % (len(failures), "" if len(failures) == 1 else "s"))
        for f in failures:
            print("  " + f)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
