"""mfrod from Python: ctypes over libmfrod.so, the public C API of include/mfrod.h.

    import mfrod
    model = mfrod.Model.open("examples/catenary.yaml")     # or Model.from_string(text)
    model.set("discretization.nodes", 81)                  # as --set discretization.nodes=81
    solver = model.solve()                                 # Solver(model).solve(), in one
    start, end = solver.reactions(-1)                      # the last converged step
    nodes = solver.nodes(-1)                               # {"s": [...], "x": [...], ...}

Fields and vectors come back as numpy arrays when numpy imports, else as lists (set
mfrod.use_numpy = False for lists anyway). Errors of the library raise mfrod.Error, with the
code, place and message of its mf_error; a step that does not converge is not an error:
Solver.solve() returns False, the converged steps stay readable and Solver.failure says why.

The library is looked for, in order: the path in $MFROD_LIB; libmfrod.so beside this file; the
system's loader (LD_LIBRARY_PATH, an installed libmfrod.so.0); last, the build/ folder of the
source checkout this file is in (after `make`).
"""

import ctypes
import ctypes.util
import json
import math
import numbers
import os

try:
    import numpy as _np
except ImportError:  # plain lists then
    _np = None

__version__ = "0.1.0"
__all__ = ["Error", "Model", "Solver", "library_version", "use_numpy", "FIELDS"]

use_numpy = _np is not None

# Status codes (include/mfrod.h).
OK, RETRY, EINPUT, ENOMEM, ESINGULAR, ENOCONVERGE, EIO, EINTERNAL = 0, 1, -1, -2, -3, -4, -5, -6

# The fields of a step at its nodes or samples, in the order of mf_field_view.
FIELDS = ("s", "x", "y", "z", "tension", "curvature", "lambda", "stretch", "moment")


def _find_library():
    env = os.environ.get("MFROD_LIB")
    if env:
        return ctypes.CDLL(env)
    here = os.path.dirname(os.path.abspath(__file__))
    for name in ("libmfrod.so", "libmfrod.so.0"):
        if os.path.exists(os.path.join(here, name)):
            return ctypes.CDLL(os.path.join(here, name))
    for name in ("libmfrod.so.0", "libmfrod.so"):
        try:
            return ctypes.CDLL(name)
        except OSError:
            pass
    found = ctypes.util.find_library("mfrod")
    if found:
        return ctypes.CDLL(found)
    checkout = os.path.join(here, os.pardir, "build", "libmfrod.so")
    if os.path.exists(checkout):
        return ctypes.CDLL(checkout)
    raise OSError(
        "libmfrod.so not found: set MFROD_LIB to its path, put it beside mfrod.py, "
        "or install mfrod (make install) and set LD_LIBRARY_PATH if it is not in a system folder"
    )


class _Error(ctypes.Structure):
    _fields_ = [("code", ctypes.c_int), ("where", ctypes.c_char * 512),
                ("message", ctypes.c_char * 1024)]


class _SolutionInfo(ctypes.Structure):
    _fields_ = [(name, ctypes.c_int) for name in (
        "solved", "converged", "nsteps", "nodes", "equations", "dimension", "samples",
        "newton_iterations", "failure_stage", "failure_step")] + [
        ("failure_load_factor", ctypes.c_double),
        ("max_tension", ctypes.c_double), ("max_tension_s", ctypes.c_double),
        ("max_tension_step", ctypes.c_int),
        ("min_bend_radius", ctypes.c_double), ("min_bend_radius_s", ctypes.c_double),
        ("min_bend_radius_step", ctypes.c_int),
        ("unstable_steps", ctypes.c_int), ("failure_kind", ctypes.c_char_p),
        ("error_estimate", ctypes.c_double * 3),
        ("max_tension_resolved", ctypes.c_int), ("min_bend_radius_resolved", ctypes.c_int),
        ("adapt_passes", ctypes.c_int), ("adapt_met", ctypes.c_int),
        ("adapt_tolerance", ctypes.c_double), ("adapt_estimate", ctypes.c_double),
        ("adapt_note", ctypes.c_char_p)]


