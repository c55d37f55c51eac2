"""Continuation through folds and envelopes that find a window the grid steps over
(rotor_fmu.periodic.continuation, rotor_fmu.periodic.envelope).

The line is the seed's headline one (alpha_s 2 deg, B1 -15 deg, V 700 ft/s): the TSM finds theta0
-12.9 steady at 292.5 rpm and theta0 -13.0 settled at 264 rpm with flapping beyond the limit, so the
upper branch must end at a fold between them. References are the TSM's own verdicts and settled
states at inputs the continuation did not choose. Airfoil table v1 (as tests/test_periodic.py).
"""

from pathlib import Path

import pytest
from test_periodic import TABLE_V1, V1, tsm_settled

import rotor_fmu
from rotor_fmu.periodic.continuation import trace_branch
from rotor_fmu.periodic.envelope import line_envelope, write_rows
from rotor_fmu.periodic.shooting import Shooter
from rotor_fmu.simulation import CaseInputs, Simulation, run_batch
from rotor_fmu.sweep import COLUMNS, read_rows

LINE = dict(b1_deg=-15.0, alpha_s_deg=2.0, v_fts=700.0)


@pytest.fixture(scope="module")
def branch():
    return trace_branch(
        CaseInputs(theta0_deg=-12.9, **LINE), "theta0_deg", -12.9, -13.1, V1, bounds=(-13.1, -12.85)
    )


def test_fold_detected_between_the_tsm_verdicts(branch):
    assert branch.folds, "no fold"
    first = branch.folds[0]
    assert -13.0 < first.p < -12.9
    k = first.index
    assert branch.points[k].fold
    # theta0 turns back there, and a real multiplier passes +1
    assert all(bp.p >= branch.points[k].p for bp in branch.points[: k + 2])
    before, after = branch.points[k - 1].solution, branch.points[k + 1].solution
    assert before.stable and not after.stable
    assert after.floquet.kind_of_loss() == "fold"
    assert abs(after.floquet.leading.imag) < 1e-9 and after.floquet.leading.real > 1.0
    assert before.omega_rpm > after.omega_rpm


def test_continuation_across_the_fold_returns_to_the_stable_branch(branch):
    """Across the upper fold the branch is a saddle, turns at a second fold and is stable again:
    that lower branch at theta0 -13.0 is the TSM's settled state there (264 rpm, flapping beyond
    the limit), which the TSM reached from 470 rpm on its own."""
    assert len(branch.folds) >= 2
    second = branch.folds[1]
    assert second.p > branch.folds[0].p  # the S: back towards larger theta0
    tail = branch.points[second.index :]
    assert tail and all(bp.solution.stable for bp in tail[1:])
    near = min(tail, key=lambda bp: abs(bp.p + 13.0))
    case = CaseInputs(theta0_deg=-13.0, **LINE)
    sol = Shooter(case, V1).solve(near.solution.x, case)
    assert Simulation([case], V1).run()[0].status == "flap_divergence"  # settled, beyond +-5 deg
    ref, _, ref_lift = tsm_settled(case, require_steady=False)
    assert sol.stable and not sol.flap_within_limit and sol.status == "flap_divergence"
    assert abs(sol.omega_rpm - ref.omega_rpm) < 0.05
    assert abs(sol.result.beta_max_deg - ref.beta_max_deg) < 0.05
    assert abs(sol.result.beta_min_deg - ref.beta_min_deg) < 0.05
    assert sol.result.lift_lbf == pytest.approx(ref_lift, rel=0.005)


def test_branch_rows_have_the_case_json_keys(branch):
    rows = branch.rows()
    assert len(rows) == len(branch.points)
    for key in COLUMNS + ["stable", "max_multiplier", "fold", "wind_lift_lbf", "wind_drag_lbf"]:
        assert key in rows[0]
    assert sum(r["fold"] for r in rows) == len(branch.folds)
    assert {r["status"] for r in rows} >= {"steady", "unstable", "flap_divergence"}


def test_envelope_finds_a_window_narrower_than_the_seed_grid(tmp_path):
    """No TSM seed on the 0.5 deg grid is steady, yet the envelope finds the window (< 0.2 deg
    wide) with its two edges to 0.02 deg: the fold on the low side, the flap limit on the high.
    The TSM from the seed's start confirms: steady inside, not steady 0.03 deg beyond either edge."""
    grid = [-12.5, -13.0, -13.5]
    verdicts = [r.status for r in run_batch([CaseInputs(theta0_deg=t, **LINE) for t in grid], V1)]
    assert "steady" not in verdicts
    env = line_envelope(2.0, -15.0, 700.0, -12.5, -13.5, cfg=V1, resolution_deg=0.02)
    assert env.seeds == list(zip(grid, verdicts))  # the grid-only verdicts, kept beside the windows
    assert len(env.windows) == 1
    w = env.windows[0]
    assert 0.02 < w.width_deg < 0.2
    assert (w.lo_reason, w.hi_reason) == ("fold", "flap_limit")
    assert -12.93 < w.theta0_lo_deg < -12.90 and -12.88 < w.theta0_hi_deg < -12.8
    probes = [w.theta0_lo_deg - 0.03, 0.5 * (w.theta0_lo_deg + w.theta0_hi_deg), w.theta0_hi_deg + 0.03]
    st = [r.status for r in run_batch([CaseInputs(theta0_deg=t, **LINE) for t in probes], V1)]
    assert st == ["flap_divergence", "steady", "flap_divergence"]
    # the rows go out in the sweeps' results format and read back with its reader
    path = tmp_path / "line.csv"
    write_rows(env.rows(), path)
    back = read_rows(path)
    assert len(back) == len(env.rows())
    assert list(back[0])[: len(COLUMNS)] == COLUMNS
    assert any(r["status"] == "steady" for r in back)


