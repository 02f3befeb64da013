"""curvefold for Python: curved-tile origami on NumPy.

    import curvefold as cf
    p = cf.Problem("problems/annulus.yaml", set={"crease.folded.tau": 0.5})  # or text="..."
    e = p.energy(t=1.0)     # the same dict as `curvefold energy --json`
    g = p.scan({"crease.folded.kappa": (1.05, 3.0, 400), "crease.folded.tau": (-0.3, 0.3, 200)})
    g["E_total"].shape      # (400, 200): the same bits as `curvefold scan`; g["axes"] holds the axes
    m = p.shape(t=1.0)      # {"vertices": (n, 3), "flat": (n, 2), "normals": (n, 3), "faces": (m, 3), "tile": (m,)}
    r = p.path(objective="integral")   # path.json as a dict; r["arrays"]: path.csv's columns

The binding is ctypes over the shared library's embedding API (include/curvefold/embed.h):
opaque handles and arrays NumPy owns, no struct layouts copied here.  ctypes releases the GIL
during every call, so other Python threads run while a scan computes.  Errors raise subclasses
of curvefold.Error with the CLI's exit code and message (file, line and column for input).

The library is found as $CURVEFOLD_LIB, else libcurvefold.so.0 next to this file (an installed
package, `make python`), else the system's (ldconfig)."""

import ctypes
import ctypes.util
import json
import math
import os
import threading

import numpy as np

__all__ = ["Problem", "Error", "InputError", "NotAFoldError", "InternalError", "library"]
__version__ = "0.1.0"


class Error(Exception):
    """A curvefold failure: .exit_code is what the CLI would exit with, .status the library's code."""

    exit_code = 1

    def __init__(self, message, status):
        super().__init__(message)
        self.status = status


class InternalError(Error):
    """Exit code 1: an internal or numerical failure."""

    exit_code = 1


class InputError(Error):
    """Exit code 2: bad usage or invalid input (the message says what and where)."""

    exit_code = 2


class NotAFoldError(Error):
    """Exit code 3: the requested state is not an isometric fold (the message says why and at which s)."""

    exit_code = 3


def _load():
    here = os.path.dirname(os.path.abspath(__file__))
    for cand in (os.environ.get("CURVEFOLD_LIB"), os.path.join(here, "libcurvefold.so.0"),
                 ctypes.util.find_library("curvefold")):
        if cand and (os.path.sep not in cand or os.path.exists(cand)):
            try:
                return ctypes.CDLL(cand)
            except OSError:
                continue
    raise ImportError("curvefold: libcurvefold.so.0 not found; set CURVEFOLD_LIB or run `make python`")


library = _load()
_c = library
_dp = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
_ip = np.ctypeslib.ndpointer(dtype=np.intc, flags="C_CONTIGUOUS")
_c.cf_embed_open.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p),
                             ctypes.c_size_t, ctypes.POINTER(ctypes.c_void_p), ctypes.c_char_p, ctypes.c_size_t]
_c.cf_embed_open.restype = ctypes.c_int
_c.cf_embed_close.argtypes = [ctypes.c_void_p]
_c.cf_embed_close.restype = None
_c.cf_embed_kind.argtypes = [ctypes.c_void_p]
_c.cf_embed_kind.restype = ctypes.c_int
_c.cf_embed_exit_code.argtypes = [ctypes.c_int]
_c.cf_embed_exit_code.restype = ctypes.c_int
_c.cf_embed_energy_json.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_char_p, ctypes.c_size_t,
                                    ctypes.c_char_p, ctypes.c_size_t]
_c.cf_embed_energy_json.restype = ctypes.c_int
_c.cf_embed_scan.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p), _dp, _dp,
                             np.ctypeslib.ndpointer(dtype=np.dtype(ctypes.c_long), flags="C_CONTIGUOUS"), ctypes.c_int,
                             _dp, _dp, _dp, _dp, _ip, ctypes.c_char_p, ctypes.c_size_t]
_c.cf_embed_scan.restype = ctypes.c_int
_c.cf_embed_shape.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_long, ctypes.c_long,
                              ctypes.POINTER(ctypes.c_long), ctypes.POINTER(ctypes.c_long), ctypes.c_char_p,
                              ctypes.c_size_t]
_c.cf_embed_shape.restype = ctypes.c_int
_c.cf_embed_shape_copy.argtypes = [ctypes.c_void_p, _dp, _dp, _dp, _ip, _ip]
_c.cf_embed_shape_copy.restype = None
_c.cf_embed_path.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_int, ctypes.c_int,
                             ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                             ctypes.c_size_t]
