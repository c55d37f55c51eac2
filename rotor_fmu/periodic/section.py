"""The once-per-revolution (Poincare) map of the TSM's own marching.

The section is blade 1 at psi = 0 mod 2 pi. A point on it is the rotor's dynamic state

    x = (Omega [rad/s], beta_1..b [rad], beta_dot_1..b [rad/s], lambda_0, lambda_s, lambda_c)

(psi is fixed by the section). :func:`section_map` marches many such points together, each with its
own inputs, through one batched :class:`~rotor_fmu.simulation.Simulation` with the seed's fixed time
step (sec. 2.2.1), until blade 1 passes the next multiple of 2 pi. A revolution is not a whole number
of steps, so the state at the crossing is interpolated: quadratically in psi through the last three
steps (the two before the crossing and the one after). The interpolation error is O((Omega dt)^3)
of the state's variation per step, far below the tolerances of the comparison with the TSM
(docs/periodic.md); a quadratic rather than linear interpolant also keeps the map's derivative
continuous to O((Omega dt)^2) where the crossing moves from one step to the next, which the
finite-difference monodromy matrix needs.

The revolution closed by the crossing step carries the seed's averages (T_ave, flapping extremes,
harmonics, mean hub forces) in the Simulation's usual results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import tsm
from ..errors import InputError
from ..simulation import CaseInputs, CaseResult, Simulation

TWO_PI = 2.0 * math.pi


def n_unknowns(blades: int) -> int:
    """Length of a section state for a rotor of ``blades`` blades."""
    return 1 + 2 * blades + 3


def pack(omega_rad_s, beta_rad, beta_dot_rad_s, lam) -> np.ndarray:
    """Section state(s) from named values (a leading case axis is kept)."""
    omega = np.asarray(omega_rad_s, dtype=float)[..., None]
    return np.concatenate([omega, np.asarray(beta_rad), np.asarray(beta_dot_rad_s), np.asarray(lam)], axis=-1)


def unpack(x: np.ndarray, blades: int) -> dict:
    """Named values of section state(s) x (the inverse of :func:`pack`)."""
    x = np.asarray(x, dtype=float)
    b = blades
    return {
        "omega_rad_s": x[..., 0],
        "beta_rad": x[..., 1 : 1 + b],
        "beta_dot_rad_s": x[..., 1 + b : 1 + 2 * b],
        "lam": x[..., 1 + 2 * b : 4 + 2 * b],
    }


def weights(x: np.ndarray, blades: int) -> np.ndarray:
    """Per-component scale of a section state, for norms and finite-difference steps: Omega in
    units of itself, beta in rad, beta_dot in rad per rad of azimuth (divided by Omega), inflow as is."""
    omega = abs(float(x[0]))
    w = np.ones(n_unknowns(blades))
    w[0] = omega
    w[1 + blades : 1 + 2 * blades] = omega
    return w


@dataclass
class MapResult:
    """What one march over a revolution gives for each point: the section state at the crossing,
    the revolution's duration and the Simulation's result (the seed's revolution averages)."""

    x_next: np.ndarray  # (cases, n)
    period_s: np.ndarray  # (cases,)
    results: list[CaseResult | None]  # None for the points not kept
    ok: np.ndarray  # (cases,) bool: crossed with the status still running


class SectionMap:
    """One Simulation reused for every evaluation of the map on a fixed number of points
    (the points' inputs change with :meth:`evaluate`)."""

    def __init__(self, sim_kwargs: dict, n_points: int, cases: list[CaseInputs]):
        if len(cases) != n_points:
            raise InputError(f"{len(cases)} cases for {n_points} points")
        self.sim = Simulation(list(cases), **sim_kwargs)
        self.blades = self.sim.blades
        self.dt = float(self.sim.cfg.criteria.dt_s)
        self._cases = list(cases)

    def evaluate(self, x: np.ndarray, cases: list[CaseInputs] | None = None, keep=None) -> MapResult:
        """March points x (cases x n, on the section) over one revolution. keep: the points whose
        CaseResult is wanted (default all; the others' are None)."""
        sim = self.sim
        x = np.atleast_2d(np.asarray(x, dtype=float))
        nc = x.shape[0]
        if nc != len(sim.cases):
            raise InputError(f"{nc} points for a map of {len(sim.cases)}")
        if cases is not None:
            for i, c in enumerate(cases):
                if c != sim.cases[i]:
                    sim.set_case(i, c)
        rows = np.arange(nc)
        v = unpack(x, self.blades)
        if not np.all(np.isfinite(x)) or np.any(v["omega_rad_s"] <= 0):
            raise InputError("section state: Omega must be > 0 and every value finite")
        # a case that crossed before the step-by-step part began is marched again with a wider
        # margin (the jump first left out: without it the marching is the step-by-step one)
        for margin, jump in ((0.03, True), (0.03, False), (0.3, True), (0.3, False)):
            out = self._march(x, rows, v, margin, keep, jump)
            if not out[-1]:
                return out[0]
        return out[0]

    def _march(self, x, rows, v, margin, keep, jump=True):
        sim = self.sim
        nc = x.shape[0]
        sim.set_rotor_state(rows, v["omega_rad_s"], 0.0, v["beta_rad"], v["beta_dot_rad_s"], v["lam"])
        dt = self.dt
        # march in one call to a few steps before the earliest likely crossing (Omega changes by
        # less than margin over the revolution), then step by step
        n_est = TWO_PI / (v["omega_rad_s"] * dt)
        n0 = np.maximum(np.floor((1.0 - margin) * n_est) - 2, 0)
        t_stop = n0 * dt
        sim.advance(t_stop)
        if jump:
            # then on to three steps before the crossing predicted from where each point is now
            # (its azimuth still to go at its present Omega: over the few steps left, Omega changes
            # by far less than a step's worth); the marching is the same, in fewer calls. Should
            # a point cross within the jump, the caller marches again without it.
            st = sim.state
            ahead = np.floor((TWO_PI - st[:, tsm.S_PSI]) / (np.maximum(st[:, tsm.S_OMEGA], 1e-9) * dt)) - 3
            t_stop = t_stop + np.clip(ahead, 0, None) * dt
            sim.advance(t_stop)
        hist = [_row_state(sim, rows)]  # the last three section states and psi
        sim.advance(t_stop + dt)
        hist.append(_row_state(sim, rows))
        x_next = np.full_like(x, np.nan)
        period = np.full(nc, np.nan)
        done = np.zeros(nc, dtype=bool)
        results: list[CaseResult | None] = [None] * nc
        early = False
        t_stop = t_stop + dt
        for _ in range(int(0.3 * n_est.max()) + 20):
            t_stop = np.where(done, t_stop, t_stop + dt)
            sim.advance(t_stop)
            hist.append(_row_state(sim, rows))
            hist = hist[-3:]
            (x0, p0, t0), (x1, p1, t1), (x2, p2, t2) = hist
            crossed = (~done) & (p2 >= TWO_PI)
            stopped = (~done) & (~sim.running)
            for i in np.flatnonzero(crossed | stopped):
                done[i] = True
                if crossed[i] and p1[i] >= TWO_PI:
                    early = True
                if not crossed[i] or p1[i] >= TWO_PI:
                    continue
                x_next[i] = _quadratic(p0[i], p1[i], p2[i], x0[i], x1[i], x2[i], TWO_PI)
                period[i] = _quadratic(p0[i], p1[i], p2[i], t0[i], t1[i], t2[i], TWO_PI)
            if done.all():
                break
        ok = np.isfinite(period) & sim.running
        for i in range(nc) if keep is None else keep:
            results[i] = sim._result(i)
        return MapResult(x_next, period, results, ok), early


def _row_state(sim: Simulation, rows) -> tuple:
    st = sim.rotor_state(rows)
    x = pack(st["omega_rad_s"], st["beta_rad"], st["beta_dot_rad_s"], st["lam"])
    return x, st["psi_rad"], st["t_s"]


def _quadratic(p0, p1, p2, y0, y1, y2, p):
    """Lagrange interpolation through (p0, y0), (p1, y1), (p2, y2) at p."""
    l0 = (p - p1) * (p - p2) / ((p0 - p1) * (p0 - p2))
    l1 = (p - p0) * (p - p2) / ((p1 - p0) * (p1 - p2))
    l2 = (p - p0) * (p - p1) / ((p2 - p0) * (p2 - p1))
    return l0 * y0 + l1 * y1 + l2 * y2


def state_on_section(sim: Simulation, i: int) -> np.ndarray:
    """March case i of a Simulation on to blade 1's next psi = 0 mod 2 pi and return the section
    state there (interpolated as in :class:`SectionMap`). Used to warm-start from a TSM state; the
    case is marched in place (the other cases are not)."""
    dt = float(sim.cfg.criteria.dt_s)
    st = sim.rotor_state(i)
    target = (math.floor(float(st["psi_rad"]) / TWO_PI) + 1) * TWO_PI
    one = Simulation([sim.cases[i]], sim.cfg, section=sim.section)
    one.set_rotor_state(
        0, st["omega_rad_s"], float(st["psi_rad"]), st["beta_rad"], st["beta_dot_rad_s"], st["lam"]
    )
    hist = [_row_state(one, [0])]
    for k in range(1, 100_000):
        one.advance(k * dt)
        hist.append(_row_state(one, [0]))
        hist = hist[-3:]
        if not one.running[0]:
            raise InputError(f"the warm start stopped ({one.status[0]}) before reaching the section")
        if len(hist) == 3 and hist[2][1][0] >= target:
            (x0, p0, _), (x1, p1, _), (x2, p2, _) = hist
            return _quadratic(p0[0], p1[0], p2[0], x0[0], x1[0], x2[0], target)
    raise InputError("the warm start did not reach the section")


#: step_values keys averaged over exactly one period by :func:`period_means`
MEAN_KEYS = ("thrust_lbf", "torque_lbft", "hub_fx_lbf", "hub_fy_lbf", "hub_fz_lbf", "ct")


def period_means(sim: Simulation, x: np.ndarray, period_s: float) -> dict:
    """Means over exactly one period of case 0's instantaneous loads (``Simulation.step_values``),
    from section state x. The seed's T_ave (sec. 2.2.1) averages the N steps of a revolution, and N
    changes by one from revolution to revolution (a revolution is not a whole number of steps), so
    at large flapping it jitters by up to ~1 % about these means; here the steps are weighted by dt
    and the last by the fraction of a step that completes the period.

    Two marches: the n_full whole steps of the period in one (the kernel's sums of the revolution
    in progress, A_*, hold their loads: the march starts at psi = 0 with those sums zeroed and
    ends before the revolution closes), then the step that completes it (its loads, at the start
    of the step, are the instantaneous values S_* after it)."""
    sums_at = [getattr(tsm, "A_" + k) for k in _MEAN_SLOTS]
    last_at = [getattr(tsm, "S_" + k) for k in _MEAN_SLOTS]
    v = unpack(x, sim.blades)
    sim.set_rotor_state(0, v["omega_rad_s"], 0.0, v["beta_rad"], v["beta_dot_rad_s"], v["lam"])
    dt = float(sim.cfg.criteria.dt_s)
    n_full = int(math.floor(period_s / dt))
    sim.advance(n_full * dt)
    s = sim.state[0]
    if not sim.running[0]:
        raise InputError(f"the revolution stopped: {sim.status[0]}")
    if s[tsm.S_REV] != 0.0 or s[tsm.A_N] != n_full:  # the revolution closed early: step by step
        return _period_means_by_steps(sim, x, period_s)
    sums = s[sums_at] * dt
    sim.advance((n_full + 1) * dt)
    if not sim.running[0]:
        raise InputError(f"the revolution stopped: {sim.status[0]}")
    sums += (period_s - n_full * dt) * sim.state[0, last_at]
    return dict(zip(MEAN_KEYS, (sums / period_s).tolist()))


#: the kernel's slot names (A_ sums, S_ instantaneous) of MEAN_KEYS, in its order
_MEAN_SLOTS = ("THRUST", "TORQUE", "FX", "FY", "FZ", "CT")


def _period_means_by_steps(sim: Simulation, x: np.ndarray, period_s: float) -> dict:
    """:func:`period_means` one step at a time, for a period that does not fit the two marches."""
    from ..simulation import STEP_KEYS

    idx = [STEP_KEYS.index(k) for k in MEAN_KEYS]
    v = unpack(x, sim.blades)
    sim.set_rotor_state(0, v["omega_rad_s"], 0.0, v["beta_rad"], v["beta_dot_rad_s"], v["lam"])
    dt = float(sim.cfg.criteria.dt_s)
    n_full = int(math.floor(period_s / dt))
    sums = np.zeros(len(idx))
    for k in range(1, n_full + 2):
        sim.advance(k * dt)
        if not sim.running[0]:
            raise InputError(f"the revolution stopped: {sim.status[0]}")
        vals = sim.step_values(0)  # the loads at the start of step k (t = (k - 1) dt)
        w = dt if k <= n_full else period_s - n_full * dt
        sums += w * np.array([vals[j] for j in idx])
    return dict(zip(MEAN_KEYS, (sums / period_s).tolist()))