def test_continue_command_writes_a_branch_and_its_plot(tmp_path, capsys):
    from rotor_fmu.cli import main

    out = tmp_path / "branch.csv"
    seed_rotor = Path(rotor_fmu.__file__).parent / "data" / "seed_rotor.toml"
    rotor = tmp_path / "rotor_v1.toml"
    rotor.write_text(seed_rotor.read_text().replace('"tables/naca0012.c81"', repr(str(TABLE_V1))))
    argv = ["continue", "--along", "theta0", "--from", "-12.9", "--to", "-12.95", "--rotor", str(rotor)]
    argv += ["--alpha-s", "2", "--b1", "-15", "--v", "700", "--out", str(out), "--no-progress"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "fold at theta0_deg = -12.91" in text
    rows = read_rows(out)
    assert list(rows[0])[: len(COLUMNS)] == COLUMNS
    assert rows[0]["parameter"] == "theta0_deg" and rows[0]["parameter_value"] == -12.9
    assert sum(r["fold"] == "True" for r in rows) >= 1
    assert main(["plot", str(out), "--out", str(tmp_path / "fig")]) == 0
    assert (tmp_path / "fig" / "branch.png").stat().st_size > 10_000


def test_continue_command_rejects_bad_input(tmp_path, capsys):
    from rotor_fmu.cli import main

    base = ["--from", "1", "--to", "2", "--alpha-s", "2", "--b1", "-15", "--v", "700"]
    base += ["--out", str(tmp_path / "x.csv"), "--no-progress"]
    assert main(["continue", "--along", "theta1", *base]) == 2
    assert "parameter 'theta1': allowed" in capsys.readouterr().err
    assert main(["continue", "--along", "v", "--theta0", "1", *base]) == 2
    assert "--v: the continued input is set by --from/--to" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


def test_envelope_agrees_with_a_dense_tsm_grid():
    """Every collective of a 0.01 deg grid across the headline window: the TSM from the seed's
    start is steady exactly where the envelope's window is (edges to its 0.02 deg resolution)."""
    env = line_envelope(2.0, -15.0, 700.0, -12.0, -14.0, cfg=V1)
    grid = [round(-13.0 + 0.01 * k, 2) for k in range(31)]  # -13.0 .. -12.7
    res = run_batch([CaseInputs(theta0_deg=t, **LINE) for t in grid], V1, parallel=True)
    steady = {t for t, r in zip(grid, res) if r.status == "steady"}
    assert len(steady) >= 5
    for t in grid:
        inside = any(w.theta0_lo_deg - 1e-9 <= t <= w.theta0_hi_deg + 1e-9 for w in env.windows)
        near_edge = any(
            min(abs(t - w.theta0_lo_deg), abs(t - w.theta0_hi_deg)) <= env.resolution_deg for w in env.windows
        )
        if not near_edge:
            assert (t in steady) == inside, t


def test_reduced_inertia_seeds_find_a_window_the_seeds_120_s_do_not_reach():
    """alpha_s 2, B1 -3, V 100 ft/s (table v2): every plain TSM seed times out at the seed's 120 s
    (the rotor is still slowing down), so no branch is traced. The reduced-inertia transient
    (rotor_fmu.study.Method(0.1), every steady verdict confirmed with the true I_P and the seed's
    criteria) settles them, and the envelope finds the window. Independent check: the seed's own
    TSM, given 600 s instead of 120 s, settles steady inside it, at a rotor speed of the window."""
    from rotor_fmu.rotor import load_config
    from rotor_fmu.study.method import Method

    plain = line_envelope(2.0, -3.0, 100.0, 1.0, -3.0)
    assert {s for _, s in plain.seeds} == {"timeout"} and not plain.windows
    env = line_envelope(2.0, -3.0, 100.0, 1.0, -3.0, seed_method=Method(0.1))
    assert len(env.windows) == 1
    w = env.windows[0]
    assert (w.lo_reason, w.hi_reason) == ("flap_limit", "flap_limit")
    assert -1.4 < w.theta0_lo_deg < -1.1 and 0.7 < w.theta0_hi_deg < 0.9
    longer = load_config().replace(criteria={"t_max_s": 600.0})
    r = run_batch([CaseInputs(theta0_deg=-0.25, b1_deg=-3.0, alpha_s_deg=2.0, v_fts=100.0)], longer)[0]
    assert r.status == "steady" and r.t_verdict_s > 120.0
    assert w.omega_rpm_range[0] < r.omega_rpm < w.omega_rpm_range[1]
