#!/usr/bin/env python3
"""test_python_safety.py - the Python module never crashes or silently changes its caller's
numbers.

    STRAPSIM_LIB=.../libstrapsim.so.0 PYTHONPATH=SRC/python \\
        python3 tests/test_python_safety.py SOURCE_ROOT

Cases (what each compares with):
  - run, predict, budget after close() and after a with block raise StrapsimError
    (status 1), each in a child interpreter so that a crash is seen as a failure;
  - close() from another thread during a run: the run ends with the numbers of the
    same run (iterations, seed) on another Scene object, bit for bit (strapsim.h: the
    same numbers for the same iterations and seed), and the scene is then closed;
  - seed=-1, seed=2**70, iterations=2**64+5, iterations=-1, threads=2**40, seed=1.5,
    seed=True raise StrapsimError naming the option, instead of a wrapped number;
  - a path with an embedded NUL ('a\\0b' where a file a exists, and output_dir)
    raises StrapsimError instead of opening a;
  - read_output of a missing directory (status 3), of a run.json that is not JSON
    (status 1, the file and line named) and of a CSV that is not UTF-8 (status 1);
  - run and budget with output_dir D of a scene whose trajectory is D/summary.csv raise
    StrapsimError before the work, the trajectory kept byte for byte;
  - strapsim_run_safety with a NULL scene or safety returns status 1 naming it, the
    result untouched.
"""
import os
import subprocess
import sys
import tempfile
import threading

import strapsim

failures = []


def expect(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def raises(fn, status, words, what):
    """fn() raises StrapsimError with status and every word of words in its message."""
    try:
        fn()
    except strapsim.StrapsimError as e:
        good = e.status == status and all(w in e.message for w in words)
        expect(good, "%s (status %d: %s)" % (what, e.status, e.message[:160]))
        return
    except Exception as e:  # noqa: BLE001 - any other exception is the failure shown
        expect(False, "%s (raised %s: %s)" % (what, type(e).__name__, e))
        return
    expect(False, what + " (no exception)")


def write_scene(path, root, iterations):
    traj = os.path.join(root, "trajectories", "aggressive_in_lane_stop_10s.csv")
    with open(path, "w", encoding="utf-8") as f:
        f.write("name: python safety\ntrajectory: '%s'\niterations: %d\nseed: 5\n"
                "imu: {gyro: {arw_mdps_rthz: 5}}\n" % (traj.replace("'", "''"), iterations))


def child(code, scene, what):
    """code, run in a child interpreter with s an open Scene of scene: exits 0, prints done."""
    prog = "import strapsim\ns = strapsim.Scene(%r)\n%s\nprint('done')\n" % (scene, code)
    p = subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True,
                       timeout=120, check=False)
    expect(p.returncode == 0 and p.stdout.strip().endswith("done"),
           "%s (exit %d%s)" % (what, p.returncode, ": " + p.stderr.strip()[-200:]
                               if p.returncode else ""))


def after_close(scene):
    used = ("try:\n    s.%s\nexcept strapsim.StrapsimError as e:\n"
            "    assert e.status == 1 and 'after close' in e.message, e.message\n"
            "else:\n    raise SystemExit('no error')\n")
    for call in ("run(iterations=2)", "predict()", "budget(iterations=2)"):
        child("s.close()\n" + used % call, scene, "%s after close(): StrapsimError" % call)
        child("with s:\n    pass\n" + used % call, scene,
              "%s after a with block: StrapsimError" % call)
    child("s.close()\ns.close()\ndel s", scene, "close() twice, then collected: no crash")


def close_during_run(scene):
    s, ref = strapsim.Scene(scene), strapsim.Scene(scene)
    out, alive = {}, []
    t = threading.Thread(target=lambda: out.update(s.run(iterations=10000, seed=9, threads=1)))
    t.start()
    threading.Event().wait(0.2)
    alive.append(t.is_alive())
    s.close()
    t.join()
    expect(alive[0], "the run was under way when close() was called")
    want = ref.run(iterations=10000, seed=9, threads=1)
    # repr: the same doubles print the same, and a NaN (north's worst_stop_ keys) equals itself
    expect(repr(out.get("channels")) == repr(want["channels"]),
           "close() during a run: the run's numbers are those of the same run elsewhere")
    raises(lambda: s.predict(), 1, ["after close"], "predict after that close(): StrapsimError")
    ref.close()


def integers(scene):
    s = strapsim.Scene(scene)
    cases = [({"seed": -1}, "seed"), ({"seed": 2**70}, "seed"),
             ({"iterations": 2**64 + 5}, "iterations"), ({"iterations": -1}, "iterations"),
             ({"threads": 2**40}, "threads"), ({"seed": 1.5}, "seed"), ({"seed": True}, "seed")]
    for kw, name in cases:
        kw = dict(kw)
        kw.setdefault("iterations", 2)
        raises(lambda: s.run(**kw), 1, [name], "run(%r): StrapsimError naming %s" % (kw, name))
    raises(lambda: s.budget(iterations=2, seed=-1), 1, ["seed"], "budget(seed=-1): refused")
    r = s.run(iterations=2, seed=2**64 - 1, threads=1)
    expect(r["seed"] == 2**64 - 1 and r["iterations"] == 2, "seed=2**64-1 runs as given")
    s.close()


