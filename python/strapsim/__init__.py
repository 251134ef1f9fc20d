"""strapsim: the strap-down inertial navigation error simulator from Python.

A thin ctypes layer over libstrapsim (the C API of strapsim.h): open a scene,
run its Monte Carlo, predict it exactly, make its error budget, compare
candidates, draw a trade-off, run the navigation modes side by side, and read
an output directory. Results are dicts with the keys of the command line's
--json (doc/output.md): per axis under "channels". Errors raise StrapsimError with the library's message
("file:line: what is wrong (expected ...)"). Needs only the standard library;
read_output gives pandas DataFrames when pandas is importable, else lists of
dicts. Positions are in metres; the axes are north, east, down, along, cross.

    import strapsim
    scene = strapsim.Scene()            # the default scene
    r = scene.run(iterations=50)
    print(r["channels"]["cross"]["sigma_m"])
    # a sweep: the scene with overrides, as `strapsim run --set KEY=VALUE`
    for arw in (1.0, 2.0, 5.0):
        s = strapsim.Scene(set={"imu.gyro.arw_mdps_rthz": arw})
        r = s.run(iterations=50, seed=1, series=True)
        print(arw, r["series"]["channels"]["cross"]["sigma_m"][-1])

The library is found as $STRAPSIM_LIB (a path) when set, else by its soname
libstrapsim.so.0 (the system's library path, LD_LIBRARY_PATH), else as
ctypes.util.find_library("strapsim") finds it.
"""
import csv
import ctypes
import ctypes.util
import json
import math
import operator
import os
import threading

__all__ = ["Scene", "StrapsimError", "AXES", "MODES", "compare", "default_scene", "data_dir",
           "read_output", "version"]

AXES = ("north", "east", "down", "along", "cross")
# The navigation modes of Scene(mode=...); the first three are the rows of `strapsim modes`
# (Scene.modes), ekf_gnss is the mode of a scene with a gnss: section only (doc/gnss.md) and
# the fourth row of such a scene's modes.
MODES = ("free_inertial", "dead_reckoning", "ekf", "ekf_gnss")
_N = len(AXES)
_MESSAGE_BYTES = 4096
_API_VERSION = 6
_DEPARTURES = ("left", "right", "overrun")
# The percentile levels of summary.csv's worst_stop_ columns, as they name them.
_PCT_NAMES = ("p50", "p95", "p99", "p99.73")