class _StepInfo(ctypes.Structure):
    _fields_ = [("stage", ctypes.c_int), ("step", ctypes.c_int), ("load_factor", ctypes.c_double),
                ("iterations", ctypes.c_int), ("cutbacks", ctypes.c_int),
                ("residual", ctypes.c_double), ("reaction_start", ctypes.c_double * 3),
                ("reaction_end", ctypes.c_double * 3), ("nodes", ctypes.c_int),
                ("samples", ctypes.c_int), ("stable", ctypes.c_int),
                ("lowest_eigenvalue", ctypes.c_double), ("negative_eigenvalues", ctypes.c_int),
                ("stage_parameter", ctypes.c_double), ("critical", ctypes.c_int),
                ("critical_stage_parameter", ctypes.c_double),
                ("critical_load_factor", ctypes.c_double), ("critical_switched", ctypes.c_int),
                ("snap_through", ctypes.c_int), ("snap_from_step", ctypes.c_int),
                ("snap_stage_parameter", ctypes.c_double), ("escaped_start", ctypes.c_int),
                ("escape_lowest", ctypes.c_double), ("escape_negative", ctypes.c_int),
                ("escape_amplitude", ctypes.c_double)]


class _ModelProperties(ctypes.Structure):
    _fields_ = [("title", ctypes.c_char_p), ("method", ctypes.c_char_p),
                ("output_directory", ctypes.c_char_p)] + [
        (name, ctypes.c_int) for name in ("steps", "stages", "seabed", "attachments")]


class _FieldView(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int)] + [(f, ctypes.POINTER(ctypes.c_double)) for f in FIELDS]


class _SegmentInfo(ctypes.Structure):
    _fields_ = [("s0", ctypes.c_double), ("s1", ctypes.c_double),
                ("max_tension", ctypes.c_double), ("max_tension_s", ctypes.c_double),
                ("max_tension_step", ctypes.c_int), ("mbl", ctypes.c_double),
                ("utilization", ctypes.c_double), ("min_bend_radius", ctypes.c_double),
                ("min_bend_radius_s", ctypes.c_double), ("min_bend_radius_step", ctypes.c_int)]


class _ConnectionInfo(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("dof", ctypes.c_int), ("fixed", ctypes.c_uint),
                ("position", ctypes.c_double * 6), ("force", ctypes.c_double * 6),
                ("stiffness", ctypes.c_double * 36)]


class _LineEndsInfo(ctypes.Structure):
    _fields_ = [("start_force", ctypes.c_double * 3), ("end_force", ctypes.c_double * 3),
                ("start_tension", ctypes.c_double), ("end_tension", ctypes.c_double),
                ("start_angle", ctypes.c_double), ("end_angle", ctypes.c_double)]


_PROGRESS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                             ctypes.c_int, ctypes.c_double, ctypes.c_int)


def _declare(lib):
    P, E = ctypes.c_void_p, ctypes.POINTER(_Error)
    i, s, d = ctypes.c_int, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)
    sig = {
        "mf_version": (s, []),
        "mf_status_name": (s, [i]),
        "mf_free": (None, [P]),
        "mf_model_open": (P, [s, E]),
        "mf_model_open_set": (P, [s, i, ctypes.POINTER(s), E]),
        "mf_model_info": (i, [P, ctypes.POINTER(_ModelProperties), E]),
        "mf_model_attachment": (i, [P, i, d, d, E]),
        "mf_solver_touchdowns": (i, [P, i, d, i, E]),
        "mf_solver_nsegments": (i, [P, E]),
        "mf_solver_start_from": (i, [P, P, E]),
        "mf_solver_segment": (i, [P, i, ctypes.POINTER(_SegmentInfo), E]),
        "mf_model_from_string": (P, [s, s, E]),
        "mf_model_set": (i, [P, s, s, E]),
        "mf_model_yaml": (P, [P, E]),  # a char * to free: kept as an address
        "mf_model_destroy": (None, [P]),
        "mf_solver_create": (P, [P, E]),
        "mf_solver_set_progress": (i, [P, _PROGRESS, P, E]),
        "mf_solver_solve": (i, [P, E]),
        "mf_solver_nsteps": (i, [P, E]),
        "mf_solver_info": (i, [P, ctypes.POINTER(_SolutionInfo), E]),
        "mf_solver_step": (i, [P, i, ctypes.POINTER(_StepInfo), E]),
        "mf_solver_reactions": (i, [P, i, d, d, E]),
        "mf_solver_nodes": (i, [P, i, ctypes.POINTER(_FieldView), E]),
        "mf_solver_samples": (i, [P, i, ctypes.POINTER(_FieldView), E]),
        "mf_solver_failure": (s, [P]),
        "mf_solver_write": (i, [P, s, E]),
        "mf_solver_json": (P, [P, E]),
        "mf_solver_destroy": (None, [P]),
        "mf_solver_nlines": (i, [P, E]),
        "mf_solver_line": (P, [P, i, E]),
        "mf_solver_line_name": (s, [P, i]),
        "mf_solver_nconnections": (i, [P, E]),
        "mf_solver_connection": (i, [P, i, i, ctypes.POINTER(_ConnectionInfo), E]),
        "mf_solver_line_ends": (i, [P, i, i, ctypes.POINTER(_LineEndsInfo), E]),
    }
    for name, (restype, argtypes) in sig.items():
        f = getattr(lib, name)
        f.restype = restype
        f.argtypes = argtypes
    return lib


