# SPDX-License-Identifier: MIT
"""amphibox: the vibration-driven amphibious robot's physics, from Python.

    import amphibox, numpy
    sim = amphibox.Sim()
    sim.set("motor.omega", "34rad/s")     # a string takes units, as the console's `set`
    sim.run(30)                            # in C; the GIL is released while it runs
    sim.metrics()["speed[BL/s]"]
    rows = amphibox.sweep({"motor.omega": numpy.arange(10, 51)}, settle=15, measure=15)
    rows["speed[BL/s]"]

Every value is SI (m, kg, s, N, rad) unless a string names its unit. Columns
are named as the program's CSV files name them ("NAME[unit]"). Errors raise
amphibox.Error with the console's one-line message. A Sim is not to be used
from two threads at once; separate Sims run in parallel threads.
"""
import os as _os
import shutil as _shutil
import subprocess as _subprocess
from collections import namedtuple

import numpy as _np

from ._amphibox import ffi as _ffi, lib as _lib

__all__ = ["Error", "Param", "Sim", "sweep", "params", "version", "channels", "metric_names", "program"]

_lib.amphpy_init()

_KINDS = ("real", "int", "bool", "choice")


class Error(Exception):
    """A refused value, a run that failed, a sweep refused: the console's one-line message."""


def _err():
    return _ffi.new("char[]", _lib.AMPHPY_ERR)


def _raise(buf):
    raise Error(_ffi.string(buf).decode("utf-8", "replace"))


def _text(p):
    return _ffi.string(p).decode("utf-8") if p != _ffi.NULL else None


def version():
    """The library's version, "MAJOR.MINOR.PATCH"."""
    return _text(_lib.amphpy_version())


Param = namedtuple("Param", "name value unit min max default typical kind choices rebuild doc")
Param.__doc__ = """One row of the parameter table: its value (SI, or a choice's name), unit,
inclusive range, default, typical range (or None), kind (real, int, bool,
choice), choices (or None), whether changing it rebuilds the world, doc."""


def _label(fn, *args):
    buf = _ffi.new("char[]", 160)
    p = fn(*args, buf, 160)
    return _text(p)


def channels():
    """The trace's columns, in order: [("t[s]", doc), ("com_x[m]", doc), ...]."""
    out = []
    for i in range(_lib.amphpy_channel_count()):
        doc = _ffi.new("const char **")
        out.append((_label(lambda b, n, i=i: _lib.amphpy_channel_label(i, b, n, doc)), _text(doc[0])))
    return out


def _metric_rows():
    rows = []
    for i in range(_lib.amphpy_metric_count()):
        in_csv, opt, doc = _ffi.new("int *"), _ffi.new("int *"), _ffi.new("const char **")
        lab = _label(lambda b, n, i=i: _lib.amphpy_metric_label(i, b, n, in_csv, opt, doc))
        rows.append((lab, in_csv[0] == 1, bool(opt[0]), _text(doc[0])))
    return rows


def metric_names():
    """The metrics' names with units, in table order: ["speed[m/s]", "speed[BL/s]", ...]."""
    return [r[0] for r in _METRICS]


_CHANNELS = [c[0] for c in channels()]
_METRICS = _metric_rows()


def _param_rows():
    rows = []
    for i in range(_lib.amphpy_param_count()):
        name, unit, doc, choices = (_ffi.new("const char **") for _ in range(4))
        kind, rebuild = _ffi.new("int *"), _ffi.new("int *")
        d, lo, hi, tlo, thi = (_ffi.new("double *") for _ in range(5))
        _lib.amphpy_param_info(i, name, unit, doc, kind, d, lo, hi, tlo, thi, choices, rebuild)
        rows.append(dict(name=_text(name[0]), unit=_text(unit[0]), doc=_text(doc[0]), kind=_KINDS[kind[0]],
                         default=d[0], min=lo[0], max=hi[0],
                         typical=(tlo[0], thi[0]) if thi[0] > tlo[0] else None,
                         choices=tuple(_text(choices[0]).split("|")) if choices[0] != _ffi.NULL else None,
                         rebuild=bool(rebuild[0])))
    return rows


_PARAMS = _param_rows()
_KIND_OF = {r["name"]: r["kind"] for r in _PARAMS}


def params():
    """Every parameter at its default, as Param rows."""
    return Sim().params()


