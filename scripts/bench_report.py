#!/usr/bin/env python3
"""Writes one self-contained HTML report of a tippick benchmark database.

Usage: bench_report.py DB -o REPORT.html [--title T]

DB is the SQLite database that ompl_benchmark_statistics makes from the OMPL
benchmark logs of `tippick bench` (docs/benchmarking.md). Per experiment (one per
case) and planner the report gives the runs, the success rate (`solved`), the
verified rate (`verified`), the distribution of the `time` column (a box plot on a
log axis with every run drawn, unsolved runs marked), the median time and, where
the logs have them, the medians of `steps`, `regrasps` and `waypoints` and the least
`min_margin`; then a summary over all cases per planner. Inline CSS and SVG, no
JavaScript, nothing fetched; the same database always gives the same bytes.

Python 3 standard library only. Exit codes as tippick's (docs/spec/cli.md):
0 written, 64 usage error, 65 not a (complete) benchmark database, 66 DB missing
or unreadable, 73 the report cannot be written, 70 internal error. Every error is
one line on stderr.
"""

import argparse
import html
import math
import os
import pathlib
import sqlite3
import sys

PROG = "bench_report.py"
EX_USAGE, EX_DATAERR, EX_NOINPUT, EX_SOFTWARE, EX_CANTCREAT = 64, 65, 66, 70, 73

# Columns every OMPL benchmark database has; others in `experiments` are the
# experiment parameters of the logs (shown per case).
STANDARD_EXPERIMENT_COLUMNS = {
    "id", "name", "totaltime", "timelimit", "memorylimit", "runcount", "version",
    "hostname", "cpuinfo", "date", "seed", "setup"}
EXTRA_RUN_COLUMNS = ("verified", "steps", "regrasps", "waypoints", "min_margin")


class Failure(Exception):
    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