class StrapsimError(Exception):
    """A failed call: .status (1 bad input, 2 memory, 3 I/O, 4 numeric) and .message."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.message = message


class _Error(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("message", ctypes.c_char * _MESSAGE_BYTES)]


class _RunOptions(ctypes.Structure):
    _fields_ = [("iterations", ctypes.c_long), ("use_seed", ctypes.c_int),
                ("seed", ctypes.c_ulonglong), ("threads", ctypes.c_int),
                ("output_dir", ctypes.c_char_p)]


_Axes = ctypes.c_double * _N


class _RunResult(ctypes.Structure):
    _fields_ = [("iterations", ctypes.c_long), ("seed", ctypes.c_ulonglong),
                ("threads", ctypes.c_int), ("wall_s", ctypes.c_double), ("t_s", ctypes.c_double),
                ("mean_m", _Axes), ("sigma_m", _Axes), ("sigma_ci95_lo_m", _Axes),
                ("sigma_ci95_hi_m", _Axes), ("cf_sigma_m", _Axes), ("lin_sigma_m", _Axes)]


class _Series(ctypes.Structure):
    _fields_ = [("n", ctypes.c_size_t), ("t_s", ctypes.POINTER(ctypes.c_double)),
                ("mean_m", ctypes.POINTER(ctypes.c_double)),
                ("sigma_m", ctypes.POINTER(ctypes.c_double)),
                ("lin_sigma_m", ctypes.POINTER(ctypes.c_double))]


class _Departure(ctypes.Structure):
    _fields_ = [("margin_m", ctypes.c_double), ("mc_count", ctypes.c_long),
                ("p_mc", ctypes.c_double), ("p_mc_ci95_lo", ctypes.c_double),
                ("p_mc_ci95_hi", ctypes.c_double), ("p_exact", ctypes.c_double),
                ("p_exact_err3", ctypes.c_double)]


class _Safety(ctypes.Structure):
    _fields_ = [("worst_3sigma_m", _Axes), ("worst_3sigma_t_s", _Axes), ("lane", ctypes.c_int),
                ("departure", _Departure * len(_DEPARTURES)), ("exact_n_times", ctypes.c_size_t),
                ("exact_grid_dt_s", ctypes.c_double), ("exact_note", ctypes.c_char * 256)]


class _WorstStop(ctypes.Structure):
    _fields_ = [("kept", ctypes.c_int), ("level", ctypes.c_double * len(_PCT_NAMES)),
                ("worst_m", (ctypes.c_double * len(_PCT_NAMES)) * (_N + 1)),
                ("worst_t_s", (ctypes.c_double * len(_PCT_NAMES)) * (_N + 1))]


class _Term(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char * 32), ("label", ctypes.c_char * 32),
                ("lin_sigma_m", _Axes), ("mc_sigma_m", _Axes)]


class _Budget(ctypes.Structure):
    _fields_ = [("t_s", ctypes.c_double), ("n_terms", ctypes.c_size_t),
                ("terms", ctypes.POINTER(_Term)), ("iterations", ctypes.c_long),
                ("wall_s", ctypes.c_double), ("note", ctypes.c_char * 256)]


class _CompareOptions(ctypes.Structure):
    _fields_ = [("at_s", ctypes.POINTER(ctypes.c_double)), ("n_times", ctypes.c_size_t),
                ("mc_iterations", ctypes.c_long), ("use_seed", ctypes.c_int),
                ("seed", ctypes.c_ulonglong), ("threads", ctypes.c_int),
                ("limit_m", ctypes.c_double), ("axis", ctypes.c_int)]


class _TradeoffOptions(ctypes.Structure):
    _fields_ = [("sensor", ctypes.c_int), ("axis", ctypes.c_int), ("k_sigma", ctypes.c_double),
                ("limit_m", ctypes.c_double), ("at_s", ctypes.POINTER(ctypes.c_double)),
                ("n_times", ctypes.c_size_t), ("points", ctypes.c_long)]


def _open_library():
    """$STRAPSIM_LIB, else the soname on the library path, else what find_library finds."""
    given = os.environ.get("STRAPSIM_LIB")
    if given:
        return ctypes.CDLL(given)
    try:
        return ctypes.CDLL("libstrapsim.so.0")
    except OSError:
        found = ctypes.util.find_library("strapsim")
        if found is None:
            raise ImportError("libstrapsim.so.0 not found (install libstrapsim0, or set "
                              "STRAPSIM_LIB to the library's path, or LD_LIBRARY_PATH to its "
                              "folder)") from None
        return ctypes.CDLL(found)


def _load():
    lib = _open_library()
    if lib.strapsim_api_version() < _API_VERSION:
        raise ImportError("libstrapsim has API version %d, this module needs %d or later"
                          % (lib.strapsim_api_version(), _API_VERSION))
    P = ctypes.c_void_p
    sigs = {
        "strapsim_version": (ctypes.c_char_p, []),
        "strapsim_data_dir": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_size_t]),
        "strapsim_default_scene": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_size_t]),
        "strapsim_scene_open": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(P),
                                               ctypes.POINTER(_Error)]),
        "strapsim_scene_open_set": (ctypes.c_int, [ctypes.c_char_p,
                                                   ctypes.POINTER(ctypes.c_char_p),
                                                   ctypes.c_size_t, ctypes.POINTER(P),
                                                   ctypes.POINTER(_Error)]),
        "strapsim_scene_open_mode": (ctypes.c_int, [ctypes.c_char_p,
                                                    ctypes.POINTER(ctypes.c_char_p),
                                                    ctypes.c_size_t, ctypes.c_char_p,
                                                    ctypes.POINTER(P), ctypes.POINTER(_Error)]),
        "strapsim_run_series": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions),
                                               ctypes.POINTER(_RunResult),
                                               ctypes.POINTER(_Series), ctypes.POINTER(_Error)]),
        "strapsim_run_safety": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions),
                                               ctypes.POINTER(_RunResult),
                                               ctypes.POINTER(_Series), ctypes.POINTER(_Safety),
                                               ctypes.POINTER(_Error)]),
        "strapsim_run_worst_stop": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions),
                                                   ctypes.POINTER(_RunResult),
                                                   ctypes.POINTER(_Series),
                                                   ctypes.POINTER(_Safety),
                                                   ctypes.POINTER(_WorstStop),
                                                   ctypes.POINTER(_Error)]),
        "strapsim_series_free": (None, [ctypes.POINTER(_Series)]),
        "strapsim_scene_free": (None, [P]),
        "strapsim_scene_name": (ctypes.c_char_p, [P]),
        "strapsim_scene_path": (ctypes.c_char_p, [P]),
        "strapsim_scene_samples": (ctypes.c_size_t, [P]),
        "strapsim_scene_duration_s": (ctypes.c_double, [P]),
        "strapsim_scene_iterations": (ctypes.c_long, [P]),
        "strapsim_scene_seed": (ctypes.c_ulonglong, [P]),
        "strapsim_run": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions),
                                        ctypes.POINTER(_RunResult), ctypes.POINTER(_Error)]),
        "strapsim_predict": (ctypes.c_int, [P, ctypes.POINTER(_Budget), ctypes.POINTER(_Error)]),
        "strapsim_budget_run": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions),
                                               ctypes.POINTER(_Budget), ctypes.POINTER(_Error)]),
        "strapsim_budget_free": (None, [ctypes.POINTER(_Budget)]),
        "strapsim_compare_json": (ctypes.c_int, [ctypes.POINTER(P),
                                                 ctypes.POINTER(ctypes.c_char_p),
                                                 ctypes.c_size_t,
                                                 ctypes.POINTER(_CompareOptions),
                                                 ctypes.POINTER(ctypes.c_void_p),
                                                 ctypes.POINTER(_Error)]),
        "strapsim_tradeoff_json": (ctypes.c_int, [P, ctypes.POINTER(_TradeoffOptions),
                                                  ctypes.POINTER(ctypes.c_void_p),
                                                  ctypes.POINTER(_Error)]),
        "strapsim_modes_json": (ctypes.c_int, [P, ctypes.POINTER(_RunOptions), ctypes.c_long,
                                               ctypes.POINTER(ctypes.c_void_p),
                                               ctypes.POINTER(_Error)]),
        "strapsim_json_free": (None, [ctypes.c_void_p]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


_lib = _load()


def _check(status, err):
    if status != 0:
        raise StrapsimError(status, err.message.decode("utf-8", "replace"))


def _path_of(fn):
    buf = ctypes.create_string_buffer(4096)
    if fn(buf, len(buf)) < 0:
        raise StrapsimError(1, "path longer than 4095 bytes")
    return buf.value.decode()


def version():
    """The library's version, "0.1.0"."""
    return _lib.strapsim_version().decode()