def nul_paths(tmp, scene):
    a = os.path.join(tmp, "a")
    write_scene(a, ROOT, 2)
    raises(lambda: strapsim.Scene(a + "\0b"), 1, ["NUL"], "Scene('a\\0b'): refused, a not opened")
    s = strapsim.Scene(scene)
    raises(lambda: s.run(iterations=2, output_dir=os.path.join(tmp, "o\0x")), 1, ["NUL"],
           "run(output_dir='o\\0x'): refused")
    expect(not os.path.exists(os.path.join(tmp, "o")), "nothing written to 'o'")
    s.close()


def read_outputs(tmp):
    raises(lambda: strapsim.read_output(os.path.join(tmp, "none")), 3, ["none"],
           "read_output of a missing directory: StrapsimError 3")
    bad = os.path.join(tmp, "badjson")
    os.mkdir(bad)
    with open(os.path.join(bad, "run.json"), "w", encoding="utf-8") as f:
        f.write('{\n  "a": 1,\n  oops\n}\n')
    raises(lambda: strapsim.read_output(bad), 1, ["run.json:3"],
           "read_output of a run.json that is not JSON: StrapsimError 1 at its line")
    badcsv = os.path.join(tmp, "badcsv")
    os.mkdir(badcsv)
    with open(os.path.join(badcsv, "summary.csv"), "wb") as f:
        f.write(b"axis,sigma_m\nnorth,\xff\xfe\n")
    raises(lambda: strapsim.read_output(badcsv), 1, ["summary.csv"],
           "read_output of a CSV that is not UTF-8: StrapsimError 1")


def output_dir_inputs(tmp):
    """run(output_dir=D) of a scene whose trajectory is D/summary.csv: refused before the work,
    the trajectory kept byte for byte (it was replaced by the run's summary)."""
    out = os.path.join(tmp, "out")
    os.mkdir(out)
    traj = os.path.join(out, "summary.csv")
    with open(os.path.join(ROOT, "trajectories", "aggressive_in_lane_stop_10s.csv"), "rb") as f:
        original = f.read()
    with open(traj, "wb") as f:
        f.write(original)
    scene = os.path.join(tmp, "in_out.yaml")
    with open(scene, "w", encoding="utf-8") as f:
        f.write("name: in out\ntrajectory: '%s'\niterations: 2\nimu: {gyro: {arw_mdps_rthz: 5}}\n"
                "outputs: [summary]\n" % traj.replace("'", "''"))
    s = strapsim.Scene(scene)
    for call in ("run", "budget"):
        raises(lambda: getattr(s, call)(iterations=2, output_dir=out), 1,
               ["summary.csv: the output is the input file"],
               "%s(output_dir=D), trajectory D/summary.csv: refused" % call)
        with open(traj, "rb") as f:
            expect(f.read() == original, "%s: the trajectory kept byte for byte" % call)
    s.close()


def safety_nulls(scene):
    """strapsim_run_safety called through ctypes with a NULL where the header needs a pointer:
    status 1 and the message naming it (strapsim.h: the library never ends the process), the
    caller's result untouched."""
    import ctypes
    lib = strapsim._lib  # the module's own handle: the signatures already set
    err, res, sf = strapsim._Error(), strapsim._RunResult(), strapsim._Safety()
    res.iterations = -7
    st = lib.strapsim_run_safety(None, None, ctypes.byref(res), None, ctypes.byref(sf),
                                 ctypes.byref(err))
    msg = err.message.decode()
    expect(st == 1 and "strapsim_run_safety: the scene and out must not be NULL" in msg
           and res.iterations == -7, "strapsim_run_safety(NULL scene): status %d, %s" % (st, msg))
    s = strapsim.Scene(scene)
    st = s._call(lib.strapsim_run_safety, None, ctypes.byref(res), None, None, ctypes.byref(err))
    msg = err.message.decode()
    expect(st == 1 and "strapsim_run_safety: safety must not be NULL" in msg
           and res.iterations == -7, "strapsim_run_safety(NULL safety): status %d, %s" % (st, msg))
    s.close()


SECTIONS = ("after_close", "close_during_run", "integers", "nul_paths", "read_outputs",
            "output_dir_inputs", "safety_nulls")


def section(name):
    """One section in this interpreter (a child of the main one)."""
    with tempfile.TemporaryDirectory(prefix="strapsim-pysafety.") as tmp:
        scene = os.path.join(tmp, "scene.yaml")
        write_scene(scene, ROOT, 20)
        if name == "nul_paths":
            nul_paths(tmp, scene)
        elif name in ("read_outputs", "output_dir_inputs"):
            globals()[name](tmp)
        else:
            globals()[name](scene)
    sys.exit(1 if failures else 0)


if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] not in SECTIONS):
    sys.exit("usage: python3 test_python_safety.py SOURCE_ROOT [SECTION]")
ROOT = os.path.abspath(sys.argv[1])
if len(sys.argv) == 3:
    section(sys.argv[2])
# each section in a child interpreter: a crash (the old module's segfaults) fails that
# section alone and the others still report
for sec in SECTIONS:
    p = subprocess.run([sys.executable, os.path.abspath(__file__), ROOT, sec], check=False,
                       timeout=280)
    expect(p.returncode == 0, "section %s: exit %d" % (sec, p.returncode))
print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
