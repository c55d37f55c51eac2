"""Envelopes that cannot step over a window: every collective range of one (alpha_s, B1, V, A1) line
with a steady solution by the seed's criteria (stable and flapping within +-flap_limit), each edge
located to a stated resolution and labelled with what ends it.

The TSM and continuation together:

1. the TSM marches the line's collectives on a seed grid (``seed_step_deg``) from the seed's start
   to their verdicts (or for ``seed_time_s``); every case that settled (steady, or settled with
   flapping beyond the limit; or still marching within the flapping bound) gives a warm start.
   ``seed_method`` (:class:`rotor_fmu.study.Method`) says how: the seed's plain TSM (default), or
   the reduced-inertia transient confirmed with the true inertia and the seed's criteria, which
   settles the slow low-speed transients the seed's 120 s leave undecided (docs/periodic.md);
2. the periodic solution of each seed is found by shooting and, unless it lies on a branch already
   traced, its branch is continued both ways across the whole collective range (through folds,
   down to the flapping bound or the rotor-speed limits), stable and unstable alike;
3. along every branch, the seed's criteria are evaluated at each solution; the continuation steps
   shorten towards an extrapolated sign change of the flap margin or of the stability margin
   1 - max|multiplier| (never below resolution / 2 in theta0), and each sign change is bisected in
   arclength until its bracketing solutions are at most ``resolution_deg`` apart;
4. the windows of all branches are merged.

An edge is where steadiness is lost: ``flap_limit`` (flapping reaches +-flap_limit), ``fold`` (a
real multiplier passes +1: the branch turns back; the rotor jumps to another branch),
``flutter`` (a complex pair leaves the unit circle), ``period_doubling`` (a multiplier passes -1),
``stall`` / ``overspeed`` (the branch reaches the rotor-speed limits of the rotor file), ``range``
(the end of the searched collective range), ``branch_end`` (the continuation could not go on).

What it can miss, said plainly: a window on a branch that no seed's TSM settles on and that is not
connected to a traced branch inside the range (an isola); and a window narrower than
``resolution_deg`` whose two edges both fall between two solutions of a branch (the step control
makes this unlikely: it aims steps at the extrapolated sign changes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import InputError
from ..rotor import RotorConfig, load_config
from ..simulation import CaseInputs, Simulation
from ..study.method import run_to_verdicts
from .continuation import Branch, BranchPoint, _margins, refine_event, trace_branch
from .rows import write_rows  # noqa: F401  (part of this module's API)
from .section import state_on_section
from .shooting import Shooter, ShootingError

#: a seed whose TSM rotor speed (after seed_time_s) is within this of a traced branch at its
#: collective is taken to lie on it and not shot (rpm): the TSM is then within a few rpm of settling,
#: and distinct branches that close together at one collective meet at a fold nearby
SEED_RPM_TOL = 3.0


@dataclass
class Window:
    """A collective range with a steady solution: [theta0_lo_deg, theta0_hi_deg] are solutions
    found steady; the edge lies within resolution_deg beyond each."""

    theta0_lo_deg: float
    theta0_hi_deg: float
    lo_reason: str
    hi_reason: str
    omega_rpm_range: tuple[float, float]
    lift_lbf_range: tuple[float, float]

    @property
    def width_deg(self) -> float:
        return self.theta0_hi_deg - self.theta0_lo_deg


@dataclass
class LineEnvelope:
    alpha_s_deg: float
    b1_deg: float
    v_fts: float
    a1_deg: float
    theta0_range_deg: tuple[float, float]
    resolution_deg: float
    windows: list[Window] = field(default_factory=list)
    branches: list[Branch] = field(default_factory=list)
    seeds: list[tuple[float, str]] = field(default_factory=list)  # (theta0, TSM verdict or status)

    @property
    def theta0_min_deg(self) -> float | None:
        return min((w.theta0_lo_deg for w in self.windows), default=None)

    @property
    def theta0_max_deg(self) -> float | None:
        return max((w.theta0_hi_deg for w in self.windows), default=None)

    def rows(self) -> list[dict]:
        """Every solution of every branch as a results row (rotor_fmu.sweep's columns first, then
        the periodic solution's own: stable, max_multiplier, fold, ...); write them with
        :func:`write_rows`."""
        out = []
        for k, br in enumerate(self.branches):
            for d in br.rows():
                d["branch"] = k
                out.append(d)
        return out

    def summary(self) -> str:
        line = f"alpha_s {self.alpha_s_deg:g}, B1 {self.b1_deg:g}, V {self.v_fts:g}, A1 {self.a1_deg:g}"
        if not self.windows:
            lo, hi = self.theta0_range_deg
            return f"{line}: no steady window in theta0 {lo:g} .. {hi:g} deg"
        parts = [
            f"{w.theta0_lo_deg:.3f} ({w.lo_reason}) .. {w.theta0_hi_deg:.3f} ({w.hi_reason}) deg, "
            f"{w.omega_rpm_range[0]:.1f}-{w.omega_rpm_range[1]:.1f} rpm, "
            f"{w.lift_lbf_range[0]:.0f}-{w.lift_lbf_range[1]:.0f} lbf"
            for w in self.windows
        ]
        return f"{line}: steady theta0 " + "; ".join(parts) + f" (edges to {self.resolution_deg:g} deg)"


def _on_branch(sol, p: float, branches: list[Branch], tol_rpm: float = 0.3) -> bool:
    """Whether a solution at input p lies on a traced branch (rpm within tol_rpm of the branch
    interpolated at p, between two of its solutions bracketing p)."""
    return _on_branch_rpm(sol.omega_rpm, p, branches, tol_rpm)


def _on_branch_rpm(omega_rpm: float, p: float, branches: list[Branch], tol_rpm: float) -> bool:
    for br in branches:
        pts = br.points
        for a, b in zip(pts[:-1], pts[1:]):
            if min(a.p, b.p) - 1e-9 <= p <= max(a.p, b.p) + 1e-9:
                f = 0.0 if b.p == a.p else (p - a.p) / (b.p - a.p)
                rpm = a.solution.omega_rpm + f * (b.solution.omega_rpm - a.solution.omega_rpm)
                if abs(rpm - omega_rpm) < tol_rpm:
                    return True
    return False


def _loss_reason(a: BranchPoint, b: BranchPoint, cfg: RotorConfig) -> str:
    """What ends steadiness between a steady point a and a non-steady point b."""
    fa, sa = _margins(a.solution)
    fb, sb = _margins(b.solution)
    if sb <= 0 < sa:
        return b.solution.floquet.kind_of_loss() or "fold"
    return "flap_limit"


def _end_reason(branch: Branch, cfg: RotorConfig) -> str:
    """What ends a branch that is steady to its last solution: the range, the rotor file's rpm
    limits (the march itself stops there, so the corrector fails within 5 % of them), or else."""
    if branch.stop_reason == "bound":
        return "range"
    rpm = branch.points[-1].solution.omega_rpm
    if rpm < 1.05 * cfg.criteria.min_rpm:
        return "stall"
    if rpm > 0.95 * cfg.criteria.max_rpm:
        return "overspeed"
    return "branch_end"


#: at most this many brackets are bisected on one branch
REFINE_GUARD = 200
#: two solutions of a branch closer than this in arclength (relative, roundoff) cannot be bisected
JUMP_DS = 1e-9


def _refine(branch: Branch, dp_tol: float) -> None:
    """Bisect every change of the seed's criteria along the branch until its bracketing solutions
    are at most dp_tol apart in theta0 (refine_event), at most REFINE_GUARD brackets."""
    k = 1
    guard = 0
    while k < len(branch.points) and guard < REFINE_GUARD:
        a, b = branch.points[k - 1], branch.points[k]
        if a.solution.steady != b.solution.steady and abs(a.p - b.p) > dp_tol:
            if b.s - a.s <= JUMP_DS * max(1.0, abs(a.s)):
                # no arclength between the two (the continuation jumped): the corrector at half
                # the gap starts on a's solution and returns it, so each bisection is a copy of a,
                # inserted until the guard ends the refinement of the branch (30 copies a
                # bracket, 6000 in all); end it now, with the same solutions and no copies
                return
            guard += 1
            n_before = len(branch.points)
            ma, mb = _margins(a.solution), _margins(b.solution)
            for which in (0, 1):
                if (ma[which] > 0) != (mb[which] > 0):
                    refine_event(branch, k, which, dp_tol)
                    break
            if len(branch.points) == n_before:
                k += 1  # could not refine: keep the bracket as it is
            continue
        k += 1


def _windows(branch: Branch, cfg: RotorConfig, begin_reason: str) -> list[Window]:
    out = []
    pts = branch.points
    run = []
    start_reason = None
    for k, bp in enumerate(pts):
        if bp.solution.steady:
            if not run:
                start_reason = begin_reason if k == 0 else _loss_reason(bp, pts[k - 1], cfg)
            run.append(bp)
            continue
        if run:
            out.append(_window(run, start_reason, _loss_reason(run[-1], bp, cfg)))
            run = []
    if run:
        out.append(_window(run, start_reason, _end_reason(branch, cfg)))
    return out


def _window(run: list[BranchPoint], first_reason: str, last_reason: str) -> Window:
    ps = [bp.p for bp in run]
    lo_first = run[0].p <= run[-1].p
    rpm = [bp.solution.omega_rpm for bp in run]
    lift = [bp.solution.result.lift_lbf for bp in run]
    return Window(
        min(ps),
        max(ps),
        first_reason if lo_first else last_reason,
        last_reason if lo_first else first_reason,
        (min(rpm), max(rpm)),
        (min(lift), max(lift)),
    )


def _merge(windows: list[Window], resolution: float) -> list[Window]:
    ws = sorted(windows, key=lambda w: w.theta0_lo_deg)
    out: list[Window] = []
    for w in ws:
        if out and w.theta0_lo_deg <= out[-1].theta0_hi_deg + resolution:
            o = out[-1]
            hi, hi_reason = (
                (w.theta0_hi_deg, w.hi_reason)
                if w.theta0_hi_deg > o.theta0_hi_deg
                or (w.theta0_hi_deg == o.theta0_hi_deg and o.hi_reason == "seed")
                else (o.theta0_hi_deg, o.hi_reason)
            )
            lo_reason = (
                w.lo_reason if (w.theta0_lo_deg == o.theta0_lo_deg and o.lo_reason == "seed") else o.lo_reason
            )
            out[-1] = Window(
                o.theta0_lo_deg,
                hi,
                lo_reason,
                hi_reason,
                (
                    min(o.omega_rpm_range[0], w.omega_rpm_range[0]),
                    max(o.omega_rpm_range[1], w.omega_rpm_range[1]),
                ),
                (
                    min(o.lift_lbf_range[0], w.lift_lbf_range[0]),
                    max(o.lift_lbf_range[1], w.lift_lbf_range[1]),
                ),
            )
        else:
            out.append(w)
    return out


def _span(a, b):
    return (min(a[0], b[0]), max(a[1], b[1]))


def line_envelope(
    alpha_s_deg: float,
    b1_deg: float,
    v_fts: float,
    theta0_from_deg: float,
    theta0_to_deg: float,
    *,
    a1_deg: float = 0.0,
    cfg: RotorConfig | None = None,
    resolution_deg: float = 0.02,
    seed_step_deg: float = 0.5,
    seed_time_s: float | None = None,
    seed_method=None,
    flap_bound_deg: float = 20.0,
    max_points: int = 400,
    progress=None,
) -> LineEnvelope:
    """Every steady theta0 window of one line in [theta0_from_deg, theta0_to_deg], each edge to
    resolution_deg (deg), from TSM seeds every seed_step_deg and continuation (module docstring).
    The seeds are the TSM's states at their verdicts (``seeds`` then holds the grid-only verdicts,
    the seed's TSM on a seed_step_deg grid), or after seed_time_s simulated seconds from the seed's
    start (faster: ten seconds bring most cases within a few rpm of where they settle, which is all
    Newton needs; ``seeds`` then holds the status at that time). seed_method: how the seeds reach
    their verdicts (:class:`rotor_fmu.study.Method`; None: the seed's plain TSM; ``seeds`` holds
    that method's verdicts). progress: called with a one-line message per stage."""
    if not (isinstance(resolution_deg, int | float) and 0 < resolution_deg <= 0.5):
        raise InputError(f"resolution_deg = {resolution_deg!r}: allowed 0 < resolution <= 0.5 deg")
    if not (isinstance(seed_step_deg, int | float) and seed_step_deg > 0):
        raise InputError(f"seed_step_deg = {seed_step_deg!r}: expected a number > 0 deg")
    if (
        seed_time_s is not None
        and seed_method is not None
        and seed_method.transient_inertia_factor not in (None, 1.0)
    ):
        raise InputError("seed_time_s and a reduced-inertia seed_method: give one of them")
    cfg = cfg if cfg is not None else load_config()
    lo, hi = sorted((float(theta0_from_deg), float(theta0_to_deg)))
    if hi - lo < resolution_deg:
        raise InputError(f"theta0 range {lo:g} .. {hi:g} deg: narrower than the resolution")
    env = LineEnvelope(alpha_s_deg, b1_deg, v_fts, a1_deg, (lo, hi), float(resolution_deg))
    n = int(math.floor((hi - lo) / seed_step_deg + 1e-9)) + 1
    grid = [hi - k * seed_step_deg for k in range(n)]
    cases = [CaseInputs(t, b1_deg, alpha_s_deg, v_fts, a1_deg) for t in grid]
    sim = Simulation(cases, cfg)
    if seed_time_s is None:
        results = run_to_verdicts(sim, cfg, seed_method)
    else:
        sim.advance(seed_time_s)
        results = sim.results()
    band = float(cfg.criteria.steady_rpm_band)
    settled = []
    for i, (t, r) in enumerate(zip(grid, results)):
        env.seeds.append((t, r.status))
        within = max(r.beta_max_deg, -r.beta_min_deg) <= flap_bound_deg  # nan: no revolution yet
        if (
            r.status == "steady"
            or (r.status == "running" and within)
            or (
                r.status == "flap_divergence"
                and math.isfinite(r.window_rpm_spread)
                and r.window_rpm_spread < band
            )
        ):
            settled.append((0 if r.status == "steady" else 1, i, t, r.omega_rpm))
    if progress:
        progress(f"TSM seeds: {len(settled)} of {len(grid)} usable")
    sim.rearm(list(range(len(cases))))
    shooter = Shooter(cases[0], cfg)
    dp_min = 0.5 * resolution_deg
    for _, i, t, rpm in sorted(settled):
        if _on_branch_rpm(rpm, t, env.branches, tol_rpm=SEED_RPM_TOL):
            continue
        try:
            x0 = state_on_section(sim, i)
            sol = shooter.solve(x0, cases[i])
        except (ShootingError, InputError):
            continue
        if _on_branch(sol, t, env.branches):
            continue
        for target in (lo, hi):
            if target == t:
                continue
            br = trace_branch(
                cases[i],
                "theta0_deg",
                t,
                target,
                cfg,
                x0=sol.x,
                bounds=(lo, hi),
                dp_min=dp_min,
                flap_bound_deg=flap_bound_deg,
                max_points=max_points,
            )
            _refine(br, resolution_deg)
            env.branches.append(br)
            if progress:
                progress(
                    f"branch from theta0 {t:g}: {len(br.points)} solutions, {len(br.folds)} folds, "
                    f"{br.stop_reason}"
                )
    windows = []
    for br in env.branches:
        p0 = br.points[0].p
        windows += _windows(br, cfg, "range" if p0 in (lo, hi) else "seed")
    # a window that begins at a branch's first point continues on its sibling (the other direction
    # from the same seed): merged below; a window that truly starts at a seed cannot, as both
    # directions are traced
    env.windows = _merge(windows, resolution_deg)
    return env