def data_dir():
    """The folder of the shipped scenarios/ and trajectories/."""
    return _path_of(_lib.strapsim_data_dir)


def default_scene():
    """The scene `strapsim run` runs when given none."""
    return _path_of(_lib.strapsim_default_scene)


def _worst_stop_keys(ws, row):
    """Row row of ws (an axis, or the radial error after them) as run --json's worst_stop_
    keys: {"worst_stop_p50_m": ..., "worst_stop_p50_t_s": ..., ...}."""
    out = {}
    for j, name in enumerate(_PCT_NAMES):
        out["worst_stop_%s_m" % name] = ws.worst_m[row][j]
        out["worst_stop_%s_t_s" % name] = ws.worst_t_s[row][j]
    return out


def _channels(values):
    """{name: per-axis array} as doc/output.md's channels: {axis: {name: value}}."""
    return {a: {k: v[i] for k, v in values.items()} for i, a in enumerate(AXES)}


def _integer(name, value, lo, hi, expected):
    """value as a Python int in [lo, hi], else StrapsimError naming it: ctypes would wrap it
    silently (seed=-1 would run 2**64-1, iterations=2**64+5 would run 5)."""
    try:
        if isinstance(value, bool):
            raise TypeError
        v = operator.index(value)
    except TypeError:
        raise StrapsimError(1, "%s: %r is not an integer (expected %s)"
                            % (name, value, expected)) from None
    if not lo <= v <= hi:
        raise StrapsimError(1, "%s: %d (expected %s)" % (name, v, expected))
    return v


