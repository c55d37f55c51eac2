"""The C kernel of the TSM (tsm_kernel.c, tsm_kernel.h), called over the engine's numpy arrays.

The shared library is compiled by the package's own build (setup.py: ``pip install -e .``) into
this folder as ``_tsm_kernel*.so``; it holds no Python (ctypes loads it as a plain library), so
the native FMU links the very same sources. Nothing is copied per call: the kernel reads and
writes the arrays of :class:`rotor_fmu.simulation.Simulation` in place.

:class:`Bound` holds what does not change during marching (the blade elements and the section,
as the C structs ``tsm_rotor`` and ``tsm_section``); :func:`march` advances cases.
"""

from __future__ import annotations

import ctypes
import importlib.machinery
import os
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import layout

HERE = Path(__file__).resolve().parent
SOURCES = ("tsm_kernel.c", "section.c", "inflow.c")
HEADERS = ("tsm_kernel.h", "tsm_layout.h", "tsm_internal.h")

_dbl = ctypes.c_double
_int = ctypes.c_int
_ptr = ctypes.c_void_p


class TsmSection(ctypes.Structure):
    _fields_ = [
        ("kind", _int),
        ("lift_slope_per_rad", _dbl),
        ("drag0", _dbl),
        ("n_alpha", _int),
        ("n_mach", _int),
        ("alpha_rad", _ptr),
        ("mach", _ptr),
        ("cl", _ptr),
        ("cd", _ptr),
    ]


class TsmRotor(ctypes.Structure):
    _fields_ = [
        ("blades", _int),
        ("elements", _int),
        ("x", _ptr),
        ("chord_ft", _ptr),
        ("twist_rad", _ptr),
        ("w_lift", _ptr),
        ("w_drag", _ptr),
    ]


class KernelNotBuilt(ImportError):
    """The compiled kernel is missing: the package was not built (``pip install -e .``)."""


def library_path() -> Path:
    """The compiled kernel: ROTOR_FMU_KERNEL_LIBRARY when set (another build of the same sources,
    e.g. in tests), else the one the package's build put beside this file."""
    other = os.environ.get("ROTOR_FMU_KERNEL_LIBRARY", "")
    if other:
        if not Path(other).is_file():
            raise KernelNotBuilt(f"ROTOR_FMU_KERNEL_LIBRARY = {other!r}: no such file")
        return Path(other)
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = HERE / f"_tsm_kernel{suffix}"
        if path.is_file():
            return path
    raise KernelNotBuilt(
        f"the C kernel is not built in {HERE} (expected _tsm_kernel"
        f"{importlib.machinery.EXTENSION_SUFFIXES[0]}): run `pip install -e .` (or `make test`)"
        " in the repository, with a C compiler on the PATH"
    )


