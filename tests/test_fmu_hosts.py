"""The AutorotatingRotor FMU in hosts other than a single fmpy instance:

* the fmpy batch-run pattern on Dask (rotor_fmu.fmu.batch) gives the verdicts of ``rotor-fmu sweep``;
* OSP's libcosim (libcosimpy, a C++ co-simulation engine) imports and runs the FMU and gets the
  engine's numbers.

The test rotor is the one of tests/test_fmu.py (linear section, polar inertia 300 slug.ft2, 1 s
steady window, t_max 20 s): three collectives at alpha_s = 10 deg, V = 200 ft/s end in flap
divergence (6 deg, about 9 s), steady autorotation (2 deg, about 14 s) and rotor stall (-6 deg,
about 17 s).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from rotor_fmu.fmu.batch import run_fmu_cases  # noqa: E402
from rotor_fmu.rotor import load_config  # noqa: E402
from rotor_fmu.simulation import CaseInputs, Simulation  # noqa: E402

REPO = Path(__file__).resolve().parent.parent

# Regression values, not physics: the reduced rotor's verdicts at alpha_s = 10 deg, B1 = 0,
# V = 200 ft/s, chosen so that the three cases drive three different verdict paths through the FMU
# batch and the sweep (the test's point is that those two agree). Regenerate with
#   rotor-fmu sweep --alpha-s 10 --b1 0 --theta0 6,2,-6 --v 200 --rotor ROTOR --out r.csv
# where ROTOR is tests/conftest.py's reduced_rotor_text() written to a file.
REGRESSION_VERDICTS = {6.0: "flap_divergence", 2.0: "steady", -6.0: "rotor_stall"}


@pytest.fixture(scope="module")
def rotor_file(reduced_rotor_file):
    return reduced_rotor_file


@pytest.fixture(scope="module")
def fmu_path(reduced_fmu):
    return reduced_fmu[0]


def test_fmpy_dask_batch_gives_the_sweep_verdicts(fmu_path, rotor_file, tmp_path):
    from rotor_fmu.sweep import read_rows

    out = tmp_path / "sweep.csv"
    exe = Path(sys.executable).parent / "rotor-fmu"
    res = subprocess.run(
        [
            str(exe),
            "sweep",
            "--alpha-s",
            "10",
            "--b1",
            "0",
            "--theta0",
            "6,2,-6",
            "--v",
            "200",
            "--rotor",
            str(rotor_file),
            "--out",
            str(out),
            "--workers",
            "0",
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert res.returncode == 0, res.stderr
    sweep = {row["input_theta0_deg"]: row for row in read_rows(out)}
    assert {k: r["status"] for k, r in sweep.items()} == REGRESSION_VERDICTS, "see REGRESSION_VERDICTS"

    cases = [CaseInputs(theta0, 0.0, 10.0, 200.0) for theta0 in (6.0, 2.0, -6.0)]
    step = 0.05
    rows = run_fmu_cases(fmu_path, cases, step_size_s=step, n_chunks=2, scheduler="processes")
    assert [r["input_theta0_deg"] for r in rows] == [6.0, 2.0, -6.0]
    for r in rows:
        s = sweep[r["input_theta0_deg"]]
        assert r["status"] == s["status"], (r, s)
        # the verdict shows at the first communication point after it
        assert r["t_verdict_s"] - step < s["t_verdict_s"] <= r["t_verdict_s"] + 1e-9
        # revolution values of the frozen case: the same numbers (the sweep's batched engine runs
        # the same per-case code)
        for fmu_key, sweep_key in (
            ("thrust_avg", "thrust_lbf"),
            ("lift", "lift_lbf"),
            ("drag", "drag_lbf"),
            ("beta_max", "beta_max_deg"),
            ("beta_min", "beta_min_deg"),
            ("a1", "a1_deg"),
        ):
            assert r[fmu_key] == pytest.approx(s[sweep_key], rel=1e-9, abs=1e-9), (fmu_key, r, s)
    steady = next(r for r in rows if r["status"] == "steady")
    assert steady["rpm"] == pytest.approx(sweep[2.0]["omega_rpm"], abs=1e-9)


def test_libcosim_imports_and_runs_the_fmu(fmu_path, rotor_file):
    """OSP libcosim (C++) loads the FMU through its own FMI import, sets an input and steps it
    with 10 ms: the outputs are the engine's after the same steps."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except ImportError:
        pytest.fail("libcosimpy is not installed: it is in the test dependencies (pip install -e '.[test]')")

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_step_size(step_size=10_000_000)  # 10 ms, in ns
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name="rotor"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.real_initial_value(index, refs["theta0"], 1.5)
    assert execution.real_initial_value(index, refs["V"], 230.0)
    assert execution.simulate_until(target_time=1_000_000_000)  # 1 s
    names = ["rpm", "thrust", "thrust_avg", "lift", "hub_My", "beta_1", "theta0", "V"]
    got = dict(zip(names, observer.last_real_values(index, [refs[n] for n in names]), strict=True))
    assert got["theta0"] == 1.5 and got["V"] == 230.0

    sim = Simulation([CaseInputs(1.5, 0.0, 10.0, 230.0)], load_config(rotor_file), continuous=True)
    sim.advance(1.0)
    inst = sim.instantaneous(0)
    for name, key in (
        ("rpm", "rpm"),
        ("thrust", "thrust_lbf"),
        ("thrust_avg", "thrust_avg_lbf"),
        ("lift", "lift_lbf"),
        ("hub_My", "hub_my_lbft"),
    ):
        assert got[name] == pytest.approx(inst[key], rel=1e-12), name
    assert got["beta_1"] == pytest.approx(inst["beta_deg"][0], rel=1e-12)