class Sim:
    """A world and its settings, as the console holds them: set parameters,
    run, read metrics and traces. Changing a parameter that shapes the robot
    rebuilds the world at the next run (its time starts at 0 again); the
    rest take effect from the next step."""

    def __init__(self):
        err = _err()
        p = _lib.amphpy_new(err)
        if p == _ffi.NULL:
            _raise(err)
        self._p = _ffi.gc(p, _lib.amphpy_free)
        self._record = []

    def copy(self):
        """A new Sim set up as this one (its world is not copied: it starts at t = 0)."""
        err = _err()
        p = _lib.amphpy_clone_spec(self._p, err)
        if p == _ffi.NULL:
            _raise(err)
        s = Sim.__new__(Sim)
        s._p = _ffi.gc(p, _lib.amphpy_free)
        s._record = [c for c in self._record if not c.startswith("run ")]
        return s

    # ------------------------------------------------------------ parameters

    def set(self, name, value):
        """Sets parameter name: a number is SI (a choice's index for a choice
        row); a string is read as the console's `set` reads it ("34rad/s",
        "7mm", a choice's name, on/off, an outline "x y, x y, ..." in mm or a
        .foot file for a shape row)."""
        err = _err()
        if isinstance(value, str):
            rc = _lib.amphpy_set_text(self._p, name.encode(), value.encode(), err)
        elif isinstance(value, (bool, int, float, _np.integer, _np.floating, _np.bool_)):
            rc = _lib.amphpy_set_number(self._p, name.encode(), float(value), err)
        else:
            raise Error("%s: a value is a number (SI) or a string with a unit, got %s" % (name, type(value).__name__))
        if rc != 0:
            _raise(err)
        self._record.append("set %s %s" % (name, self._word(name, value)))
        return self

    def _word(self, name, value):
        """value of row name as the console's `set` takes it back."""
        kind = _KIND_OF.get(name)
        if kind == "choice":
            return _quote(self.get(name))
        if isinstance(value, str):
            return _quote(value)
        if kind in ("int", "bool"):
            return str(int(value))
        return repr(float(value))

    def get(self, name):
        """Parameter name's value: a float (SI), or a choice's name (a shape
        row's outline file or inline text) for a choice row. A both-feet row
        (foot.r1) whose feet differ raises Error: get foot.front.r1 or
        foot.hind.r1."""
        err, v, text = _err(), _ffi.new("double *"), _ffi.new("char[]", 4096)
        rc = _lib.amphpy_get(self._p, name.encode(), v, text, 4096, err)
        if rc < 0:
            _raise(err)
        return _text(text) if rc == 1 else v[0]

    def reset(self, name=None):
        """Parameter name back to its default; every parameter when name is None."""
        err = _err()
        if _lib.amphpy_reset(self._p, name.encode() if name else _ffi.NULL, err) != 0:
            _raise(err)
        self._record.append("reset %s" % name if name else "reset")
        return self

    def params(self):
        """Every parameter as a Param row with this Sim's value (None for a
        both-feet row whose feet differ: its one-foot rows hold the values)."""
        def value(name):
            try:
                return self.get(name)
            except Error:
                return None
        return [Param(value=value(r["name"]), **r) for r in _PARAMS]

    def sets(self):
        """The console commands that set this Sim up from the defaults ("set NAME VALUE; ...")."""
        err, buf = _err(), _ffi.new("char[]", 1 << 16)
        if _lib.amphpy_sets(self._p, buf, 1 << 16, err) != 0:
            _raise(err)
        return _text(buf)

    # ------------------------------------------------------------ running

    @property
    def time(self):
        """Simulated time of the world, s."""
        return _lib.amphpy_time(self._p)

    def run(self, seconds):
        """Runs seconds of simulated time (whole steps of sim.dt), measured
        from metrics.settle after its start, as the console's `run`."""
        err = _err()
        if _lib.amphpy_run(self._p, float(seconds), 0.0, _ffi.NULL, 0, _ffi.NULL, err) != 0:
            self._failed(seconds)
            _raise(err)
        self._record.append("run %r" % float(seconds))
        return self

    def trace(self, seconds, rate=None):
        """Runs seconds as run() does and returns its trace: a numpy
        structured array, one field a channel ("t[s]", "com_x[m]", ...), the
        starting state first, then every step or, at rate Hz, the states at
        exact times on that grid (as the console's `trace FILE SECONDS rate HZ`)."""
        r = 0.0 if rate is None else float(rate)
        if rate is not None and not (r > 0.0):
            raise Error("rate must be a frequency > 0 Hz, got %r" % (rate,))
        cap = _lib.amphpy_trace_cap(self._p, float(seconds), r)
        nch = len(_CHANNELS)
        buf = _np.empty((max(cap, 1), nch), dtype=_np.float64)
        err, n = _err(), _ffi.new("size_t *")
        rc = _lib.amphpy_run(self._p, float(seconds), r, _ffi.cast("double *", buf.ctypes.data), cap, n, err)
        if rc != 0:
            self._failed(seconds)
            _raise(err)
        self._record.append("run %r" % float(seconds))
        rows = _np.ascontiguousarray(buf[: n[0]])
        return rows.view(_np.dtype([(c, _np.float64) for c in _CHANNELS])).reshape(n[0])

    def metrics(self):
        """The last run's metrics, keyed as the console names them with their
        units ("speed[BL/s]"), plus "window[s]" (t0, t1) and "periods[-]"."""
        err = _err()
        vals = _ffi.new("double[]", len(_METRICS))
        t0, t1, per = _ffi.new("double *"), _ffi.new("double *"), _ffi.new("int *")
        if _lib.amphpy_metrics(self._p, vals, t0, t1, per, err) != 0:
            _raise(err)
        out = {"window[s]": (t0[0], t1[0]), "periods[-]": per[0]}
        for (lab, _in_csv, optional, _doc), v in zip(_METRICS, vals):
            if optional and v != v:
                continue
            out[lab] = v
        return out

    def state(self):
        """The state now: a dict keyed as the trace's columns."""
        err, row = _err(), _ffi.new("double[]", len(_CHANNELS))
        if _lib.amphpy_state(self._p, row, err) != 0:
            _raise(err)
        return dict(zip(_CHANNELS, row))


    def _failed(self, seconds):
        # the console's record of a run that failed: the world is built again
        self._record.append("run %r" % float(seconds))
        self._record = ["# " + c if c.startswith("run ") else c for c in self._record]

    def script(self):
        """The console commands that make this Sim's world again, from a
        fresh start: every set, reset and run in order (a run that failed
        commented out). amphibox -c "SCRIPT" reaches the same state."""
        return "; ".join(c for c in self._record if not c.startswith("#"))

    def snapshot(self, path, view=None):
        """Draws the world now into the PNG path with the program's
        renderer (the program replays script(), which gives the same world
        bit for bit). view: console view settings, {"render.width": 1280}."""
        self._film(path, "snapshot %s" % _quote(_os.path.abspath(path)), view)

    def record(self, path, seconds, view=None):
        """Runs seconds more (as run()) and films them into the MP4 path with
        the program's renderer (record.speed, render.* from view)."""
        before = self.script()
        self.run(seconds)
        self._film(path, "record %s %r" % (_quote(_os.path.abspath(path)), float(seconds)), view, before)

    def _film(self, path, command, view, script=None):
        exe = program()
        sets = "".join("set %s %s; " % (k, _quote(v) if isinstance(v, str) else repr(v)) for k, v in (view or {}).items())
        text = "; ".join(x for x in (self.script() if script is None else script, sets + command) if x)
        r = _subprocess.run([exe, "-c", text], capture_output=True, text=True)
        if r.returncode != 0:
            lines = [l for l in r.stderr.splitlines() if l.strip()]
            raise Error(lines[-1] if lines else "%s failed (exit %d)" % (exe, r.returncode))


