#!/usr/bin/env python3
"""test_python_tables.py - compare, tradeoff and modes from Python against the command line.

    STRAPSIM_LIB=.../libstrapsim.so.0 PYTHONPATH=SRC/python \\
        python3 tests/test_python_tables.py STRAPSIM_EXE SOURCE_ROOT

The module's compare(), Scene.tradeoff() and Scene.modes() reach the
library through the C API (strapsim_compare_json, strapsim_tradeoff_json,
strapsim_modes_json); the commands `strapsim compare --json`, `tradeoff
--json` and `modes --json` run the same analyses from montecarlo/cli/.
Each check compares the two paths:

  - compare of the scene and a Scene(set=...) variant, with a Monte Carlo
    of a fixed seed and a limit, against `compare --variant ... --json`:
    the same doubles printed by the same printer (%.10g), so every value at
    every time is equal, and so is meets_limit;
  - tradeoff against `tradeoff --json` with the same options: the whole
    object equal;
  - modes (strapsim_modes_json, the command's own code run by the library)
    against `modes --json` with the same iterations, seed and
    --ekf-budget-iterations, key by key: the golden EKF scene (the EKF's
    budget given and by default), and a short GNSS drive in navigation mode
    ekf_gnss (the stop cut from the drive for the three modes, the fused
    filter's row; with gnss.stop ekf and dead_reckoning): both texts come
    from one printer (%.10g), so every number is equal, not close; with an
    output directory its files are the command's byte for byte; a mode's
    row is run() of the scene in that mode (1e-9 relative: the text's
    %.10g rounds to 5e-10); iterations=1 is refused, as `modes -n 1` is;
    doc/python.md's modes block runs and prints the three rows;
  - the module's dicts hold the keys of doc/output.md (the json module
    parses them; numpy or pandas are not needed: the test runs with them
    hidden too);
  - bad input raises StrapsimError with status 1 naming what is wrong (a time
    beyond the trajectory, an axis, a mode name), before or inside C;
  - doc/python.md's block of "Candidates, trade-off, modes" runs as it
    stands and prints a line per candidate: the better IMU (lower noise on
    every term) has the smaller 3 sigma.

Prints "ok NAME" / "FAIL NAME: why" per check, then "N passed, M failed".
"""
import filecmp
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import strapsim
import testlib

exe, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
tally = testlib.Tally()
expect = tally.check


