"""Periodic solutions by shooting: Newton's method on the once-per-revolution map.

A periodic solution is a fixed point x* = P(x*) of the section map of :mod:`.section` (blade 1 at
psi = 0 mod 2 pi). Newton's method solves P(x) - x = 0 with the monodromy matrix M = dP/dx by forward
differences: the point and its n perturbed copies march together in one batched Simulation (one
kernel call per revolution, spread over the cores with ``parallel=True``). The solution need not be
stable: Newton converges to saddles and unstable foci as well, which the TSM never settles on
(seed sec. 3.0: it "catches only the quasi-static torque equilibrium condition").

>>> from rotor_fmu.simulation import CaseInputs
>>> sol = find_periodic(CaseInputs(theta0_deg=2.0, b1_deg=0.0, alpha_s_deg=10.0, v_fts=200.0))
>>> sol.stable, sol.steady
(True, True)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, RotorFmuError
from ..rotor import RotorConfig, load_config
from ..simulation import CaseInputs, CaseResult, Simulation
from ..units import DEG, RPM
from .floquet import Floquet, floquet_of
from .section import SectionMap, n_unknowns, pack, period_means, state_on_section, unpack, weights

#: Relative finite-difference step of the monodromy matrix (in units of :func:`.section.weights`).
FD_STEP = 1e-6
#: Newton's tolerance on the weighted residual |P(x) - x| (max norm, :func:`.section.weights`).
NEWTON_TOL = 1e-9

#: CaseInputs fields a continuation can follow, with the scale of one unit of arclength.
PARAMETERS = {
    "theta0_deg": 1.0,
    "b1_deg": 1.0,
    "alpha_s_deg": 1.0,
    "a1_deg": 1.0,
    "v_fts": 20.0,
    "density_slugft3": 2e-4,
}
#: command-line names of :data:`PARAMETERS`
PARAMETER_ALIASES = {
    "theta0": "theta0_deg",
    "b1": "b1_deg",
    "alpha_s": "alpha_s_deg",
    "alpha-s": "alpha_s_deg",
    "a1": "a1_deg",
    "v": "v_fts",
    "density": "density_slugft3",
    "rho": "density_slugft3",
}


class ShootingError(RotorFmuError):
    """Newton's method did not converge (or the march left the section's validity)."""


def parameter_name(name: str) -> str:
    """The CaseInputs field of a continuation parameter given by field or command-line name."""
    key = PARAMETER_ALIASES.get(name, name)
    if key not in PARAMETERS:
        allowed = ", ".join(sorted(set(PARAMETER_ALIASES) | set(PARAMETERS)))
        raise InputError(f"parameter {name!r}: allowed: {allowed}")
    return key


def with_parameter(case: CaseInputs, name: str, value: float, cfg: RotorConfig) -> CaseInputs:
    """case with its input ``name`` set to value (air density: the rotor file's when unset)."""
    return dataclasses.replace(case, **{name: float(value)})


def parameter_value(case: CaseInputs, name: str, cfg: RotorConfig) -> float:
    v = getattr(case, name)
    if v is None and name == "density_slugft3":
        return float(cfg.air.density_slugft3)
    return float(v)


@dataclass
class PeriodicSolution:
    """A periodic solution of one case: its section state, Floquet multipliers and the seed's
    criteria on it; ``result`` is the revolution's CaseResult (the seed's averages and L_R, D_R)."""

    case: CaseInputs
    x: np.ndarray  # section state (see rotor_fmu.periodic.section)
    period_s: float
    result: CaseResult
    floquet: Floquet
    flap_limit_deg: float
    iterations: int = 0
    residual: float = 0.0
    monodromy: np.ndarray = field(default=None, repr=False)

    @property
    def omega_rpm(self) -> float:
        return float(self.x[0] / RPM)

    @property
    def stable(self) -> bool:
        return self.floquet.stable

    @property
    def flap_within_limit(self) -> bool:
        """Flapping within +-flap_limit over the revolution (seed sec. 3.1)."""
        r = self.result
        return bool(r.beta_max_deg <= self.flap_limit_deg and r.beta_min_deg >= -self.flap_limit_deg)

    @property
    def steady(self) -> bool:
        """The seed's steady autorotation: stable and within the flap limit."""
        return self.stable and self.flap_within_limit

    @property
    def status(self) -> str:
        """steady; flap_divergence (beyond the flap limit); unstable (within it, not stable)."""
        if self.steady:
            return "steady"
        return "flap_divergence" if not self.flap_within_limit else "unstable"

    @property
    def flap_margin_deg(self) -> float:
        """flap_limit - max |beta| over the revolution (> 0 within the limit)."""
        r = self.result
        return self.flap_limit_deg - max(r.beta_max_deg, -r.beta_min_deg)

    def wind_axis_loads(self) -> tuple[float, float]:
        """Lift and drag (lbf) of the revolution's mean resolved hub force (H-force included) in
        wind axes: the flight velocity is V (cos alpha_s, 0, sin alpha_s) in shaft axes (x forward,
        z down), lift is the component along (sin alpha_s, 0, -cos alpha_s), drag against the velocity."""
        a = self.case.alpha_s_deg * DEG
        fx, fz = self.result.hub_fx_lbf, self.result.hub_fz_lbf
        lift = fx * math.sin(a) - fz * math.cos(a)
        drag = -(fx * math.cos(a) + fz * math.sin(a))
        return float(lift), float(drag)

    def row(self) -> dict:
        """One results row: the case --json keys (rotor_fmu.sweep's columns) with status from the
        seed's criteria on this solution, then the periodic solution's own columns."""
        d = self.result.to_json_dict()
        d["status"] = self.status
        d["omega_rpm"] = self.omega_rpm
        d["t_verdict_s"] = None
        lift, drag = self.wind_axis_loads()
        d.update(
            {
                "stable": self.stable,
                "max_multiplier": self.floquet.max_modulus,
                "leading_multiplier_re": float(self.floquet.leading.real),
                "leading_multiplier_im": float(self.floquet.leading.imag),
                "period_s": self.period_s,
                "wind_lift_lbf": lift,
                "wind_drag_lbf": drag,
                "newton_iterations": self.iterations,
            }
        )
        return d


class Shooter:
    """Evaluates the section map and its derivatives for one case (and one continuation parameter)
    in a single batched Simulation of n + 2 points: the point, n state perturbations, one parameter
    perturbation."""

    def __init__(
        self,
        case: CaseInputs,
        cfg: RotorConfig | None = None,
        *,
        parameter: str | None = None,
        parallel: bool = False,
        inflow: str | None = None,
        section=None,
    ):
        self.cfg = cfg if cfg is not None else load_config()
        self.parameter = parameter
        probe = Simulation([case.checked()], self.cfg, inflow=inflow, section=section)
        self.cfg = probe.cfg
        self.blades = probe.blades
        self.n = n_unknowns(self.blades)
        self.flap_limit_deg = float(self.cfg.criteria.flap_limit_deg)
        self._sim_kwargs = {"cfg": self.cfg, "parallel": parallel, "section": probe.section}
        self.section = probe.section
        self._full = None
        self._one = None
        self.case = case
        self.evaluations = 0

    def _map(self, full: bool):
        if full:
            if self._full is None:
                self._full = SectionMap(self._sim_kwargs, self.n + 2, [self.case] * (self.n + 2))
            return self._full
        if self._one is None:
            kw = dict(self._sim_kwargs, parallel=False)
            self._one = SectionMap(kw, 1, [self.case])
        return self._one

    def value(self, x: np.ndarray, case: CaseInputs):
        """P(x) at case: (x_next, period, result); raises ShootingError if the march stopped."""
        m = self._map(False).evaluate(x[None, :], [case])
        self.evaluations += 1
        if not m.ok[0]:
            raise ShootingError(f"the revolution stopped: {m.results[0].status}")
        return m.x_next[0], float(m.period_s[0]), m.results[0]

    def jacobian(self, x: np.ndarray, case: CaseInputs):
        """P(x), M = dP/dx and dP/dp (p: the parameter, zero column without one) at case, by forward
        differences in one batched march."""
        n = self.n
        w = weights(x, self.blades)
        h = FD_STEP * w
        pts = np.repeat(x[None, :], n + 2, axis=0)
        pts[1 : n + 1] += np.diag(h)
        cases = [case] * (n + 2)
        hp = 0.0
        if self.parameter is not None:
            p0 = parameter_value(case, self.parameter, self.cfg)
            hp = FD_STEP * PARAMETERS[self.parameter]
            cases[n + 1] = with_parameter(case, self.parameter, p0 + hp, self.cfg)
        m = self._map(True).evaluate(pts, cases, keep=[0])
        self.evaluations += n + 2
        if not m.ok[0]:
            raise ShootingError(f"the revolution stopped: {m.results[0].status}")
        if not m.ok[1 : n + 1].all() or (self.parameter is not None and not m.ok[n + 1]):
            raise ShootingError("a perturbed revolution stopped")
        f0 = m.x_next[0]
        jac = (m.x_next[1 : n + 1] - f0).T / h
        dp = (m.x_next[n + 1] - f0) / hp if self.parameter is not None else np.zeros(n)
        self.last = (f0, float(m.period_s[0]), m.results[0], jac, dp)
        return self.last

    def solve(
        self, x0: np.ndarray, case: CaseInputs | None = None, *, max_iter: int = 12, tol: float = NEWTON_TOL
    ) -> PeriodicSolution:
        """Newton's method from x0 (a section state) at case (default: the shooter's)."""
        case = self.case if case is None else case
        x = np.array(x0, dtype=float)
        eye = np.eye(self.n)
        for it in range(1, max_iter + 1):
            f, period, res, jac, _ = self.jacobian(x, case)
            r = f - x
            w = weights(x, self.blades)
            err = float(np.max(np.abs(r) / w))
            if not math.isfinite(err):
                raise ShootingError("the residual is not finite")
            if err < tol:
                return self._solution(case, x, period, res, jac, it, err)
            try:
                dx = np.linalg.solve(jac - eye, -r)
            except np.linalg.LinAlgError:
                raise ShootingError("the Newton matrix M - I is singular") from None
            # damp steps that would change Omega by more than 10 %
            scale = min(1.0, 0.1 * abs(x[0]) / max(abs(dx[0]), 1e-300))
            x = x + scale * dx
            if x[0] <= 0:
                raise ShootingError("Newton's iterate has Omega <= 0")
        raise ShootingError(f"Newton did not converge in {max_iter} iterations (residual {err:.2e})")

    def _solution(self, case, x, period, res, jac, it, err) -> PeriodicSolution:
        return PeriodicSolution(
            case=case,
            x=x.copy(),
            period_s=period,
            result=self._exact_period(case, x, period, res),
            floquet=floquet_of(jac),
            flap_limit_deg=self.flap_limit_deg,
            iterations=it,
            residual=err,
            monodromy=jac,
        )

    def _exact_period(self, case, x, period, res: CaseResult) -> CaseResult:
        """The revolution's result with its means taken over exactly one period
        (:func:`.section.period_means`); the seed's L_R, D_R and power scale with T_ave at the same
        alpha_T (sec. 2.2.2), so they are rescaled by the ratio of the means."""
        one = self._map(False).sim
        if one.cases[0] != case:
            one.set_case(0, case)
        m = period_means(one, x, period)
        ratio = m["thrust_lbf"] / res.thrust_lbf if res.thrust_lbf else 1.0
        return dataclasses.replace(
            res,
            thrust_lbf=m["thrust_lbf"],
            ct=m["ct"],
            torque_lbft=m["torque_lbft"],
            hub_fx_lbf=m["hub_fx_lbf"],
            hub_fy_lbf=m["hub_fy_lbf"],
            hub_fz_lbf=m["hub_fz_lbf"],
            lift_lbf=res.lift_lbf * ratio,
            drag_lbf=res.drag_lbf * ratio,
            power_hp=res.power_hp * ratio,
        )


def tsm_warm_start(
    case: CaseInputs, cfg: RotorConfig | None = None, *, t_s: float | None = None, inflow=None
) -> tuple[np.ndarray, CaseResult]:
    """March the TSM from the seed's start (sec. 2.2.1) to its verdict (or t_s simulated seconds)
    and return the section state at the next psi = 0 mod 2 pi with the TSM's result. A diverged
    march (flapping beyond the hard limit, stall, overspeed) gives no usable start: ShootingError."""
    sim = Simulation([case], cfg, inflow=inflow)
    if t_s is None:
        res = sim.run()[0]
    else:
        sim.advance(t_s)
        res = sim.results()[0]
    if res.status not in ("running", "steady", "timeout") and not (
        res.status == "flap_divergence" and math.isfinite(res.window_rpm_spread)
    ):
        raise ShootingError(f"the TSM ended {res.status}: no warm start")
    sim.rearm(0)
    return state_on_section(sim, 0), res


def find_periodic(
    case: CaseInputs,
    cfg: RotorConfig | None = None,
    *,
    x0: np.ndarray | None = None,
    parallel: bool = False,
    inflow: str | None = None,
) -> PeriodicSolution:
    """The periodic solution of case, by Newton from x0 or from the TSM's settled state."""
    if x0 is None:
        x0, _ = tsm_warm_start(case, cfg, inflow=inflow)
    return Shooter(case, cfg, parallel=parallel, inflow=inflow).solve(x0)


__all__ = [
    "PeriodicSolution",
    "Shooter",
    "ShootingError",
    "find_periodic",
    "tsm_warm_start",
    "pack",
    "unpack",
    "PARAMETERS",
]