@lru_cache(maxsize=1)
def lib() -> ctypes.CDLL:
    """The loaded kernel, its functions typed.

    OpenMP's threads wait passively (asleep, OMP_WAIT_POLICY=PASSIVE, unless the environment says
    otherwise): spinning at the end of a batch cost 70 % more CPU time than the work itself on a
    loaded 2-core machine (benchmarks/bench_sweep.py), and would take cores from an FMU's host."""
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")  # read by libgomp when it loads
    so = ctypes.CDLL(str(library_path()))
    rotor_p = ctypes.POINTER(TsmRotor)
    sect_p = ctypes.POINTER(TsmSection)
    so.tsm_march.argtypes = [_ptr, _int, _ptr, _ptr, _ptr, _ptr, _ptr, _ptr, rotor_p, sect_p, _int]
    so.tsm_march.restype = _int
    so.tsm_step.argtypes = [_ptr, _ptr, _ptr, _ptr, _ptr, _ptr, rotor_p, sect_p, _ptr]
    so.tsm_step.restype = None
    so.tsm_blade_loads.argtypes = [_ptr, _ptr, _ptr, _ptr, _ptr, rotor_p, sect_p, _ptr, _ptr, _ptr, _ptr]
    so.tsm_blade_loads.restype = _int
    so.tsm_section_lookup.argtypes = [sect_p, _dbl, _dbl, _ptr, _ptr, _ptr, _ptr, _ptr]
    so.tsm_section_lookup.restype = None
    so.tsm_atan2.argtypes = [_dbl, _dbl]
    so.tsm_atan2.restype = _dbl
    so.tsm_inflow_target.argtypes = [_int, _dbl, _dbl, _dbl, _dbl, _dbl, _dbl, _ptr]
    so.tsm_inflow_target.restype = None
    so.tsm_have_openmp.restype = _int
    so.tsm_work_size.argtypes = [rotor_p]
    so.tsm_work_size.restype = _int
    so.tsm_elements.argtypes = [_int, _dbl, _dbl, _ptr, _ptr, _ptr]
    so.tsm_profile.argtypes = [_int, _ptr, _int, _ptr, _ptr, _dbl, _dbl, _dbl, _ptr]
    so.tsm_params.argtypes = [_ptr, _ptr]
    so.tsm_inputs.argtypes = [_dbl] * 7 + [_ptr]
    so.tsm_reset.argtypes = [_dbl, _int, _ptr, _ptr, _ptr, _ptr]
    so.tsm_state_size.argtypes = [_int]
    so.tsm_state_size.restype = _int
    so.tsm_state_save.argtypes = [_int, _ptr, _ptr, _ptr, _ptr, _ptr]
    so.tsm_state_restore.argtypes = [_int, _ptr, _ptr, _ptr, _ptr, _ptr]
    return so


def have_openmp() -> bool:
    return bool(lib().tsm_have_openmp())


def _f64(a, name: str) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: the kernel's element arrays must be finite")
    return a


class Bound:
    """The blade elements and the section, held as the C structs the kernel reads (with the arrays
    they point into, so that these live as long as the structs)."""

    def __init__(self, blades: int, x, chord, twist, w_lift, w_drag, sect):
        n = int(np.asarray(x).size)
        self.arrays = [_f64(a, k) for a, k in ((x, "x"), (chord, "chord"), (twist, "twist"))]
        self.arrays += [_f64(w_lift, "w_lift"), _f64(w_drag, "w_drag")]
        if any(a.shape != (n,) for a in self.arrays):
            raise ValueError("x, chord, twist, w_lift, w_drag: one value per element each")
        kind, a_lin, d_lin, alpha_grid, mach_grid, cl_tab, cd_tab = sect
        grids = [np.ascontiguousarray(g, dtype=np.float64) for g in (alpha_grid, mach_grid, cl_tab, cd_tab)]
        na, nm = grids[0].size, grids[1].size
        if na < 2 or nm < 2 or grids[2].size != na * nm or grids[3].size != na * nm:
            raise ValueError("section: grids of at least 2 points and tables of n_alpha x n_mach values")
        self.grids = grids
        self.blades = int(blades)
        self.elements = n
        self.rotor = TsmRotor(self.blades, n, *(a.ctypes.data for a in self.arrays))
        self.section = TsmSection(
            int(kind), float(a_lin), float(d_lin), na, nm, *(g.ctypes.data for g in grids)
        )
        self.work = np.empty(lib().tsm_work_size(ctypes.byref(self.rotor)))
        self.checked = None  # march's last arrays and their checked pointers


def _check(a: np.ndarray, shape: tuple, name: str) -> int:
    if a.dtype != np.float64 or not a.flags.c_contiguous or a.shape != shape:
        raise ValueError(
            f"{name}: expected a C-contiguous float64 array of shape {shape}, got {a.dtype} {a.shape}"
        )
    return a.ctypes.data