def _path_bytes(name, path):
    """path as the bytes the C library reads, refusing an embedded NUL (C would cut it there)."""
    b = os.fsencode(path)
    if b"\0" in b:
        raise StrapsimError(1, "%s: %r holds a NUL character (expected a file path)"
                            % (name, path))
    return b


def _options(iterations, seed, threads, output_dir):
    return _RunOptions(
        iterations=0 if iterations is None else
        _integer("iterations", iterations, 0, 10**9,
                 "1 to 1000000000, or 0 or None for the scene's"),
        use_seed=seed is not None,
        seed=0 if seed is None else
        _integer("seed", seed, 0, 2**64 - 1, "0 to 2**64-1, or None for the scene's"),
        threads=0 if threads is None else
        _integer("threads", threads, 0, 256, "1 to 256, or 0 or None for one per CPU"),
        output_dir=None if output_dir is None else _path_bytes("output_dir", output_dir))


_SETS_MAX = 32


def _yaml(key, value):
    """value as the YAML flow text the scene reader takes at key (a number, a bool, a text in
    single quotes, a list or dict of them); StrapsimError naming key for anything else."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # a numpy array or scalar
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise StrapsimError(1, "--set %s: %r is not finite (expected a number)"
                                % (key, value))
        return repr(value)
    if isinstance(value, str):
        if "\0" in value or "\n" in value:
            raise StrapsimError(1, "--set %s: %r holds a NUL or a newline (expected one line)"
                                % (key, value))
        return "'" + value.replace("'", "''") + "'"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(key, v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join("%s: %s" % (_key(key, k), _yaml("%s.%s" % (key, k), v))
                               for k, v in value.items()) + "}"
    raise StrapsimError(1, "--set %s: %r is a %s (expected a number, bool, text, list or dict)"
                        % (key, value, type(value).__name__))


def _key(where, k):
    """k as one name of a dotted key, or StrapsimError (the reader refuses other names too, but
    a '=' or ': ' would change what the text means before it got there)."""
    if not isinstance(k, str) or not k or not all(c.isalnum() or c in "._" for c in k):
        raise StrapsimError(1, "--set %s: key %r (expected names of letters, digits and '_')"
                            % (where, k))
    return k


def _overrides(sets, imu):
    """The "KEY=VALUE" texts of imu (a dict: the whole IMU, as an IMU file holds it) and then
    set (a dict of dotted keys, applied in order)."""
    texts = []
    if imu is not None:  # first: set's imu.* keys then reach into it
        if not isinstance(imu, dict):
            raise StrapsimError(1, "imu: %r (expected a dict as an IMU file holds it)" % (imu,))
        texts.append("imu=" + _yaml("imu", imu))
    for k, v in (sets or {}).items():
        texts.append("%s=%s" % (_key(k, k), _yaml(k, v)))
    if len(texts) > _SETS_MAX:
        raise StrapsimError(1, "set: %d overrides (expected at most %d)"
                            % (len(texts), _SETS_MAX))
    return [t.encode() for t in texts]


def _array(ptr, n, stride=1, offset=0):
    """n doubles of ptr (every stride-th from offset) as a numpy array, else a list."""
    try:
        import numpy
    except ImportError:
        return [ptr[k * stride + offset] for k in range(n)]
    if n == 0:
        return numpy.zeros(0)
    return numpy.ctypeslib.as_array(ptr, shape=(n * stride,))[offset::stride].copy()


def _series_dict(sr):
    names = ("mean_m", "sigma_m", "lin_sigma_m")
    return {"t_s": _array(sr.t_s, sr.n),
            "channels": {a: {k: _array(getattr(sr, k), sr.n, _N, i) for k in names}
                         for i, a in enumerate(AXES)}}


def _departure_dict(sf):
    """The asked departure answers of sf as `run --json`'s "departure" ({} without a lane)."""
    out = {}
    for i, side in enumerate(_DEPARTURES):
        d = sf.departure[i]
        if d.margin_m > 0.0:
            out[side] = {k: getattr(d, k) for k in ("margin_m", "p_mc", "p_mc_ci95_lo",
                                                    "p_mc_ci95_hi", "p_exact", "p_exact_err3")}
            out[side]["n_times"] = sf.exact_n_times
            out[side]["mc_count"] = d.mc_count
    return out


