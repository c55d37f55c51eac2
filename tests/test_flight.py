"""The gyroplane, the schedule and the closed loop (integration/): JSBSim loads the aircraft, the
propeller data obey momentum theory, the schedule rule finds known trims, a short closed-loop
flight holds its altitude with the rotor carrying the weight, and failures leave the history."""

import csv
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from integration import schedule as sch
from integration.fly import REQUIRED_COLUMNS, fly, read_flight
from integration.harness import Airframe, FlightError, NativeRotor, RotorInputs

AIRCRAFT_DIR = Path(__file__).resolve().parent.parent / "integration" / "aircraft" / "compound_gyroplane"


# ------------------------------------------------------------------ the aircraft


def _mass_items():
    """(weight lb, x, y, z in, Ixx, Iyy, Izz own slug ft^2) of every mass in the aircraft file:
    the empty base, the point masses and the fuel, read from the XML (not from JSBSim)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(AIRCRAFT_DIR / "compound_gyroplane.xml").getroot()
    mb = root.find("mass_balance")

    def loc(el):
        return [float(el.find(a).text) for a in "xyz"]

    items = [
        (
            float(mb.find("emptywt").text),
            *loc(mb.find("location")),
            *(float(mb.find(k).text) for k in ("ixx", "iyy", "izz")),
        )
    ]
    for pm in mb.findall("pointmass"):
        items.append((float(pm.find("weight").text), *loc(pm.find("location")), 0.0, 0.0, 0.0))
    tank = root.find("propulsion/tank")
    items.append((float(tank.find("contents").text), *loc(tank.find("location")), 0.0, 0.0, 0.0))
    return np.array(items)


def test_mass_budget_closes_and_jsbsim_computes_cg_and_inertias_from_it():
    """The components (rotor, engines, gearboxes, propellers, wing, structure, pilot, payload,
    fuel) sum to JSBSim's weight; the CG and the inertias JSBSim computes are the point masses'
    (parallel axes, summed here independently from the XML) -- so the propellers on the wing
    tips are in Ixx and Izz."""
    af = Airframe()
    af.initialise(800.0, 250.0)
    m = _mass_items()
    w = m[:, 0]
    assert af["inertia/weight-lbs"] == pytest.approx(w.sum(), abs=0.5)
    cg = (w[:, None] * m[:, 1:4]).sum(axis=0) / w.sum()
    assert af["inertia/cg-x-in"] == pytest.approx(cg[0], abs=0.01)
    assert af["inertia/cg-z-in"] == pytest.approx(cg[2], abs=0.01)
    slug = w / 32.174
    d = (m[:, 1:4] - cg) / 12.0  # ft
    ixx = (slug * (d[:, 1] ** 2 + d[:, 2] ** 2)).sum() + m[:, 4].sum()
    iyy = (slug * (d[:, 0] ** 2 + d[:, 2] ** 2)).sum() + m[:, 5].sum()
    izz = (slug * (d[:, 0] ** 2 + d[:, 1] ** 2)).sum() + m[:, 6].sum()
    assert af["inertia/ixx-slugs_ft2"] == pytest.approx(ixx, rel=0.01)
    assert af["inertia/iyy-slugs_ft2"] == pytest.approx(iyy, rel=0.01)
    assert af["inertia/izz-slugs_ft2"] == pytest.approx(izz, rel=0.01)
    # the rotor's share of the weight is the seed's 3000 lb; the wing carries the rest
    assert af["ap/rotor-lift-cmd-lbs"] == 3000.0 < af["inertia/weight-lbs"]
    # both engines running, the density at 800 ft within 0.5 % of the seed's 0.002320 slug/ft^3
    assert af["propulsion/engine[0]/set-running"] == 1 and af["propulsion/engine[1]/set-running"] == 1
    assert af["atmosphere/rho-slugs_ft3"] == pytest.approx(0.002320, rel=5e-3)


def test_propellers_clear_the_ground_and_the_fuel_burns():
    """Propeller discs (11 ft) above the skids' contact points; running the engines burns fuel
    (about their psfc, 0.5 lb/hp/h, times their power) and the weight drops by it."""
    import xml.etree.ElementTree as ET

    root = ET.parse(AIRCRAFT_DIR / "compound_gyroplane.xml").getroot()
    skid_z = min(float(c.find("location/z").text) for c in root.findall("ground_reactions/contact"))
    for thr in root.findall("propulsion/engine/thruster"):
        z = float(thr.find("location/z").text)
        assert z - 66.0 > skid_z + 6.0  # radius 5.5 ft = 66 in; 6 in of clearance at least
    af = Airframe()
    af.initialise(800.0, 250.0)
    fuel0 = af["propulsion/total-fuel-lbs"]
    af["fcs/throttle-cmd-norm[0]"] = af["fcs/throttle-cmd-norm[1]"] = 0.8
    burnt, power_s = 0.0, 0.0
    for _ in range(2000):  # 10 s
        af.fdm.run()
        power_s += (af["propulsion/engine[0]/power-hp"] + af["propulsion/engine[1]/power-hp"]) * af.dt_s
    burnt = fuel0 - af["propulsion/total-fuel-lbs"]
    # JSBSim's turboprop burns more than psfc x shaft power (its fuel law adds to it: 1.6x here);
    # what the flight needs is that the fuel burns and the weight follows
    assert 0.5 * power_s / 3600.0 < burnt < 2.0 * 0.5 * power_s / 3600.0
    assert af["inertia/weight-lbs"] == pytest.approx(6050.0 - burnt, abs=0.01)


def _table(text, name):
    block = re.search(rf'<table name="{name}"[^>]*>\s*<tableData>(.*?)</tableData>', text, re.S).group(1)
    rows = [list(map(float, ln.split())) for ln in block.strip().splitlines()]
    return np.array(rows[0]), np.array([r[0] for r in rows[1:]]), np.array([r[1:] for r in rows[1:]])


def test_propeller_tables_respect_the_actuator_disc_limit():
    """No propeller beats the ideal (Froude) efficiency at its thrust coefficient:
    eta <= 2 / (1 + sqrt(1 + 8 C_T / (pi J^2))). And the design point J ~ 3.2 (700 ft/s at the
    governed 1200 rpm) gives a usable efficiency at the blade angle of best efficiency."""
    text = (AIRCRAFT_DIR / "Engines" / "pusher_prop.xml").read_text()
    betas, js, ct = _table(text, "C_THRUST")
    _, js2, cp = _table(text, "C_POWER")
    assert np.array_equal(js, js2)
    checked = 0
    for i, j in enumerate(js):
        for k in range(len(betas)):
            if j >= 0.2 and ct[i, k] > 0.0 and cp[i, k] > 0.0:
                eta = j * ct[i, k] / cp[i, k]
                ideal = 2.0 / (1.0 + math.sqrt(1.0 + 8.0 * ct[i, k] / (math.pi * j * j)))
                assert eta <= ideal + 1e-3, (j, betas[k], eta, ideal)
                checked += 1
    assert checked > 100
    i = int(np.argmin(abs(js - 3.2)))
    best = max(js[i] * ct[i, k] / cp[i, k] for k in range(len(betas)) if ct[i, k] > 0 and cp[i, k] > 0)
    assert 0.7 < best < 0.95


# ------------------------------------------------------------------ the schedule rule


def _write_sweep(path, rows):
    """A results file in the sweeps' format (rotor_fmu.study.results.COLUMNS); cells not given stay empty."""
    from rotor_fmu.study.results import COLUMNS

    keys = COLUMNS
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})


