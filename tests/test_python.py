#!/usr/bin/env python3
"""test_python.py - the Python module (python/strapsim) over libstrapsim.

    STRAPSIM_LIB=.../libstrapsim.so.0 PYTHONPATH=SRC/python \\
        python3 tests/test_python.py STRAPSIM SOURCE_ROOT
    python3 tests/test_python.py --snippet-only SOURCE_ROOT   (the doc's block alone:
                                                               an installed module)

What each check compares with, and why the tolerance:
  - the library's run against `strapsim run --no-cv` of the same scene, iterations and
    seed (the command line is the reference): summary.csv holds %.10g, so a
    relative 1e-9 covers its rounding (5e-10) and nothing else; the library
    runs 1 thread, the command 2 (the result does not depend on threads);
  - the budget's all-terms Monte Carlo against the run: the same streams, so
    equal bits (mc_budget.h); predict's all-terms 1 sigma against the run's
    exact linear column: the same computation, equal bits;
  - the Monte-Carlo 1 sigma against the exact linear one (an independent
    prediction, ins/ins_linear.h): within 3 standard errors, the relative
    standard error of a sample 1 sigma from N Gaussian errors being 1/sqrt(2N);
  - run()'s worst_stop_ keys (each percentile's worst over the stop, per axis and
    "radial") against the cells of summary.csv of `strapsim run --no-cv` of the same
    scene, iterations and seed, as texts: %.10g of the library's number is the
    command's cell (the same order statistics of the same errors), empty for north
    and east; the library's summary.csv is the command's, percentiles included;
  - the departure answers and worst points of run() (strapsim_run_safety) against
    `strapsim run --json` of the in-lane stop with a 0.3 m lane margin and overrun
    allowance, same iterations and seed: the same numbers, so each printed with
    %.10g is the command's JSON text character for character; mc_count is p_mc
    times the iterations (the Clopper-Pearson count); run(output_dir=) writes the
    command's departure rows of summary.csv; so for the dead-reckoning and the EKF
    stops (20 iterations: the filter is slow); with a temperature drift (no sequence
    statistics) the Monte Carlo's answer and no exact one (null in the JSON, NaN here,
    with the note);
  - every bad scene of the catalogue (tests/bad/expected_scene.tsv,
    expected_run.tsv: the messages the command line prints) raises
    StrapsimError with status 1 and that message;
  - the Python blocks of doc/python.md and README.md run as they stand (the
    README's prints the cross-track 1 sigma of 100 iterations of the default
    scene: between 0.05 and 0.5 m holds it, exact linear 0.115 m, for any
    seed: 3 standard errors at N = 100 are 21 %).
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

failures = []


def expect(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def doc_snippet(root, name, after=""):
    """The first ```python block of file name (relative to root) after the line `after`."""
    with open(os.path.join(root, name), encoding="utf-8") as f:
        text = f.read()
    m = re.search(re.escape(after) + r".*?```python\n(.*?)```", text, re.S)
    if m is None:
        raise SystemExit("FAIL: %s has no ```python block after %r" % (name, after))
    return m.group(1)


def run_block(code):
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=tempfile.mkdtemp())
    sys.stdout.write(r.stdout)
    return r


def run_snippet(root):
    r = run_block(doc_snippet(root, os.path.join("doc", "python.md"), "## An example\n"))
    expect(r.returncode == 0 and "cross-track 1 sigma" in r.stdout
           and "error: no_such_scene.yaml" in r.stdout,
           "the block of doc/python.md runs (from another directory) and prints its result"
           + ("" if r.returncode == 0 else ": " + r.stderr[-2000:]))
    r = run_block(doc_snippet(root, "README.md"))
    expect(r.returncode == 0 and 0.05 < float(r.stdout.strip() or "nan") < 0.5,
           "the block of README.md runs and prints a cross-track 1 sigma (m) of the in-lane "
           "stop's order (0.115 m exact linear)" + ("" if r.returncode == 0 else ": "
                                                     + r.stderr[-2000:]))


def same_value(a, b):
    """a equals b, or both are NaN (an empty cell reads as NaN, and NaN != NaN)."""
    if a == b:
        return True
    try:
        return math.isnan(a) and math.isnan(b)
    except TypeError:  # a string against a number, or two different strings
        return False


def same_rows(a, b):
    """Two tables as lists of dicts hold the same columns and values, NaN matching NaN."""
    return len(a) == len(b) and all(
        x.keys() == y.keys() and all(same_value(x[k], y[k]) for k in x) for x, y in zip(a, b))


def importable(name):
    try:
        __import__(name)
        return True
    except ImportError:
        return False