def die(code, message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(code)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        die(EX_USAGE, f"{message} (usage: {PROG} DB -o REPORT.html [--title T])")


# --- reading -------------------------------------------------------------------

def display_planner(name):
    """OMPL's planner name in the log -> the name tippick's suite files use."""
    for prefix in ("control_", "geometric_"):
        if name.startswith(prefix):
            name = name[len(prefix):]
            break
    if name == "analytic" or name.startswith("ompl:"):
        return name
    return "ompl:" + name


def planner_order(name):
    return (0 if name == "analytic" else 1, name)


def as_float(value):
    if value is None:
        return None
    try:
        x = float(value)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def as_bool(value):
    x = as_float(value)
    return x is not None and x != 0


def open_db(path):
    p = pathlib.Path(path)
    if not p.exists():
        raise Failure(EX_NOINPUT, f"{path}: no such file")
    if p.is_dir():
        raise Failure(EX_NOINPUT, f"{path}: is a directory, not a database file")
    try:
        with open(p, "rb") as f:
            head = f.read(16)
    except OSError as e:
        raise Failure(EX_NOINPUT, f"{path}: cannot read: {e.strerror}")
    if head != b"SQLite format 3\x00":
        what = "empty file" if not head else "not an SQLite database"
        raise Failure(EX_DATAERR, f"{path}: {what} (make one with "
                      "ompl_benchmark_statistics LOG... -d DB)")
    try:
        return sqlite3.connect(p.resolve().as_uri() + "?mode=ro", uri=True)
    except sqlite3.Error as e:
        raise Failure(EX_NOINPUT, f"{path}: cannot open: {e}")


def columns(cur, table):
    return [row[1] for row in cur.execute(f'PRAGMA table_info("{table}")')]


def read_db(path):
    con = open_db(path)
    try:
        cur = con.cursor()
        tables = {row[0] for row in cur.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
        for t in ("experiments", "plannerConfigs", "runs"):
            if t not in tables:
                raise Failure(EX_DATAERR, f"{path}: not an OMPL benchmark database: "
                              f"no table '{t}'")
        need = {"experiments": ("id", "name", "timelimit"),
                "plannerConfigs": ("id", "name"),
                "runs": ("experimentid", "plannerid", "solved", "time")}
        have = {t: columns(cur, t) for t in need}
        for t, cols in need.items():
            for c in cols:
                if c not in have[t]:
                    raise Failure(EX_DATAERR, f"{path}: table '{t}' has no column '{c}'")
        exp_cols = have["experiments"]
        shown = [c for c in ("timelimit", "memorylimit", "runcount", "version",
                             "hostname", "date", "seed") if c in exp_cols]
        params = sorted(c for c in exp_cols if c not in STANDARD_EXPERIMENT_COLUMNS)
        experiments = {}
        for row in cur.execute(
                "SELECT id, name, " + ", ".join(f'"{c}"' for c in shown + params)
                + " FROM experiments ORDER BY id"):
            info = dict(zip(shown, row[2:2 + len(shown)]))
            info["params"] = list(zip(params, row[2 + len(shown):]))
            experiments[row[0]] = (str(row[1]), info)
        planners = {row[0]: display_planner(str(row[1])) for row in cur.execute(
            "SELECT id, name FROM plannerConfigs")}
        extras = [c for c in EXTRA_RUN_COLUMNS if c in have["runs"]]
        runs = cur.execute(
            "SELECT experimentid, plannerid, solved, time"
            + "".join(f', "{c}"' for c in extras) + " FROM runs ORDER BY id").fetchall()
    except sqlite3.DatabaseError as e:
        raise Failure(EX_DATAERR, f"{path}: corrupt or unreadable database: {e}")
    finally:
        con.close()
    if not runs:
        raise Failure(EX_DATAERR, f"{path}: the database holds no runs")

    cases = {}  # case name -> {"info": ..., "logs": n, "planners": {name: [run]}}
    for eid, (name, info) in experiments.items():
        case = cases.setdefault(name, {"info": info, "logs": 0, "planners": {}})
        case["logs"] += 1
    for row in runs:
        eid, pid = row[0], row[1]
        if eid not in experiments or pid not in planners:
            raise Failure(EX_DATAERR, f"{path}: a run refers to a missing experiment "
                          "or planner")
        run = {"solved": as_bool(row[2]), "time": as_float(row[3])}
        for c, v in zip(extras, row[4:]):
            run[c] = (None if v is None else as_bool(v)) if c == "verified" else as_float(v)
        cases[experiments[eid][0]]["planners"].setdefault(planners[pid], []).append(run)
    return cases, extras


# --- statistics ----------------------------------------------------------------

def quantile(sorted_values, q):
    """Linear interpolation between order statistics (numpy's default)."""
    n = len(sorted_values)
    pos = q * (n - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, n - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (pos - lo)


def median(values):
    values = sorted(v for v in values if v is not None)
    return quantile(values, 0.5) if values else None


def stats(runs, extras):
    times = sorted(r["time"] for r in runs if r["time"] is not None)
    s = {
        "runs": len(runs),
        "solved": sum(r["solved"] for r in runs),
        "median": quantile(times, 0.5) if times else None,
        "median_solved": median(r["time"] for r in runs if r["solved"]),
        "quartiles": ([quantile(times, q) for q in (0.0, 0.25, 0.5, 0.75, 1.0)]
                      if times else None),
    }
    if "verified" in extras:
        s["verified"] = sum(1 for r in runs if r.get("verified"))
    for c in ("steps", "regrasps", "waypoints"):
        if c in extras:
            s[c] = median(r.get(c) for r in runs)
    if "min_margin" in extras:
        m = [r["min_margin"] for r in runs if r.get("min_margin") is not None]
        s["min_margin"] = (min(m), median(m)) if m else None
    return s


# --- formatting ----------------------------------------------------------------

def esc(text):
    return html.escape(str(text), quote=True)


def fmt_g(x, digits=3):
    if x is None:
        return "\u2014"
    s = f"{x:.{digits}g}"
    return "0" if s in ("-0", "0") else s


def fmt_time(t):
    if t is None:
        return "\u2014"
    if t < 1e-3:
        return f"{fmt_g(t * 1e6)} \u00b5s"
    if t < 1.0:
        return f"{fmt_g(t * 1e3)} ms"
    return f"{fmt_g(t)} s"


def fmt_rate(k, n):
    return f"{k}/{n} ({100.0 * k / n:.0f}%)" if n else "\u2014"


def fmt_mm(metres):
    return "\u2014" if metres is None else f"{fmt_g(metres * 1e3)} mm"


def rate_colour(k, n):
    """Overview matrix: pale red for none solved, pale to full green for some to all."""
    if not n or not k:
        return "#f4cccc"
    f = k / n
    lo, hi = (232, 245, 232), (120, 200, 120)
    return "#" + "".join(f"{round(a + f * (b - a)):02x}" for a, b in zip(lo, hi))


# --- the time plot (inline SVG, presentation attributes only so that it also
# renders on its own, e.g. with rsvg-convert) -------------------------------------

def time_plot(case_name, planner_names, per_planner, timelimit):
    times = [r["time"] for p in planner_names for r in per_planner[p]
             if r["time"] is not None and r["time"] > 0]
    hi_t = max(times + ([timelimit] if timelimit else []) or [1.0])
    lo_t = min(times) if times else hi_t / 1000
    # whole decades, labelled; the axis runs a little past them on both sides, so
    # runs just over the time limit (OMPL stops a planner only after the limit)
    # need no extra decade
    lo_e = math.floor(math.log10(lo_t))
    hi_e = math.ceil(math.log10(hi_t) - 0.1)
    if hi_e - lo_e < 2:
        lo_e = hi_e - 2
    ax_lo, ax_hi = lo_e - 0.04, hi_e + 0.1
    left, right, top, row_h = 120, 92, 14, 30
    width = 800
    plot_w = width - left - right
    height = top + row_h * len(planner_names) + 66

    def x_of(t):
        e = math.log10(t) if t is not None and t > 0 else ax_lo
        return left + plot_w * (min(max(e, ax_lo), ax_hi) - ax_lo) / (ax_hi - ax_lo)

    def f1(v):
        return f"{v:.1f}"

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="DejaVu Sans, Arial, sans-serif" '
           f'font-size="12" role="img" aria-label="{esc("planning time per run, " + case_name)}">',
           f'<rect x="0" y="0" width="{width}" height="{height}" fill="#ffffff"/>']
    axis_y = top + row_h * len(planner_names)
    for i in range(1, len(planner_names), 2):  # row bands under everything else
        out.append(f'<rect x="{left}" y="{top + row_h * i}" width="{plot_w}" '
                   f'height="{row_h}" fill="#f2f4f7"/>')
    # grid: decades (labelled) and 2..9 (light)
    for e in range(lo_e, hi_e + 1):
        x = x_of(10.0 ** e)
        out.append(f'<line x1="{f1(x)}" y1="{top}" x2="{f1(x)}" y2="{axis_y}" '
                   'stroke="#bbbbbb" stroke-width="1"/>')
        out.append(f'<text x="{f1(x)}" y="{axis_y + 16}" text-anchor="middle" '
                   f'fill="#333333">{esc(fmt_time(10.0 ** e))}</text>')
        if e < hi_e:
            for k in range(2, 10):
                xm = x_of(k * 10.0 ** e)
                out.append(f'<line x1="{f1(xm)}" y1="{top}" x2="{f1(xm)}" y2="{axis_y}" '
                           'stroke="#eeeeee" stroke-width="1"/>')
    out.append(f'<line x1="{left}" y1="{axis_y}" x2="{left + plot_w}" y2="{axis_y}" '
               'stroke="#333333" stroke-width="1"/>')
    out.append(f'<text x="{left + plot_w / 2:.1f}" y="{axis_y + 32}" text-anchor="middle" '
               'fill="#333333">planning time per run (log scale)</text>')
    if timelimit:
        xl = x_of(timelimit)
        out.append(f'<line x1="{f1(xl)}" y1="{top - 6}" x2="{f1(xl)}" y2="{axis_y}" '
                   'stroke="#c0392b" stroke-width="1.5" stroke-dasharray="5,3"/>')
        out.append(f'<text x="{f1(xl - 4)}" y="{top + 2}" text-anchor="end" font-size="11" '
                   f'fill="#c0392b">limit {esc(fmt_time(timelimit))}</text>')
    for i, p in enumerate(planner_names):
        runs = per_planner[p]
        yc = top + row_h * i + row_h / 2
        out.append(f'<text x="{left - 8}" y="{yc + 4:.1f}" text-anchor="end" '
                   f'fill="#111111">{esc(p)}</text>')
        ts = sorted(r["time"] for r in runs if r["time"] is not None)
        if ts:
            q0, q1, q2, q3, q4 = (x_of(quantile(ts, q)) for q in (0, .25, .5, .75, 1))
            out.append(f'<line x1="{f1(q0)}" y1="{yc:.1f}" x2="{f1(q4)}" y2="{yc:.1f}" '
                       'stroke="#555555" stroke-width="1"/>')
            for xw in (q0, q4):
                out.append(f'<line x1="{f1(xw)}" y1="{yc - 5:.1f}" x2="{f1(xw)}" '
                           f'y2="{yc + 5:.1f}" stroke="#555555" stroke-width="1"/>')
            out.append(f'<rect x="{f1(q1)}" y="{yc - 9:.1f}" width="{f1(max(q3 - q1, 1.0))}" '
                       'height="18" fill="#d6e4f0" stroke="#2c5d8a" stroke-width="1"/>')
            out.append(f'<line x1="{f1(q2)}" y1="{yc - 11:.1f}" x2="{f1(q2)}" '
                       f'y2="{yc + 11:.1f}" stroke="#10304d" stroke-width="2.5"/>')
        unsolved = sum(1 for r in runs if not r["solved"])
        if unsolved:
            out.append(f'<text x="{left + plot_w + 8}" y="{yc + 4:.1f}" font-size="11" '
                       f'fill="#c0392b">{unsolved} not solved</text>')
        for j, r in enumerate(runs):
            if r["time"] is None:
                continue
            x = x_of(r["time"])
            y = yc + ((j * 7) % 13 - 6) * 0.9  # deterministic jitter, +-5.4 px
            if not r["solved"]:
                out.append(f'<path d="M{x - 4:.1f},{y - 4:.1f} L{x + 4:.1f},{y + 4:.1f} '
                           f'M{x - 4:.1f},{y + 4:.1f} L{x + 4:.1f},{y - 4:.1f}" '
                           'stroke="#c0392b" stroke-width="2" fill="none"/>')
            elif r.get("verified") is False:
                out.append(f'<circle cx="{f1(x)}" cy="{y:.1f}" r="3.6" fill="#ffffff" '
                           'stroke="#d35400" stroke-width="1.8"/>')
            else:
                out.append(f'<circle cx="{f1(x)}" cy="{y:.1f}" r="3.2" fill="#1f4e79" '
                           'fill-opacity="0.85"/>')
    # legend
    ly = axis_y + 52
    out.append(f'<circle cx="{left + 6}" cy="{ly - 4}" r="3.2" fill="#1f4e79"/>'
               f'<text x="{left + 14}" y="{ly}" fill="#333333">solved</text>')
    out.append(f'<circle cx="{left + 80}" cy="{ly - 4}" r="3.6" fill="#ffffff" '
               f'stroke="#d35400" stroke-width="1.8"/><text x="{left + 88}" y="{ly}" '
               'fill="#333333">solved, not verified</text>')
    xx = left + 232
    out.append(f'<path d="M{xx - 4},{ly - 8} L{xx + 4},{ly} M{xx - 4},{ly} L{xx + 4},{ly - 8}" '
               f'stroke="#c0392b" stroke-width="2" fill="none"/><text x="{xx + 10}" y="{ly}" '
               'fill="#333333">not solved</text>')
    out.append(f'<text x="{xx + 90}" y="{ly}" fill="#555555">box: quartiles, bar: median, '
               'whiskers: min to max</text>')
    out.append("</svg>")
    return "\n".join(out)


# --- the report ----------------------------------------------------------------

CSS = """
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 14px; color: #111;
       margin: 24px auto; max-width: 1100px; padding: 0 16px; line-height: 1.4; }
h1 { font-size: 22px; margin-bottom: 4px; }
h2 { font-size: 18px; margin-top: 32px; border-bottom: 1px solid #ccc; }
h3 { font-size: 15px; margin: 28px 0 4px; font-family: "DejaVu Sans Mono", monospace; }
table { border-collapse: collapse; margin: 8px 0; }
th, td { border: 1px solid #ccc; padding: 3px 8px; }
th { background: #eef1f4; text-align: left; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
td.planner { font-family: "DejaVu Sans Mono", monospace; }
p.meta { color: #444; margin: 2px 0; font-size: 13px; }
p.warn { color: #a04000; }
table.matrix td { text-align: center; font-variant-numeric: tabular-nums; }
table.matrix td.case { text-align: left; font-family: "DejaVu Sans Mono", monospace; }
dl { font-size: 13px; } dt { font-weight: bold; margin-top: 6px; }
dd { margin-left: 16px; }
"""


def case_table(case_name, planner_names, per_planner, extras):
    head = ['<th>planner</th>', '<th class="num">runs</th>', '<th class="num">solved</th>']
    if "verified" in extras:
        head.append('<th class="num">verified</th>')
    head += ['<th class="num">median time</th>', '<th class="num">quartiles</th>',
             '<th class="num">median time, solved</th>']
    if "steps" in extras:
        head.append('<th class="num">steps</th>')
    if "regrasps" in extras:
        head.append('<th class="num">regrasps</th>')
    if "waypoints" in extras:
        head.append('<th class="num">waypoints</th>')
    if "min_margin" in extras:
        head.append('<th class="num">min margin: least / median</th>')
    rows = ["<table>", "<tr>" + "".join(head) + "</tr>"]
    for p in planner_names:
        s = stats(per_planner[p], extras)
        attrs = f'data-case="{esc(case_name)}" data-planner="{esc(p)}"'
        q = s["quartiles"]
        cells = [f'<td class="planner">{esc(p)}</td>',
                 f'<td class="num">{s["runs"]}</td>',
                 f'<td class="num solved" {attrs}>{fmt_rate(s["solved"], s["runs"])}</td>']
        if "verified" in extras:
            cells.append(f'<td class="num verified" {attrs}>'
                         f'{fmt_rate(s["verified"], s["runs"])}</td>')
        iqr = f"{fmt_time(q[1])} \u2013 {fmt_time(q[3])}" if q else "\u2014"
        cells += [f'<td class="num">{fmt_time(s["median"])}</td>',
                  f'<td class="num">{iqr}</td>',
                  f'<td class="num">{fmt_time(s["median_solved"])}</td>']
        if "steps" in extras:
            cells.append(f'<td class="num">{fmt_g(s["steps"])}</td>')
        if "regrasps" in extras:
            cells.append(f'<td class="num">{fmt_g(s["regrasps"])}</td>')
        if "waypoints" in extras:
            cells.append(f'<td class="num">{fmt_g(s["waypoints"], 6)}</td>')
        if "min_margin" in extras:
            mm = s["min_margin"]
            text = f"{fmt_mm(mm[0])} / {fmt_mm(mm[1])}" if mm else "\u2014"
            cells.append(f'<td class="num">{text}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def case_meta(case):
    info = case["info"]
    bits = []
    if info.get("timelimit") is not None:
        bits.append(f"time limit {fmt_time(as_float(info['timelimit']))} per run")
    if info.get("memorylimit") is not None:
        bits.append(f"memory limit {fmt_g(as_float(info['memorylimit']), 6)} MB")
    if info.get("runcount") is not None:
        bits.append(f"{info['runcount']} runs per planner")
    for key, label in (("version", ""), ("hostname", "host "), ("date", "started "),
                       ("seed", "seed ")):
        if info.get(key) not in (None, ""):
            bits.append(label + str(info[key]))
    lines = [f'<p class="meta">{esc("; ".join(bits))}</p>']
    if info["params"]:
        lines.append('<p class="meta">' + esc("; ".join(
            f"{k} = {'' if v is None else v}" for k, v in info["params"])) + "</p>")
    if case["logs"] > 1:
        lines.append(f'<p class="meta warn">{case["logs"]} experiments of this name in the '
                     'database (logs loaded twice, or a case run twice); their runs are '
                     'pooled, and the header shows the first.</p>')
    return "\n".join(lines)


def summary(cases, all_planners, extras):
    head = ['<th>planner</th>', '<th class="num">cases</th>', '<th class="num">runs</th>',
            '<th class="num">solved</th>']
    if "verified" in extras:
        head.append('<th class="num">verified</th>')
    head += ['<th class="num">cases solved at least once</th>',
             '<th class="num">median of the case medians</th>']
    rows = ["<table>", "<tr>" + "".join(head) + "</tr>"]
    for p in all_planners:
        per_case = [c["planners"][p] for _, c in sorted(cases.items()) if p in c["planners"]]
        runs = [r for rs in per_case for r in rs]
        n = len(runs)
        k = sum(r["solved"] for r in runs)
        attrs = f'data-planner="{esc(p)}"'
        cells = [f'<td class="planner">{esc(p)}</td>', f'<td class="num">{len(per_case)}</td>',
                 f'<td class="num">{n}</td>',
                 f'<td class="num summary-solved" {attrs}>{fmt_rate(k, n)}</td>']
        if "verified" in extras:
            v = sum(1 for r in runs if r.get("verified"))
            cells.append(f'<td class="num summary-verified" {attrs}>{fmt_rate(v, n)}</td>')
        once = sum(1 for rs in per_case if any(r["solved"] for r in rs))
        meds = [stats(rs, ())["median"] for rs in per_case]
        cells += [f'<td class="num">{once}/{len(per_case)}</td>',
                  f'<td class="num">{fmt_time(median(meds))}</td>']
        rows.append("<tr>" + "".join(cells) + "</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def matrix(cases, all_planners, extras):
    rows = ['<table class="matrix">', "<tr><th>case</th>" + "".join(
        f"<th>{esc(p)}</th>" for p in all_planners) + "</tr>"]
    for name, case in sorted(cases.items()):
        cells = [f'<td class="case"><a href="#{esc(anchor(name))}">{esc(name)}</a></td>']
        for p in all_planners:
            runs = case["planners"].get(p)
            if not runs:
                cells.append("<td>\u2014</td>")
                continue
            n, k = len(runs), sum(r["solved"] for r in runs)
            text = f"{k}/{n}"
            if "verified" in extras:
                v = sum(1 for r in runs if r.get("verified"))
                if v != k:
                    text += f" ({v} verified)"
            cells.append(f'<td style="background:{rate_colour(k, n)}">{esc(text)}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def anchor(case_name):
    return "case-" + "".join(ch if ch.isalnum() or ch in "-_" else "-" for ch in case_name)


def report(cases, extras, title, db_name):
    all_planners = sorted({p for c in cases.values() for p in c["planners"]}, key=planner_order)
    total_runs = sum(len(rs) for c in cases.values() for rs in c["planners"].values())
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           f"<title>{esc(title)}</title>", f"<style>{CSS}</style>", "</head>", "<body>",
           f"<h1>{esc(title)}</h1>",
           f'<p class="meta">{len(cases)} cases, {len(all_planners)} planners, '
           f'{total_runs} runs; from {esc(db_name)}. '
           'Made by scripts/bench_report.py from the logs of <code>tippick bench</code> '
           '(docs/benchmarking.md).</p>',
           "<h2>Summary over all cases</h2>", summary(cases, all_planners, extras),
           "<h2>Solved runs per case</h2>", matrix(cases, all_planners, extras),
           "<h2>Cases</h2>"]
    for name, case in sorted(cases.items()):
        names = sorted(case["planners"], key=planner_order)
        out += [f'<h3 id="{esc(anchor(name))}">{esc(name)}</h3>', case_meta(case),
                case_table(name, names, case["planners"], extras),
                time_plot(name, names, case["planners"], as_float(case["info"].get("timelimit")))]
    out += ["<h2>What the columns mean</h2>", "<dl>",
            "<dt>solved</dt><dd>OMPL's <code>solved</code>: runs that found an exact "
            "solution within the time limit (approximate solutions do not count).</dd>",
            "<dt>verified</dt><dd>tippick's <code>verified</code>: runs whose plan passed "
            "tippick's checks (the plan-format rules and the start and end conditions, as "
            "<code>tippick verify</code>, and with a scene the collision check).</dd>",
            "<dt>median time, quartiles</dt><dd>of OMPL's <code>time</code> over all runs "
            "(an unsolved run counts with the time it took, about the limit); "
            "interpolated between order statistics. <em>Median time, solved</em>: over the "
            "solved runs only.</dd>",
            "<dt>steps, regrasps, waypoints</dt><dd>medians over the runs that give them "
            "(those with a plan): the plan's steps (approach, tip, regrasp, lift ...), "
            "regrasps and waypoints.</dd>",
            "<dt>min margin</dt><dd>each run's <code>min_margin</code> is the least "
            "equilibrium margin over its plan (metres, shown in mm); the table gives the "
            "least over the runs and their median.</dd>",
            "<dt>summary</dt><dd>runs of all cases pooled; <em>median of the case "
            "medians</em>: the median over the cases of each case's median time.</dd>",
            "<dt>planner names</dt><dd>as in the suite files: OMPL's "
            "<code>control_X</code> or <code>geometric_X</code> is shown as "
            "<code>ompl:X</code>, tippick's own planner as <code>analytic</code>.</dd>",
            "</dl>", "</body>", "</html>", ""]
    return "\n".join(out)


def default_title(cases):
    suites = sorted({name.split("/", 1)[0] for name in cases if "/" in name})
    return "tippick benchmark" + (": " + ", ".join(suites) if suites else "")


def main(argv):
    parser = Parser(prog=PROG, description="Write one self-contained HTML report of a "
                    "benchmark database made by ompl_benchmark_statistics.")
    parser.add_argument("db", metavar="DB", help="SQLite database (ompl_benchmark_statistics -d)")
    parser.add_argument("-o", "--output", metavar="REPORT.html", required=True,
                        help="the HTML file to write")
    parser.add_argument("--title", help="report title (default: the suite names)")
    args = parser.parse_args(argv)
    cases, extras = read_db(args.db)
    title = args.title if args.title is not None else default_title(cases)
    text = report(cases, extras, title, os.path.basename(args.db))
    tmp = args.output + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, args.output)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise Failure(EX_CANTCREAT, f"{args.output}: cannot write: {e.strerror}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except Failure as e:
        die(e.code, str(e))
    except Exception as e:  # a bug: say so in one line
        die(EX_SOFTWARE, f"internal error: {type(e).__name__}: {e}")