def _curve(v, a, b, theta_cross, ld, slope=1000.0, bad_below=None):
    rows = []
    for t in np.arange(-16.0, 4.01, 1.0):
        status = "steady" if bad_below is None or t >= bad_below else "flap_divergence"
        lift = 3000.0 + slope * (t - theta_cross)
        rows.append(
            {
                "status": status,
                "lift_lbf": lift,
                "drag_lbf": lift / ld,
                "lift_to_drag": ld,
                "omega_rpm": 350,
                "beta_max_deg": 2.0,
                "beta_min_deg": -1.0,
                "window_beta_max_deg": 2.0,
                "window_beta_min_deg": -1.0,
                "window_rpm_spread": 0.05,
                "input_theta0_deg": t,
                "input_b1_deg": b,
                "input_alpha_s_deg": a,
                "input_v_fts": v,
                "input_a1_deg": 0.0,
            }
        )
    return rows


def test_schedule_rule_finds_the_target_lift_and_keeps_the_fig9_direction(tmp_path):
    """Lift linear in theta0 on each curve: the rule must return the exact crossing. At 400 ft/s a
    curve with a larger shaft angle has the best L/D, but Fig. 9's direction (alpha_s never rising
    with speed) rules it out after alpha_s = 5 at 300 ft/s (the only curve there)."""
    rows = (
        _curve(200, 10, 0, -1.3, 5.0)
        + _curve(300, 5, 0, -0.4, 8.0)
        + _curve(400, 10, -3, -4.0, 12.0)
        + _curve(400, 5, -3, -5.25, 7.0)
    )
    path = tmp_path / "sweep.csv"
    _write_sweep(path, rows)
    s = sch.derive_schedule(path, target_lift_lbf=3000.0)
    assert list(s.v_fts) == [200, 300, 400]
    assert list(s.alpha_s_deg) == [10, 5, 5]  # the 400 ft/s alpha_s = 10 curve is excluded
    assert s.theta0_deg == pytest.approx([-1.3, -0.4, -5.25], abs=1e-9)
    assert s.at(350.0) == pytest.approx((5.0, -1.5, 0.5 * (-0.4 - 5.25)))
    # unusable cases below theta0 = -1.5 at 200 ft/s leave no bracket there: that speed drops out
    rows2 = _curve(200, 10, 0, -1.3, 5.0, bad_below=-1.0) + _curve(300, 5, 0, -0.4, 8.0)
    _write_sweep(path, rows2)
    s2 = sch.derive_schedule(path)
    assert list(s2.v_fts) == [300]
    assert s2.provenance["speeds_without_a_point_fts"] == [200]