def check_hidden():
    """The packages that tests/hide_modules hides (a second run sees a machine without
    pandas and numpy) are really absent to this interpreter and to its children."""
    hidden = [m for m in os.environ.get("STRAPSIM_HIDE_MODULES", "").split(",") if m]
    if not hidden:
        return
    code = "import sys\nfor m in sys.argv[1:]:\n    try:\n        __import__(m)\n" \
           "        print(m)\n    except ImportError:\n        pass\n"
    seen = [m for m in hidden if importable(m)]
    r = subprocess.run([sys.executable, "-c", code] + hidden, capture_output=True, text=True)
    seen += r.stdout.split()
    expect(not seen and r.returncode == 0, "hidden from this run and its subprocesses: %s%s"
           % (", ".join(hidden), "" if not seen else " (yet importable: %s)" % " ".join(seen)))


def rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a)


def check_against_cli(strapsim, exe, root):
    scene_path = os.path.join(root, "scenarios", "stationary.yaml")
    n, seed = 50, 7
    out = tempfile.mkdtemp()
    # the library's run has no control variate (doc/api.md); it has the percentiles
    subprocess.run([exe, "run", scene_path, "-n", str(n), "-s", str(seed), "-t", "2", "-q",
                    "--no-cv", "-o", os.path.join(out, "cli")], check=True,
                   capture_output=True)
    cli = strapsim.read_output(os.path.join(out, "cli"))
    rows = cli["summary"]
    with_pandas = importable("pandas")
    expect(isinstance(rows, list) != with_pandas, "read_output's tables are %s (pandas %s)"
           % ("DataFrames" if with_pandas else "lists of dicts",
              "importable" if with_pandas else "absent"))
    if not isinstance(rows, list):  # pandas
        rows = rows.to_dict("records")
    with strapsim.Scene(scene_path) as scene:
        r = scene.run(iterations=n, seed=seed, threads=1, output_dir=os.path.join(out, "lib"))
        lib_rows = strapsim.read_output(os.path.join(out, "lib"))["summary"]
        if not isinstance(lib_rows, list):
            lib_rows = lib_rows.to_dict("records")
        worst = max(rel(r["channels"][row["axis"]]["sigma_m"], row["sigma_m"]) for row in rows
                    if row["axis"] in r["channels"])
        expect(r["iterations"] == n and r["seed"] == seed and worst < 1e-9,
               "run = strapsim run -n %d -s %d (summary.csv sigma_m, worst rel. %.1e)"
               % (n, seed, worst))
        expect(same_rows(lib_rows, rows), "run(output_dir=) writes the summary.csv of strapsim run -o")
        check_worst_stop(r, os.path.join(out, "cli", "summary.csv"), "stationary")
        p = scene.predict()
        expect(all(p["all"]["channels"][a]["lin_sigma_m"] == r["channels"][a]["lin_sigma_m"]
                   for a in strapsim.AXES),
               "predict's all-terms 1 sigma = the run's exact linear column (same bits)")
        b = scene.budget(iterations=n, seed=seed, threads=2)
        expect(all(b["all"]["channels"][a]["sigma_m"] == r["channels"][a]["sigma_m"]
                   for a in strapsim.AXES)
               and len(b["terms"]) == len(p["terms"]) and b["iterations"] == n,
               "budget's all-terms Monte Carlo = the run (same streams, same bits)")
        tol = 3 / math.sqrt(2 * n)
        worst = max(rel(r["channels"][a]["sigma_m"], r["channels"][a]["lin_sigma_m"])
                    for a in ("north", "east", "down"))
        expect(worst < tol, "Monte-Carlo 1 sigma within 3 standard errors (%.3f) of the exact "
               "linear one: worst %.3f" % (tol, worst))
        try:
            scene.run(iterations=-1)
            expect(False, "iterations=-1 is refused")
        except strapsim.StrapsimError as e:
            expect(e.status == 1 and "iterations: -1" in e.message,
                   "iterations=-1 is refused: " + e.message)


WORST_STOP = ["worst_stop_%s%s" % (p, end) for p in ("p50", "p95", "p99", "p99.73")
              for end in ("_m", "_t_s")]


def check_worst_stop(r, summary_csv, what):
    """run()'s worst_stop_ keys (r: per axis and "radial") against summary.csv's cells of the
    command's run of the same scene, iterations and seed, as texts: %.10g of the library's
    double is the command's cell character for character (the same order statistics of the
    same errors), an empty cell NaN (north, east)."""
    with open(summary_csv, newline="", encoding="utf-8") as f:
        cells = {row["axis"]: row for row in csv.DictReader(f)}
    bad = []
    for axis in ("north", "east", "down", "along", "cross", "radial"):
        got = r["radial"] if axis == "radial" else r["channels"][axis]
        for k in WORST_STOP:
            g = text_of(got[k]) or ""
            if g != cells[axis][k]:
                bad.append("%s %s: %s, summary.csv %r" % (axis, k, g, cells[axis][k]))
    for b in bad:
        print("  " + b)
    filled = sum(cells[a][k] != "" for a in ("along", "cross", "down", "radial") for k in WORST_STOP)
    expect(not bad and filled == 4 * len(WORST_STOP),
           "%s: run()'s worst_stop_ keys = summary.csv's %d cells (north, east NaN)"
           % (what, filled))


