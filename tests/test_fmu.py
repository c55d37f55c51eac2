"""The AutorotatingRotor FMU: model description, FMI behaviour, bad input, the packed code.

Most tests run a test rotor: the seed's Table 1 rotor with the linear section (cl = 5.73 alpha,
cd = 0.012), a polar inertia of 300 slug.ft2 instead of 2070 and a 1 s steady window: the polar
inertia only sets how fast the rotor speed settles (seed sec. 3.0), so a case reaches its
verdict in under 20 s of simulated time instead of 80-120 s. The FMU is driven through fmpy
(FMU2Slave, simulate_fmu), i.e. through pythonfmu's binary, as any host would.

"Equal" below means bit for bit: the FMU runs the very engine code the reference runs (the
test process has imported that same rotor_fmu, so the FMU uses it, see rotor_fmu/fmu/entry.py),
with the same inputs, so any difference is a bug in the FMU layer.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from conftest import reduced_config  # noqa: E402
from fmpy import read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2Discard  # noqa: E402

from rotor_fmu import tsm  # noqa: E402
from rotor_fmu.fmu import slave as fmu_module  # noqa: E402
from rotor_fmu.fmu.batch import capturing_callbacks  # noqa: E402
from rotor_fmu.rotor import load_config  # noqa: E402
from rotor_fmu.simulation import CaseInputs, Simulation  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
DT = 1e-3
needs_table = pytest.mark.skipif(
    not (REPO / "tables" / "naca0012.c81").is_file(), reason="tables/naca0012.c81 not generated"
)

# The FMU's Real outputs and the engine's Simulation.instantaneous() key each one must equal,
# written out here independently of the FMU's own table.
EXPECTED_OUTPUT_KEYS = {
    "Omega": "omega_rad_s",
    "rpm": "rpm",
    "azimuth": "azimuth_deg",
    "thrust": "thrust_lbf",
    "thrust_avg": "thrust_avg_lbf",
    "lift": "lift_lbf",
    "drag": "drag_lbf",
    "lift_to_drag": "lift_to_drag",
    "torque": "torque_lbft",
    "torque_avg": "torque_avg_lbft",
    "power": "power_hp",
    "mu": "mu",
    "lambda": "lambda",
    "CT": "ct",
    "beta_max": "beta_max_deg",
    "beta_min": "beta_min_deg",
    "a0": "a0_deg",
    "a1": "a1_deg",
    "b1": "b1_deg",
    "hub_Fx": "hub_fx_lbf",
    "hub_Fy": "hub_fy_lbf",
    "hub_Fz": "hub_fz_lbf",
    "hub_Mx": "hub_mx_lbft",
    "hub_My": "hub_my_lbft",
    "hub_Mz": "hub_mz_lbft",
}


def rotor_for_tests():
    """The reduced rotor (tests/conftest.py), which the FMU ``built`` is built for."""
    return reduced_config()


@pytest.fixture(scope="module")
def built(reduced_fmu):
    """The test rotor's FMU, built and extracted once per session (tests/conftest.py)."""
    return reduced_fmu


class Instance:
    """One FMU instance through fmpy, with its log messages captured."""

    def __init__(self, built, name="rotor", params=None, inputs=None, start_time=0.0):
        path, self.md, unzipdir = built
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.messages = []
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        try:
            self.fmu.instantiate(callbacks=capturing_callbacks(self.messages), loggingOn=True)
        except Exception as exc:
            raise AssertionError(f"instantiation failed: {self.messages}") from exc
        self.initialize(params, inputs, start_time)

    def initialize(self, params=None, inputs=None, start_time=0.0):
        self.fmu.setupExperiment(startTime=start_time)
        self.set(**(params or {}))
        self.fmu.enterInitializationMode()
        self.set(**(inputs or {}))
        self.fmu.exitInitializationMode()

    def set(self, **values):
        for name, value in values.items():
            v = self.vars[name]
            setter, convert = {
                "Real": (self.fmu.setReal, float),
                "Integer": (self.fmu.setInteger, int),
                "Boolean": (self.fmu.setBoolean, bool),
                "String": (self.fmu.setString, str),
            }[v.type]
            setter([v.valueReference], [convert(value)])

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def outputs(self) -> dict:
        outs = [v for v in self.md.modelVariables if v.causality == "output"]
        real = [v for v in outs if v.type == "Real"]
        d = dict(zip([v.name for v in real], self.fmu.getReal([v.valueReference for v in real]), strict=True))
        for name in ("steady", "diverged"):
            d[name] = bool(self.fmu.getBoolean([self.vars[name].valueReference])[0])
        for name in ("verdict", "mach_clamped"):
            d[name] = int(self.fmu.getInteger([self.vars[name].valueReference])[0])
        return d

    def free(self):
        self.fmu.terminate()
        self.fmu.fmi2FreeInstance(self.fmu.component)  # keep the library loaded for the other tests


def native(cfg, case, continuous=True):
    sim = Simulation([case], cfg, continuous=continuous)
    return sim