def test_stored_schedules_have_provenance_and_the_fig9_shape():
    adverse, fixed = sch.load_schedule("adverse"), sch.load_schedule("fixed")
    for s in (adverse, fixed):
        assert np.all(np.diff(s.v_fts) > 0)
        assert np.all(np.diff(s.alpha_s_deg) <= 1e-9) and np.all(np.diff(s.b1_deg) <= 1e-9)
        assert s.provenance["command"].startswith("python -m integration.schedule derive")
        assert s.provenance["target_lift_lbf"] == 3000.0
    assert np.all(fixed.b1_deg == 0.0)
    assert adverse.b1_deg[-1] <= -12.0 and adverse.alpha_s_deg[-1] <= 3.0  # seed sec. 3.3.3's end


def test_every_stored_schedule_row_is_steady_autorotation_at_3000_lb():
    """An independent path: each row's (theta0, B1, alpha_s, V), run by the TSM from the seed's start
    (470 rpm, sec. 2.2.1), settles steady and lifts the target within 2.5 % (the fixed schedule
    interpolates linearly between grid collectives 0.5 deg apart, the adverse one between periodic
    solutions; the curvature of lift in theta0 gives up to ~2 %)."""
    from rotor_fmu.simulation import CaseInputs, Simulation

    for s in (sch.load_schedule("adverse"), sch.load_schedule("fixed")):
        cases = [
            CaseInputs(float(th), float(b1), float(a), float(v))
            for th, b1, a, v in zip(s.theta0_deg, s.b1_deg, s.alpha_s_deg, s.v_fts)
        ]
        results = Simulation(cases, parallel=True).run()
        assert [r.status for r in results] == ["steady"] * len(cases), s.name
        lift = np.array([r.lift_lbf for r in results])
        np.testing.assert_allclose(lift, s.provenance["target_lift_lbf"], rtol=0.025)


def test_bad_schedule_names_say_what_is_allowed():
    with pytest.raises(sch.InputError, match="allowed: adverse, fixed"):
        sch.load_schedule("sideways")


# ------------------------------------------------------------------ the closed loop


@pytest.fixture(scope="module")
def short_flight(tmp_path_factory):
    out = tmp_path_factory.mktemp("flight")
    result = fly("adverse", duration_s=20.0, out_dir=out, rotor_backend="native", progress=False, plots=True)
    return result, read_flight(result.csv_path)