_c.cf_embed_path.restype = ctypes.c_int
_c.cf_embed_design.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_char_p),
                               ctypes.POINTER(ctypes.c_char_p), ctypes.c_int, ctypes.c_double, ctypes.c_char_p,
                               ctypes.c_char_p, ctypes.c_size_t]
_c.cf_embed_design.restype = ctypes.c_int
_c.cf_status_name.argtypes = [ctypes.c_int]
_c.cf_status_name.restype = ctypes.c_char_p

_MSG = 4096


def _raise(st, msg):
    code = _c.cf_embed_exit_code(st)
    text = msg.value.decode("utf-8", "replace") or "curvefold: status %d" % st
    raise {1: InternalError, 2: InputError, 3: NotAFoldError}.get(code, Error)(text, st)


def _whole(x, lo, hi):
    """x as an int when it is a whole number in lo..hi (3, 3.0, numpy integers), else None"""
    if isinstance(x, bool):
        return None
    try:
        f = float(x)
    except (TypeError, ValueError, OverflowError):
        return None
    return int(f) if math.isfinite(f) and f == int(f) and lo <= f <= hi else None


def _out_folder(out):
    """refuse an out= that is a file (os.makedirs would raise its own error, after the checks)"""
    if out is not None and os.path.exists(out) and not os.path.isdir(out):
        raise InputError("curvefold: out=%r is a file, not a folder" % (out,), -1)


def _value(v):
    """a Python value as --set takes it (numbers exactly, strings quoted as YAML)"""
    if isinstance(v, bool):
        raise TypeError("curvefold: a boolean is not a value of a problem file")
    if isinstance(v, (int, float, np.floating, np.integer)):
        return repr(float(v))
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return json.dumps(str(v))  # a YAML double-quoted string