def assert_outputs_equal(fmu_out: dict, inst: dict, where: str):
    """Every Real output equals the engine's value where that is finite (the FMU holds the last finite
    value otherwise, checked separately)."""
    for name, key in EXPECTED_OUTPUT_KEYS.items():
        ref = inst[key]
        if math.isfinite(ref):
            assert fmu_out[name] == ref, f"{where}: {name} = {fmu_out[name]!r}, engine {key} = {ref!r}"
    assert fmu_out["beta_1"] == inst["beta_deg"][0], where


# ---------------------------------------------------------------- the model description


def test_fmpy_validate_reports_nothing(built):
    path = built[0]
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(path)) == []
    exe = Path(sys.executable).parent / "fmpy"
    res = subprocess.run([str(exe), "validate", str(path)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "No problems found" in res.stdout


def test_units_are_the_us_customary_units_in_si(built):
    """Each unit's factor against the definitions: 1 ft = 0.3048 m, 1 lbf = 0.45359237 kg x 9.80665
    m/s^2, 1 slug = 1 lbf s^2/ft, 1 hp = 550 ft lbf/s."""
    md = built[1]
    ft, lbf = 0.3048, 0.45359237 * 9.80665
    slug = lbf / ft
    expected = {
        "ft": ({"m": 1}, ft),
        "ft/s": ({"m": 1, "s": -1}, ft),
        "lbf": ({"kg": 1, "m": 1, "s": -2}, lbf),
        "lbf.ft": ({"kg": 1, "m": 2, "s": -2}, lbf * ft),
        "hp": ({"kg": 1, "m": 2, "s": -3}, 550 * ft * lbf),
        "slug/ft3": ({"kg": 1, "m": -3}, slug / ft**3),
        "slug.ft2": ({"kg": 1, "m": 2}, slug * ft**2),
        "deg": ({"rad": 1}, math.pi / 180),
        "rpm": ({"rad": 1, "s": -1}, 2 * math.pi / 60),
        "rad/s": ({"rad": 1, "s": -1}, 1.0),
        "s": ({"s": 1}, 1.0),
        "1": ({}, 1.0),
        "1/rad": ({"rad": -1}, 1.0),
    }
    units = {u.name: u for u in md.unitDefinitions}
    assert set(units) == set(expected)
    for name, (exps, factor) in expected.items():
        bu = units[name].baseUnit
        got = {k: getattr(bu, k) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad") if getattr(bu, k)}
        assert got == exps, name
        # slug and slug.ft2 follow from units.py's SLUG_KG (9 significant digits)
        assert bu.factor == pytest.approx(factor, rel=1e-9), name
    types = {t.name: t for t in md.typeDefinitions}
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real":
            assert v.unit in units, f"{v.name} has no declared unit"
            assert v.declaredType is not None and types[v.declaredType.name].unit == v.unit, v.name


def test_causality_variability_initial_and_default_experiment(built):
    md = built[1]
    by_name = {v.name: v for v in md.modelVariables}
    required_inputs = {
        "theta0": "deg",
        "B1": "deg",
        "A1": "deg",
        "alpha_s": "deg",
        "V": "ft/s",
        "rho": "slug/ft3",
        "speed_of_sound": "ft/s",
    }
    raw = {
        sv.get("name"): sv
        for sv in ET.fromstring(zipfile.ZipFile(built[0]).read("modelDescription.xml")).find("ModelVariables")
    }
    for name, unit in required_inputs.items():
        v = by_name[name]
        assert (v.causality, v.variability, v.unit) == ("input", "continuous", unit)
        assert raw[name].get("initial") is None and v.start is not None  # FMI 2.0: inputs have no initial
    required_outputs = {
        "Omega": "rad/s",
        "rpm": "rpm",
        "azimuth": "deg",
        "thrust": "lbf",
        "thrust_avg": "lbf",
        "lift": "lbf",
        "drag": "lbf",
        "lift_to_drag": "1",
        "torque": "lbf.ft",
        "power": "hp",
        "mu": "1",
        "lambda": "1",
        "CT": "1",
        "beta_1": "deg",
        "beta_max": "deg",
        "beta_min": "deg",
        "a0": "deg",
        "a1": "deg",
        "b1": "deg",
        "hub_Fx": "lbf",
        "hub_Fy": "lbf",
        "hub_Fz": "lbf",
        "hub_Mx": "lbf.ft",
        "hub_My": "lbf.ft",
        "hub_Mz": "lbf.ft",
    }
    for name, unit in required_outputs.items():
        v = by_name[name]
        assert (v.causality, v.variability, v.initial, v.unit, v.start) == (
            "output",
            "continuous",
            "calculated",
            unit,
            None,
        ), name
    for name in ("steady", "diverged"):
        v = by_name[name]
        assert (v.type, v.causality, v.variability) == ("Boolean", "output", "discrete")
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    for v in params:
        assert (v.variability, v.initial) == ("fixed", "exact") and v.start is not None, v.name
    cfg = rotor_for_tests()
    assert float(by_name["rotor.radius_ft"].start) == cfg.rotor.radius_ft
    assert float(by_name["rotor.polar_inertia_slugft2"].start) == 300.0
    assert float(by_name["criteria.initial_rpm"].start) == 470.0
    assert float(by_name["criteria.dt_s"].start) == DT
    assert by_name["inflow.model"].start == "pitt-peters"
    assert by_name["airfoil.table"].start in ("", None)  # the test rotor: the linear section
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    de = md.defaultExperiment
    assert de.startTime == "0.0" and float(de.stopTime) > 0 and float(de.stepSize) > 0
    outputs = [i for i, v in enumerate(md.modelVariables, 1) if v.causality == "output"]
    assert [u.variable.name for u in md.initialUnknowns] == [md.modelVariables[i - 1].name for i in outputs]


def test_docs_table_is_the_fmus_variables():
    doc = (REPO / "docs" / "fmu.md").read_text()
    assert fmu_module.variables_markdown() in doc, "docs/fmu.md: regenerate the table (variables_markdown())"


# ---------------------------------------------------------------- outputs equal the engine's


def test_simulate_fmu_collective_ramp_equals_native_engine(built):
    """fmpy.simulate_fmu with an input signal (theta0 ramp 0 -> 2 deg, then V ramp) against the engine
    driven with the inputs the FMU actually received at each communication point."""
    signal = np.array(
        [(0.0, 0.0, 200.0), (0.6, 2.0, 200.0), (1.2, 2.0, 230.0)],
        dtype=[("time", float), ("theta0", float), ("V", float)],
    )
    outs = list(EXPECTED_OUTPUT_KEYS) + ["beta_1", "theta0", "V", "alpha_s", "steady", "diverged"]
    res = fmpy.simulate_fmu(str(built[0]), stop_time=1.2, output_interval=0.01, input=signal, output=outs)
    assert len(res) == 121
    # fmpy sets the inputs at the start of each step and records them with the outputs at its end:
    # row k holds the inputs interpolated at t_(k-1), which drove the step to t_k
    assert res["theta0"][31] == pytest.approx(1.0) and res["V"][-1] == pytest.approx(229.5)
    cfg = rotor_for_tests()
    sim = native(cfg, CaseInputs(0.0, 0.0, 10.0, 200.0))
    for k in range(1, len(res)):
        row = res[k]
        sim.set_case(
            0,
            CaseInputs(
                theta0_deg=float(row["theta0"]),
                b1_deg=0.0,
                alpha_s_deg=float(row["alpha_s"]),
                v_fts=float(row["V"]),
                density_slugft3=cfg.air.density_slugft3,
                speed_of_sound_fts=cfg.air.speed_of_sound_fts,
            ),
        )
        sim.advance(float(res["time"][k]))
        inst = sim.instantaneous(0)
        assert_outputs_equal(
            {n: float(res[n][k]) for n in outs if n not in ("steady", "diverged")},
            inst,
            f"t = {res['time'][k]:.2f}",
        )
    # physical consistency of the outputs, independent of the comparison: rpm and Omega are the same
    # speed; the hub force down the shaft is minus the thrust tilted by the coning (a few degrees)
    assert np.allclose(res["rpm"], res["Omega"] * 60 / (2 * math.pi), rtol=1e-12)
    late = res[res["time"] > 0.3]
    assert np.all(np.abs(late["hub_Fz"] + late["thrust"]) < 0.01 * late["thrust"])
    assert np.allclose(late["power"], late["drag"] * late["V"] / 550.0, rtol=1e-12)
    assert np.all(np.isfinite(res["thrust_avg"])) and res["thrust_avg"][0] == 0.0  # no revolution yet


def test_communication_steps_not_a_multiple_of_dt(built):
    """Any communication grid gives the fixed-dt engine's trajectory, sampled at the engine time
    nearest each communication point; the time error never accumulates."""
    case = CaseInputs(1.0, 0.0, 10.0, 200.0)
    cfg = rotor_for_tests()
    steps = {
        "0.01": [0.01] * 50,
        "0.0025": [0.0025] * 200,
        "0.0004": [0.0004] * 1250,
        "irregular": [0.0037, 0.0011, 0.05, 0.0003, 0.00049, 0.02] * 6,
    }
    steps["irregular"].append(0.5 - sum(steps["irregular"]))
    finals = {}
    for label, hs in steps.items():
        inst = Instance(built, name=f"grid{label}", inputs={"theta0": 1.0})
        sim = native(cfg, case)
        t = 0.0
        for h in hs:
            inst.step(t, h)
            t += h
            sim.advance(t)
            assert_outputs_equal(inst.outputs(), sim.instantaneous(0), f"grid {label}, t = {t:.4f}")
        # the engine made round(t / dt) steps: its clock is within dt/2 of the host's
        assert abs(sim.instantaneous(0)["t_s"] - t) <= 0.5 * DT + 1e-12
        finals[label] = inst.outputs()
        inst.free()
    first = finals["0.01"]
    for label, out in finals.items():
        # the means over the last step (the *_step outputs) depend on the step, the state does not
        out, ref = ({k: v for k, v in d.items() if not k.endswith("_step")} for d in (out, first))
        assert out == ref, f"grid {label} ends elsewhere than the 0.01 s grid at t = 0.5 s"


def test_inputs_act_from_the_next_step(built):
    a = Instance(built, name="a")
    b = Instance(built, name="b")
    t = 0.0
    for _ in range(20):
        a.step(t, 0.01)
        b.step(t, 0.01)
        t += 0.01
    before = a.outputs()
    a.set(theta0=3.0)
    assert a.outputs() == before == b.outputs()  # setting an input changes no output by itself
    a.step(t, 0.01)
    b.step(t, 0.01)
    assert a.outputs()["thrust"] != b.outputs()["thrust"]
    sim = native(rotor_for_tests(), CaseInputs(0.0, 0.0, 10.0, 200.0))
    sim.advance(0.2)
    sim.set_case(0, CaseInputs(3.0, 0.0, 10.0, 200.0, density_slugft3=0.00232, speed_of_sound_fts=1116.4))
    sim.advance(0.21)
    assert_outputs_equal(a.outputs(), sim.instantaneous(0), "after the theta0 change")
    a.free()
    b.free()


def test_two_instances_in_one_process_are_independent(built):
    cases = {"one": CaseInputs(2.0, 0.0, 10.0, 200.0), "two": CaseInputs(-1.0, -3.0, 5.0, 300.0)}
    insts = {
        k: Instance(
            built,
            name=k,
            inputs={"theta0": c.theta0_deg, "B1": c.b1_deg, "alpha_s": c.alpha_s_deg, "V": c.v_fts},
        )
        for k, c in cases.items()
    }
    sims = {k: native(rotor_for_tests(), c) for k, c in cases.items()}
    t = 0.0
    for _ in range(60):  # interleaved
        for k in cases:
            insts[k].step(t, 0.01)
        t += 0.01
        for k in cases:
            sims[k].advance(t)
            assert_outputs_equal(insts[k].outputs(), sims[k].instantaneous(0), f"instance {k}, t = {t:.2f}")
    assert insts["one"].outputs()["rpm"] != insts["two"].outputs()["rpm"]
    for inst in insts.values():
        inst.free()


def test_reset_returns_to_the_initial_state(built):
    inst = Instance(built, inputs={"theta0": 2.0})
    initial = inst.outputs()
    assert initial["rpm"] == pytest.approx(470.0, rel=1e-15) and initial["thrust"] == 0.0
    first = []
    for k in range(30):
        inst.step(k * 0.01, 0.01)
        first.append(inst.outputs())
    inst.fmu.reset()
    inst.initialize(inputs={"theta0": 2.0})
    assert inst.outputs() == initial
    second = []
    for k in range(30):
        inst.step(k * 0.01, 0.01)
        second.append(inst.outputs())
    assert first == second
    inst.free()


def test_fmu_state_restores_the_same_trajectory(built):
    """State saved at 13 s, before the steady verdict (about 14 s: the window's ring buffer and the
    revolution accumulators are in use), restored into the same and into a fresh instance, and
    through serialisation: the next 2 s are identical, the steady flag included."""
    inputs = {"theta0": 2.0}
    inst = Instance(built, inputs=inputs)
    t, h = 0.0, 0.02
    while t < 13.0 - 1e-9:
        inst.step(t, h)
        t += h
    state = inst.fmu.getFMUstate()
    serialized = inst.fmu.serializeFMUstate(state)
    t_saved = t
    reference = []
    for _ in range(100):
        inst.step(t, h)
        t += h
        reference.append(inst.outputs())
    assert not reference[0]["steady"] and reference[-1]["steady"], "the window should close in between"

    def replay(target, st):
        target.fmu.setFMUstate(st)
        tt, got = t_saved, []
        for _ in range(100):
            target.step(tt, h)
            tt += h
            got.append(target.outputs())
        return got

    assert replay(inst, state) == reference
    fresh = Instance(built, name="fresh", params={"criteria.dt_s": 0.002})  # other parameters: rebuilt
    assert replay(fresh, state) == reference
    restored = inst.fmu.deSerializeFMUstate(serialized)
    assert replay(fresh, restored) == reference
    inst.fmu.freeFMUstate(state)
    inst.fmu.freeFMUstate(restored)
    inst.free()
    fresh.free()


# ---------------------------------------------------------------- verdicts, bad input


@pytest.mark.parametrize(
    "inputs, params, verdict",
    [
        ({"theta0": -10.0, "alpha_s": 2.0, "V": 500.0}, {}, "overspeed"),
        (
            {"theta0": 2.0},
            {"criteria.flap_limit_deg": 2.0, "criteria.flap_hard_limit_deg": 2.0},
            "flap_divergence",
        ),
    ],
)
def test_a_diverged_rotor_freezes_with_finite_outputs(built, inputs, params, verdict):
    inst = Instance(built, inputs=inputs, params=params)
    t = 0.0
    for _ in range(150):
        inst.step(t, 0.01)
        t += 0.01
    out = inst.outputs()
    assert out["diverged"] and out["verdict"] == fmu_module.VERDICT_CODES[verdict]
    assert all(math.isfinite(v) for v in out.values())
    inst.step(t, 0.01)  # frozen: a further step is accepted and changes nothing
    assert inst.outputs() == out
    assert any(verdict.replace("_", " ") in m and "frozen" in m for _, _, m in inst.messages)
    ref = Simulation(
        [CaseInputs(inputs.get("theta0", 0.0), 0.0, inputs.get("alpha_s", 10.0), inputs.get("V", 200.0))],
        rotor_for_tests().replace(criteria={k.split(".")[1]: v for k, v in params.items()}),
        continuous=True,
    )
    ref.advance(t)
    assert ref.status == [verdict]
    inst.free()


@pytest.mark.parametrize(
    "name, value, expected",
    [
        ("V", -1.0, "input V = -1 ft/s: allowed V >= 0 ft/s"),
        ("V", float("nan"), "input V = nan ft/s: expected a finite number"),
        ("theta0", float("inf"), "input theta0 = inf deg: expected a finite number"),
        ("rho", 0.0, "input rho = 0 slug/ft3: allowed rho > 0 slug/ft3"),
        ("speed_of_sound", -5.0, "input speed_of_sound = -5 ft/s: allowed speed_of_sound > 0 ft/s"),
        ("alpha_s", 120.0, "input alpha_s = 120 deg: allowed -90 .. 90 deg"),
    ],
)
def test_bad_input_discards_the_step_with_a_message(built, name, value, expected):
    inst = Instance(built)
    clean = Instance(built, name="clean")
    for k in range(5):
        inst.step(k * 0.01, 0.01)
        clean.step(k * 0.01, 0.01)
    before = inst.outputs()
    inst.set(**{name: value})
    with pytest.raises(FMICallException) as info:
        inst.step(0.05, 0.01)
    assert info.value.status == fmi2Discard
    assert any(expected in m and s == fmi2Discard for s, _, m in inst.messages), inst.messages
    assert inst.outputs() == before  # the engine did not move
    default = {v.name: v.start for v in inst.md.modelVariables if v.causality == "input"}
    inst.set(**{name: float(default[name])})  # repaired: the run goes on as if nothing happened
    inst.step(0.05, 0.01)
    clean.step(0.05, 0.01)
    assert inst.outputs() == clean.outputs()
    inst.free()
    clean.free()


@pytest.mark.parametrize(
    "params, expected",
    [
        ({"rotor.radius_ft": -1.0}, "rotor.radius_ft = -1.0: expected a number >= 0"),
        ({"inflow.model": "vortex"}, "inflow.model = 'vortex': allowed: pitt-peters"),
        ({"criteria.dt_s": float("nan")}, "parameter criteria.dt_s = nan: expected a finite number"),
        ({"airfoil.table": "no/such%s.c81"}, "airfoil.table = 'no/such%s.c81': file not found"),
    ],
)
def test_bad_parameter_discards_every_step_with_a_message(built, params, expected):
    inst = Instance(built, params=params)  # initialisation itself succeeds: no fatal status
    for _ in range(2):
        with pytest.raises(FMICallException) as info:
            inst.step(0.0, 0.01)
        assert info.value.status == fmi2Discard
    assert any(expected in m for _, _, m in inst.messages), inst.messages
    assert all(math.isfinite(v) for v in inst.outputs().values())
    inst.free()


def _tiny_table(path: Path, mach_max: float):
    """A symmetric thin-airfoil C81 table (cl = 2 pi sin(a) cos(a), cd = 0.01 + sin^2 a) up to mach_max."""
    from rotor_fmu.c81 import C81Airfoil, C81Block, write_c81

    alpha = np.arange(-180.0, 181.0, 10.0)
    mach = np.array([0.0, mach_max])
    a = np.deg2rad(alpha)[:, None] * np.ones((1, 2))
    write_c81(
        path,
        C81Airfoil(
            "TEST",
            C81Block(alpha, mach, np.round(np.pi * np.sin(2 * a), 3)),
            C81Block(alpha, mach, np.round(0.01 + np.sin(a) ** 2, 4)),
            C81Block(alpha, mach, np.zeros_like(a)),
        ),
    )
    return path


def test_mach_beyond_the_table_discards_unless_clamped(built, tmp_path):
    """A table that stops at Mach 0.3: at 470 rpm the tip alone is at Mach 0.71."""
    table = _tiny_table(tmp_path / "low_mach.c81", 0.3)
    inst = Instance(built, params={"airfoil.table": str(table)})
    with pytest.raises(FMICallException) as info:
        inst.step(0.0, 0.01)
    assert info.value.status == fmi2Discard
    msg = next(m for s, _, m in inst.messages if s == fmi2Discard)
    assert "Mach number beyond the airfoil table (its last Mach is 0.3" in msg and "clamp_mach" in msg
    assert inst.outputs()["rpm"] == pytest.approx(470.0, rel=1e-15) and inst.outputs()["mach_clamped"] == 0
    # set after initialization, clamp_mach acts only after a reset, as every parameter
    inst.set(clamp_mach=True)
    assert any("clamp_mach = True set after initialization" in m for _, _, m in inst.messages)
    with pytest.raises(FMICallException):
        inst.step(0.0, 0.01)
    clamped = Instance(built, name="clamped", params={"airfoil.table": str(table), "clamp_mach": True})
    clamped.step(0.0, 0.01)
    out = clamped.outputs()
    assert out["mach_clamped"] > 0 and out["rpm"] != pytest.approx(470.0, rel=1e-12)
    inst.free()
    clamped.free()


def _fmu_state(inst) -> dict:
    """The instance's whole FMU state, through fmi2SerializeFMUstate."""
    from rotor_fmu.fmu.entry import state_from_bytes

    state = inst.fmu.getFMUstate()
    data = bytes(inst.fmu.serializeFMUstate(state))
    inst.fmu.freeFMUstate(state)
    return state_from_bytes(data)


def test_a_mach_discard_within_a_step_leaves_the_state_where_the_step_began(built, tmp_path):
    """A table that stops at Mach 0.9; theta0 = 2 deg spins the rotor up until the advancing tip
    passes it at about 1 s. The communication step from 0.8 s to 1.3 s reaches that after
    revolutions have closed (ring buffer and revolution averages written): it is discarded and the
    whole FMU state is bit for bit the one of 0.8 s; with speed_of_sound raised the run goes on
    exactly as that of an instance that never tried the step."""
    table = _tiny_table(tmp_path / "mach09.c81", 0.9)
    params, inputs = {"airfoil.table": str(table)}, {"theta0": 2.0}
    cfg = rotor_for_tests().replace(airfoil={"table": str(table)})
    sim = native(cfg, CaseInputs(2.0, 0.0, 10.0, 200.0))  # where the engine first clamps
    sim.advance(0.8)
    revolutions = sim.state[0, tsm.S_RING_N]
    while sim.state[0, tsm.S_N_CLAMPED] == 0:
        sim.advance(sim.state[0, tsm.S_T] + DT)
    assert 0.9 < sim.state[0, tsm.S_T] < 1.3 and sim.state[0, tsm.S_RING_N] >= revolutions + 1

    inst = Instance(built, params=params, inputs=inputs)
    ref = Instance(built, name="ref", params=params, inputs=inputs)
    for k in range(80):
        inst.step(k * 0.01, 0.01)
        ref.step(k * 0.01, 0.01)
    before, outputs = _fmu_state(inst), inst.outputs()
    with pytest.raises(FMICallException) as info:
        inst.step(0.8, 0.5)
    assert info.value.status == fmi2Discard
    assert any("Mach number beyond the airfoil table" in m for s, _, m in inst.messages if s == fmi2Discard)
    after = _fmu_state(inst)
    for key in ("state", "beta", "beta_dot", "ring", "inputs"):
        assert after["sim"][key].tobytes() == before["sim"][key].tobytes(), key
    assert {k: v for k, v in after.items() if k != "sim"} == {k: v for k, v in before.items() if k != "sim"}
    assert inst.outputs() == outputs and outputs["mach_clamped"] == 0
    for fmu in (inst, ref):
        fmu.set(speed_of_sound=1400.0)
        fmu.step(0.8, 0.5)
    assert inst.outputs() == ref.outputs() and inst.outputs()["mach_clamped"] == 0
    inst.free()
    ref.free()


def test_the_getters_give_what_pythonfmus_give(built):
    """The slave's own get_real, get_integer and get_boolean (the outputs read straight from their
    lists) give, for every variable and mix of them, what pythonfmu's Fmi2Slave methods give (one
    getter per variable), and fail as they do (TypeError) on a value reference of another type."""
    from pythonfmu import Fmi2Slave

    slave = fmu_module.AutorotatingRotor(instance_name="py", resources=str(Path(built[2]) / "resources"))
    vr = {v.name: v.value_reference for v in slave.vars.values()}
    slave.setup_experiment(0.0)
    slave.enter_initialization_mode()
    slave.set_real([vr["theta0"], vr["criteria.steady_window_s"]], [1.5, 1.0])
    slave.exit_initialization_mode()
    for k in range(30):
        assert slave.do_step(k * 0.01, 0.01)
    by_type = {}
    for ref, var in slave.vars.items():
        by_type.setdefault(type(var).__name__, []).append(ref)
    for type_name, method in (
        ("Real", "get_real"),
        ("Integer", "get_integer"),
        ("Boolean", "get_boolean"),
        ("String", "get_string"),
    ):
        refs = by_type[type_name]
        for ask in (refs, refs[::-1], refs[-2:] + refs[:2], []):
            ours, base = getattr(slave, method)(ask), getattr(Fmi2Slave, method)(slave, ask)
            assert ours == base and [type(x) for x in ours] == [type(x) for x in base], (method, ask)
        for other, other_refs in by_type.items():
            if other != type_name:
                for ask in ([other_refs[-1]], refs + [other_refs[0]]):
                    with pytest.raises(TypeError, match=f"is not of type {type_name}"):
                        getattr(slave, method)(ask)
    assert slave.get_real([vr["theta0"], vr["rpm"], vr["criteria.steady_window_s"]])[::2] == [1.5, 1.0]
    # set_real as pythonfmu's: the values before one of another type are set, then TypeError
    with pytest.raises(TypeError, match="is not of type Real"):
        slave.set_real([vr["B1"], vr["steady"], vr["A1"]], [0.5, 1.0, 0.25])
    assert slave.get_real([vr["B1"], vr["A1"]]) == [0.5, 0.0]
    slave.set_real([vr["B1"], vr["criteria.flap_limit_deg"]], [0.0, 4.0])  # a parameter: a warning
    assert slave.get_real([vr["B1"], vr["criteria.flap_limit_deg"]]) == [0.0, 4.0]
    assert "takes effect after a reset" in slave.log_queue[-1].msg
    # inputs set again to the values they have pass again; a bool equal to one of them does not
    slave.set_real([vr["V"]], [1.0])
    assert slave.do_step(0.3, 0.01)
    slave.set_real([vr["V"]], [1.0])
    assert slave.do_step(0.31, 0.01)
    slave.set_real([vr["V"]], [True])
    assert not slave.do_step(0.32, 0.01)
    assert "input V = True ft/s: expected a finite number" in slave.log_queue[-1].msg


def test_stop_at_verdict_gives_the_engine_verdict(built):
    """stop_at_verdict = true is the seed's TSM run: the verdict, its time and the revolution values
    are those of rotor-fmu case (run_case), here steady and rotor stall."""
    from rotor_fmu.simulation import run_case

    for inputs, expected in (({"theta0": 2.0}, "steady"), ({"theta0": -6.0}, "rotor_stall")):
        case = CaseInputs(inputs["theta0"], 0.0, 10.0, 200.0)
        ref = run_case(case, rotor_for_tests())
        assert ref.status == expected
        inst = Instance(built, inputs=inputs, params={"stop_at_verdict": True})
        t = 0.0
        while t < 20.0 and inst.outputs()["verdict"] == 0:
            inst.step(t, 0.1)
            t += 0.1
        out = inst.outputs()
        assert out["verdict"] == fmu_module.VERDICT_CODES[expected]
        assert t - 0.1 < ref.t_verdict_s <= t + 1e-9
        assert out["thrust_avg"] == ref.thrust_lbf and out["lift"] == ref.lift_lbf
        assert out["beta_max"] == ref.beta_max_deg and out["a1"] == ref.a1_deg
        inst.free()


# ---------------------------------------------------------------- building, and the packed code


def test_build_fmu_cli(tmp_path):
    rotor = tmp_path / "rotor.toml"
    text = (REPO / "rotor_fmu" / "data" / "seed_rotor.toml").read_text()
    text = text.replace(
        'table = "tables/naca0012.c81"', "linear = { lift_slope_per_rad = 5.73, drag = 0.012 }"
    )
    rotor.write_text(text.replace("polar_inertia_slugft2 = 2070.0", "polar_inertia_slugft2 = 999.0"))
    exe = Path(sys.executable).parent / "rotor-fmu"
    res = subprocess.run(
        [str(exe), "build-fmu", "--out", str(tmp_path / "out"), "--rotor", str(rotor)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    path = tmp_path / "out" / "AutorotatingRotor.fmu"
    # both FMUs, side by side (the native one: tests/test_fmu_native.py)
    assert res.stdout.split() == [str(path), str(tmp_path / "out" / "AutorotatingRotorNative.fmu")]
    md = read_model_description(str(path))
    assert float({v.name: v.start for v in md.modelVariables}["rotor.polar_inertia_slugft2"]) == 999.0
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    assert {
        "resources/AutorotatingRotor.py",
        "resources/rotor_fmu_code/rotor_fmu/tsm.py",
        "resources/rotor_fmu_code/CODE_ID",
        "resources/rotor.json",
        "binaries/linux64/AutorotatingRotor.so",
    } <= names
    (tmp_path / "blocker").write_text("")
    bad = subprocess.run(
        [str(exe), "build-fmu", "--out", str(tmp_path / "blocker" / "x")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
    assert "--out" in bad.stderr and "cannot write there" in bad.stderr


def test_the_default_fmu_carries_its_airfoil_table(default_fmu):
    path = default_fmu[0]
    with zipfile.ZipFile(path) as z:
        assert z.read("resources/tables/naca0012.c81") == (REPO / "tables" / "naca0012.c81").read_bytes()
        base = json.loads(z.read("resources/rotor.json"))
    assert base["airfoil"] == {"table": "tables/naca0012.c81"}
    md = read_model_description(str(path))
    assert {v.name: v.start for v in md.modelVariables}["airfoil.table"] == "tables/naca0012.c81"


SELF_CONTAINED = textwrap.dedent("""
    # A host without the repository's rotor_fmu: the FMU must run its own code.
    import importlib.util, json, sys
    sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in getattr(f, "__module__", "")]
    sys.path[:] = [p for p in sys.path if p and p.rstrip("/") != {repo!r}]
    assert importlib.util.find_spec("rotor_fmu") is None, "rotor_fmu must not be importable here"
    import fmpy
    logged = []
    res = fmpy.simulate_fmu({fmu!r}, stop_time={stop}, output_interval=0.01, start_values={starts!r},
                            output={outputs!r}, debug_logging=True,
                            logger=lambda c, i, s, cat, m: logged.append((int(s), m.decode())))
    modules = sorted(sys.modules)
    print(json.dumps({{"last": {{n: float(res[n][-1]) for n in {outputs!r}}}, "logged": logged,
                      "rows": len(res),
                      "canonical": [m for m in modules if m == "rotor_fmu" or m.startswith("rotor_fmu.")],
                      "private": [m for m in modules if m.startswith("_rotor_fmu_")]}}))
""")


def _run_self_contained(fmu_path, tmp_path, starts, stop, outputs):
    script = tmp_path / "host.py"
    script.write_text(
        SELF_CONTAINED.format(repo=str(REPO), fmu=str(fmu_path), stop=stop, starts=starts, outputs=outputs)
    )
    env = dict(os.environ, ROTOR_FMU_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("PYTHONPATH", None)
    res = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path, env=env
    )
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_the_fmu_runs_its_own_code_without_rotor_fmu(built, tmp_path):
    """In a process that cannot import rotor_fmu, the FMU runs the code it carries (under a private
    name, from the cache folder, with the C kernel it packs) and gives the engine's numbers (1e-8:
    the packed library is built with the same flags, so in practice the same bits)."""
    outputs = ["rpm", "thrust", "beta_1", "hub_My", "lambda"]
    got = _run_self_contained(built[0], tmp_path, {"theta0": 1.5}, 0.3, outputs)
    assert [m for s, m in got["logged"] if s >= 2] == [] and got["rows"] == 31
    assert got["canonical"] == [] and len(got["private"]) > 3
    cid = zipfile.ZipFile(built[0]).read("resources/rotor_fmu_code/CODE_ID").decode().strip()
    copy = tmp_path / "cache" / "fmu-code" / cid[:32] / "rotor_fmu"
    assert (copy / "tsm.py").is_file() and (copy / "fmu" / "slave.py").is_file()
    sim = native(rotor_for_tests(), CaseInputs(1.5, 0.0, 10.0, 200.0))
    sim.advance(0.3)
    inst = sim.instantaneous(0)
    for name, key in (
        ("rpm", "rpm"),
        ("thrust", "thrust_lbf"),
        ("hub_My", "hub_my_lbft"),
        ("lambda", "lambda"),
    ):
        assert got["last"][name] == pytest.approx(inst[key], rel=1e-8), name
    assert got["last"]["beta_1"] == pytest.approx(inst["beta_deg"][0], rel=1e-8, abs=1e-10)


def test_the_fmu_runs_its_own_code_with_the_airfoil_table(default_fmu, tmp_path):
    """As above with the seed rotor's NACA 0012 table: the packed table reader must use the packed
    package (relative imports), never a rotor_fmu of the host."""
    path = default_fmu[0]
    got = _run_self_contained(path, tmp_path, {"rotor.polar_inertia_slugft2": 300.0}, 0.05, ["rpm", "thrust"])
    assert [m for s, m in got["logged"] if s >= 2] == [] and got["rows"] == 6
    assert got["canonical"] == []
    cfg = load_config().replace(rotor={"polar_inertia_slugft2": 300.0})
    sim = native(cfg, CaseInputs(0.0, 0.0, 10.0, 200.0))
    sim.advance(0.05)
    assert got["last"]["rpm"] == pytest.approx(sim.instantaneous(0)["rpm"], rel=1e-8)


def test_a_host_exits_cleanly_after_the_fmu_compiled_its_engine(built, tmp_path, request):
    """A fresh host runs the FMU's private copy of the engine (from the copy cached in pytest's cache
    folder) and fmpy.simulate_fmu unloads the FMU library at the end: the process must exit with
    status 0. With the numba-compiled engine most such processes aborted in their teardown
    ("corrupted double-linked list") unless the first call was made on a thread of its own; the C
    kernel needs no such thread, and the host runs six times here, so that a regression shows."""
    cache = request.config.cache.mkdir("rotor-fmu-code")
    script = tmp_path / "host.py"
    script.write_text(
        textwrap.dedent(f"""
        import sys
        sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in getattr(f, "__module__", "")]
        import fmpy
        res = fmpy.simulate_fmu({str(built[0])!r}, stop_time=0.05, output_interval=0.01, output=["rpm"])
        assert "rotor_fmu" not in sys.modules and len(res) == 6
        print("done", float(res["rpm"][-1]))
    """)
    )
    env = dict(os.environ, ROTOR_FMU_CACHE_DIR=str(cache))
    for _ in range(6):
        res = subprocess.run(
            [sys.executable, str(script)], capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env
        )
        assert res.returncode == 0, f"exit status {res.returncode}: {res.stderr[-2000:]}"
        assert res.stdout.startswith("done")