def _quote(text):
    """A word as the console reads it: in double quotes when it holds a blank or a ;."""
    t = str(text)
    if t and not any(c in t for c in ' \t;"#'):
        return t
    return '"%s"' % t.replace("\\", "\\\\").replace('"', '\\"')


def program():
    """The amphibox program that draws stills and clips: $AMPHIBOX, else the
    one beside this package (the build tree's, or the installed one), else
    the one on PATH. Raises Error when there is none."""
    here = _os.path.dirname(_os.path.abspath(__file__))
    cands = [_os.environ.get("AMPHIBOX", ""),
             _os.path.join(here, "..", "..", "amphibox"),                       # <build>/python/amphibox
             _os.path.join(here, "..", "..", "..", "..", "bin", "amphibox"),    # <prefix>/lib/python3.x/dist-packages
             _shutil.which("amphibox") or ""]
    for c in cands:
        if c and _os.path.isfile(c) and _os.access(c, _os.X_OK):
            return _os.path.realpath(c)
    raise Error("no amphibox program to draw with (set AMPHIBOX to its path)")


# ---------------------------------------------------------------- sweeps

def _axis_values(sim, name, values):
    """A list of SI values (strings read as `set` reads them)."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        values = [values]
    out = []
    row = next((r for r in _PARAMS if r["name"] == name), None)
    for v in values:
        if row and name.endswith(".shape") and row["choices"] and (
                (isinstance(v, str) and v not in row["choices"][:-1]) or (not isinstance(v, str) and v == len(row["choices"]) - 1)):
            raise Error("sweep: %s takes built-in outlines here (%s); for an outline of your own, set it on the "
                        "base Sim (base.set(%r, OUTLINE)) and sweep the rest, or use the console's sweep"
                        % (name, ", ".join(row["choices"][:-1]), name))
        if isinstance(v, str):
            scratch = sim.copy()
            scratch.set(name, v)
            err, x, text = _err(), _ffi.new("double *"), _ffi.new("char[]", 4096)
            if _lib.amphpy_get(scratch._p, name.encode(), x, text, 4096, err) < 0:
                _raise(err)
            out.append(x[0])
        else:
            out.append(float(v))
    return _np.asarray(out, dtype=_np.float64)


def sweep(axes, settle=15.0, measure=15.0, threads=0, base=None):
    """Runs one experiment point per value (a grid over several keys, the
    first key slowest), each in a fresh world set up as base (a Sim; the
    defaults when None), settle s then measure s, on threads threads (0: one
    a core). Returns a numpy structured array of the rows the console's
    `sweep` writes: one field a column, named as the CSV names them
    ("motor.omega[rad/s]", "speed[BL/s]", ..., "status")."""
    if not isinstance(axes, dict) or not axes:
        raise Error("sweep: give a dict of parameter names and their values")
    base = base if base is not None else Sim()
    names, nvals, vals, ranges, labels = [], [], [], [], []
    for name, values in axes.items():
        x = _axis_values(base, name, values)
        if x.size == 0:
            raise Error("sweep: %s has no values" % name)
        lab = _label(lambda b, n, nm=name: _lib.amphpy_param_label(nm.encode(), b, n))
        if lab is None:
            raise Error("unknown parameter '%s' (amphibox.params() lists them)" % name)
        names.append(_ffi.new("char[]", name.encode()))
        labels.append(lab)
        # an even range goes as a range (any length), the rest as a list
        step = x[1] - x[0] if x.size > 1 else 0.0
        even = x.size > 1 and step != 0 and all(x[i] == x[0] + i * step for i in range(x.size))
        if even:
            nvals.append(0)
            ranges.extend([x[0], x[-1], step])
        else:
            nvals.append(int(x.size))
            vals.extend(x.tolist())
            ranges.extend([0.0, 0.0, 0.0])
    na = len(names)
    c_names = _ffi.new("const char *[]", names)
    c_nvals = _ffi.new("int[]", nvals)
    c_vals = _ffi.new("double[]", vals if vals else [0.0])
    c_ranges = _ffi.new("double[]", ranges)
    err = _err()
    total = _lib.amphpy_sweep_count(na, c_names, c_nvals, c_vals, c_ranges, err)
    if total == 0:
        _raise(err)
    cols = [r[0] for r in _METRICS if r[1]]
    width = na + len(cols)
    out = _np.empty((total, width), dtype=_np.float64)
    status = _np.empty(total, dtype=_np.intc)
    n, wall = _ffi.new("size_t *"), _ffi.new("double *")
    rc = _lib.amphpy_sweep(base._p, na, c_names, c_nvals, c_vals, c_ranges, float(settle), float(measure),
                           int(threads), _ffi.cast("double *", out.ctypes.data),
                           _ffi.cast("int *", status.ctypes.data), total, n, wall, err)
    if rc != 0:
        _raise(err)
    dt = _np.dtype([(c, _np.float64) for c in labels + cols] + [("status", "U16")])
    rows = _np.empty(n[0], dtype=dt)
    for k, c in enumerate(labels + cols):
        rows[c] = out[: n[0], k]
    rows["status"] = [_text(_lib.amphpy_status_name(int(s))) for s in status[: n[0]]]
    return rows