class Problem:
    """A problem file (path) or YAML text (text=...), with overrides set={"key.path": value}."""

    def __init__(self, path=None, set=None, text=None):
        if (path is None) == (text is None):
            raise TypeError("curvefold.Problem: give a file path or text=, not both")
        sets = ["%s=%s" % (k, _value(v)) for k, v in (set or {}).items()]
        if any("\0" in x for x in sets):  # (C would read each up to the NUL: another override)
            raise InputError("curvefold: an override holds a NUL byte: %r" % ([x for x in sets if "\0" in x][0],), -1)
        arr = (ctypes.c_char_p * max(1, len(sets)))(*[s.encode("utf-8", "surrogateescape") for s in sets])
        h = ctypes.c_void_p()
        msg = ctypes.create_string_buffer(_MSG)
        name = os.fsencode(path) if path is not None else b"<text>"
        if b"\0" in name:  # (C would read the name up to the NUL: another file)
            raise InputError("curvefold: the file name %r holds a NUL byte" % (path,), -1)
        if text is not None and not isinstance(text, (str, bytes)):
            raise InputError("curvefold: text= is the problem's YAML as str or bytes, got %s" % type(text).__name__, -1)
        data = (text if isinstance(text, bytes) else text.encode("utf-8", "surrogateescape")) if text is not None else None
        st = _c.cf_embed_open(name, data, len(data) if data else 0, arr, len(sets), ctypes.byref(h), msg, _MSG)
        if st != 0:
            _raise(st, msg)
        self._h = h
        self._lock = threading.Lock()  # a handle is used by one thread at a time (embed.h)
        self.kind = ("crease", "structure", "vertex")[_c.cf_embed_kind(h)]

    def _handle(self):
        if not getattr(self, "_h", None):
            raise InputError("curvefold: this Problem is closed", -1)
        return self._h

    def close(self):
        if getattr(self, "_h", None):
            with self._lock:
                _c.cf_embed_close(self._h)
                self._h = None

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def energy(self, t=None):
        """The energy at t (None: the file's t) as the dict `curvefold energy --json` prints."""
        buf = ctypes.create_string_buffer(8192)
        msg = ctypes.create_string_buffer(_MSG)
        with self._lock:
            st = _c.cf_embed_energy_json(self._handle(), t is not None, float(t) if t is not None else 0.0, buf, 8192,
                                         msg, _MSG)
        if st != 0:
            _raise(st, msg)
        return json.loads(buf.value.decode())

    def scan(self, axes, threads=0):
        """The energy over a grid: axes {"key": (a, b, n), ...} in order (the first varies fastest in
        scan.csv).  Arrays of shape (n1, n2, ...): E_left, E_right, E_total, abserr (NaN where no
        fold), margin_rulings_left, margin_rulings_right, margin_kappa, fail_s, and status (names as
        in scan.csv); "axes" maps each key to its values."""
        keys = list(axes)
        if not 1 <= len(keys) <= 6:
            raise InputError("curvefold: a scan takes 1 to 6 axes", -1)
        spec = {}
        for k in keys:  # (checked here: NumPy would raise its own errors allocating the results)
            if not isinstance(k, str) or "\0" in k:
                raise InputError("curvefold: an axis key is a string without NUL bytes, got %r" % (k,), -1)
            try:
                v = tuple(axes[k])
                spec[k] = (float(v[0]), float(v[1]), _whole(v[2], 1, 50_000_000)) if len(v) == 3 else None
            except (TypeError, ValueError, OverflowError):
                spec[k] = None
            if spec[k] is None or spec[k][2] is None:
                raise InputError("curvefold: axis %s needs (a, b, n) with a whole n in 1..5e7, got %r" % (k, axes[k]), -1)
        nth = _whole(threads, 0, 1024)
        if nth is None:
            raise InputError("curvefold: threads needs an integer in 0..1024 (0: all cores), got %r" % (threads,), -1)
        threads = nth
        a = np.array([spec[k][0] for k in keys])
        b = np.array([spec[k][1] for k in keys])
        n = np.array([spec[k][2] for k in keys], dtype=np.dtype(ctypes.c_long))
        npts = float(np.prod(n.astype(float)))
        if npts > 50_000_000:
            raise InputError("curvefold: %.0f points is more than a scan holds (5e7)" % npts, -1)
        N = int(np.prod(n))
        E = np.empty(3 * N)
        abserr = np.empty(N)
        margin = np.empty(3 * N)
        fail_s = np.empty(N)
        status = np.empty(N, dtype=np.intc)
        karr = (ctypes.c_char_p * len(keys))(*[k.encode() for k in keys])
        msg = ctypes.create_string_buffer(_MSG)
        with self._lock:
            st = _c.cf_embed_scan(self._handle(), len(keys), karr, a, b, n, int(threads), E, abserr, margin, fail_s,
                                  status, msg, _MSG)
        if st != 0:
            _raise(st, msg)
        shape = tuple(int(x) for x in n)

        def grid(v):  # point i = i1 + n1 (i2 + n2 (...)): Fortran order of the axes
            return v.reshape(shape, order="F")

        out = {"E_left": grid(E[0::3]), "E_right": grid(E[1::3]), "E_total": grid(E[2::3]), "abserr": grid(abserr),
               "margin_rulings_left": grid(margin[0::3]), "margin_rulings_right": grid(margin[1::3]),
               "margin_kappa": grid(margin[2::3]), "fail_s": grid(fail_s)}
        lo = int(status.min())  # the names by a table over the codes present: no loop over points
        lut = np.array([_c.cf_status_name(c).decode() for c in range(lo, int(status.max()) + 1)], dtype=object)
        out["status"] = grid(lut[status - lo])
        out["status_code"] = grid(status)
        out["axes"] = {k: _axis(a[i], b[i], int(n[i])) for i, k in enumerate(keys)}
        return out

    def shape(self, t=None, ns=64, nv=16):
        """The folded tiles at t as arrays: vertices (n, 3), flat (n, 2), normals (n, 3), faces (m, 3)
        and tile (m,: 0 left, 1 right): the mesh `curvefold shape` writes."""
        np_ = ctypes.c_long()
        nt = ctypes.c_long()
        msg = ctypes.create_string_buffer(_MSG)
        with self._lock:
            h = self._handle()
            st = _c.cf_embed_shape(h, t is not None, float(t) if t is not None else 0.0, int(ns), int(nv),
                                   ctypes.byref(np_), ctypes.byref(nt), msg, _MSG)
            if st != 0:
                _raise(st, msg)
            flat = np.empty(2 * np_.value)
            folded = np.empty(3 * np_.value)
            normal = np.empty(3 * np_.value)
            faces = np.empty(3 * nt.value, dtype=np.intc)
            tile = np.empty(nt.value, dtype=np.intc)
            _c.cf_embed_shape_copy(h, flat, folded, normal, faces, tile)
        return {"vertices": folded.reshape(-1, 3), "flat": flat.reshape(-1, 2), "normals": normal.reshape(-1, 3),
                "faces": faces.reshape(-1, 3), "tile": tile}


def _result(out, stem, given):
    """STEM.json of a command's folder as a dict, STEM.csv's columns as NumPy arrays in "arrays", and
    "out" (the folder) when the caller gave it"""
    r = json.load(open(os.path.join(out, stem + ".json")))
    cols = np.genfromtxt(os.path.join(out, stem + ".csv"), delimiter=",", names=True, dtype=None, encoding="utf-8",
                         ndmin=1)  # (one row: 1-d arrays, not 0-d)
    r["arrays"] = {name: np.asarray(cols[name]) for name in cols.dtype.names}
    if given:
        r["out"] = os.fspath(out)
    return r


