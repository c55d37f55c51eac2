"""How each case of a study reaches its verdict: the seed's TSM, or a faster transient
confirmed by it (beyond the seed), and the batch that runs a chunk of cases."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..airfoil import Section
from ..errors import InputError
from ..rotor import RotorConfig
from ..simulation import CaseResult, Simulation


@dataclass(frozen=True)
class Method:
    """How each case reaches its verdict.

    ``transient_inertia_factor = None``: the seed's TSM as it is. A factor f < 1: the transient
    is marched with the polar inertia f * I_P (Omega_dot = Q / I_P, eq. 2, so the rotor speed
    settles about 1/f times faster) and a steadiness band widened by 1/f; a case found steady (or
    still undecided at t_max) is then marched on from that state with the true I_P and the seed's
    criteria until they give their verdict (0.1 rpm over 3 s, flapping within +-5 deg, sec. 3.1),
    so every steady verdict is the seed's own test. The equilibrium (mean torque zero) does not
    depend on I_P (seed sec. 3.0). Cases that stall, overspeed or pass the hard flapping limit in
    the reduced phase keep that verdict. ``t_verdict_s`` is the simulated time of both phases.
    Where two periodic solutions coexist the faster transient can land on the other one
    (docs/sweeps.md); tests/test_sweep.py checks the envelope against the plain method.
    """

    transient_inertia_factor: float | None = None

    def checked(self) -> Method:
        f = self.transient_inertia_factor
        if f is not None:
            if isinstance(f, bool) or not isinstance(f, int | float) or not (0.0 < f <= 1.0):
                raise InputError(f"transient_inertia_factor = {f!r}: allowed 0 < factor <= 1")
        return self

    def as_dict(self) -> dict:
        return asdict(self)


def run_cases(
    cases,
    cfg: RotorConfig,
    section: Section | None = None,
    method: Method | None = None,
    parallel: bool = False,
) -> list[CaseResult]:
    """Run cases as one batch with the given method: the work unit of a sweep."""
    sim = Simulation(list(cases), cfg, section=section, parallel=parallel)
    return run_to_verdicts(sim, cfg, method)


def run_to_verdicts(sim: Simulation, cfg: RotorConfig, method: Method | None = None) -> list[CaseResult]:
    """March a Simulation of rotor file cfg from its start to every case's verdict with the given
    method; the Simulation ends with cfg (its states are the verdicts' states)."""
    method = method or Method()
    f = method.transient_inertia_factor
    if f is None or f == 1.0:
        return sim.run()
    c = cfg.criteria
    # the reduced phase: Omega_dot = Q / (f I_P); the rotor speed's oscillations grow about 1/f, so
    # the steadiness band is widened by 1/f; the flapping limit of the steady window is left to the
    # confirmation (only the hard limit acts here, unless flap_check = "always")
    reduced = {"steady_rpm_band": c.steady_rpm_band / f}
    if c.flap_check != "always":
        reduced["flap_limit_deg"] = c.flap_hard_limit_deg
    sim.reconfigure(
        cfg.replace(rotor={"polar_inertia_slugft2": cfg.rotor.polar_inertia_slugft2 * f}, criteria=reduced)
    )
    t_first = [r.t_verdict_s for r in sim.run()]
    # steady and undecided cases go on from where they are with the seed's I_P and criteria
    again = np.flatnonzero(np.isin(np.array(sim.status), ("steady", "timeout")))
    sim.reconfigure(cfg)
    if again.size:
        sim.rearm(again)
        sim.run()
    results = sim.results()
    for i in again:
        results[i].t_verdict_s += t_first[i]
    return results
