"""Periodic solutions by shooting and their Floquet multipliers (rotor_fmu.periodic).

The references are independent paths through the engine: the TSM's own settled state (marched on
past its steady verdict until the slowest Floquet mode has decayed), and the growth of a
perturbation marched by the TSM for many revolutions (the multiplier raised to that power).

The cases use airfoil table v1 (tables/naca0012_v1.c81), with which the headline line has its
fold and saddle at theta0 -12.91 deg (docs/periodic.md); table v2 moves its window to -13.6..-13.3.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from rotor_fmu.periodic import section
from rotor_fmu.periodic.continuation import trace_branch
from rotor_fmu.periodic.section import state_on_section, unpack
from rotor_fmu.periodic.shooting import Shooter, ShootingError, find_periodic, tsm_warm_start
from rotor_fmu.rotor import load_config
from rotor_fmu.simulation import CaseInputs, Simulation
from rotor_fmu.units import RPM

HEADLINE = dict(b1_deg=-15.0, alpha_s_deg=2.0, v_fts=700.0)
TABLE_V1 = Path(__file__).resolve().parent.parent / "tables" / "naca0012_v1.c81"
V1 = load_config().replace(airfoil={"table": str(TABLE_V1)})


def tsm_settled(case, extra_s=40.0, require_steady=True):
    """The TSM from the seed's start, marched on extra_s past its verdict (continuous mode does not
    stop there): the slowest mode of the headline case (multiplier 0.95 per revolution) decays by
    0.95^200 in 40 s. Returns the last revolution's result, the Simulation and the mean lift of the
    20 revolutions before: the seed's per-revolution T_ave jitters by up to ~1 % at large flapping,
    as a revolution is N or N + 1 steps."""
    first = Simulation([case], V1).run()[0]
    if require_steady:
        assert first.status == "steady"
    sim = Simulation([case], V1, continuous=True)
    t0 = first.t_verdict_s + extra_s
    lifts = []
    for k in range(20):
        sim.advance(t0 + k * 0.25)
        lifts.append(sim.results()[0].lift_lbf)
    return sim.results()[0], sim, float(np.mean(lifts))


@pytest.mark.parametrize(
    "case",
    [
        CaseInputs(theta0_deg=2.0, b1_deg=0.0, alpha_s_deg=10.0, v_fts=200.0),  # the seed's mu 0.3 case
        CaseInputs(theta0_deg=-12.9, **HEADLINE),  # mu 1.40
    ],
    ids=["mu0.3", "mu1.4"],
)
def test_shooting_equals_the_tsm_settled_state(case):
    ref, sim, ref_lift = tsm_settled(case)
    sol = Shooter(case, V1).solve(state_on_section(sim, 0))
    r = sol.result
    assert sol.stable and sol.steady and sol.status == "steady"
    assert sol.floquet.max_modulus < 1.0
    # tolerances of the acceptance: 0.05 rpm, 0.05 deg, 0.5 % lift
    assert abs(sol.omega_rpm - ref.omega_rpm) < 0.05
    assert abs(r.beta_max_deg - ref.beta_max_deg) < 0.05
    assert abs(r.beta_min_deg - ref.beta_min_deg) < 0.05
    assert abs(r.lift_lbf / ref_lift - 1.0) < 0.005
    assert r.mu > 1.0 or case.v_fts < 300
    # a fixed point: one more revolution of the map returns the state
    x1, period, _ = Shooter(case, V1).value(sol.x, case)
    assert np.max(np.abs(x1 - sol.x) / np.abs(sol.x).clip(1e-3)) < 1e-6
    assert period == pytest.approx(2 * math.pi / sol.x[0], rel=0.01)


def test_period_means_from_the_kernel_sums_equal_the_step_by_step_sums():
    """period_means takes the whole steps of the period from the kernel's revolution sums (A_*)
    in one march: the same loads as summing each step's instantaneous values, to roundoff."""
    case = CaseInputs(theta0_deg=-12.9, **HEADLINE)
    sol = find_periodic(case, V1)
    one = Simulation([case], V1)
    for x, period in ((sol.x, sol.period_s), (sol.x * 1.001, sol.period_s * 0.999)):
        fast = section.period_means(one, x, period)
        slow = section._period_means_by_steps(one, x, period)
        for k in section.MEAN_KEYS:
            assert fast[k] == pytest.approx(slow[k], rel=1e-12, abs=1e-9), k


def test_the_section_map_jump_marches_the_same_steps():
    """The section map jumps to three steps before each point's predicted crossing in one call:
    the same kernel steps as marching them one call at a time, so the same crossing state and
    period to the last bit, for the solution and for points off it (other rotor speeds)."""
    case = CaseInputs(theta0_deg=-12.9, **HEADLINE)
    sol = find_periodic(case, V1)
    m = section.SectionMap({"cfg": V1}, 3, [case] * 3)
    x = np.stack([sol.x, sol.x * 1.02, sol.x * 0.97])
    v = section.unpack(x, m.blades)
    rows = np.arange(3)
    a, early_a = m._march(x, rows, v, 0.03, None, jump=True)
    b, early_b = m._march(x, rows, v, 0.03, None, jump=False)
    assert not early_a and not early_b
    np.testing.assert_array_equal(a.x_next, b.x_next)
    np.testing.assert_array_equal(a.period_s, b.period_s)
    assert np.all(np.isfinite(a.x_next))