def text_of(v):
    """v as the command line's JSON prints a number (%.10g; null when not finite)."""
    return "%.10g" % v if math.isfinite(v) else None


def check_departure(strapsim, exe, root, scene_name, exact, n=200, more=None):
    scene_path = os.path.join(root, "scenarios", scene_name)
    seed = 3
    sets = {"lane.margin_m": 0.3, "lane.overrun_m": 0.3}
    sets.update(more or {})
    out = tempfile.mkdtemp()
    cmd = [exe, "run", scene_path, "-n", str(n), "-s", str(seed), "-t", "2", "-q", "--json",
           "-o", os.path.join(out, "cli")]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, v)]
    p = subprocess.run(cmd, check=True, capture_output=True, text=True)
    cli = json.loads(p.stdout, parse_float=str, parse_int=str)  # the texts as printed
    with strapsim.Scene(scene_path, set=sets) as scene:
        r = scene.run(iterations=n, seed=seed, threads=1, output_dir=os.path.join(out, "lib"))
    bad = []
    for side, want in cli["departure"].items():
        got = r["departure"].get(side, {})
        for k, w in want.items():
            g = got.get(k)
            g = str(g) if k == "n_times" else text_of(g) if g is not None else "missing"
            if g != w:
                bad.append("%s %s: %s, the command %s" % (side, k, g, w))
        if got.get("mc_count") != round(float(want["p_mc"]) * n):
            bad.append("%s mc_count %s, p_mc %s" % (side, got.get("mc_count"), want["p_mc"]))
    for a in strapsim.AXES:
        for k in ("worst_3sigma_m", "worst_3sigma_t_s"):
            if text_of(r["channels"][a][k]) != cli["channels"][a][k]:
                bad.append("%s %s: %r, the command %s" % (a, k, r["channels"][a][k],
                                                          cli["channels"][a][k]))
    check_worst_stop(r, os.path.join(out, "cli", "summary.csv"), scene_name)
    for b in bad:
        print("  " + b)
    expect(not bad and set(r["departure"]) == {"left", "right", "overrun"},
           "%s: run()'s departure (left, right, overrun) and worst points = strapsim run --json"
           % scene_name)
    asked = [(d["p_exact"] is None) != exact for d in cli["departure"].values()]
    expect(all(asked) and ("departure_note" in r) != exact,
           "%s: %s" % (scene_name, "the exact answer is there" if exact else
                       "no exact answer, and a note says why: %s" % r.get("departure_note")))
    rows = [strapsim.read_output(os.path.join(out, d))["summary"] for d in ("cli", "lib")]
    rows = [x if isinstance(x, list) else x.to_dict("records") for x in rows]
    dep = [[row for row in x if row["axis"] in ("left", "right", "overrun")] for x in rows]
    expect(len(dep[0]) == 3 and same_rows(dep[0], dep[1]),
           "%s: run(output_dir=) writes the departure rows of strapsim run -o" % scene_name)


def catalogue(root, name):
    rows = []
    with open(os.path.join(root, "tests", "bad", name), encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                file, substring = line.rstrip("\n").split("\t", 1)
                rows.append((file, substring))
    return rows


def check_bad_inputs(strapsim, root):
    bad = []
    rows = catalogue(root, "expected_scene.tsv") + catalogue(root, "expected_run.tsv")
    for file, substring in rows:
        path = file if file.startswith("tests/") else os.path.join("tests", "bad", file)
        path = os.path.join(root, path)
        try:
            with strapsim.Scene(path) as s:
                s.run(iterations=1, threads=1)
            bad.append("%s: no error" % file)
        except strapsim.StrapsimError as e:
            if e.status != 1 or substring not in e.message:
                bad.append("%s: status %d, %r" % (file, e.status, e.message[:300]))
    for b in bad:
        print("  " + b)
    expect(not bad, "%d bad scenes of the catalogue raise StrapsimError(1) with the "
           "command line's message" % len(rows))


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--snippet-only":
        run_snippet(sys.argv[2])
        return 1 if failures else 0
    if len(sys.argv) != 3:
        sys.stderr.write("usage: test_python.py STRAPSIM SOURCE_ROOT | --snippet-only ROOT\n")
        return 2
    exe, root = sys.argv[1:]
    check_hidden()
    import strapsim
    expect(os.path.isfile(strapsim.default_scene()), "the default scene is found: "
           + strapsim.default_scene())
    check_against_cli(strapsim, exe, root)
    check_departure(strapsim, exe, root, "aggressive_in_lane_stop.yaml", exact=True)
    check_departure(strapsim, exe, root, "aggressive_in_lane_stop_dr.yaml", exact=True)
    check_departure(strapsim, exe, root, "aggressive_in_lane_stop_ekf.yaml", exact=True, n=20)
    check_departure(strapsim, exe, root, "aggressive_in_lane_stop.yaml", exact=False,
                    more={"imu.gyro.tco_dps_per_k": 0.001, "imu.delta_temp_k": 10})
    check_bad_inputs(strapsim, root)
    run_snippet(root)
    print("%d failed" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