def _times(at_s):
    """at_s (None, a number or a sequence of seconds) as a ctypes array and its length."""
    if at_s is None:
        return None, 0
    if isinstance(at_s, (int, float)) and not isinstance(at_s, bool):
        at_s = [at_s]
    if hasattr(at_s, "tolist"):
        at_s = at_s.tolist()
    try:
        values = [float(t) for t in at_s]
    except (TypeError, ValueError):
        raise StrapsimError(1, "at_s: %r (expected a time in s or a list of them)"
                            % (at_s,)) from None
    if not 1 <= len(values) <= 8 or not all(math.isfinite(t) for t in values):
        raise StrapsimError(1, "at_s: %r (expected 1 to 8 finite times in s)" % (at_s,))
    return (ctypes.c_double * len(values))(*values), len(values)


def _real(name, value, expected):
    """value as a finite float, else StrapsimError naming it (a text, None, NaN)."""
    try:
        if isinstance(value, bool):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        raise StrapsimError(1, "%s: %r is not a number (expected %s)"
                            % (name, value, expected)) from None
    if not math.isfinite(v):
        raise StrapsimError(1, "%s: %r (expected %s)" % (name, value, expected))
    return v


def _axis(name, allowed):
    if name not in allowed:
        raise StrapsimError(1, "axis: %r (expected one of %s)" % (name, ", ".join(allowed)))
    return AXES.index(name)


def _json_of(fn, *args):
    """The JSON text a strapsim_*_json call returns, parsed (json module), or StrapsimError."""
    err, out = _Error(), ctypes.c_void_p()
    _check(fn(*args, ctypes.byref(out), ctypes.byref(err)), err)
    try:
        return json.loads(ctypes.string_at(out.value).decode("utf-8"))
    finally:
        _lib.strapsim_json_free(out)


def compare(scenes, labels=None, at_s=None, mc=0, seed=None, threads=None, limit_m=None,
            axis="cross"):
    """Candidates side by side (`strapsim compare`): a dict with the keys of `compare --json`.

    scenes: Scene objects (each with its own overrides or IMU dict), 1 to 32;
    labels: a name per candidate (None: each scene's name); at_s: a time in s
    or up to 8 (None: the trajectory's end); mc: Monte-Carlo iterations per
    candidate (0: the exact linear prediction only); limit_m with axis
    ("along", "cross", "down"): which candidates keep 3 sigma within it.
    Keys: doc/output.md; the values are floats, None where there is none.
    """
    scenes = list(scenes)
    if not scenes or not all(isinstance(s, Scene) for s in scenes):
        raise StrapsimError(1, "compare: scenes %r (expected 1 to 32 Scene objects)" % (scenes,))
    if labels is not None and len(labels) != len(scenes):
        raise StrapsimError(1, "compare: %d labels for %d scenes (expected one per scene)"
                            % (len(labels), len(scenes)))
    arr, n = _times(at_s)
    opt = _CompareOptions(
        at_s=arr, n_times=n,
        mc_iterations=_integer("mc", mc, 0, 10**9, "0 for none, or 2 to 1000000000"),
        use_seed=seed is not None,
        seed=0 if seed is None else _integer("seed", seed, 0, 2**64 - 1, "0 to 2**64-1"),
        threads=0 if threads is None else _integer("threads", threads, 0, 256, "1 to 256"),
        limit_m=0.0 if limit_m is None else _real("limit_m", limit_m, "a length in m, > 0"),
        axis=_axis(axis, ("along", "cross", "down")))
    texts = None if labels is None else [str(x).encode() for x in labels]
    entered = []
    try:
        for s in scenes:
            entered.append(s)
            s._enter()
    except StrapsimError:
        for s in entered[:-1]:
            s._leave()
        raise
    try:
        handles = (ctypes.c_void_p * len(scenes))(*[s._h.value for s in scenes])
        kv = None if texts is None else (ctypes.c_char_p * len(texts))(*texts)
        return _json_of(_lib.strapsim_compare_json, handles, kv, len(scenes), ctypes.byref(opt))
    finally:
        for s in scenes:
            s._leave()