def test_short_closed_loop_flight_holds_altitude_and_follows_the_speed_command(short_flight):
    result, d = short_flight
    assert result.outcome == "completed"
    assert d["time_s"][-1] == pytest.approx(20.0, abs=0.05)
    # altitude held (the issue's +-100 ft; the loops do much better)
    assert np.max(np.abs(d["altitude_ft"] - 800.0)) < 100.0
    # the speed command: 200 ft/s for 8 s, then +8 ft/s^2; allow the loop a 2 s lag
    cmd = d["cmd_v_cmd_fts"]
    assert cmd[-1] == pytest.approx(200.0 + 8.0 * 12.0, abs=0.5)
    assert d["airspeed_fts"][-1] > 200.0 + 8.0 * 10.0
    # the rotor autorotates: no divergence, rotor speed within the engine's limits, flapping small
    assert not np.any(d["diverged"])
    assert np.all((d["rpm"] > 100.0) & (d["rpm"] < 900.0))
    assert np.max(d["flapping_deg"]) < 5.0
    assert result.plot_paths and result.plot_paths[0].is_file()
    summary = json.loads((result.csv_path.parent / "flight_summary.json").read_text())
    assert summary["rotor_backend"] == "native"


def test_the_rotor_carries_its_share_in_level_flight(short_flight):
    """The rotor carries the schedule's 3000 lb (seed sec. 2.2.2's lift), the wing the rest (the
    flaperons hold the split): within 1 % while the speed is held (2-8 s), within 5 % in the
    acceleration (15-20 s), where the flaperons' PI lags the growing dynamic pressure."""
    _, d = short_flight
    t = d["time_s"]
    hold, late = (t > 2.0) & (t < 8.0), t > 15.0
    assert np.mean(d["rotor_lift_lbf"][hold]) == pytest.approx(3000.0, rel=0.01)
    assert np.mean(d["rotor_lift_lbf"][late]) == pytest.approx(3000.0, rel=0.05)
    assert np.mean(np.abs(d["climb_rate_fts"][late])) < 3.0


def test_flight_csv_has_the_issue_columns(short_flight):
    result, _ = short_flight
    with result.csv_path.open() as fh:
        header = next(csv.reader(fh))
    for col in REQUIRED_COLUMNS:
        assert col in header


class FailingRotor(NativeRotor):
    """The native rotor, failing like a broken FMU step after ``fail_after`` communication steps
    of the flight (0.02 s; the coupled trim's steps are longer)."""

    def __init__(self, fail_after):
        super().__init__()
        self.fail_after = fail_after
        self.flight_steps = 0

    def step(self, inputs: RotorInputs, dt_s: float):
        if abs(dt_s - 0.02) < 1e-12:
            self.flight_steps += 1
            if self.flight_steps > self.fail_after:
                raise RuntimeError("fmi2DoStep returned fmi2Error")
        return super().step(inputs, dt_s)


def test_a_failing_rotor_step_stops_the_flight_and_leaves_the_history(tmp_path):
    rotor = FailingRotor(fail_after=150)  # 3 s into the flight
    with pytest.raises(
        FlightError, match=r"rotor step at t = .* failed: fmi2DoStep returned fmi2Error.*flight\.csv"
    ):
        fly("adverse", duration_s=20.0, out_dir=tmp_path, rotor_backend=rotor, progress=False, plots=False)
    d = read_flight(tmp_path / "flight.csv")
    assert d["time_s"][-1] == pytest.approx(3.0, abs=0.03)  # every step up to the failure
    assert set(REQUIRED_COLUMNS) <= set(d)