def cli_json(args, cwd):
    r = subprocess.run([exe] + args, capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise SystemExit("FAIL strapsim %s: exit %d: %s" % (" ".join(args), r.returncode,
                                                             r.stderr))
    return json.loads(r.stdout)


def raises(fn, words, name):
    try:
        fn()
        expect(False, name + " (no error)")
    except strapsim.StrapsimError as e:
        expect(e.status == 1 and all(w in e.message for w in words), "%s: %s" % (name, e.message))


def cli_run(args, cwd):
    r = subprocess.run([exe] + args, capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise SystemExit("FAIL strapsim %s: exit %d: %s" % (" ".join(args), r.returncode,
                                                             r.stderr))


def differences(got, want, path="$"):
    """The paths at which got and want differ: keys, list lengths, values (== on numbers)."""
    if isinstance(want, dict) and isinstance(got, dict):
        out = ["%s.%s (missing or extra)" % (path, k) for k in sorted(set(got) ^ set(want))]
        for k in sorted(set(got) & set(want)):
            out += differences(got[k], want[k], "%s.%s" % (path, k))
        return out
    if isinstance(want, list) and isinstance(got, list):
        out = [] if len(got) == len(want) else ["%s (length %d, want %d)"
                                                % (path, len(got), len(want))]
        for i, (g, w) in enumerate(zip(got, want)):
            out += differences(g, w, "%s[%d]" % (path, i))
        return out
    return [] if type(got) is type(want) and got == want else ["%s (%r, want %r)"
                                                               % (path, got, want)]


def count_leaves(v):
    if isinstance(v, dict):
        return sum(count_leaves(x) for x in v.values())
    if isinstance(v, list):
        return sum(count_leaves(x) for x in v)
    return 1


# The short GNSS drive of tests/data/short_drive.yaml (tests/lib_gnss.sh's short_drive): 10 s at
# 100 km/h with a lane change, then a 4 s stop, at 100 Hz; and a scene on it in navigation mode
# ekf_gnss, the outage at the stop's start (GNSS_SCENE % gnss.stop).
SHORT_DRIVE = os.path.join(root, "tests", "data", "short_drive.yaml")
GNSS_SCENE = """trajectory: drive.csv
iterations: 3
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
navigation: {mode: ekf_gnss}
gnss: {preset: dgnss, lever_arm_m: [1.0, 0.0, -1.2], stop: %s}
outage_s: 10
"""


stop = os.path.join(root, "scenarios", "aggressive_in_lane_stop.yaml")
ekf = os.path.join(root, "tests", "golden", "scenes", "ekf.yaml")
VARIANT = "imu.gyro.bis_dph"
with tempfile.TemporaryDirectory(prefix="strapsim-python-tables.") as tmp:
    # compare: the module and the command line, values at every time
    base, variant = strapsim.Scene(stop), strapsim.Scene(stop, set={VARIANT: 2})
    got = strapsim.compare([base, variant], labels=["base", "bis2"], at_s=[5, 10], mc=10, seed=1,
                           threads=1, limit_m=0.3, axis="cross")
    want = cli_json(["compare", stop, "--variant", "%s=2" % VARIANT, "--at-s", "5", "--at-s", "10",
                     "--mc", "10", "-s", "1", "-t", "1", "--limit-m", "0.3", "--json"], tmp)
    expect([c["candidate"] for c in got["candidates"]] == ["base", "bis2"] and
           [c["kind"] for c in got["candidates"]] == ["scene", "scene"],
           "compare: the labels given, kind scene")
    expect(got["candidates"][1]["times"] == want["candidates"][0]["times"],
           "compare: the variant's values at 5 and 10 s = strapsim compare --variant --json's")
    expect({k: got[k] for k in ("axis", "limit_m", "mc_iterations", "t_s")} ==
           {k: want[k] for k in ("axis", "limit_m", "mc_iterations", "t_s")},
           "compare: the request as the command's (axis, limit_m, mc_iterations, t_s)")
    plain = strapsim.compare([base])
    t = plain["candidates"][0]["times"][0]
    expect(plain["limit_m"] is None and t["meets_limit"] is None and
           t["channels"]["cross"]["sigma_m"] is None and
           isinstance(t["channels"]["cross"]["lin_sigma_m"], float) and
           math.isclose(t["channels"]["cross"]["lin_sigma_m"],
                        base.predict()["all"]["channels"]["cross"]["lin_sigma_m"], rel_tol=1e-9),
           "compare without mc and limit: nulls, and the end's exact 1 sigma is predict()'s")
    raises(lambda: strapsim.compare([base], at_s=[99]), ["at-s", "99", "candidate"],
           "compare at 99 s of a 10 s trajectory")
    raises(lambda: strapsim.compare([base], axis="north"), ["axis", "north"],
           "compare's limit on north")

    # tradeoff: the whole object
    got = base.tradeoff("cross", 3, 0.3, [5, 10], points=5)
    want = cli_json(["tradeoff", stop, "--axis", "cross", "--sigma", "3", "--limit-m", "0.3",
                     "--at-s", "5", "--at-s", "10", "--points", "5", "--json"], tmp)
    expect(got == want, "tradeoff = strapsim tradeoff --json")
    got = base.tradeoff("down", 1, 0.2, 10, sensor="accel", points=3)
    want = cli_json(["tradeoff", stop, "--axis", "down", "--sigma", "1", "--limit-m", "0.2",
                     "--at-s", "10", "--points", "3", "--sensor", "accel", "--json"], tmp)
    expect(got == want and got["bis_column"] == "accel_bis_ug",
           "tradeoff of the accelerometer = the command's")
    raises(lambda: base.tradeoff("sideways", 3, 0.3, 10), ["axis", "sideways"],
           "tradeoff on an axis that is none")
    raises(lambda: base.tradeoff("cross", "three", 0.3, 10), ["sigma", "three"],
           "tradeoff with a sigma that is no number")
    raises(lambda: base.tradeoff("cross", 3, -0.3, 10), ["limit_m"],
           "tradeoff with a negative limit (refused in C)")

    # modes: the library's object and the command's, key by key
    def modes_same(got, want, name):
        bad = differences(got, dict(want, output_dir=None))
        expect(not bad, "%s: modes() = strapsim modes --json's, key by key (%d keys compared)%s"
               % (name, count_leaves(want), "; differ: " + ", ".join(bad[:5]) if bad else ""))

    e = strapsim.Scene(ekf)
    got = e.modes(iterations=10, seed=1, threads=1, ekf_budget_iterations=3)
    want = cli_json(["modes", ekf, "-n", "10", "-s", "1", "-q", "-t", "2", "-o", "modes",
                     "--ekf-budget-iterations", "3", "--json"], tmp)
    modes_same(got, want, "modes of the golden EKF scene")
    expect([m["budget"] for m in got["modes"]] == ["exact", "exact", "monte_carlo"] and
           got["modes"][2]["nees_h_mean"] > 0 and "no gnss: section" in got["ekf_gnss_omitted"],
           "modes: exact budgets, the EKF's by Monte Carlo with its NEES, no ekf_gnss row")
    got = e.modes(iterations=4, seed=2, threads=1)
    want = cli_json(["modes", ekf, "-n", "4", "-s", "2", "-q", "-o", "modes", "--json"], tmp)
    modes_same(got, want, "modes with the command's default EKF budget")

    cli_run(["generate", SHORT_DRIVE, "-o", "drive.csv", "-q"], tmp)
    for stop_mode in ("ekf", "dead_reckoning"):
        fused = os.path.join(tmp, "g_%s.yaml" % stop_mode)  # one path for both: run.json's
        with open(fused, "w", encoding="utf-8") as f:
            f.write(GNSS_SCENE % stop_mode)
        out = os.path.join(tmp, "py_" + stop_mode)
        got = strapsim.Scene(fused).modes(iterations=6, seed=3, threads=1,
                                          ekf_budget_iterations=4, output_dir=out)
        want = cli_json(["modes", fused, "-n", "6", "-s", "3", "-q", "-t", "2",
                         "--ekf-budget-iterations", "4", "-o", "cli_" + stop_mode, "--json"],
                        tmp)
        modes_same(dict(got, output_dir=None), want,
                   "modes of an ekf_gnss drive, gnss.stop " + stop_mode)
        expect(got["output_dir"] == out and
               [m["mode"] for m in got["modes"]] == list(strapsim.MODES) and
               got["ekf_gnss_omitted"] is None and got["t_s"] == 4 and
               got["modes"][3]["channels"]["cross"]["since_outage_sigma_m"] > 0 and
               got["modes"][3]["budget"] == ("exact" if stop_mode == "ekf" else None),
               "modes of the drive (%s): four rows, the stop's 4 s, since the outage" % stop_mode)
        same = [n for n in ("modes.csv", "modes_budget.csv", "run.json")
                if filecmp.cmp(os.path.join(out, n), os.path.join(tmp, "cli_" + stop_mode, n),
                               shallow=False)]
        expect(len(same) == 3, "modes' files (%s) = the command's: %s" % (stop_mode, same))
    raises(lambda: e.modes(iterations=1), ["iterations: 1", "2 to"],
           "modes with 1 iteration (the command's -n 1)")
    raises(lambda: e.modes(iterations=2, ekf_budget_iterations=-1), ["ekf_budget_iterations"],
           "modes with a negative EKF budget")
    raises(lambda: strapsim.Scene(ekf, mode="kalman"), ["mode", "kalman"],
           "Scene(mode='kalman')")
    first = strapsim.Scene(ekf).modes(iterations=10, seed=1, threads=1, ekf_budget_iterations=0)
    fi = strapsim.Scene(ekf, mode="free_inertial")
    r = fi.run(iterations=10, seed=1, threads=1)["channels"]["cross"]["sigma_m"]
    expect(fi.mode == "free_inertial" and
           math.isclose(first["modes"][0]["channels"]["cross"]["sigma_m"], r, rel_tol=1e-9),
           "Scene(mode='free_inertial') runs as modes' first row")
    with open(os.path.join(root, "doc", "python.md"), encoding="utf-8") as f:
        code = re.search(r"## Candidates, trade-off, modes.*?```python\n(.*?)```", f.read(),
                         re.S).group(1)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp)
    lines = [ln for ln in r.stdout.splitlines() if "3 sigma cross" in ln]
    sig = [float(re.search(r"cross ([0-9.]+) m", ln).group(1)) for ln in lines]
    expect(r.returncode == 0 and len(sig) == 2 and sig[1] < sig[0] and
           "gyro frontier at 10 s" in r.stdout,
           "doc/python.md's compare block runs, the better IMU smaller: %s%s"
           % (sig, r.stderr[-400:]))
    with open(os.path.join(root, "doc", "python.md"), encoding="utf-8") as f:
        code = re.search(r"## Candidates, trade-off, modes.*?```python\n.*?```.*?```python\n"
                         r"(.*?)```", f.read(), re.S).group(1)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp)
    rows = [ln.split()[0] for ln in r.stdout.splitlines() if "3 sigma cross" in ln]
    expect(r.returncode == 0 and rows == list(strapsim.MODES[:3]),
           "doc/python.md's modes block runs, a line per mode: %s%s" % (rows, r.stderr[-400:]))
sys.exit(tally.done())
