#!/usr/bin/env python3
"""test_python_gnss.py - navigation mode ekf_gnss (doc/gnss.md) from the Python module.

    STRAPSIM_LIB=.../libstrapsim.so.0 PYTHONPATH=SRC/python \\
        python3 tests/test_python_gnss.py STRAPSIM SOURCE_ROOT

What each check compares with, and why the tolerance:
  - Scene(path, mode="ekf_gnss").run() of a GNSS-aided drive against `strapsim run --json`
    of the same scene, iterations and seed (the command line is the reference): every
    number the two share, printed with %.10g as the command prints it, is the command's
    text character for character (no tolerance: the same streams, merged in block order,
    so the same bits on 1 thread as on 2); run(output_dir=) writes the command's
    error_vs_time.csv byte for byte; among the shared numbers each percentile's worst
    over the stop (worst_stop_*, per axis and "radial"), at least one of them before the
    stop's end (the grid of the stop, not only its last sample);
  - the mode's files of run(output_dir=) with an outage start sweep (gnss.sweep_s, 3
    starts, 20 iterations): gnss_handover.csv, gnss_handover_corr.csv and sweep.csv are
    the command's `run -o DIR` byte for byte (the same writers on the same numbers);
    run.json lists them as the command's does (less its checkpoint files) and holds the
    command's bridging and sweep keys, equal as parsed;
  - Scene(path) (the scene's own mode) gives the same numbers as mode="ekf_gnss";
  - refused with StrapsimError status 1 and a message naming the mode: a scene without
    gnss: opened in mode ekf_gnss (its trajectory was cut at outage_s and it has no
    receiver) and the ekf_gnss scene opened in another mode (its trajectory holds the
    drive before outage_s, which the other modes do not navigate); a mode that is no
    text names ekf_gnss among the modes; strapsim.MODES lists it.
The drive: tests/data/short_drive.yaml, 10 s at 100 km/h with a lane change, then a 4 s
stop, at 100 Hz.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

failures = []


def expect(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def raises(strapsim, fn, words, name):
    try:
        fn()
        expect(False, name + " (no error)")
    except strapsim.StrapsimError as e:
        expect(e.status == 1 and all(w in e.message for w in words), "%s: %s" % (name, e.message))


def text_of(v):
    """v as the command line's JSON prints a number (%.10g; null when not finite)."""
    return "%.10g" % v if isinstance(v, float) and math.isfinite(v) else (
        str(v) if isinstance(v, int) else None)


SCENE = """trajectory: drive.csv
iterations: 50
seed: 3
imu:
  gyro: {arw_mdps_rthz: 5, bis_dph: 5}
  accel: {vrw_ug_rthz: 200, bis_ug: 50}
navigation: {mode: ekf_gnss}
gnss: {preset: dgnss, lever_arm_m: [1.0, 0.0, -1.2], gaps_s: [4, 5]}
outage_s: 10
outputs: [error_vs_time, summary]
"""


def differences(got, want):
    """The shared numbers of run() (got) and `run --json` (want, texts) that differ."""
    bad = [k for k in ("iterations", "seed", "t_s") if text_of(got[k]) != want[k]]
    shared = 0
    for a, w in want["channels"].items():
        for k, text in w.items():
            if k in got["channels"][a]:
                shared += 1
                if text_of(got["channels"][a][k]) != text:
                    bad.append("%s %s: %r, the command %s" % (a, k, got["channels"][a][k], text))
    return bad, shared


MODE_FILES = ("gnss_handover.csv", "gnss_handover_corr.csv", "sweep.csv")


def check_mode_files(strapsim, exe, tmp, scene):
    """The ekf_gnss files of run(output_dir=) against `strapsim run -o DIR` (see the top)."""
    sweep = {"gnss.sweep_s": [4, 10, 3]}
    cli, lib = os.path.join(tmp, "files_cli"), os.path.join(tmp, "files_lib")
    subprocess.run([exe, "run", scene, "-n", "20", "-s", "3", "-t", "2", "-q", "--set",
                    "gnss.sweep_s=[4, 10, 3]", "-o", cli], check=True, capture_output=True)
    with strapsim.Scene(scene, set=sweep) as s:
        s.run(iterations=20, seed=3, threads=1, output_dir=lib)
    for name in MODE_FILES:
        paths = [os.path.join(d, name) for d in (lib, cli)]
        same = all(os.path.exists(p) for p in paths)
        if same:
            with open(paths[0], "rb") as a, open(paths[1], "rb") as b:
                same = a.read() == b.read()
        expect(same, "run(output_dir=) writes the command's %s byte for byte" % name)
    meta = []
    for d in (lib, cli):
        with open(os.path.join(d, "run.json"), encoding="utf-8") as f:
            meta.append(json.load(f))
    want = [f for f in meta[1]["files"] if not f.startswith("strapsim.")]
    expect(meta[0]["files"] == want and all(f in want for f in MODE_FILES),
           "run.json lists the mode's files as the command's does: %s" % meta[0]["files"])
    same = [k for k in ("bridging", "sweep") if k in meta[1] and meta[0].get(k) == meta[1][k]]
    expect(same == ["bridging", "sweep"], "run.json's bridging and sweep = the command's")