def _path(self, out=None, objective="barrier", t=None, start_t=None, images=16, modes_kappa=1, modes_tau=1,
          reference=0, frames=0):
    """The least-energy folding path, as `curvefold path --out OUT` computes and writes it (OUT:
    a temporary folder when None): path.json as a dict, with "arrays" (the re-checked samples of
    path.csv as NumPy arrays by column) and "out" (the folder, when given)."""
    import tempfile
    if objective not in ("barrier", "integral"):
        raise InputError("curvefold: objective is barrier or integral, got %r" % (objective,), -1)
    for name, v in (("t", t), ("start_t", start_t)):  # (a NaN start_t once meant the flat start)
        if v is not None and not math.isfinite(float(v)):
            raise InputError("curvefold: %s must be finite, got %r" % (name, v), -1)
    _out_folder(out)
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="curvefold-path-")
        out = tmp.name
    os.makedirs(out, exist_ok=True)
    msg = ctypes.create_string_buffer(_MSG)
    try:
        with self._lock:
            st = _c.cf_embed_path(self._handle(), t is not None, float(t) if t is not None else 0.0,
                              float(start_t) if start_t is not None else math.nan, objective == "integral", int(images),
                              int(modes_kappa), int(modes_tau), int(reference), int(frames), os.fspath(out).encode(),
                              msg, _MSG)
        if st != 0:
            _raise(st, msg)
        return _result(out, "path", tmp is None)
    finally:
        if tmp is not None:
            tmp.cleanup()


Problem.path = _path


def _option_text(name, v):
    """a design option's value as the CLI takes it: numbers exactly, (a, b) as A:B, (t0, t1, n) as T0:T1:N"""
    if isinstance(v, bool):
        raise InputError("curvefold: design option %s takes a value, not %r" % (name, v), -1)
    def count(x):  # a count must be a whole number: 1.5 is refused, not cut to 1
        c = _whole(x, -math.inf, math.inf)
        if c is None:
            raise InputError("curvefold: design option %s needs a whole number, got %r" % (name, x), -1)
        return repr(c)
    if isinstance(v, (tuple, list)) and all(isinstance(x, (int, float, np.floating, np.integer)) for x in v):
        return ":".join(count(x) if (name == "path" and i == 2) else repr(float(x)) for i, x in enumerate(v))
    if isinstance(v, (int, float, np.floating, np.integer)):
        return count(v) if name in ("maxeval", "nodes") else repr(float(v))
    return str(v)


def _design(self, out=None, t=None, **options):
    """A thickness design, as `curvefold design --out OUT` computes and writes it (OUT: a temporary
    folder when None).  The options are the CLI's with '_' for '-': model="profile:8",
    target_branch="B", goal="stiffness", target="energy:left@1=0.5" (or a list of them),
    h_range=(0.5, 2), volume=V, volume_max=V, no_budget=True, path=(t0, t1, n), margin="difference",
    tiles="left", profile="0.1*t^2", algorithm="LD_MMA", maxeval=N, nodes=N, goal_tol=X.
    Returns design.json as a dict, with "arrays" (design.csv by column, NumPy arrays) and "out"
    (the folder, when given).  A goal not reached raises NotAFoldError (exit 3), a design that
    fails its re-check InternalError, as the CLI exits; their files are written to OUT."""
    import tempfile
    names, values = [], []
    for key, v in options.items():
        name = key.replace("_", "-")
        if name == "no-budget":
            if v:
                names.append(name)
                values.append(None)
            continue
        for x in (v if name == "target" and isinstance(v, (list, tuple)) and v and isinstance(v[0], str) else [v]):
            names.append(name)
            values.append(_option_text(name, x).encode())
    _out_folder(out)
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="curvefold-design-")
        out = tmp.name
    os.makedirs(out, exist_ok=True)
    msg = ctypes.create_string_buffer(_MSG)
    n = len(names)
    karr = (ctypes.c_char_p * max(1, n))(*[k.encode() for k in names])
    varr = (ctypes.c_char_p * max(1, n))(*values)
    try:
        with self._lock:
            st = _c.cf_embed_design(self._handle(), n, karr, varr, t is not None, float(t) if t is not None else 0.0,
                                    os.fspath(out).encode(), msg, _MSG)
        if st != 0:
            _raise(st, msg)
        return _result(out, "design", tmp is None)
    finally:
        if tmp is not None:
            tmp.cleanup()


Problem.design = _design


def _axis(a, b, n):
    """the values of an axis exactly as the library's cf_axis_value gives them"""
    if n <= 1:
        return np.array([a])
    i = np.arange(n, dtype=np.float64)
    v = a + (b - a) * (i / (n - 1))
    v[-1] = b
    return v
