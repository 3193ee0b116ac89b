#!/usr/bin/env python3
"""End-to-end runs of `tippick execute --mode trajectory` against `tippick armsim` over
a real pseudo-terminal (ctest label `e2e`).

Usage: e2e_test.py TIPPICK SOURCE_DIR WORK_DIR

1. Plans bundled objects with the bundled arm (OMPL RRT, seed 1, as a user would) and
   executes each against armsim: execute exits 0, armsim reports the object lifted,
   no motor was asked for more than the arm's torque limit, and coast reached both
   modules when execute ended.
2. An IQUART client written from the public protocol (iquart_probe.py, no shared code)
   gets valid replies from armsim.
3. SIGINT mid-motion: coast, exit 130 within 3 s, the log written.
4. Faults: silence-after stops execute within 3 s with exit 69 and coast sent;
   corrupt and drop either complete or stop safely (exit 0, 1 or 69, coast sent, within
   the torque limit).
"""
import json
import os
import signal
import subprocess
import sys
import time

TORQUE_LIMIT = 0.5  # N m, data/arms/dd_arm.yaml
# Bundled Table I objects, and a test object the planners were never tuned on.
OBJECTS = [("data/objects/cylinder.yaml", 0.0505), ("data/objects/metal_bar.yaml", 0.0255),
           ("data/objects/oil_can.yaml", 0.0605), ("data/objects/pencil_case.yaml", 0.0405),
           ("tests/data/objects/u_shape.yaml", 0.04)]
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


class ArmSim:
    """armsim in the background: its pty path, then its report when stopped."""

    def __init__(self, tippick, plan, arm, report, fault=None, seed=1):
        args = [tippick, "armsim", "--plan", plan, "--arm", arm, "--report", report, "--seed", str(seed)]
        if fault:
            args += ["--fault", fault]
        self.report_path = report
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        if not line.startswith("pty: "):
            raise RuntimeError("armsim did not print its pty: %r %s" % (line, self.proc.stderr.read()))
        self.pty = line[5:].strip()

    def stop(self):
        self.proc.send_signal(signal.SIGINT)
        self.proc.wait(timeout=20)
        with open(self.report_path) as f:
            return json.load(f)


def execute(tippick, plan, arm, pty, work, name):
    log = os.path.join(work, name + ".csv")
    start = time.monotonic()
    run = subprocess.run([tippick, "execute", plan, "--port", pty, "--arm", arm, "--mode", "trajectory",
                          "--log", log, "--plot", os.path.join(work, name + ".svg")],
                         capture_output=True, text=True, timeout=120)
    return run, time.monotonic() - start, log


def last_sample_time(log):
    with open(log) as f:
        rows = f.read().splitlines()
    return float(rows[-1].split(",")[0]) if len(rows) > 1 else 0.0


def plan_object(tippick, source, work, path, delta):
    name = os.path.splitext(os.path.basename(path))[0]
    plan = os.path.join(work, name + ".json")
    run = subprocess.run([tippick, "plan", os.path.join(source, path), "--delta",
                          str(delta), "--surface", "rubber", "--arm", os.path.join(source, "data/arms/dd_arm.yaml"),
                          "--planner", "ompl:RRT", "--seed", "1", "-o", plan], capture_output=True, text=True)
    check(run.returncode == 0, "plan %s with the arm: %s" % (name, run.stdout.strip()[-120:]))
    return plan if run.returncode == 0 else None


def lift_cases(tippick, arm, work, plans):
    for name, plan in plans.items():
        sim = ArmSim(tippick, plan, arm, os.path.join(work, name + ".report.json"))
        run, took, _ = execute(tippick, plan, arm, sim.pty, work, name)
        report = sim.stop()
        check(run.returncode == 0, "%s: execute exits 0 in %.1f s (%s)" % (name, took, (run.stdout + run.stderr).strip()[-160:]))
        check(report["lifted"], "%s: armsim reports the object lifted (highest %.1f mm)" % (name, 1000 * report["max_lift_height_m"]))
        check(max(report["max_torque_nm"]) <= TORQUE_LIMIT, "%s: torques asked %s N m <= %.1f" % (name, report["max_torque_nm"], TORQUE_LIMIT))
        check(all(report["coast_received"]), "%s: coast reached both modules" % name)
        check(report["packets"]["bad"] == 0, "%s: %d good frames, none bad" % (name, report["packets"]["good"]))