_lib = _declare(_find_library())


def library_version():
    """The version of the libmfrod.so loaded, "MAJOR.MINOR.PATCH"."""
    return _lib.mf_version().decode()


if library_version().split(".")[:2] != __version__.split(".")[:2]:
    raise ImportError("mfrod.py %s does not match libmfrod %s" % (__version__, library_version()))


class Error(Exception):
    """A failure of the library: code (MF_EINPUT, ...), status (its name), where, message."""

    def __init__(self, err):
        self.code = err.code
        self.status = _lib.mf_status_name(err.code).decode()
        self.where = err.where.decode("utf-8", "replace")
        self.message = err.message.decode("utf-8", "replace")
        super().__init__("%s: %s" % (self.where, self.message) if self.where else self.message)


def _bytes(text):
    return text.encode("utf-8") if isinstance(text, str) else text


def _taken_string(address):
    """A char * the library returned for the caller: decoded, then freed."""
    try:
        return ctypes.string_at(address).decode("utf-8", "replace")
    finally:
        _lib.mf_free(address)


def _yaml(value):
    """A Python value as the YAML text of an override; a str is taken as YAML already."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if isinstance(value, dict):
        return "{" + ", ".join("%s: %s" % (k, _yaml(v)) for k, v in value.items()) + "}"
    if hasattr(value, "tolist"):  # a numpy array
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    raise TypeError("cannot write %r as a model value" % (value,))


def _vector(values):
    values = list(values)
    return _np.array(values) if use_numpy and _np is not None else values


def _array(pointer, n):
    if n <= 0 or not pointer:
        return _np.zeros(0) if use_numpy and _np is not None else []
    if use_numpy and _np is not None:
        return _np.ctypeslib.as_array(pointer, shape=(n,)).copy()
    return pointer[:n]


class _Handle:
    """A library handle, freed by close() (or `with`, or when garbage): _destroy names the
    library function that frees it."""
    _destroy = None

    def close(self):
        if self._h:
            getattr(_lib, self._destroy)(self._h)
            self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_h", None):
            self.close()


class Model(_Handle):
    """A model file's text, the overrides applied to it, and the validated model they give."""
    _destroy = "mf_model_destroy"

    def __init__(self, handle):
        self._h = handle

    @classmethod
    def open(cls, path, overrides=None):
        """Reads and validates the model file at path; raises Error (EIO, EINPUT). overrides
        (a dict of dotted keys and values, or "KEY=VALUE" strings) are applied with the file,
        all at once, as `mfrod solve --set` does (mf_model_open_set)."""
        err = _Error()
        if overrides:
            items = overrides.items() if isinstance(overrides, dict) else None
            sets = ["%s=%s" % (k, _yaml(v)) for k, v in items] if items else list(overrides)
            array = (ctypes.c_char_p * len(sets))(*[_bytes(x) for x in sets])
            h = _lib.mf_model_open_set(_bytes(os.fspath(path)), len(sets), array,
                                       ctypes.byref(err))
        else:
            h = _lib.mf_model_open(_bytes(os.fspath(path)), ctypes.byref(err))
        if not h:
            raise Error(err)
        return cls(h)

    def info(self):
        """What the model is: title, method, output_directory (None when not given), steps (of
        the whole run), stages, seabed (bool), attachments."""
        err, out = _Error(), _ModelProperties()
        if _lib.mf_model_info(self._handle(), ctypes.byref(out), ctypes.byref(err)) != OK:
            raise Error(err)
        text = lambda b: b.decode("utf-8", "replace") if b is not None else None
        return {"title": text(out.title), "method": text(out.method),
                "output_directory": text(out.output_directory), "steps": out.steps,
                "stages": out.stages, "seabed": bool(out.seabed),
                "attachments": out.attachments}

    def attachment(self, index):
        """(s, position) of attachment index (0-based)."""
        err, at, position = _Error(), ctypes.c_double(), (ctypes.c_double * 3)()
        if _lib.mf_model_attachment(self._handle(), index, ctypes.byref(at), position,
                                    ctypes.byref(err)) != OK:
            raise Error(err)
        return at.value, _vector(position)

    @classmethod
    def from_string(cls, text, name=None):
        """The same from YAML text; name stands for the file in messages and the result."""
        err = _Error()
        h = _lib.mf_model_from_string(_bytes(text), _bytes(name), ctypes.byref(err))
        if not h:
            raise Error(err)
        return cls(h)

    def _handle(self):
        if not self._h:
            raise ValueError("the model is closed")
        return self._h

    def set(self, key, value):
        """Overrides a key by its dotted path, as --set KEY=VALUE: value is YAML text or a
        Python number, bool, list or dict. Raises Error (EINPUT) and keeps the model as it was
        on an unknown key or a value that breaks a rule. Returns self."""
        err = _Error()
        if _lib.mf_model_set(self._handle(), _bytes(key), _bytes(_yaml(value)),
                             ctypes.byref(err)) != OK:
            raise Error(err)
        return self

    def yaml(self):
        """The resolved model, every default filled in (what `mfrod check` prints)."""
        err = _Error()
        address = _lib.mf_model_yaml(self._handle(), ctypes.byref(err))
        if not address:
            raise Error(err)
        return _taken_string(address)

    def solve(self, progress=None):
        """A new Solver of this model, solved (see Solver.solve)."""
        solver = Solver(self)
        solver.solve(progress)
        return solver