def _budget_dict(b, scene):
    terms = []
    for i in range(b.n_terms + 1):
        t = b.terms[i]
        terms.append({"term": t.label.decode(), "name": t.name.decode(),
                      "channels": _channels({"lin_sigma_m": t.lin_sigma_m,
                                             "sigma_m": t.mc_sigma_m})})
    return {"scene": scene, "t_s": b.t_s, "iterations": b.iterations, "wall_s": b.wall_s,
            "note": b.note.decode(), "terms": terms[:-1], "all": terms[-1]}


class Scene:
    """A scene file and its trajectory, read once (Scene() is the default scene).

    close() (or leaving a with block) releases it; a call after that raises
    StrapsimError. A close() from another thread while a run, predict or
    budget is under way waits for nothing: the scene is released when the
    last such call returns.
    """

    def __init__(self, path=None, set=None, imu=None, mode=None):
        err = _Error()
        h = ctypes.c_void_p()
        self._h = None
        self._busy = 0
        self._closing = False
        self._lock = threading.Lock()
        path = default_scene() if path is None else os.fspath(path)
        texts = _overrides(set, imu)
        kv = (ctypes.c_char_p * max(len(texts), 1))(*texts)
        if mode is not None and not isinstance(mode, str):
            raise StrapsimError(1, "mode: %r (expected %s or %s)"
                                % (mode, ", ".join(MODES[:-1]), MODES[-1]))
        _check(_lib.strapsim_scene_open_mode(_path_bytes("scene", path), kv, len(texts),
                                             None if mode is None else mode.encode(),
                                             ctypes.byref(h), ctypes.byref(err)), err)
        self._h = h
        self._set = dict(set or {})
        self._imu = imu
        self.mode = mode
        self.overrides = [t.decode() for t in texts]
        self.name = _lib.strapsim_scene_name(h).decode()
        self.path = _lib.strapsim_scene_path(h).decode()
        self.samples = _lib.strapsim_scene_samples(h)
        self.duration_s = _lib.strapsim_scene_duration_s(h)
        self.iterations = _lib.strapsim_scene_iterations(h)
        self.seed = _lib.strapsim_scene_seed(h)

    def with_overrides(self, set=None, imu=None):
        """A new Scene of the same file with this one's overrides, then set's (a later value of
        a key wins) and imu (None: this one's)."""
        merged = dict(self._set)
        merged.update(set or {})
        return Scene(self.path, set=merged, imu=self._imu if imu is None else imu, mode=self.mode)

    def _enter(self):
        """The handle for one call, counted so that close() does not free it under the call."""
        with self._lock:
            if self._h is None or self._closing:
                raise StrapsimError(1, "scene %s: used after close()" % self.path)
            self._busy += 1
            return self._h

    def _leave(self):
        with self._lock:
            self._busy -= 1
            if self._closing and self._busy == 0:
                self._free()

    def _free(self):
        """Release the handle; the caller holds the lock."""
        if self._h is not None:
            _lib.strapsim_scene_free(self._h)
            self._h = None

    def close(self):
        """Release the scene (also done when it is collected): at once, or when the calls under
        way in other threads have returned."""
        lock = getattr(self, "_lock", None)
        if lock is None:
            return
        with lock:
            self._closing = True
            if self._busy == 0:
                self._free()

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, fn, *args):
        h = self._enter()
        try:
            return fn(h, *args)
        finally:
            self._leave()

    def run(self, iterations=None, seed=None, threads=None, output_dir=None, series=False):
        """The Monte Carlo (`strapsim run`): a dict of the final-time results, per axis under
        "channels" (doc/output.md).

        iterations, seed: None for the scene's; threads None: one per CPU;
        output_dir: also write the run's files there (as `strapsim run -o DIR`);
        series: also "series", the statistics at every sample ({"t_s": array,
        "channels": {axis: {"mean_m", "sigma_m", "lin_sigma_m": array}}}), numpy
        arrays when numpy is importable, else lists.
        Each axis also has its worst point over the stop ("worst_3sigma_m",
        "worst_3sigma_t_s"); a scene with a lane: section has "departure", the
        probabilities of leaving the lane and of overrunning the stopping point
        ({"left"|"right"|"overrun": {"margin_m", "p_mc", "p_mc_ci95_lo",
        "p_mc_ci95_hi", "p_exact", "p_exact_err3", "n_times", "mc_count"}}, the
        asked ones, as `run --json`; doc/departure.md) and, where the exact
        answer is missing, "departure_note" saying why. Each axis and "radial" (the
        horizontal error) have each percentile's worst point over the stop
        ("worst_stop_p50_m", "worst_stop_p50_t_s", ... "worst_stop_p99.73_t_s":
        summary.csv's columns; NaN for north and east, and for every axis of a run
        too large to keep the grid of the stop).
        """
        err, res, sr, sf, ws = _Error(), _RunResult(), _Series(), _Safety(), _WorstStop()
        opt = _options(iterations, seed, threads, output_dir)
        _check(self._call(_lib.strapsim_run_worst_stop, ctypes.byref(opt), ctypes.byref(res),
                          ctypes.byref(sr) if series else None, ctypes.byref(sf),
                          ctypes.byref(ws), ctypes.byref(err)), err)
        try:
            out = {"scene": self.name}
            out.update({k: getattr(res, k) for k in ("iterations", "seed", "threads", "wall_s",
                                                     "t_s")})
            values = {k: getattr(res, k) for k in ("mean_m", "sigma_m", "sigma_ci95_lo_m",
                                                   "sigma_ci95_hi_m")}
            values["3sigma_m"] = [3.0 * s for s in res.sigma_m]
            values["cf_sigma_m"] = res.cf_sigma_m
            values["lin_sigma_m"] = res.lin_sigma_m
            values["worst_3sigma_m"] = sf.worst_3sigma_m
            values["worst_3sigma_t_s"] = sf.worst_3sigma_t_s
            out["channels"] = _channels(values)
            for i, a in enumerate(AXES):
                out["channels"][a].update(_worst_stop_keys(ws, i))
            out["radial"] = _worst_stop_keys(ws, _N)
            if sf.lane:
                out["departure"] = _departure_dict(sf)
                note = sf.exact_note.decode("utf-8", "replace")
                if note:
                    out["departure_note"] = note
            if series:
                out["series"] = _series_dict(sr)
            return out
        finally:
            _lib.strapsim_series_free(ctypes.byref(sr))

    def predict(self):
        """The exact linear prediction (`strapsim predict`): {"terms": [...], "all": {...}}, each
        term with "term", "name" and per axis under "channels" "lin_sigma_m" ("sigma_m" NaN)."""
        err, b = _Error(), _Budget()
        _check(self._call(_lib.strapsim_predict, ctypes.byref(b), ctypes.byref(err)), err)
        try:
            return _budget_dict(b, self.name)
        finally:
            _lib.strapsim_budget_free(ctypes.byref(b))

    def tradeoff(self, axis, sigma, limit_m, at_s, sensor="gyro", points=41):
        """The white-noise / bias-instability frontier of one sensor (`strapsim tradeoff`): a
        dict with the keys of `tradeoff --json` (doc/output.md).

        For each time of at_s (a time in s or up to 8), the pairs at which sigma
        times the 1 sigma of axis equals limit_m (m), the sensor's three axes
        alike and the scene's other terms as they are, from the exact linear
        prediction; and the scene's own IMU against each ("scene_imu").
        """
        arr, n = _times(at_s)
        if arr is None:
            raise StrapsimError(1, "at_s: None (expected a time in s or a list of them)")
        if sensor not in ("gyro", "accel"):
            raise StrapsimError(1, "sensor: %r (expected gyro or accel)" % (sensor,))
        opt = _TradeoffOptions(sensor=0 if sensor == "gyro" else 1, axis=_axis(axis, AXES),
                               k_sigma=_real("sigma", sigma, "a multiple of sigma, > 0"),
                               limit_m=_real("limit_m", limit_m, "a length in m, > 0"),
                               at_s=arr, n_times=n,
                               points=_integer("points", points, 2, 10000, "2 to 10000"))
        return self._call(lambda h: _json_of(_lib.strapsim_tradeoff_json, h, ctypes.byref(opt)))

    def modes(self, iterations=None, seed=None, threads=None, ekf_budget_iterations=None,
              output_dir=None):
        """The scene free inertial, dead reckoning and EKF-aided (`strapsim modes`): a dict with
        the keys and values of `modes --json` for the same iterations, seed and
        ekf_budget_iterations (doc/output.md), the command's own code run by the library
        (strapsim_modes_json).

        Per mode ("modes": a list of dicts) its 1 sigma and 3 sigma along and cross at
        the end, the exact budget of free inertial and dead reckoning with its dominant
        terms, the EKF's per-source Monte-Carlo budget and its NEES. A scene in navigation
        mode ekf_gnss (a gnss: receiver and outage_s, doc/gnss.md) runs those three over
        its stop alone, cut from the drive at outage_s, from the truth there, and adds the
        row "ekf_gnss": the filter GNSS-aided over the drive, then the stop from its own
        hand-over, its 1 sigma absolute and since the outage ("since_outage_sigma_m");
        "t_s" is then the stop's duration. A scene without gnss: has three rows, and
        "ekf_gnss_omitted" says why.

        iterations, seed: None for the scene's (iterations 1 is refused, as the command's
        -n 1); threads None: one per CPU (the numbers do not depend on it);
        ekf_budget_iterations: iterations of each Monte Carlo of the EKF's budget, None
        for the command's default (200, or iterations if fewer), 0 for none;
        output_dir: also write the command's files there (modes.csv, modes_budget.csv,
        run.json), its path then under "output_dir" (else None).
        """
        opt = _options(iterations, seed, threads, output_dir)
        nb = -1 if ekf_budget_iterations is None else _integer(
            "ekf_budget_iterations", ekf_budget_iterations, 0, 10**9,
            "0 for no EKF budget, 1 to 1000000000, or None for the default")
        return self._call(lambda h: _json_of(_lib.strapsim_modes_json, h, ctypes.byref(opt), nb))

    def budget(self, iterations=None, seed=None, threads=None, output_dir=None):
        """The error budget (`strapsim budget`): predict's dict, each term's "sigma_m" the 1 sigma
        of its own Monte Carlo."""
        err, b = _Error(), _Budget()
        opt = _options(iterations, seed, threads, output_dir)
        _check(self._call(_lib.strapsim_budget_run, ctypes.byref(opt), ctypes.byref(b),
                          ctypes.byref(err)), err)
        try:
            return _budget_dict(b, self.name)
        finally:
            _lib.strapsim_budget_free(ctypes.byref(b))