def main():
    exe, root = os.path.abspath(sys.argv[1]), sys.argv[2]
    drive = os.path.join(os.path.abspath(root), "tests", "data", "short_drive.yaml")
    import strapsim
    expect("ekf_gnss" in strapsim.MODES, "strapsim.MODES lists ekf_gnss")
    with tempfile.TemporaryDirectory(prefix="strapsim-python-gnss.") as tmp:
        with open(os.path.join(tmp, "g.yaml"), "w", encoding="utf-8") as f:
            f.write(SCENE)
        subprocess.run([exe, "generate", drive, "-o", "drive.csv", "-q"], cwd=tmp, check=True)
        scene = os.path.join(tmp, "g.yaml")
        p = subprocess.run([exe, "run", scene, "-n", "50", "-s", "3", "-t", "2", "-q", "--json",
                            "-o", os.path.join(tmp, "cli")], check=True, capture_output=True,
                           text=True)
        want = json.loads(p.stdout, parse_float=str, parse_int=str)  # the texts as printed
        with strapsim.Scene(scene, mode="ekf_gnss") as s:
            got = s.run(iterations=50, seed=3, threads=1, output_dir=os.path.join(tmp, "lib"))
        bad, shared = differences(got, want)
        for b in bad:
            print("  " + b)
        expect(not bad and shared >= 5 * 17,
               "Scene(mode='ekf_gnss').run() = strapsim run --json (%d numbers)" % shared)
        worst = {k: v for k, v in want["radial"].items() if k.startswith("worst_stop_")}
        bad = [k for k, v in worst.items() if text_of(got["radial"].get(k)) != v]
        expect(len(worst) == 8 and not bad, "run()'s radial worst_stop_ keys = the command's %s"
               % (bad or ""))
        inside = [k for a in ("along", "cross", "down") for k, v in got["channels"][a].items()
                  if k.startswith("worst_stop_") and k.endswith("_t_s") and v < got["t_s"]]
        expect(inside, "a worst_stop_ point inside the stop, before its end (%d)" % len(inside))
        for name in ("error_vs_time.csv",):
            with open(os.path.join(tmp, "lib", name), "rb") as a, \
                    open(os.path.join(tmp, "cli", name), "rb") as b:
                same = a.read() == b.read()
            if not same:
                subprocess.run(["diff", os.path.join(tmp, "lib", name),
                                os.path.join(tmp, "cli", name)])
            expect(same, "run(output_dir=)'s %s = the command's" % name)
        with strapsim.Scene(scene) as s:
            own = s.run(iterations=50, seed=3, threads=1)
        texts = [{a: {k: text_of(v) for k, v in r["channels"][a].items()} for a in strapsim.AXES}
                 for r in (own, got)]
        expect(texts[0] == texts[1], "Scene(path) runs as mode='ekf_gnss'")

        check_mode_files(strapsim, exe, tmp, scene)

        ekf = os.path.join(root, "tests", "golden", "scenes", "ekf.yaml")
        raises(strapsim, lambda: strapsim.Scene(ekf, mode="ekf_gnss"),
               ["mode 'ekf_gnss'", "has no gnss: section"], "a scene without gnss: as ekf_gnss")
        for other in ("ekf", "free_inertial"):
            raises(strapsim, lambda: strapsim.Scene(scene, mode=other),
                   ["mode '%s'" % other, "is in navigation mode ekf_gnss"],
                   "the ekf_gnss scene as %s" % other)
        raises(strapsim, lambda: strapsim.Scene(scene, mode=3), ["mode: 3", "ekf_gnss"],
               "a mode that is no text")
    print("%d failed" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
