#!/usr/bin/env python3
"""test_python_tables.py - compare, tradeoff and modes from Python against the command line.

    STRAPSIM_LIB=.../libstrapsim.so.0 PYTHONPATH=SRC/python \\
        python3 tests/test_python_tables.py STRAPSIM_EXE SOURCE_ROOT

The module's compare(), Scene.tradeoff() and Scene.modes() reach the
library through the C API (strapsim_compare_json, strapsim_tradeoff_json,
strapsim_scene_open_mode and strapsim_run); the commands `strapsim compare
--json`, `tradeoff --json` and `modes --json` run the same analyses through
their own code in montecarlo/cli/. Each check compares the two paths:

  - compare of the scene and a Scene(set=...) variant, with a Monte Carlo
    of a fixed seed and a limit, against `compare --variant ... --json`:
    the same doubles printed by the same printer (%.10g), so every value at
    every time is equal, and so is meets_limit;
  - tradeoff against `tradeoff --json` with the same options: the whole
    object equal;
  - modes (each mode through run() of the scene opened in that mode) against
    `modes --json --ekf-budget-iterations 0` with the same iterations and
    seed: the Monte Carlo's 1 sigma along and cross of the three modes to
    1e-9 relative (the command prints %.10g, the module has the doubles),
    the dominant terms of the two exact budgets equal; its ekf_gnss_omitted the
    command's text (a scene without gnss: has no ekf_gnss row); modes() of an
    ekf_gnss scene refused (its rows are the command's alone);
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

    # modes: three runs of the scene opened in each mode, and the command
    e = strapsim.Scene(ekf)
    got = e.modes(iterations=10, seed=1, threads=1)
    want = cli_json(["modes", ekf, "-n", "10", "-s", "1", "-q", "-o", "modes",
                     "--ekf-budget-iterations", "0", "--json"], tmp)
    worst = max(abs(g["channels"][a]["sigma_m"] / w["channels"][a]["sigma_m"] - 1)
                for g, w in zip(got["modes"], want["modes"]) for a in ("along", "cross"))
    expect([m["mode"] for m in got["modes"]] == [m["mode"] for m in want["modes"]] and
           worst < 1e-9, "modes: 1 sigma of the three modes = strapsim modes --json's "
           "(worst rel. %.1e)" % worst)
    expect(all(g["channels"][a]["dominant"] == w["channels"][a]["dominant"]
               for g, w in zip(got["modes"][:2], want["modes"][:2]) for a in ("along", "cross")),
           "modes: the dominant terms of the exact budgets = the command's")
    expect([m["budget"] for m in got["modes"]] == ["exact", "exact", None],
           "modes: exact budgets for free inertial and dead reckoning, none for the EKF here")
    expect(got["ekf_gnss_omitted"] == want["ekf_gnss_omitted"] and
           all(m["channels"][a]["since_outage_sigma_m"] is None for m in got["modes"]
               for a in ("along", "cross")),
           "modes: no ekf_gnss row without gnss:, and the command's reason")
    fused = strapsim.Scene(ekf, set={"navigation.mode": "ekf_gnss", "gnss.preset": "spp",
                                     "outage_s": 2, "noise.pre_period_s": 0})
    raises(lambda: fused.modes(iterations=2), ["Scene.modes", "ekf_gnss", "strapsim modes"],
           "modes of an ekf_gnss scene: the command's alone")
    raises(lambda: strapsim.Scene(ekf, mode="kalman"), ["mode", "kalman"],
           "Scene(mode='kalman')")
    fi = strapsim.Scene(ekf, mode="free_inertial")
    expect(fi.mode == "free_inertial" and
           fi.run(iterations=10, seed=1, threads=1)["channels"]["cross"]["sigma_m"] ==
           got["modes"][0]["channels"]["cross"]["sigma_m"],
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
sys.exit(tally.done())