def test_warm_start_from_the_seed_start_converges_to_the_same_solution():
    case = CaseInputs(theta0_deg=-12.9, **HEADLINE)
    a = find_periodic(case, V1)
    x0, _ = tsm_warm_start(case, V1, t_s=8.0)  # a state still 1..2 rpm from settled
    b = Shooter(case, V1).solve(x0)
    assert abs(a.omega_rpm - b.omega_rpm) < 1e-6
    assert a.iterations <= 4 and b.iterations <= 6


def test_wind_axis_loads_resolve_the_hub_force():
    """Wind-axis lift and drag from the mean hub force: with the hub force along the shaft only they
    would be T cos(alpha_s), T sin(alpha_s); the H-force (hub x force, here backwards) adds drag."""
    case = CaseInputs(theta0_deg=-12.9, **HEADLINE)
    sol = find_periodic(case, V1)
    r = sol.result
    lift, drag = sol.wind_axis_loads()
    a = math.radians(case.alpha_s_deg)
    assert lift == pytest.approx(-r.hub_fz_lbf * math.cos(a) + r.hub_fx_lbf * math.sin(a))
    assert drag == pytest.approx(-r.hub_fz_lbf * math.sin(a) - r.hub_fx_lbf * math.cos(a))
    assert math.hypot(lift, drag) == pytest.approx(math.hypot(r.hub_fx_lbf, r.hub_fz_lbf))
    # thrust of the revolution ~ the normal hub force (the blades cone by a few degrees only)
    assert -r.hub_fz_lbf == pytest.approx(r.thrust_lbf, rel=0.02)
    assert r.hub_fx_lbf < 0 and drag > r.drag_lbf


def test_unstable_solution_on_the_middle_branch_and_the_tsm_leaves_it():
    """Past the fold of the headline line (theta0 -12.912 deg) the branch comes back as a saddle:
    at theta0 -12.90 a periodic solution within the flap limit with a real multiplier > 1. The TSM
    started on it does not stay: a perturbation along the unstable eigenvector grows by the
    multiplier per revolution, and the march ends on another solution."""
    branch = trace_branch(
        CaseInputs(theta0_deg=-12.9, **HEADLINE), "theta0_deg", -12.9, -13.0, V1, bounds=(-13.0, -12.85)
    )
    middle = [bp for bp in branch.points if not bp.solution.stable and bp.solution.flap_within_limit]
    assert middle, "no unstable solution within the flap limit"
    shooter = Shooter(CaseInputs(theta0_deg=-12.9, **HEADLINE), V1)
    start = min(middle, key=lambda bp: abs(bp.p + 12.9))
    sol = shooter.solve(start.solution.x, CaseInputs(theta0_deg=-12.9, **HEADLINE))
    assert sol.status == "unstable" and sol.flap_within_limit
    mu = sol.floquet.leading
    assert abs(mu.imag) < 1e-9 and 1.005 < mu.real < 1.1
    assert sol.floquet.kind_of_loss() == "fold"
    assert 270 < sol.omega_rpm < 290  # between the upper (292.5 rpm) and lower (~265 rpm) branches
    # the unstable eigenvector; march the perturbed solution with the TSM for k revolutions
    w, v = np.linalg.eig(sol.monodromy)
    e = np.real(v[:, np.argmax(np.abs(w))])
    e = e / abs(e[0]) * 1e-3 * RPM * np.sign(e[0])  # 0.001 rpm
    k = 20
    x = sol.x + e
    for _ in range(k):
        x, _, _ = shooter.value(x, sol.case)
    growth = (x[0] - sol.x[0]) / e[0]
    assert growth == pytest.approx(mu.real**k, rel=0.05)
    # The TSM started on the saddle a steady band (0.1 rpm) away marches off it: the seed's steady
    # test (0.1 rpm over 3 s) cannot tell a weak saddle (1.02 per revolution) from a stable solution
    # within those 3 s, so the march goes on past any verdict (continuous mode) for 60 s
    sim = Simulation([sol.case], V1, continuous=True)
    u = unpack(sol.x + 100 * e, sim.blades)
    sim.set_rotor_state(0, u["omega_rad_s"], 0.0, u["beta_rad"], u["beta_dot_rad_s"], u["lam"])
    sim.advance(60.0)
    end = sim.results()[0]
    assert abs(end.omega_rpm - sol.omega_rpm) > 5.0


def test_a_diverged_tsm_gives_no_warm_start():
    case = CaseInputs(theta0_deg=0.0, b1_deg=-15.0, alpha_s_deg=2.0, v_fts=700.0)  # beta hits 30 deg
    with pytest.raises(ShootingError, match="no warm start"):
        tsm_warm_start(case, V1)
