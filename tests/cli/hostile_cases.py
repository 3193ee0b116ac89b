#!/usr/bin/env python3
"""Hostile inputs against every subcommand (docs/spec/cli.md, "Limits" and "Outputs").

Generates several hundred hostile plan, object, scene, arm, suite and trajectory files
and flags (numbers out of range, wrong types, huge arrays, deep nesting, duplicate
keys, non-UTF-8, control characters, empty and truncated files, wrong enum strings,
steps contradicting waypoints, special files, flags at and beyond each cap) and checks
the contract on each:

- the exit code is one of the documented ones (0, 1, 64, 65, 66, 74), never 70 (an
  internal error) nor a signal, and is the expected one where the case says;
- a failure (64 and up) prints exactly one stderr line starting 'tippick: error:',
  which names the file at fault where a file is at fault;
- no control character other than a newline in stdout or stderr;
- the command ends within the timeout;
- a failing command leaves no file behind: its output folder is as it was.

Usage: hostile_cases.py TIPPICK_BINARY SOURCE_DIR [--list]
Prints one line per failing case and a summary by kind; exit 1 if any case failed.
"""
import concurrent.futures
import copy
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

TIPPICK, SRC = sys.argv[1], sys.argv[2]
DATA = os.path.join(SRC, "data")
OBJECT = os.path.join(DATA, "objects/beverage_container.yaml")
ARM = os.path.join(DATA, "arms/dd_arm.yaml")
TIMEOUT = 60
DOCUMENTED = {0, 1, 64, 65, 66, 74}
CONTROL = re.compile(rb"[\x00-\x09\x0b-\x1f\x7f]|\xc2[\x80-\x9f]")  # C0, DEL, C1
MAX_SEED = 2**64 - 1


class Case:
    """One command line; `fault` is the file the error must name (None: a flag)."""

    def __init__(self, kind, args, fault=None, expect=None, words=()):
        self.kind, self.args, self.fault, self.words = kind, args, fault, list(words)
        self.expect = expect  # a set of exit codes, or None for any documented one