def test_cli_fly_reports_bad_input_in_one_line(capsys):
    from rotor_fmu.cli import main

    assert main(["fly", "--schedule", "sideways", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rotor-fmu: error: schedule = 'sideways'") and err.count("\n") == 1


def test_fmu_backend_gives_the_native_engine_s_outputs(tmp_path):
    """The FMU wraps the same engine: driven through fmpy with the same inputs it must give the
    native backend's outputs (the FMU helper's tests check the FMU itself)."""
    fmu_build = pytest.importorskip("rotor_fmu.fmu.build", reason="the FMU builder is not there")
    from integration.harness import FmuRotor

    path = fmu_build.build_fmu(tmp_path)
    u = RotorInputs(
        theta0_deg=-1.2,
        b1_deg=0.0,
        a1_deg=0.3,
        alpha_s_deg=10.0,
        v_fts=200.0,
        density_slugft3=0.00232,
        speed_of_sound_fts=1116.4,
        p_hub_rad_s=0.05,
        q_hub_rad_s=-0.03,
    )
    fmu, native = FmuRotor(path), NativeRotor()
    try:
        fmu.start(u)
        native.start(u)
        for _ in range(150):
            a, b = fmu.step(u, 0.01), native.step(u, 0.01)
        for name in (
            "rpm",
            "thrust_lbf",
            "lift_lbf",
            "beta_max_deg",
            "hub_fx_lbf",
            "hub_fz_lbf",
            "hub_mx_lbft",
            "hub_my_lbft",
            "hub_fz_step_lbf",
            "hub_mx_step_lbft",
            "hub_my_step_lbft",
            "verdict",
        ):
            assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-9, abs=1e-9), name
    finally:
        fmu.close()
    # the seed's form (hub_motion false) takes no hub rates: the FMU discards the step, with a reason
    seed_form = FmuRotor(path, hub_motion=False)
    try:
        seed_form.start(u)
        with pytest.raises(FlightError, match="FMU step at t = 0.000 s failed"):
            seed_form.step(u, 0.01)
    finally:
        seed_form.close()


def test_a_non_seed_rotor_flies_through_the_fmu_backend(tmp_path):
    """make_backend builds the FMU for the rotor it is given: a rotor with a 10 % wider chord
    gives, through the FMU, the native engine's loads for that rotor, not the seed's."""
    pytest.importorskip("rotor_fmu.fmu.build")
    from integration.fly import make_backend
    from rotor_fmu.rotor import load_config

    cfg = load_config().replace(rotor={"chord_ft": 0.886 * 1.1})
    fmu, _ = make_backend("fmu", tmp_path, rotor_cfg=cfg)
    native, seed = NativeRotor(cfg), NativeRotor()
    u = RotorInputs(-1.2, 0.0, 0.0, 10.0, 200.0, 0.00232, 1116.4)
    try:
        for r in (fmu, native, seed):
            r.start(u)
        for _ in range(100):
            a, b, c = fmu.step(u, 0.02), native.step(u, 0.02), seed.step(u, 0.02)
        assert a.thrust_step_lbf == pytest.approx(b.thrust_step_lbf, rel=1e-9)
        assert a.rpm == pytest.approx(b.rpm, rel=1e-9)
        assert abs(a.thrust_step_lbf - c.thrust_step_lbf) > 50.0  # the seed's rotor differs
    finally:
        fmu.close()


# ------------------------------------------------------------------ JSBSim's sense of the aircraft


def _level_with_loads(af, force, moment, alpha_deg=0.0):
    af.set_level(800.0, 250.0, alpha_deg)
    af.set_rotor_loads(np.array(force), np.array(moment))


@pytest.mark.parametrize("mode", [0, 1], ids=["longitudinal", "full"])
def test_aircraft_trims_in_jsbsim_with_constant_rotor_loads(mode):
    """JSBSim's own trim converges with the rotor's loads held (the pitch trim drives the
    elevator): a rotor carrying most of the weight with some drag and a nose-up hub moment.
    Afterwards the accelerations are JSBSim's tolerances (udot, wdot 1e-3 ft/s^2, qdot 1e-4
    rad/s^2) and the pitch trim sits inside its travel."""
    af = Airframe()
    af.initialise(800.0, 250.0)
    _level_with_loads(af, (-500.0, 0.0, -2950.0), (0.0, 800.0, 0.0))
    af.trim(mode)
    assert abs(af["accelerations/udot-ft_sec2"]) < 1e-2
    assert abs(af["accelerations/wdot-ft_sec2"]) < 1e-2
    assert abs(af["accelerations/qdot-rad_sec2"]) < 1e-3
    assert -1.0 < af["fcs/pitch-trim-cmd-norm"] < 1.0 and af["fcs/pitch-trim-cmd-norm"] != 0.0
    assert 0.0 < af["fcs/throttle-cmd-norm[0]"] < 1.0


def test_normalised_channels_reach_the_rotor_controls():
    """Collective +-1 = +-10 deg of theta0, lateral stick +-1 = +-8 deg of A1, pitch trim adds to
    the elevator: the FCS actuators (what the harness sends the rotor) follow after their rate
    limits."""
    af = Airframe()
    af.initialise(800.0, 250.0)
    af["fcs/theta0-cmd-deg"] = -2.0
    af["fcs/collective-cmd-norm"] = 0.1
    af["fcs/a1-cmd-deg"] = 1.0
    af["fcs/aileron-cmd-norm"] = -0.25
    af["fcs/elevator-cmd-norm"] = 0.1
    af["fcs/pitch-trim-cmd-norm"] = 0.2
    for _ in range(400):  # 2 s: past the rate limits and the elevator's lag
        af.fdm.run()
    assert af["fcs/theta0-deg"] == pytest.approx(-2.0 + 1.0, abs=1e-6)
    assert af["fcs/a1-deg"] == pytest.approx(1.0 - 2.0, abs=1e-6)
    assert af["fcs/elevator-pos-norm"] == pytest.approx(0.3, abs=1e-3)


def test_initial_condition_files_load():
    """reset00 and schedule_start are JSBSim initfiles of the aircraft: level flight at 800 ft."""
    import jsbsim

    from integration.harness import AIRCRAFT_ROOT

    for name, v in (("reset00", 200.0), ("schedule_start", sch.load_schedule("adverse").v_min_fts)):
        fdm = jsbsim.FGFDMExec(str(AIRCRAFT_ROOT), None)
        fdm.set_debug_level(0)
        assert fdm.load_model("compound_gyroplane")
        assert fdm.load_ic(name, True)
        assert fdm.run_ic()
        assert fdm["position/h-sl-ft"] == pytest.approx(800.0, abs=0.01)
        assert fdm["velocities/vt-fps"] == pytest.approx(v, abs=0.01)


def test_shipped_scripts_are_what_make_scripts_writes():
    from integration import make_scripts

    for path, text in make_scripts.files().items():
        assert path.read_text() == text, f"{path}: run python -m integration.make_scripts"


@pytest.fixture(scope="module")
def script_flight(tmp_path_factory):
    from integration.fly import SCRIPTS_DIR, fly_script

    out = tmp_path_factory.mktemp("script")
    result = fly_script(
        SCRIPTS_DIR / "adverse.xml", out_dir=out, rotor_backend="native", duration_s=4.0, progress=False
    )
    return result, read_flight(result.csv_path)


def test_a_shipped_script_flies_coupled_with_the_rotor(script_flight):
    """The adverse script, 4 s with the rotor coupled: the coupled trim holds it (altitude within
    a few feet, no roll-off), the script's commands are what the loops follow, and the loops'
    commands reach the FCS (the flaperons move less than their rate limit, 0.04 a step, here)."""
    result, d = script_flight
    assert result.outcome == "completed"
    assert d["time_s"][-1] == pytest.approx(4.0 - 0.02, abs=1e-6)
    assert np.max(np.abs(d["altitude_ft"] - 800.0)) < 10.0
    assert np.max(np.abs(d["phi_deg"])) < 3.0
    assert np.all(d["cmd_v_cmd_fts"] == 200.0)  # the script holds 200 ft/s for 8 s
    # the loops act through the FCS in a script too: the flaperons follow their command (one step
    # late, the row's state is read before the command), and the rotor keeps its 3000 lb
    np.testing.assert_allclose(d["flaperon"][1:], d["cmd_flaperon"][:-1], atol=1e-9)
    assert np.any(d["cmd_flaperon"] != 0.0)
    assert np.mean(d["rotor_lift_lbf"][d["time_s"] > 1.0]) == pytest.approx(3000.0, rel=0.01)
    trim = result.summary["coupled_trim"]
    assert trim["iterations"] < 10 and -2.0 < trim["alpha_deg"] < 8.0  # the wing's share at 200 ft/s


def test_logged_interval_is_the_communication_step(script_flight, short_flight):
    """flight.csv has one row per communication step (0.02 s), as docs/flight.md says."""
    for result, d in (script_flight, short_flight):
        dt = np.diff(d["time_s"])
        assert np.allclose(dt, 0.02, atol=1e-9)
        assert result.summary["record_interval_s"] == 0.02


def test_coupled_trim_agrees_with_jsbsim():
    """At the coupled trim's end JSBSim is in equilibrium with the loads it held, and the rotor,
    run on at the trimmed settings, gives those loads again (both sides agree); the rotor carries
    its 3000 lb (seed sec. 2.2.2's lift), the wing the rest, at the shaft angle asked for, with
    no rolling moment about the CG."""
    from integration.fly import coupled_trim, revolution_mean_loads
    from integration.harness import shaft_to_body

    af = Airframe()
    af.initialise(800.0, 200.0)
    rotor = NativeRotor()
    trim = coupled_trim(rotor, af, 200.0, 800.0, 10.0, 0.0, -1.25, preroll_s=30.0, rotor_lift_lbf=3000.0)
    assert abs(af["accelerations/wdot-ft_sec2"]) < 0.05
    assert abs(af["accelerations/qdot-rad_sec2"]) < 1e-3
    assert abs(af["accelerations/udot-ft_sec2"]) < 0.05
    u = RotorInputs(
        trim.theta0_deg,
        trim.b1_deg,
        trim.a1_deg,
        10.0,
        200.0,
        af["atmosphere/rho-slugs_ft3"],
        af["atmosphere/a-fps"],
    )
    f, m, out = revolution_mean_loads(rotor, u, 4.0)
    np.testing.assert_allclose(shaft_to_body(f, trim.mast_tilt_deg), trim.force_body_lbf, rtol=0.01, atol=5.0)
    assert out.lift_lbf == pytest.approx(3000.0, abs=0.01 * 1360.0 + 15.0)  # tol 0.01 deg of theta0
    assert af["aero/wing-lift-lbs"] > 2000.0  # the wing's share
    assert trim.alpha_deg + trim.mast_tilt_deg == pytest.approx(10.0, abs=1e-9)
    # roll about the CG: the hub moment plus the side force 3.7 ft above the CG (body z down)
    arm_ft = (100.0 - af["inertia/cg-z-in"]) / 12.0
    assert abs(trim.moment_body_lbft[0] + arm_ft * trim.force_body_lbf[1]) < 50.0
    rotor.close()


def test_rotor_outputs_reach_the_property_tree():
    """One coupled step: rotor/* holds what the rotor computed and was given."""
    from integration.harness import CoSimulation

    af = Airframe()
    af.initialise(800.0, 200.0)
    rotor = NativeRotor()
    u = RotorInputs(-1.25, 0.0, 0.0, 10.0, 200.0, af["atmosphere/rho-slugs_ft3"], af["atmosphere/a-fps"])
    rotor.start(u)
    af["fcs/mast-tilt-cmd-deg"] = 10.0
    rec = CoSimulation(af, rotor, None, step_s=0.02).step()
    out = rec.rotor_out
    assert af["rotor/rpm"] == pytest.approx(out.rpm)
    assert af["rotor/thrust-lbs"] == pytest.approx(out.thrust_step_lbf)
    assert af["rotor/beta-max-deg"] == pytest.approx(out.beta_max_deg, nan_ok=True)
    assert af["rotor/verdict"] == out.verdict == 0
    assert af["rotor/alpha-s-deg"] == pytest.approx(rec.rotor_in.alpha_s_deg)
    assert af["external_reactions/rotor-z/magnitude"] == pytest.approx(rec.force_body[2])
    rotor.close()


@pytest.mark.parametrize("name", sch.SCHEDULE_NAMES)
def test_a_shipped_script_sets_the_schedule_at_the_airspeed(name):
    """The scripts' rotor settings are JSBSim tables of the true airspeed: JSBSim's own table lookup,
    started at speeds between and beyond the schedule's rows, gives Schedule.at (numpy.interp's
    linear interpolation, held at the ends) to the 1e-6 deg the script writes."""
    import jsbsim

    from integration.fly import SCRIPTS_DIR
    from integration.harness import AIRCRAFT_ROOT

    sched = sch.load_schedule(name)
    v = np.asarray(sched.v_fts)
    speeds = [v[0] - 20.0, *(0.5 * (v[:-1] + v[1:])), v[-1], v[-1] + 30.0]
    for speed in speeds:
        fdm = jsbsim.FGFDMExec(str(AIRCRAFT_ROOT), None)
        fdm.set_debug_level(0)
        assert fdm.load_script(str(SCRIPTS_DIR / f"{name}.xml"))
        fdm["ic/vt-fps"] = speed
        assert fdm.run_ic()
        fdm.run()  # the script's events act at the start of the frame, on the initial airspeed
        got = (fdm["ap/alpha-s-cmd-deg"], fdm["fcs/b1-cmd-deg"], fdm["fcs/theta0-cmd-deg"])
        np.testing.assert_allclose(got, sched.at(speed), atol=2e-6, err_msg=f"{name} at {speed} ft/s")
