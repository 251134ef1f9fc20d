"""strapsim: the strap-down inertial navigation error simulator from Python.

A thin ctypes layer over libstrapsim (the C API of strapsim.h): open a scene,
run its Monte Carlo, predict it exactly, make its error budget, and read an
output directory. Errors raise StrapsimError with the library's message
("file:line: what is wrong (expected ...)"). Needs only the standard library;
read_output gives pandas DataFrames when pandas is importable, else lists of
dicts. Positions are in metres; the axes are north, east, down, along, cross.

    import strapsim
    scene = strapsim.Scene()            # the default scene
    r = scene.run(iterations=50)
    print(r["sigma_m"]["cross"])

The library is found as $STRAPSIM_LIB (a path) when set, else by its soname
libstrapsim.so.0 (the system's library path, LD_LIBRARY_PATH).
"""
import csv
import ctypes
import json
import math
import os

__all__ = ["Scene", "StrapsimError", "AXES", "default_scene", "data_dir", "read_output",
           "version"]

AXES = ("north", "east", "down", "along", "cross")
_N = len(AXES)
_MESSAGE_BYTES = 4096
_API_VERSION = 1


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


class _Term(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char * 32), ("label", ctypes.c_char * 32),
                ("lin_sigma_m", _Axes), ("mc_sigma_m", _Axes)]


class _Budget(ctypes.Structure):
    _fields_ = [("t_s", ctypes.c_double), ("n_terms", ctypes.c_size_t),
                ("terms", ctypes.POINTER(_Term)), ("iterations", ctypes.c_long),
                ("wall_s", ctypes.c_double), ("note", ctypes.c_char * 256)]


def _load():
    lib = ctypes.CDLL(os.environ.get("STRAPSIM_LIB") or "libstrapsim.so.0")
    if lib.strapsim_api_version() != _API_VERSION:
        raise ImportError("libstrapsim has API version %d, this module needs %d"
                          % (lib.strapsim_api_version(), _API_VERSION))
    P = ctypes.c_void_p
    sigs = {
        "strapsim_version": (ctypes.c_char_p, []),
        "strapsim_data_dir": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_size_t]),
        "strapsim_default_scene": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_size_t]),
        "strapsim_scene_open": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(P),
                                               ctypes.POINTER(_Error)]),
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


def _axes(arr):
    return {a: arr[i] for i, a in enumerate(AXES)}


def _options(iterations, seed, threads, output_dir):
    return _RunOptions(iterations=iterations or 0, use_seed=seed is not None,
                       seed=seed or 0, threads=threads or 0,
                       output_dir=None if output_dir is None else os.fsencode(output_dir))


def _budget_dict(b):
    terms = []
    for i in range(b.n_terms + 1):
        t = b.terms[i]
        terms.append({"name": t.name.decode(), "label": t.label.decode(),
                      "lin_sigma_m": _axes(t.lin_sigma_m), "mc_sigma_m": _axes(t.mc_sigma_m)})
    return {"t_s": b.t_s, "iterations": b.iterations, "wall_s": b.wall_s,
            "note": b.note.decode(), "terms": terms[:-1], "all": terms[-1]}


class Scene:
    """A scene file and its trajectory, read once (Scene() is the default scene)."""

    def __init__(self, path=None):
        err = _Error()
        self._h = ctypes.c_void_p()
        path = default_scene() if path is None else os.fspath(path)
        _check(_lib.strapsim_scene_open(os.fsencode(path), ctypes.byref(self._h),
                                        ctypes.byref(err)), err)
        self.name = _lib.strapsim_scene_name(self._h).decode()
        self.path = _lib.strapsim_scene_path(self._h).decode()
        self.samples = _lib.strapsim_scene_samples(self._h)
        self.duration_s = _lib.strapsim_scene_duration_s(self._h)
        self.iterations = _lib.strapsim_scene_iterations(self._h)
        self.seed = _lib.strapsim_scene_seed(self._h)

    def close(self):
        """Release the scene (also done when it is collected)."""
        if self._h:
            _lib.strapsim_scene_free(self._h)
            self._h = ctypes.c_void_p()

    def __del__(self):
        if getattr(self, "_h", None) is not None:
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def run(self, iterations=None, seed=None, threads=None, output_dir=None):
        """The Monte Carlo (`strapsim run`): a dict of the final-time results per axis.

        iterations, seed: None for the scene's; threads None: one per CPU;
        output_dir: also write the run's files there (as `strapsim run -o DIR`).
        """
        err, res = _Error(), _RunResult()
        opt = _options(iterations, seed, threads, output_dir)
        _check(_lib.strapsim_run(self._h, ctypes.byref(opt), ctypes.byref(res),
                                 ctypes.byref(err)), err)
        out = {k: getattr(res, k) for k in ("iterations", "seed", "threads", "wall_s", "t_s")}
        for k in ("mean_m", "sigma_m", "sigma_ci95_lo_m", "sigma_ci95_hi_m", "cf_sigma_m",
                  "lin_sigma_m"):
            out[k] = _axes(getattr(res, k))
        return out

    def predict(self):
        """The exact linear prediction (`strapsim predict`): {"terms": [...], "all": {...}}."""
        err, b = _Error(), _Budget()
        _check(_lib.strapsim_predict(self._h, ctypes.byref(b), ctypes.byref(err)), err)
        try:
            return _budget_dict(b)
        finally:
            _lib.strapsim_budget_free(ctypes.byref(b))

    def budget(self, iterations=None, seed=None, threads=None, output_dir=None):
        """The error budget (`strapsim budget`): predict's dict with each term's Monte Carlo."""
        err, b = _Error(), _Budget()
        opt = _options(iterations, seed, threads, output_dir)
        _check(_lib.strapsim_budget_run(self._h, ctypes.byref(opt), ctypes.byref(b),
                                        ctypes.byref(err)), err)
        try:
            return _budget_dict(b)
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


def read_output(directory):
    """The files of an output directory: {"summary": table, ..., "run": dict of run.json}.

    Each NAME.csv becomes a table under NAME: a pandas DataFrame when pandas is
    importable, else a list of dicts (numbers as floats, empty cells NaN).
    """
    out = {}
    for name in sorted(os.listdir(directory)):
        path = os.path.join(directory, name)
        if name.endswith(".csv"):
            out[name[:-4]] = _read_csv(path)
        elif name == "run.json":
            with open(path, encoding="utf-8") as f:
                out["run"] = json.load(f)
    if not out:
        raise StrapsimError(3, "%s: no strapsim outputs (expected summary.csv, run.json, ...)"
                            % directory)
    return out