def _number(s):
    try:
        return float(s) if s != "" else math.nan
    except ValueError:
        return s


def _read_csv(path):
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        return pandas.read_csv(path)
    with open(path, newline="", encoding="utf-8") as f:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise StrapsimError(1, "%s:%d: not JSON: %s (expected the run.json strapsim writes)"
                            % (path, e.lineno, e.msg)) from None


def read_output(directory):
    """The files of an output directory: {"summary": table, ..., "run": dict of run.json}.

    Each NAME.csv becomes a table under NAME: a pandas DataFrame when pandas is
    importable, else a list of dicts (numbers as floats, empty cells NaN).
    Every failure raises StrapsimError: status 3 for a file that cannot be
    read, 1 for one that does not parse (the file named).
    """
    out = {}
    try:
        names = sorted(os.listdir(directory))
    except OSError as e:
        raise StrapsimError(3, "%s: cannot read the output directory: %s"
                            % (directory, e.strerror or e)) from None
    for name in names:
        path = os.path.join(directory, name)
        try:
            if name.endswith(".csv"):
                out[name[:-4]] = _read_csv(path)
            elif name == "run.json":
                out["run"] = _read_json(path)
        except StrapsimError:
            raise
        except OSError as e:
            raise StrapsimError(3, "%s: cannot read: %s" % (path, e.strerror or e)) from None
        except (ValueError, csv.Error) as e:  # UnicodeDecodeError, pandas' ParserError
            raise StrapsimError(1, "%s: not a CSV table strapsim writes: %s"
                                % (path, str(e).splitlines()[0] if str(e) else type(e).__name__)
                                ) from None
    if not out:
        raise StrapsimError(3, "%s: no strapsim outputs (expected summary.csv, run.json, ...)"
                            % directory)
    return out