def probe_case(tippick, source, arm, work, plan):
    sim = ArmSim(tippick, plan, arm, os.path.join(work, "probe.report.json"))
    probe = subprocess.run([sys.executable, os.path.join(source, "tests/hardware/iquart_probe.py"), sim.pty, "--coast"],
                           capture_output=True, text=True, timeout=30)
    report = sim.stop()
    check(probe.returncode == 0, "an outside IQUART client gets every reply: " + probe.stdout.strip())
    check(all(report["coast_received"]), "armsim took the outside client's ctrl_coast")


def fault_cases(tippick, arm, work, plan):
    sim = ArmSim(tippick, plan, arm, os.path.join(work, "silence.report.json"), fault="silence-after:3")
    run, took, log = execute(tippick, plan, arm, sim.pty, work, "silence")
    report = sim.stop()
    stopped_after = took - 3.0
    check(run.returncode == 69, "silence-after:3: execute exits 69 (%d): %s" % (run.returncode, run.stderr.strip()[-140:]))
    check(took < 3.0 + 3.0, "silence-after:3: stopped %.2f s after the line went silent (< 3 s)" % stopped_after)
    check(all(report["coast_received"]), "silence-after:3: coast reached both modules")
    for fault in ["corrupt:0.05", "drop:0.05", "corrupt:0.5", "drop:0.3,delay:20", "delay:300"]:
        sim = ArmSim(tippick, plan, arm, os.path.join(work, "fault.report.json"), fault=fault)
        run, took, _ = execute(tippick, plan, arm, sim.pty, work, "fault")
        report = sim.stop()
        outcome = "completed, lifted" if run.returncode == 0 and report["lifted"] else "stopped (exit %d)" % run.returncode
        check(run.returncode in (0, 1, 69), "%s: %s in %.1f s: %s" % (fault, outcome, took, (run.stdout + run.stderr).strip()[-120:]))
        check(run.returncode != 0 or report["lifted"], "%s: a run that completes lifts the object" % fault)
        check(max(report["max_torque_nm"]) <= TORQUE_LIMIT, "%s: torques asked %s N m <= %.1f" % (fault, report["max_torque_nm"], TORQUE_LIMIT))
        check(all(report["coast_received"]), "%s: coast reached both modules" % fault)


def signal_case(tippick, arm, work, plan):
    """SIGINT to execute mid-motion: coast, exit 130, the log written."""
    sim = ArmSim(tippick, plan, arm, os.path.join(work, "sigint.report.json"))
    log = os.path.join(work, "sigint.csv")
    run = subprocess.Popen([tippick, "execute", plan, "--port", sim.pty, "--arm", arm, "--mode", "trajectory",
                            "--log", log], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    sent = time.monotonic()
    run.send_signal(signal.SIGINT)
    _, err = run.communicate(timeout=30)
    took = time.monotonic() - sent
    report = sim.stop()
    check(run.returncode == 130, "SIGINT: execute exits 130 (%d): %s" % (run.returncode, err.strip()[-120:]))
    check(took < 3.0, "SIGINT: stopped %.2f s after the signal (< 3 s)" % took)
    check(all(report["coast_received"]), "SIGINT: coast reached both modules")
    check(os.path.exists(log) and last_sample_time(log) > 1.0, "SIGINT: the log of the run so far is written")


def main():
    tippick, source, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    arm = os.path.join(source, "data/arms/dd_arm.yaml")
    plans = {}
    for path, delta in OBJECTS:
        plan = plan_object(tippick, source, work, path, delta)
        if plan:
            plans[os.path.splitext(os.path.basename(path))[0]] = plan
    lift_cases(tippick, arm, work, plans)
    first = next(iter(plans.values()))
    probe_case(tippick, source, arm, work, first)
    fault_cases(tippick, arm, work, first)
    signal_case(tippick, arm, work, first)
    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
