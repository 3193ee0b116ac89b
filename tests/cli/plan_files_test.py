#!/usr/bin/env python3
"""CLI contract for hand-edited plan files (docs/spec/plan-format.md, "Limits"):
every command that reads a plan refuses what is out of range or malformed with one
'tippick: error:' line naming the field (exit 65), simulate and trajectory refuse an
unverified plan unless --unverified, file text is printed escaped, and seeds run from
0 to 2^64 - 1 on every command that takes one.

Usage: plan_files_test.py TIPPICK_BINARY SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

TIPPICK, SRC = sys.argv[1], sys.argv[2]
OBJECT = os.path.join(SRC, "data/objects/beverage_container.yaml")
MAX_SEED = 2**64 - 1
failures = []


def run(*args):
    p = subprocess.run([TIPPICK, *args], capture_output=True, timeout=300)
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr


def expect(code, keywords, *args):
    """Exit `code`; for errors one 'tippick: error:' line holding every keyword."""
    got, out, err = run(*args)
    what = "tippick " + " ".join(args)
    if got != code:
        failures.append(f"{what}: exit {got}, expected {code}: {err[:300]!r}")
        return out, err
    if code >= 64:
        lines = err.decode("utf-8", "replace").splitlines()
        if len(lines) != 1 or not lines[0].startswith("tippick: error: "):
            failures.append(f"{what}: stderr is not one 'tippick: error:' line: {err[:300]!r}")
        for word in keywords:
            if word.lower() not in err.decode("utf-8", "replace").lower():
                failures.append(f"{what}: error does not mention {word!r}: {err[:300]!r}")
    return out, err


def write(path, plan=None, text=None):
    with open(path, "wb") as f:
        f.write(text if text is not None else json.dumps(plan, indent=1).encode())
    return path


def main():
    tmp = tempfile.mkdtemp()
    good = os.path.join(tmp, "good.json")
    expect(0, [], "plan", OBJECT, "--delta", "0.059", "-o", good)
    with open(good, "rb") as f:
        text = f.read()
    plan = json.loads(text)

    # Out of a double, or of the physical range: every reader names the field.
    mass = write(os.path.join(tmp, "mass.json"), text=text.replace(b'"mass": 0.19', b'"mass": 1e400'))
    huge = write(os.path.join(tmp, "huge.json"), text=text.replace(b'"mass": 0.19', b'"mass": 1e308'))
    late = dict(plan, waypoints=plan["waypoints"][:-1] + [dict(plan["waypoints"][-1], t=1e4)])
    late = write(os.path.join(tmp, "late.json"), late)
    last = len(plan["waypoints"]) - 1
    out_svg, out_csv = os.path.join(tmp, "x.svg"), os.path.join(tmp, "x.csv")
    for path, words in [(mass, ["mass.json", "object.mass", "range of a double"]),
                        (huge, ["object.mass", "100] kg"]),
                        (late, [f"waypoints[{last}].t", "600] s"])]:
        expect(65, words, "verify", path)
        expect(65, words, "render", path, "-o", out_svg)
        expect(65, words, "trajectory", path, "-o", out_csv)
        expect(65, words, "simulate", path, "--noise", "none")
    dup = write(os.path.join(tmp, "dup.json"),
                text=text.replace(b'"status": "solved"', b'"status": "infeasible", "status": "solved"'))
    expect(65, ["status", "duplicate"], "verify", dup)
    nul = write(os.path.join(tmp, "nul.json"), text=text + b"\0garbage")
    expect(65, ["NUL"], "verify", nul)
    expect(65, ["nested"], "verify", write(os.path.join(tmp, "deep.json"), text=b"[" * 100000))

    # The steps: verify says so, simulate and trajectory refuse even with --unverified.
    reversed_plan = dict(plan, waypoints=plan["waypoints"][::-1])
    rev = write(os.path.join(tmp, "reversed.json"), reversed_plan)
    out, _ = expect(1, [], "verify", rev)
    if "rule steps" not in out:
        failures.append(f"verify of reversed waypoints: {out!r}")
    expect(65, ["reversed.json", "rule steps"], "simulate", rev, "--noise", "none")
    expect(65, ["rule steps"], "simulate", rev, "--noise", "none", "--unverified")
    expect(65, ["rule steps"], "trajectory", rev, "-o", out_csv)
    steps = [dict(s) for s in plan["steps"]]
    tip = next(i for i, s in enumerate(steps) if s["kind"] == "tip")
    steps[tip]["pivot"] = 7
    expect(1, [], "verify", write(os.path.join(tmp, "pivot.json"), dict(plan, steps=steps)))
    one = write(os.path.join(tmp, "one.json"), dict(plan, waypoints=plan["waypoints"][:1]))
    expect(65, ["waypoints"], "simulate", one, "--noise", "none")

    # A waypoint rule broken (rule 1: the fingers further apart): refused, or replayed
    # with --unverified, which says so.
    wide = dict(plan, gripper=dict(plan["gripper"], delta=plan["gripper"]["delta"] + 0.001))
    wide = write(os.path.join(tmp, "wide.json"), wide)
    expect(65, ["rule 1", "--unverified"], "simulate", wide, "--noise", "none")
    expect(65, ["rule 1"], "trajectory", wide, "-o", out_csv)
    # Rule 2 broken (the plan's finger friction halved below its contacts' mu): the
    # motion is whole, so --unverified times and replays it, and says so.
    slippery = dict(plan, friction=dict(plan["friction"], finger=plan["friction"]["finger"] / 2))
    slippery = write(os.path.join(tmp, "slippery.json"), slippery)
    expect(65, ["rule 2", "--unverified"], "trajectory", slippery, "-o", out_csv)
    for args in (["simulate", slippery, "--noise", "none"], ["trajectory", slippery, "-o", out_csv]):
        got, out, _ = run(*args, "--unverified")
        if got not in (0, 1) or "unverified: waypoint 0: rule 2" not in out:
            failures.append(f"{args[0]} --unverified: exit {got}: {out!r}")
    got, out, _ = run("simulate", slippery, "--noise", "none", "--unverified")
    if "trials succeeded" not in out:
        failures.append(f"simulate --unverified does not replay: {out!r}")
    expect(0, [], "render", wide, "-o", out_svg)

    # File text is printed escaped: no terminal escape reaches the terminal.
    hostile = dict(plan, status="infeasible", reason="\u001b]0;owned\u0007\u001b[2J\u009b done", waypoints=[])
    hostile = write(os.path.join(tmp, "hostile.json"), hostile)
    got, out, _ = run("verify", hostile)
    if got != 1 or "\x1b" in out or "\x07" in out or "\u009b" in out or "\\x1B]0;owned" not in out:
        failures.append(f"verify prints the reason raw: exit {got}: {out!r}")
    expect(0, [], "render", hostile, "-o", out_svg)
    with open(out_svg, "rb") as f:
        svg = f.read()
    if b"\x1b" in svg or b"\x07" in svg:
        failures.append("render writes control characters into the SVG")
    if subprocess.run(["xmllint", "--noout", out_svg], capture_output=True).returncode != 0:
        failures.append("render of a hostile reason is not well-formed XML")
    raw = write(os.path.join(tmp, "raw.json"), text=text.replace(b'"name": "', b'"name": "\xff\x1b[2J', 1))
    expect(65, ["object.name", "\\xFF"], "render", raw, "-o", out_svg)

    # plan refuses what a plan file could not hold, before planning.
    for args, word in ((["--delta", "2"], "--delta 2"), (["--delta", "0.06", "--finger-radius", "0"], "--finger-radius"),
                       (["--delta", "0.06", "--mu-finger", "20"], "--mu-finger 20")):
        expect(65, [word, "plan file cannot hold"], "plan", OBJECT, *args)

    # Seeds: negative refused, the whole unsigned range accepted and read back.
    for command in (["plan", OBJECT, "--delta", "0.059"], ["simulate", good, "--noise", "none"],
                    ["bench", os.path.join(SRC, "data/benchmarks/smoke.yaml"), "-o", tmp]):
        expect(64, ["seed"], *command, "--seed", "-1")
        expect(64, ["seed"], *command, "--seed", str(MAX_SEED + 1))
    seeded = os.path.join(tmp, "seeded.json")
    expect(0, [], "plan", OBJECT, "--delta", "0.059", "--seed", str(MAX_SEED), "-o", seeded)
    with open(seeded) as f:
        if json.load(f)["seed"] != MAX_SEED:
            failures.append("plan --seed 2^64-1 does not write that seed")
    expect(0, [], "verify", seeded)
    expect(0, [], "render", seeded, "-o", out_svg)
    expect(0, [], "trajectory", seeded, "-o", out_csv)
    expect(0, [], "simulate", seeded, "--noise", "none", "--seed", str(MAX_SEED))
    out, _ = expect(0, [], "simulate", seeded, "--noise", "none", "--seed", "010")
    if "seed 10)" not in out:  # decimal, not octal
        failures.append(f"simulate --seed 010: {out!r}")

    for f in failures:
        print("FAIL:", f)
    print(f"plan files: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