def run_case(case, scratch):
    out_dir = os.path.join(scratch, "out")
    before = sorted(os.listdir(out_dir))
    args = [a.replace("@OUT", out_dir) for a in case.args]
    try:
        p = subprocess.run([TIPPICK, *args], capture_output=True, timeout=TIMEOUT, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return ["did not end within %d s" % TIMEOUT]
    problems = []
    code = p.returncode
    if code < 0:
        problems.append("killed by signal %d" % -code)
    elif code == 70:
        problems.append("exit 70 (internal error)")
    elif code not in DOCUMENTED:
        problems.append("exit %d, not a documented code" % code)
    elif case.expect is not None and code not in case.expect:
        problems.append("exit %d, expected %s" % (code, sorted(case.expect)))
    if code >= 64:
        lines = p.stderr.decode("utf-8", "replace").splitlines()
        if len(lines) != 1 or not lines[0].startswith("tippick: error: "):
            problems.append("stderr is not one 'tippick: error:' line")
        elif case.fault and os.path.basename(case.fault) not in lines[0]:
            problems.append("the error does not name %s" % os.path.basename(case.fault))
        for word in case.words:
            if word not in lines[0]:
                problems.append("the error does not say %r" % word)
    for name, stream in (("stdout", p.stdout), ("stderr", p.stderr)):
        if CONTROL.search(stream):
            problems.append("a control character on " + name)
    after = sorted(os.listdir(out_dir))
    if code != 0 and code != 1 and after != before:
        problems.append("left %s behind" % sorted(set(after) - set(before)))
    for name in after:
        path = os.path.join(out_dir, name)
        if os.path.isdir(path):
            shutil.rmtree(path)
        else:
            os.unlink(path)
    if problems:
        detail = p.stderr[:200] if code >= 0 else b""
        return ["%s: %s" % ("; ".join(problems), detail)]
    return []


class Files:
    """Writes the hostile files of one kind into a folder, each under its own name."""

    def __init__(self, folder):
        self.folder = folder
        self.count = 0

    def write(self, stem, data, suffix):
        self.count += 1
        path = os.path.join(self.folder, "%03d_%s%s" % (self.count, re.sub(r"[^A-Za-z0-9_]", "_", stem)[:40], suffix))
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
        return path


def json_with(doc, path, raw):
    """`doc` as JSON text with the value at `path` (keys and indices) replaced by the raw token."""
    d = copy.deepcopy(doc)
    node = d
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = "@@RAW@@"
    return json.dumps(d, indent=1).replace('"@@RAW@@"', raw)


def plan_files(files, good_text):
    """(name, path, verify_exit) of hostile plan files: the exits verify may give."""
    plan = json.loads(good_text)
    out = []
    numbers = [
        ("object", "mass"), ("gripper", "delta"), ("gripper", "finger_radius"), ("friction", "ground"),
        ("friction", "finger"), ("gravity",), ("planning_time_s",), ("waypoints", 0, "t"),
        ("waypoints", 1, "object_pose", 2), ("waypoints", 0, "fingers", 0, 0), ("object", "polygon", 0, 0),
        ("object", "com", 1), ("waypoints", 0, "contacts", 0, "mu"), ("steps", 1, "pole", 0), ("seed",),
        ("waypoints", 2, "step"), ("steps", 1, "pivot"), ("version",),
    ]
    tokens = ["1e400", "-1e400", "1e-320", "NaN", "Infinity", "1e308", "-1e308", '"nan"', "true", "null", "[]", "{}",
              "-0", "18446744073709551616", "1e16"]
    for path in numbers:
        for token in tokens:
            name = "%s=%s" % (".".join(map(str, path)), token)
            out.append((name, files.write(name, json_with(plan, path, token), ".json"), {0, 1, 65}))
    # Wrong types of whole parts, wrong enum strings.
    for path, token in [(("status",), "5"), (("steps",), '"x"'), (("waypoints",), "{}"), (("object",), '"box"'),
                        (("task",), '"grab"'), (("status",), '"SOLVED"'), (("steps", 0, "kind"), '"hop"'),
                        (("steps", 1, "type"), '"III"'), (("steps", 1, "direction"), '"up"'),
                        (("waypoints", 0, "contacts", 0, "with"), '"table"'), (("format",), '"tippick-plan2"'),
                        (("version",), "2"), (("object", "polygon"), "[]"), (("object", "polygon"), "[[0,0],[1,0]]"),
                        (("waypoints", 0, "fingers"), "[[0,0]]"), (("waypoints", 0, "object_pose"), "[0,0]"),
                        (("gripper",), "{}"), (("friction", "ground"), '"0.5"'), (("reason",), "42"),
                        (("waypoints",), "[]"), (("steps",), "[]")]:
        name = "%s=%s" % (".".join(map(str, path)), token)
        out.append((name, files.write(name, json_with(plan, path, token), ".json"), {1, 65}))
    # Steps contradicting the waypoints.
    contra = []
    p = copy.deepcopy(plan)
    p["waypoints"] = list(reversed(p["waypoints"]))
    contra.append(("reversed waypoints", p))
    p = copy.deepcopy(plan)
    p["waypoints"] = p["waypoints"][:1]
    contra.append(("one waypoint", p))
    for k, step in enumerate(plan["steps"]):
        if step["kind"] == "tip":
            for field, value in (("pivot", 7), ("pivot", -1), ("pole", [5.0, 0.0])):
                p = copy.deepcopy(plan)
                p["steps"][k][field] = value
                contra.append(("tip %s %s" % (field, value), p))
            break
    p = copy.deepcopy(plan)
    p["steps"].append({"kind": "release"})
    contra.append(("release step in a pick", p))
    p = copy.deepcopy(plan)
    p["waypoints"][3]["step"] = 99
    contra.append(("waypoint step 99", p))
    p = copy.deepcopy(plan)
    p["waypoints"][5]["t"] = p["waypoints"][4]["t"]
    contra.append(("repeated time", p))
    p = copy.deepcopy(plan)
    p["gripper"]["delta"] = 0.03
    contra.append(("delta contradicting fingers", p))
    p = copy.deepcopy(plan)
    p["task"] = "place"
    contra.append(("a pick called a place", p))
    for name, p in contra:
        out.append((name, files.write(name, json.dumps(p), ".json"), {1, 65}))
    # Whole-file damage.
    raw = [("empty", b""), ("spaces", b"   \n"), ("null", b"null"), ("array", b"[]"), ("string", b'"plan"'),
("nul inside", good_text[:50] + b"\0" + good_text[50:]),
           ("trailing garbage", good_text + b"}"), ("two documents", good_text + good_text),
           ("deep arrays", b"[" * 100000), ("deep objects", b'{"a":' * 50000),
           ("huge array", b'{"format":"tippick-plan","waypoints":[' + b"0," * 60000 + b"0]}"),
           ("many vertices", json_with(plan, ("object", "polygon"), json.dumps([[i * 1e-6, (i % 2) * 1e-6]
                                                                                for i in range(10001)])).encode()),
           ("many contacts", json_with(plan, ("waypoints", 0, "contacts"),
                                       json.dumps([plan["waypoints"][0]["contacts"][0]] * 17)).encode()),
           ("long reason", json_with(plan, ("reason",), json.dumps("x" * 70000)).encode()),
           ("duplicate status", good_text.replace(b'"status": "solved"', b'"status": "infeasible", "status": "solved"')),
           ("duplicate t", good_text.replace(b'"t": 0.0,', b'"t": 0.0, "t": 1.0,', 1)),
           ("unknown field", good_text.replace(b'"status"', b'"colour": 1, "status"', 1)),
           ("name not utf8", good_text.replace(b'"beverage_container"', b'"bev\xff\xfe"', 1)),
           ("reason overlong utf8", good_text.replace(b'"reason": ""', b'"reason": "\xc0\xaf"', 1)),
           ("name raw newline", good_text.replace(b'"beverage_container"', b'"a\nb"', 1)),
           ("surrogate escape", good_text.replace(b'"beverage_container"', b'"\\ud800"', 1)),
           ("not json", b"format: tippick-plan\n"), ("binary", bytes(range(256)) * 4)]
    for cut in (1, 10, 100, len(good_text) // 2, len(good_text) - 2):
        raw.append(("truncated at %d" % cut, good_text[:cut]))
    for name, data in raw:
        out.append((name, files.write(name, data, ".json"), {1, 65}))
    # Plans still, whose text is printed escaped.
    for name, data in [("bom", b"\xef\xbb\xbf" + good_text),
                       ("name escape sequence", good_text.replace(b'"beverage_container"', b'"\\u001b[31mred\\u0007"', 1)),
                       ("name C1 control", good_text.replace(b'"beverage_container"', b'"\\u009b2J"', 1))]:
        out.append((name, files.write(name, data, ".json"), {0, 1, 65}))
    return out


def yaml_files(files, good, suffix=".yaml"):
    """Hostile variants of a YAML text `good` that hold on any reader."""
    variants = [("empty", ""), ("null", "~\n"), ("list", "- 1\n- 2\n"), ("scalar", "hello\n"),
                ("tab indent", "\tname: x\n"), ("deep", "a: " + "[" * 200 + "]" * 200 + "\n"),
                ("alias bomb", "a: &a [1,1,1,1,1,1,1,1,1,1]\n" + "".join(
                    "%s: &%s [*%s,*%s,*%s,*%s,*%s,*%s,*%s,*%s,*%s,*%s]\n" % ((chr(98 + i), chr(98 + i)) + (chr(97 + i),) * 10)
                    for i in range(8))),
                ("not utf8", good.replace("\n", "\n# \xff\n", 1).encode("latin-1") if False else
                 good.encode() + b"extra: \"\xff\xfe\"\n"),
                ("nul", good.encode() + b"\0"), ("binary", bytes(range(256))),
                ("unknown key", good + "colour: red\n"), ("truncated", good[: len(good) // 2]),
                ("truncated 5", good[:5])]
    return [(name, files.write(name, data, suffix)) for name, data in variants]


def object_cases(files):
    good = "name: box\nmass: 0.1\nshape:\n  polygon: [[0, 0], [0.05, 0], [0.05, 0.1], [0, 0.1]]\n"
    cases = []
    for token in ["1e400", "-0", "1e-320", ".nan", "NaN", ".inf", "-1", "0", "1e308", "'0.1'", "[0.1]", "{a: 1}", "~",
                  "0x10", "1e-5", "1e5"]:
        cases.append(("mass=" + token, files.write("mass " + token, good.replace("0.1\n", token + "\n", 1), ".yaml")))
    for token in ["1e400", ".nan", "1e16", "-1e16", "1e-320", "a"]:
        cases.append(("vertex=" + token, files.write("vertex " + token, good.replace("[0.05, 0]", "[%s, 0]" % token), ".yaml")))
    for name, text in [
            ("bowtie", good.replace("[[0, 0], [0.05, 0], [0.05, 0.1], [0, 0.1]]", "[[0, 0], [0.05, 0.1], [0.05, 0], [0, 0.1]]")),
            ("two vertices", good.replace("[[0, 0], [0.05, 0], [0.05, 0.1], [0, 0.1]]", "[[0, 0], [0.05, 0]]")),
            ("collinear", good.replace("[[0, 0], [0.05, 0], [0.05, 0.1], [0, 0.1]]", "[[0, 0], [0.05, 0], [0.1, 0]]")),
            ("many vertices", good.replace("[[0, 0], [0.05, 0], [0.05, 0.1], [0, 0.1]]",
                                           "[" + ", ".join("[%g, %g]" % (0.05 * (i % 2), 1e-5 * i) for i in range(200001)) + "]")),
            ("duplicate mass", good + "mass: 0.2\n"), ("name control", good.replace("box", '"a\\x1b[2Jb"')),
            ("name newline", good.replace("box", '"a\\nb"')), ("name not utf8", good.replace("box", '"\xff"')),
            ("surface unknown", good + "ground_surface: ice_rink\n"), ("mu_finger huge", good + "mu_finger: 1e100\n"),
            ("mu_finger negative", good + "mu_finger: -0.5\n"), ("rest_edge", good + "rest_edge: 99\n"),
            ("rest_edge negative", good + "rest_edge: -2\n"), ("com far", good + "com: [5, 5]\n"),
            ("com wrong", good + "com: [0.01]\n"), ("mesh and polygon", good + "  mesh: x.stl\n"),
            ("mesh empty", "name: m\nmass: 0.1\nshape:\n  mesh: ''\n"),
            ("mesh missing", "name: m\nmass: 0.1\nshape:\n  mesh: nowhere.stl\n"),
            ("mesh dir", "name: m\nmass: 0.1\nshape:\n  mesh: meshdir.stl\n"),
            ("mesh fifo", "name: m\nmass: 0.1\nshape:\n  mesh: fifo.stl\n"),
            ("mesh device", "name: m\nmass: 0.1\nshape:\n  mesh: /dev/zero\n"),
            ("mesh bad ext", "name: m\nmass: 0.1\nshape:\n  mesh: x.txt\n"),
            ("mesh garbage", "name: m\nmass: 0.1\nshape:\n  mesh: garbage.off\n"),
            ("mesh units", "name: m\nmass: 0.1\nshape:\n  mesh: " + os.path.join(DATA, "meshes/cylinder.stl") +
             "\n  units: furlong\n"),
            ("mesh plane zero", "name: m\nmass: 0.1\nshape:\n  mesh: " + os.path.join(DATA, "meshes/cylinder.stl") +
             "\n  plane: [0, 0, 0]\n")]:
        cases.append((name, files.write(name, text, ".yaml")))
    cases += yaml_files(files, good)
    return cases


def scene_cases(files):
    good = "start_x: 0.0\nobstacles:\n  - name: wall\n    polygon: [[-0.2, 0], [-0.19, 0], [-0.19, 0.1], [-0.2, 0.1]]\n"
    cases = []
    for token in ["1e400", "1e16", ".nan", "-0", "1e-320", "'x'", "[0]", "11"]:
        cases.append(("start_x=" + token, files.write("start_x " + token, good.replace("0.0", token, 1), ".yaml")))
    for name, text in [
            ("obstacle over start", good.replace("-0.2, 0], [-0.19, 0], [-0.19, 0.1], [-0.2, 0.1]",
                                                 "-0.1, 0], [0.1, 0], [0.1, 0.1], [-0.1, 0.1]")),
            ("obstacle bowtie", good.replace("[-0.19, 0], [-0.19, 0.1]", "[-0.19, 0.1], [-0.19, 0]")),
            ("obstacle far", good.replace("-0.2, 0]", "-1e16, 0]")),
            ("obstacle vertices", good.replace("[[-0.2, 0], [-0.19, 0], [-0.19, 0.1], [-0.2, 0.1]]",
                                               "[" + ", ".join("[%g, %g]" % (-0.3 + 1e-6 * i, 0.1 * (i % 2)) for i in range(2001)) + "]")),
            ("obstacles many", "start_x: 0\nobstacles:\n" + "".join(
                "  - polygon: [[%g, 0], [%g, 0], [%g, 0.01]]\n" % (1 + i * 1e-3, 1.0005 + i * 1e-3, 1 + i * 1e-3) for i in range(1001))),
            ("obstacles not list", "start_x: 0\nobstacles: 5\n"), ("name control", good.replace("wall", '"w\\x07"')),
            ("duplicate start_x", good + "start_x: 1\n")]:
        cases.append((name, files.write(name, text, ".yaml")))
    cases += yaml_files(files, good)
    return cases


def arm_cases(files):
    with open(ARM) as f:
        good = f.read()
    cases = []
    for field, value in [("link_a: 0.05 ", "link_a: 1e400 "), ("link_a: 0.05 ", "link_a: -0.05 "),
                         ("link_a: 0.05 ", "link_a: .nan "), ("link_a: 0.05 ", "link_a: 11 "),
                         ("reach_tolerance: 0.001", "reach_tolerance: 1e300"), ("phi_offset: 0.0", "phi_offset: 1e300"),
                         ("base: first_pole", "base: somewhere"), ("base: first_pole", "base: [1e16, 0]"),
                         ("max_speed: 1.0", "max_speed: 1e-300"), ("max_speed: 1.0", "max_speed: 1e300"),
                         ("max_acceleration: 4.0", "max_acceleration: 0"), ("min: 0.0", "min: -1e300"),
                         ("min: 0.0", "min: 4.0"), ("name: dd_arm", "name: \"a\\x1b\""),
                         ("joints:", "joints: 5\nx:"), ("theta1:", "theta3:")]:
        cases.append((value, files.write(value, good.replace(field, value, 1), ".yaml")))
    cases += yaml_files(files, good)
    return cases


def suite_cases(files):
    obj = os.path.join(DATA, "objects/beverage_container.yaml")
    good = ("name: hostile\ntime: 0.5\nruns: 1\nplanners: [analytic]\ncases:\n  - object: %s\n    delta: 0.059\n"
            "    surface: rubber\n" % obj)
    cases = []
    # Each is bad in a way found before any case runs, so that nothing plans for long.
    for field, value in [("time: 0.5", "time: 1e400"), ("time: 0.5", "time: 0"), ("time: 0.5", "time: 1e7"),
                         ("runs: 1", "runs: 1000000000"), ("runs: 1", "runs: -1"), ("runs: 1", "runs: 0"),
                         ("[analytic]", "[ompl:NOPE]"), ("[analytic]", "[]"), ("[analytic]", "analytic"),
                         ("delta: 0.059", "delta: 1e400"), ("delta: 0.059", "delta: -0.059"),
                         ("delta: 0.059", "delta: .nan"), ("surface: rubber", "surface: ice_rink"),
                         ("object: " + obj, "object: no_such_object.yaml"), ("object: " + obj, "object: /dev/zero"),
                         ("object: " + obj, "object: ''"), ("name: hostile", "name: \"../x\""),
                         ("name: hostile", "name: \"a\\x1b\""), ("cases:", "cases: []\nx:"),
                         ("    surface: rubber\n", "    surface: rubber\n    scene: /dev/zero\n"),
                         ("    surface: rubber\n", "    surface: rubber\n    rest_edge: 99\n"),
                         ("    surface: rubber\n", "    surface: rubber\n    task: grab\n"),
                         ("    surface: rubber\n", "    surface: rubber\n    mu_ground: 1e400\n")]:
        cases.append((value, files.write(value, good.replace(field, value, 1), ".yaml")))
    late = good + "  - object: %s\n    delta: 0.059\n    surface: ice_rink\n" % obj
    cases.append(("bad last case", files.write("bad last case", late, ".yaml")))
    dup = good + "  - name: twice\n    object: %s\n    delta: 0.059\n  - name: twice\n    object: %s\n    delta: 0.059\n" % (obj, obj)
    cases.append(("duplicate case names", files.write("duplicate case names", dup, ".yaml")))
    cases += yaml_files(files, good)
    return cases


def trajectory_csv_cases(files, good_csv):
    lines = good_csv.split(b"\n")
    header, rows = lines[0], [r for r in lines[1:] if r]
    out = [("empty", b""), ("header only", header + b"\n"), ("no header", b"\n".join(rows) + b"\n"),
           ("nan cell", header + b"\n" + rows[0].replace(b"0.000000", b"nan", 1) + b"\n"),
           ("1e400 cell", header + b"\n" + rows[0].replace(b"0.000000", b"1e400", 1) + b"\n"),
           ("short row", header + b"\n" + rows[0].rsplit(b",", 1)[0] + b"\n"),
           ("time backwards", header + b"\n" + b"\n".join(reversed(rows[:5])) + b"\n"),
           ("text cell", header + b"\n" + rows[0].replace(b"0.000000", b"abc", 1) + b"\n"),
           ("not utf8", header + b"\n\xff\xfe\n"), ("nul", header + b"\n\0\n"), ("binary", bytes(range(256))),
           ("fingers far", header + b"\n" + b"\n".join(r.replace(b"-0.0295", b"-5.0295") for r in rows) + b"\n"),
           ("many blank lines", header + b"\n" + b"\n" * 1000000),
           ("truncated", good_csv[: len(good_csv) // 2]), ("columns renamed", good_csv.replace(b"finger1_x_m", b"f1x", 1))]
    return [(name, files.write(name, data, ".csv")) for name, data in out]


def special_paths(tmp):
    """Paths that are not regular files, and one that does not exist."""
    fifo = os.path.join(tmp, "fifo.yaml")
    os.mkfifo(fifo)
    folder = os.path.join(tmp, "folder.yaml")
    os.mkdir(folder)
    return [("missing", os.path.join(tmp, "missing.yaml"), {66}, "no such file"),
            ("fifo", fifo, {66}, "is not a regular file (a FIFO)"),
            ("folder", folder, {66}, "is not a regular file (a directory)"),
            ("device", "/dev/zero", {66}, "is not a regular file (a device)"), ("empty name", "", {64}, "needs a file name")]


def build_cases(tmp, good_plan, good_csv):
    cases = []
    plan_dir = os.path.join(tmp, "plans")
    os.mkdir(plan_dir)
    with open(good_plan, "rb") as f:
        good_text = f.read()
    for name, path, verify_exit in plan_files(Files(plan_dir), good_text):
        # A changed number may leave a valid plan; every other case is not one.
        replay_exit = {0, 1, 65} if 0 in verify_exit else {65}
        cases.append(Case("plan file: verify", ["verify", path], path, verify_exit))
        cases.append(Case("plan file: render", ["render", path, "-o", "@OUT/p.svg"], path, {0, 65}))
        cases.append(Case("plan file: trajectory", ["trajectory", path, "-o", "@OUT/p.csv"], path, replay_exit))
        cases.append(Case("plan file: simulate", ["simulate", path, "--noise", "none"], path, replay_exit))
    obj_dir = os.path.join(tmp, "objects")
    os.mkdir(obj_dir)
    os.mkdir(os.path.join(obj_dir, "meshdir.stl"))
    os.mkfifo(os.path.join(obj_dir, "fifo.stl"))
    with open(os.path.join(obj_dir, "garbage.off"), "wb") as f:
        f.write(b"OFF\n3 1 0\n0 0 0\n1 0 0\n")
    for name, path in object_cases(Files(obj_dir)):
        cases.append(Case("object file: inspect", ["inspect", path, "--delta", "0.03"], path, {0, 65, 66}))
        cases.append(Case("object file: plan", ["plan", path, "--delta", "0.03", "-o", "@OUT/p.json"], path,
                          {0, 1, 65, 66}))
    scene_dir = os.path.join(tmp, "scenes")
    os.mkdir(scene_dir)
    for name, path in scene_cases(Files(scene_dir)):
        cases.append(Case("scene file: plan", ["plan", OBJECT, "--delta", "0.059", "--scene", path, "-o", "@OUT/p.json"],
                          path, {0, 1} if name in ("start_x=-0", "start_x=1e-320") else {65, 66}))
    arm_dir = os.path.join(tmp, "arms")
    os.mkdir(arm_dir)
    for name, path in arm_cases(Files(arm_dir)):
        cases.append(Case("arm file: trajectory", ["trajectory", good_plan, "--arm", path, "-o", "@OUT/t.csv"], path,
                          {65, 66}))
        cases.append(Case("arm file: plan", ["plan", OBJECT, "--delta", "0.059", "--arm", path, "-o", "@OUT/p.json"],
                          path, {65, 66}))
    suite_dir = os.path.join(tmp, "suites")
    os.mkdir(suite_dir)
    for name, path in suite_cases(Files(suite_dir)):
        cases.append(Case("suite file: bench", ["bench", path, "-o", "@OUT/bench"], path, {65, 66}))
        cases.append(Case("suite file: simulate", ["simulate", "--suite", path, "-o", "@OUT/sim"], path, {65, 66}))
    csv_dir = os.path.join(tmp, "csv")
    os.mkdir(csv_dir)
    for name, path in trajectory_csv_cases(Files(csv_dir), good_csv):
        cases.append(Case("trajectory file: simulate", ["simulate", good_plan, "--trajectory", path, "--noise", "none"],
                          path, {65, 66} if name != "many blank lines" else {65}))
    # Special files in every file-valued place.
    special = os.path.join(tmp, "special")
    os.mkdir(special)
    for name, path, code, word in special_paths(special):
        fault = path or None
        for args in (["verify", path], ["render", path, "-o", "@OUT/p.svg"], ["trajectory", path, "-o", "@OUT/t.csv"],
                     ["simulate", path], ["inspect", path], ["plan", path, "--delta", "0.05", "-o", "@OUT/p.json"],
                     ["plan", OBJECT, "--delta", "0.059", "--scene", path, "-o", "@OUT/p.json"],
                     ["plan", OBJECT, "--delta", "0.059", "--arm", path, "-o", "@OUT/p.json"],
                     ["trajectory", good_plan, "--arm", path, "-o", "@OUT/t.csv"],
                     ["simulate", good_plan, "--trajectory", path, "--noise", "none"],
                     ["bench", path, "-o", "@OUT/bench"], ["simulate", "--suite", path, "-o", "@OUT/sim"],
                     ["simulate", "--suite", os.path.join(DATA, "benchmarks/smoke.yaml"), "--paper", path, "-o", "@OUT/sim"]):
            cases.append(Case("special file (%s)" % name, args, fault, code, [word]))
    # Empty output names.
    for args in (["plan", OBJECT, "--delta", "0.059", "-o", ""], ["plan", OBJECT, "--delta", "0.059", "--svg", ""],
                 ["render", good_plan, "-o", ""], ["trajectory", good_plan, "-o", ""], ["bench", OBJECT, "-o", ""],
                 ["simulate", "--suite", OBJECT, "-o", ""]):
        cases.append(Case("empty output name", args, None, {64}, ["needs a file name"]))
    cases += flag_cases(good_plan)
    cases += over_input_cases(tmp)
    return cases


def over_input_cases(tmp):
    """Outputs that are an input, the mesh an object file names included (exit 64, the
    input untouched: run_case compares the folder, and main() the bytes)."""
    folder = os.path.join(tmp, "over")
    os.mkdir(folder)
    mesh = os.path.join(folder, "cyl.stl")
    shutil.copy(os.path.join(DATA, "meshes/cylinder.stl"), mesh)
    obj = os.path.join(folder, "cyl.yaml")
    with open(obj, "w") as f:
        f.write("name: cyl\nmass: 0.1\nshape:\n  mesh: cyl.stl\n  units: mm\n")
    suite = os.path.join(folder, "suite.yaml")
    with open(suite, "w") as f:
        f.write("name: over\ntime: 0.5\nruns: 1\nplanners: [analytic]\ncases:\n  - name: cyl\n    object: cyl.yaml\n"
                "    delta: 0.0505\n    surface: rubber\n")
    logs = os.path.join(folder, "logs")
    os.mkdir(logs)
    os.symlink(mesh, os.path.join(logs, "cyl.log"))  # the case's log is the mesh
    reports = os.path.join(folder, "reports")
    os.mkdir(reports)
    os.symlink(mesh, os.path.join(reports, "over_simulation.svg"))
    plan = ["plan", obj, "--delta", "0.0505"]
    return [Case("output over input", plan + ["-o", mesh], None, {64}, ["cyl.stl", "mesh"]),
            Case("output over input", plan + ["--svg", mesh], None, {64}, ["cyl.stl", "mesh"]),
            Case("output over input", plan + ["-o", obj], None, {64}, ["cyl.yaml"]),
            Case("output over input", ["bench", suite, "-o", logs], None, {64}, ["cyl.log", "mesh"]),
            Case("output over input", ["simulate", "--suite", suite, "-o", reports], None, {64}, ["mesh"])]


def flag_cases(good_plan):
    """Flags at (exit 0 or 1) and beyond (64 or 65) each cap."""
    smoke = os.path.join(DATA, "benchmarks/smoke.yaml")
    plan = ["plan", OBJECT, "--delta", "0.059", "-o", "@OUT/p.json"]
    ok, bad = {0, 1}, {64, 65}
    table = [
        (plan + ["--time", "1e6"], ok), (plan + ["--time", "1000001"], bad), (plan + ["--time", "0"], bad),
        (plan + ["--time", "-1"], bad), (plan + ["--time", "nan"], bad), (plan + ["--time", "1e400"], bad),
        (["plan", OBJECT, "--delta", "1e400"], bad), (["plan", OBJECT, "--delta", "-0"], bad),
        (["plan", OBJECT, "--delta", "1e-320"], bad), (["plan", OBJECT, "--delta", "nan"], bad),
        (["plan", OBJECT, "--delta", "1.0001"], bad), (["plan", OBJECT, "--delta", "x"], bad),
        (plan + ["--seed", str(MAX_SEED)], ok), (plan + ["--seed", str(MAX_SEED + 1)], bad),
        (plan + ["--seed", "-1"], bad), (plan + ["--seed", "0x10"], bad), (plan + ["--seed", "1e3"], bad),
        (plan + ["--rest-edge", "-2"], bad), (plan + ["--rest-edge", "99"], bad),
        (plan + ["--rest-edge", "99999999999"], bad), (plan + ["--mu-ground", "1e400"], bad),
        (plan + ["--mu-ground", "11"], bad), (plan + ["--mu-finger", "-0.1"], bad),
        (plan + ["--finger-radius", "1"], bad), (plan + ["--tip-clearance", "0.0051"], bad),
        (plan + ["--lift-height", "2"], bad), (plan + ["--hold-stiffness", "0"], bad),
        (plan + ["--max-grip-force", "-1"], bad), (plan + ["--planner", "ompl:NOPE"], bad),
        (plan + ["--surface", "ice_rink"], bad), (plan + ["--surface", "\x1b[31m"], bad),
        (["plan", OBJECT, "--delta", "0.059", "-o", OBJECT], {64}),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--rate", "1e4"], {0}),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--rate", "10001"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--rate", "0.5"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--rate", "nan"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--rate", "1", "--max-speed", "1e-4"], {0, 1}),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--max-speed", "9e-5"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--max-speed", "1e-300"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--max-accel", "-1"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--max-angular-speed", "0"], bad),
        (["trajectory", good_plan, "-o", "@OUT/t.csv", "--max-angular-accel", "nan"], bad),
        (["trajectory", good_plan, "-o", good_plan], {64}),
        (["render", good_plan, "-o", "@OUT/p.svg", "--frames", "2"], {0}),
        (["render", good_plan, "-o", "@OUT/p.svg", "--frames", "2000"], {0}),
        (["render", good_plan, "-o", "@OUT/p.svg", "--frames", "1"], bad),
        (["render", good_plan, "-o", "@OUT/p.svg", "--frames", "2001"], bad),
        (["render", good_plan, "-o", "@OUT/p.svg", "--animate", "--frames", "2000"], {0}),
        (["render", good_plan, "-o", good_plan], {64}),
        (["simulate", good_plan, "--trials", "0"], bad), (["simulate", good_plan, "--trials", "1000001"], bad),
        (["simulate", good_plan, "--trials", "-1"], bad), (["simulate", good_plan, "--trials", "1e9"], bad),
        (["simulate", good_plan, "--threads", "257"], bad), (["simulate", good_plan, "--threads", "-1"], bad),
        (["simulate", good_plan, "--time-scale", "0.5"], bad), (["simulate", good_plan, "--time-scale", "101"], bad),
        (["simulate", good_plan, "--screen", "1"], bad), (["simulate", good_plan, "--mount-stiffness", "99"], bad),
        (["simulate", good_plan, "--mount-rotation-stiffness", "101"], bad),
        (["simulate", good_plan, "--noise", "com=0.051"], bad), (["simulate", good_plan, "--noise", "finger=1e300"], bad),
        (["simulate", good_plan, "--noise", "mass=1"], bad), (["simulate", good_plan, "--noise", "mass=-0.5"], bad),
        (["simulate", good_plan, "--noise", "mu_ground=nan"], bad), (["simulate", good_plan, "--noise", "colour=1"], bad),
        (["simulate", good_plan, "--noise", "\x1b"], bad), (["simulate", good_plan, "--seed", "-1"], bad),
        (["simulate", good_plan, "--noise", "none", "--seed", str(MAX_SEED)], {0, 1}),
        (["simulate", "--suite", smoke, "-o", "@OUT/sim", "--trials", "400000"], bad),
        (["simulate", "--suite", smoke, "-o", "@OUT/sim", "--screen", "1000001"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--shard", "0/1"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--shard", "2/1"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--shard", "1/1000001"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--shard", "1/99999999999"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--shard", "-1/2"], bad),
        (["bench", smoke, "-o", "@OUT/bench", "--seed", str(MAX_SEED + 1)], bad),
        (["bench", smoke, "-o", smoke], {64, 66}),
        (["inspect", OBJECT, "--delta", "nan"], bad), (["inspect", OBJECT, "--mu-finger", "-1"], bad),
        (["nosuchcommand"], {64}), (["verify"], {64}), (["verify", good_plan, "--colour"], {64}),
    ]
    # A refused flag is named in the error.
    return [Case("flag", args, args[-2] if expect == bad and args[-2].startswith("--") else None, expect)
            for args, expect in table]


def main():
    tmp = tempfile.mkdtemp(prefix="tippick_hostile_")
    try:
        good_plan = os.path.join(tmp, "good.json")
        subprocess.run([TIPPICK, "plan", OBJECT, "--delta", "0.059", "-o", good_plan], check=True,
                       capture_output=True)
        good_csv_path = os.path.join(tmp, "good.csv")
        subprocess.run([TIPPICK, "trajectory", good_plan, "-o", good_csv_path], check=True, capture_output=True)
        with open(good_csv_path, "rb") as f:
            good_csv = f.read()
        cases = build_cases(tmp, good_plan, good_csv)
        if "--list" in sys.argv:
            for c in cases:
                print(c.kind, c.args)
            return 0

        def one(k):
            scratch = os.path.join(tmp, "run%d" % k)
            os.makedirs(os.path.join(scratch, "out"), exist_ok=True)
            return run_case(cases[k], scratch)

        # Two at a time: the machine is shared. Each case's scratch folder is its own.
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(one, range(len(cases))))
        failed = {}
        for case, problems in zip(cases, results):
            for problem in problems:
                failed[case.kind] = failed.get(case.kind, 0) + 1
                print("FAIL [%s] tippick %s: %s" % (case.kind, " ".join(repr(a) if not a or " " in a else a
                                                                          for a in case.args)[:300], problem))
        with open(os.path.join(DATA, "meshes/cylinder.stl"), "rb") as a, open(os.path.join(tmp, "over/cyl.stl"), "rb") as b:
            if a.read() != b.read():
                failed["output over input"] = failed.get("output over input", 0) + 1
                print("FAIL [output over input] the mesh was overwritten")
        print("hostile cases: %d run, %d failed" % (len(cases), sum(failed.values())))
        for kind, count in sorted(failed.items()):
            print("  %4d %s" % (count, kind))
        return 1 if failed else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