def march(p, inputs, state, beta, beta_dot, ring, t_stop, bound: Bound, parallel: bool = False) -> None:
    """Advance every running case until its verdict or t_stop (arrays over cases, in place).

    The arrays' checks (dtype, layout, shape) and pointers are kept on ``bound`` for the arrays
    last passed: a Simulation passes the same arrays at every call (hundreds of thousands of calls
    in an envelope, where the checks cost a fifth of the kernel's time). They are held, so their
    memory cannot move or be reused while kept; other arrays are checked afresh."""
    arrays = (p, inputs, state, beta, beta_dot, ring, t_stop)
    kept = bound.checked
    if kept is None or any(a is not k for a, k in zip(arrays, kept[0])):
        nc = inputs.shape[0]
        b = bound.blades
        ptrs = (
            _check(p, (layout.N_PARAMS,), "params"),
            nc,
            _check(inputs, (nc, layout.N_INPUTS), "inputs"),
            _check(state, (nc, layout.N_STATE), "state"),
            _check(beta, (nc, b), "beta"),
            _check(beta_dot, (nc, b), "beta_dot"),
            _check(ring, (nc, layout.N_RING, layout.N_RING_FIELDS), "ring"),
            _check(t_stop, (nc,), "t_stop"),
            ctypes.byref(bound.rotor),
            ctypes.byref(bound.section),
        )
        kept = bound.checked = (arrays, ptrs)
    rc = lib().tsm_march(*kept[1], 1 if parallel else 0)
    if rc != 0:
        raise MemoryError("the C kernel could not allocate its scratch arrays")


def step(p, u, s, beta, beta_dot, ring, bound: Bound) -> None:
    """One time step of one case (rows of the arrays over cases), in place."""
    b = bound.blades
    lib().tsm_step(
        _check(p, (layout.N_PARAMS,), "params"),
        _check(u, (layout.N_INPUTS,), "inputs"),
        _check(s, (layout.N_STATE,), "state"),
        _check(beta, (b,), "beta"),
        _check(beta_dot, (b,), "beta_dot"),
        _check(ring, (layout.N_RING, layout.N_RING_FIELDS), "ring"),
        ctypes.byref(bound.rotor),
        ctypes.byref(bound.section),
        bound.work.ctypes.data,
    )


def blade_loads(p, u, s, beta, beta_dot, bound: Bound):
    """Per-blade integrals (blades x 4: normal force, in-plane force, flap moment, torque; lbf,
    lbf.ft) at the current state, mu, lambda_free and the number of Mach-clamped elements."""
    b = bound.blades
    out = np.empty((b, 4))
    mu = _dbl()
    lam = _dbl()
    n = lib().tsm_blade_loads(
        _check(np.ascontiguousarray(p, dtype=float), (layout.N_PARAMS,), "params"),
        _check(np.ascontiguousarray(u, dtype=float), (layout.N_INPUTS,), "inputs"),
        _check(np.ascontiguousarray(s, dtype=float), (layout.N_STATE,), "state"),
        _check(np.ascontiguousarray(beta, dtype=float), (b,), "beta"),
        _check(np.ascontiguousarray(beta_dot, dtype=float), (b,), "beta_dot"),
        ctypes.byref(bound.rotor),
        ctypes.byref(bound.section),
        out.ctypes.data,
        bound.work.ctypes.data,
        ctypes.byref(mu),
        ctypes.byref(lam),
    )
    return out, mu.value, lam.value, int(n)


def section_lookup(bound: Bound, alpha_rad, mach):
    """cl, cd and the Mach-clamped flags of elements one at a time, as the element loop reads them
    (cell hints carried from one element to the next)."""
    alpha = np.ravel(np.asarray(alpha_rad, dtype=float))
    m = np.broadcast_to(np.asarray(mach, dtype=float), alpha.shape).ravel()
    cl = np.empty(alpha.size)
    cd = np.empty(alpha.size)
    clamped = np.zeros(alpha.size, dtype=bool)
    ia, jm, c = _int(0), _int(0), _int(0)
    v_cl, v_cd = _dbl(), _dbl()
    f = lib().tsm_section_lookup
    for k in range(alpha.size):
        f(
            ctypes.byref(bound.section),
            alpha[k],
            m[k],
            ctypes.byref(ia),
            ctypes.byref(jm),
            ctypes.byref(v_cl),
            ctypes.byref(v_cd),
            ctypes.byref(c),
        )
        cl[k], cd[k], clamped[k] = v_cl.value, v_cd.value, bool(c.value)
    return cl, cd, clamped


def atan2(y: float, x: float) -> float:
    """The kernel's polynomial atan2."""
    return lib().tsm_atan2(y, x)