class Solver(_Handle):
    """A discretized model (its own copy of it), solved once, and every converged step."""
    _destroy = "mf_solver_destroy"

    def __init__(self, model):
        err = _Error()
        h = _lib.mf_solver_create(model._handle(), ctypes.byref(err))
        if not h:
            raise Error(err)
        self._h = h
        self._progress = None
        self.converged = None  # True / False after solve()
        self.error = None  # the Error of a step that did not converge

    def _handle(self):
        if not self._h:
            raise ValueError("the solver is closed")
        return self._h

    def start_from(self, previous):
        """A warm start: solve from the last static equilibrium of `previous`, a solved Solver of
        a neighbouring case with the same discretization (mf_solver_start_from). Before solve()."""
        err = _Error()
        if _lib.mf_solver_start_from(self._handle(), previous._handle(), ctypes.byref(err)) != OK:
            raise Error(err)

    def solve(self, progress=None):
        """Solves the load steps and every stage. progress, if given, is called as
        progress(stage, step, nsteps, iteration, residual, done) (include/mfrod.h). Returns True
        when every step converged, False when one failed after every retry or when the last
        equilibrium is unstable without analysis.allow_unstable (failure kind
        unstable_equilibrium; self.failure says why, self.error where; the converged steps are
        kept); raises Error on anything else.
        A solver solves once."""
        err = _Error()
        if progress is not None:
            def relay(ctx, stage, step, nsteps, iteration, residual, done):
                progress(stage, step, nsteps, iteration, residual, bool(done))

            self._progress = _PROGRESS(relay)  # kept alive while the library may call it
            _lib.mf_solver_set_progress(self._handle(), self._progress, None, None)
        rc = _lib.mf_solver_solve(self._handle(), ctypes.byref(err))
        if progress is not None:
            _lib.mf_solver_set_progress(self._h, _PROGRESS(), None, None)
            self._progress = None
        if rc == ENOCONVERGE:
            self.converged = False
            self.error = Error(err)
            return False
        if rc != OK:
            raise Error(err)
        self.converged = True
        return True

    def __len__(self):
        return self.nsteps

    @property
    def nsteps(self):
        """The number of converged steps."""
        err = _Error()
        n = _lib.mf_solver_nsteps(self._handle(), ctypes.byref(err))
        if n < 0:
            raise Error(err)
        return n

    def _index(self, step):
        return step + self.nsteps if step < 0 else step

    def info(self):
        """The solve as a dict: solved, converged, nsteps, nodes, equations, dimension, samples,
        newton_iterations, failure_stage/step/load_factor, max_tension(_s, _step),
        min_bend_radius(_s, _step), unstable_steps, failure_kind (None, or the failure's class:
        "diverged", "singular_tangent", "limit_point", "unstable_path", "non_finite",
        "invalid_state", "precision_floor") and error_estimate (a dict of position, tension, reactions: the
        estimated relative errors, the largest over the steps, None where not known)."""
        err, out = _Error(), _SolutionInfo()
        if _lib.mf_solver_info(self._handle(), ctypes.byref(out), ctypes.byref(err)) != OK:
            raise Error(err)
        info = {name: getattr(out, name) for name, _ in _SolutionInfo._fields_}
        info["solved"], info["converged"] = bool(info["solved"]), bool(info["converged"])
        if info["failure_kind"] is not None:
            info["failure_kind"] = info["failure_kind"].decode()
        if info["adapt_note"] is not None:
            info["adapt_note"] = info["adapt_note"].decode()
        info["error_estimate"] = {
            name: None if math.isnan(v) else v
            for name, v in zip(("position", "tension", "reactions"), out.error_estimate)}
        return info

    def step(self, step):
        """Converged step `step` (negative from the end) as a dict: stage, step, load_factor,
        iterations, cutbacks, residual, reaction_start, reaction_end, nodes, samples, stable
        (True, False, or None when not known), lowest_eigenvalue (of the energy's second variation
        against the mass matrix, over its physical scale), negative_eigenvalues (None when not
        known), stage_parameter (the fraction of its stage's change applied: the load factor
        in stage 0, the linear progress of a later stage's keys) and critical (None, or the
        bifurcation or limit point the step passed: a dict of kind, stage_parameter,
        load_factor, switched), escaped_start (None, or on a step whose start was an unstable
        equilibrium left along a mode: a dict of lowest_eigenvalue, negative_eigenvalues,
        amplitude) and snap_through (None, or on the step that ends a snap-through
        found by arc length: a dict of from_step, the 0-based index of the stable step before
        the limit point, and stage_parameter, the limit's)."""
        err, out = _Error(), _StepInfo()
        if _lib.mf_solver_step(self._handle(), self._index(step), ctypes.byref(out),
                               ctypes.byref(err)) != OK:
            raise Error(err)
        d = {name: getattr(out, name) for name, _ in _StepInfo._fields_}
        d["reaction_start"] = _vector(out.reaction_start)
        d["reaction_end"] = _vector(out.reaction_end)
        d["stable"] = None if out.stable < 0 else bool(out.stable)
        d["lowest_eigenvalue"] = None if math.isnan(out.lowest_eigenvalue) else out.lowest_eigenvalue
        d["negative_eigenvalues"] = None if out.negative_eigenvalues < 0 else out.negative_eigenvalues
        for name in ("critical_stage_parameter", "critical_load_factor", "critical_switched",
                     "snap_from_step", "snap_stage_parameter", "escape_lowest",
                     "escape_negative", "escape_amplitude"):
            del d[name]
        d["escaped_start"] = None if not out.escaped_start else {
            "lowest_eigenvalue": out.escape_lowest, "negative_eigenvalues": out.escape_negative,
            "amplitude": out.escape_amplitude}
        d["snap_through"] = None if not out.snap_through else {
            "from_step": out.snap_from_step, "stage_parameter": out.snap_stage_parameter}
        d["critical"] = None if out.critical == 0 else {
            "kind": "bifurcation" if out.critical == 1 else "limit_point",
            "stage_parameter": out.critical_stage_parameter,
            "load_factor": out.critical_load_factor, "switched": bool(out.critical_switched)}
        return d

    def reactions(self, step=-1):
        """(start, end): the force of each end's support on the rod at step, model axes."""
        err = _Error()
        start, end = (ctypes.c_double * 3)(), (ctypes.c_double * 3)()
        if _lib.mf_solver_reactions(self._handle(), self._index(step), start, end,
                                    ctypes.byref(err)) != OK:
            raise Error(err)
        return _vector(start), _vector(end)

    def touchdowns(self, step=-1):
        """The arc lengths where step touches down on the seabed (empty without one)."""
        err, out = _Error(), (ctypes.c_double * 256)()
        n = _lib.mf_solver_touchdowns(self._handle(), self._index(step), out, 256,
                                      ctypes.byref(err))
        if n < 0:
            raise Error(err)
        return list(out[:n])

    def segments(self):
        """Each segment of the line over the run, a list of dicts: s0, s1, max_tension,
        max_tension_s, max_tension_step, mbl and utilization (None when the breaking load is not
        known), min_bend_radius (inf when straight), min_bend_radius_s, min_bend_radius_step."""
        err = _Error()
        n = _lib.mf_solver_nsegments(self._handle(), ctypes.byref(err))
        if n < 0:
            raise Error(err)
        out = []
        for k in range(n):
            g = _SegmentInfo()
            if _lib.mf_solver_segment(self._handle(), k, ctypes.byref(g), ctypes.byref(err)) != OK:
                raise Error(err)
            d = {name: getattr(g, name) for name, _ in _SegmentInfo._fields_}
            for key in ("mbl", "utilization"):
                if math.isnan(d[key]):
                    d[key] = None
            out.append(d)
        return out

    def _fields(self, getter, step):
        err, view = _Error(), _FieldView()
        if getter(self._handle(), self._index(step), ctypes.byref(view), ctypes.byref(err)) != OK:
            raise Error(err)
        return {f: _array(getattr(view, f), view.n) for f in FIELDS}

    def nodes(self, step=-1):
        """The fields at the nodes of step: a dict of FIELDS, each n values."""
        return self._fields(_lib.mf_solver_nodes, step)

    def samples(self, step=-1):
        """The same at output.samples evenly spaced points (empty when the model has none)."""
        return self._fields(_lib.mf_solver_samples, step)

    @property
    def failure(self):
        """Why the solve stopped at a step that failed, or None."""
        why = _lib.mf_solver_failure(self._handle())
        return why.decode("utf-8", "replace") if why else None

    def write(self, directory):
        """Writes result.json and step_NNNN.csv into directory (created if missing)."""
        err = _Error()
        if _lib.mf_solver_write(self._handle(), _bytes(os.fspath(directory)),
                                ctypes.byref(err)) != OK:
            raise Error(err)

    # ---- systems (README "Mooring systems") -------------------------------------------------

    def lines(self):
        """A system's lines, each a Solver view of that line (its nodes, reactions, segments, ...),
        valid while this solver is open; [] for a one-line model."""
        err = _Error()
        n = _lib.mf_solver_nlines(self._handle(), ctypes.byref(err))
        if n < 0:
            raise Error(err)
        views = []
        for k in range(n):
            h = _lib.mf_solver_line(self._handle(), k, ctypes.byref(err))
            if not h:
                raise Error(err)
            v = _LineView.__new__(_LineView)
            v._h, v._owner, v.converged, v.error = h, self, self.converged, None
            v.name = _lib.mf_solver_line_name(self._handle(), k).decode()
            views.append(v)
        return views

    def connections(self, step=-1):
        """A system's points and bodies at a step, by name: {"position", "force", "stiffness"
        (a dof x dof list of lists), "dof", "fixed"}."""
        err = _Error()
        n = _lib.mf_solver_nconnections(self._handle(), ctypes.byref(err))
        out = {}
        for k in range(max(n, 0)):
            c = _ConnectionInfo()
            if _lib.mf_solver_connection(self._handle(), self._index(step), k, ctypes.byref(c),
                                         ctypes.byref(err)) != OK:
                raise Error(err)
            d = c.dof
            out[c.name.decode()] = {
                "dof": d, "fixed": c.fixed, "position": list(c.position[:d]),
                "force": list(c.force[:d]),
                "stiffness": [list(c.stiffness[d * r:d * r + d]) for r in range(d)]}
        return out

    def line_ends(self, line, step=-1):
        """Where line `line` (an index) is held at a step: the force on what holds each end, the
        tension there and the angle of the pull below the horizontal (degrees)."""
        err = _Error()
        e = _LineEndsInfo()
        if _lib.mf_solver_line_ends(self._handle(), self._index(step), line, ctypes.byref(e),
                                    ctypes.byref(err)) != OK:
            raise Error(err)
        return {"start_force": list(e.start_force), "end_force": list(e.end_force),
                "start_tension": e.start_tension, "end_tension": e.end_tension,
                "start_angle": e.start_angle, "end_angle": e.end_angle}

    def result(self):
        """The result document (result.json) as a dict."""
        err = _Error()
        address = _lib.mf_solver_json(self._handle(), ctypes.byref(err))
        if not address:
            raise Error(err)
        return json.loads(_taken_string(address))


class _LineView(Solver):
    """One line of a system's solver (Solver.lines()): every reading call of Solver works on it;
    it is freed with its system, never by itself."""

    def close(self):
        self._h = None

    def solve(self, progress=None):
        raise ValueError("a line of a system is solved with its system")

