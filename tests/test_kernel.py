"""The C kernel (rotor_fmu/kernel) against its oracle, the numpy implementation in rotor_fmu/tsm.py,
against the committed results, and its layout against the one field table.

Tolerances: the two implementations do the same operations except the arctangent (a polynomial
within 2 ulp of libm's in C, numpy's arctan2 in the oracle) and the order of a few sums (per
blade in C, whole arrays in numpy), so they differ by rounding, ~1e-16 relative a step; over a
30 s transient of a converging rotor that stays far below the 1e-9 asked of the rotor speed, and
a verdict, which is a comparison against a band of 0.1 rpm, lands on the same step unless a
trajectory passes within ~1e-9 of a threshold (none of the cases here do).
"""

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rotor_fmu import kernel, tsm
from rotor_fmu.kernel import layout
from rotor_fmu.rotor import load_config
from rotor_fmu.simulation import CaseInputs, Simulation

REPO = Path(__file__).resolve().parents[1]
LINEAR = {"table": None, "lift_slope_per_rad": 5.73, "drag": 0.012}
# the verdict bounds out of the way, so that a transient runs as long as asked
LOOSE = {"t_max_s": 1e6, "flap_hard_limit_deg": 90.0, "flap_limit_deg": 90.0}


# ---------------------------------------------------------------- the layout


def test_the_committed_header_is_what_the_layout_table_generates():
    """tsm_layout.h is generated (python tools/kernel_layout.py); editing the table without
    regenerating it, or the header by hand, fails here."""
    assert layout.HEADER.read_text() == layout.c_header()


def test_every_slot_has_a_unit_and_a_meaning_and_the_engine_takes_its_indices_from_the_table():
    for name, table in layout.TABLES.items():
        assert [f.name for f in table] == list(dict.fromkeys(f.name for f in table)), name
        assert all(f.unit and f.meaning for f in table), name
        for i, f in enumerate(table):
            assert getattr(tsm, f.name) == i
    assert (tsm.N_PARAMS, tsm.N_INPUTS, tsm.N_STATE) == (20, 9, 71)
    assert tsm.STATUS_NAMES == {0: "running", 1: "steady", 2: "flap_divergence", 3: "rotor_stall"} | {
        4: "overspeed",
        5: "timeout",
    }


def test_verdict_codes_are_those_of_the_verdict_enum():
    verdicts = pytest.importorskip("rotor_fmu.verdicts")
    for name, code in layout.VERDICT_CODES.items():
        assert int(verdicts.Verdict[name]) == code


# ---------------------------------------------------------------- C = numpy


def _both(cases, cfg, t_stops, continuous=False):
    """Each kernel marched through the same stops: the Simulations and Omega at every stop."""
    out = {}
    for k in ("c", "numpy"):
        sim = Simulation(cases, cfg, continuous=continuous, kernel=k)
        omegas = []
        for t in t_stops:
            sim.advance(t)
            omegas.append(sim.state[:, tsm.S_OMEGA].copy())
        out[k] = (sim, np.array(omegas))
    return out


def _same_verdicts(c, n):
    assert c.status == n.status
    # the same step: the same number of steps taken, the same clock (a sum of the same dt's)
    assert np.array_equal(c.state[:, tsm.S_STEPS], n.state[:, tsm.S_STEPS])
    assert np.array_equal(c.state[:, tsm.S_T_VERDICT], n.state[:, tsm.S_T_VERDICT])
    assert np.array_equal(c.state[:, tsm.S_RING_N], n.state[:, tsm.S_RING_N])


def test_c_equals_numpy_over_a_30_s_transient_on_the_table_with_mach_clamping():
    """mu ~ 1 (V 600 ft/s at alpha_s 4 deg, B1 -8 deg): reversed flow on the retreating side, the
    advancing tip beyond the table's last Mach (the clamped count must be the same integer)."""
    cfg = load_config().replace(criteria=LOOSE)
    case = CaseInputs(theta0_deg=-6.0, b1_deg=-8.0, alpha_s_deg=4.0, v_fts=600.0)
    runs = _both([case], cfg, np.arange(1.0, 31.0), continuous=True)
    (c, om_c), (n, om_n) = runs["c"], runs["numpy"]
    assert c.state[0, tsm.S_T] == pytest.approx(30.0, abs=1e-6)
    np.testing.assert_allclose(om_c, om_n, rtol=1e-9, atol=0)
    np.testing.assert_allclose(c.beta, n.beta, rtol=0, atol=1e-9)
    assert c.state[0, tsm.S_N_CLAMPED] == n.state[0, tsm.S_N_CLAMPED] > 0
    _same_verdicts(c, n)


def test_c_equals_numpy_verdicts_and_verdict_steps_on_the_table():
    """Seed-grid cases of docs/data/seed_b1_0.csv that end early, with the table that file ran with
    (v1): steady at 3.2 s, a flap divergence at 0.17 s with elements beyond the table's Mach."""
    cfg = load_config().replace(airfoil={"table": str(REPO / "tables" / "naca0012_v1.c81")})
    cases = [CaseInputs(-1.5, 0.0, 10.0, 220.0), CaseInputs(-20.0, 0.0, 0.0, 620.0)]
    runs = _both(cases, cfg, [1.0, 2.0, 3.0, 4.0])
    (c, om_c), (n, om_n) = runs["c"], runs["numpy"]
    assert c.status == ["steady", "flap_divergence"]
    _same_verdicts(c, n)
    np.testing.assert_allclose(om_c, om_n, rtol=1e-9, atol=0)
    assert c.state[1, tsm.S_N_CLAMPED] == n.state[1, tsm.S_N_CLAMPED] > 0


def test_c_equals_numpy_verdicts_and_verdict_steps_on_the_linear_section():
    """Steady at 6.8 s, overspeed at 0.6 s, a flap divergence on the 'always' check at 0.03 s."""
    cfg = load_config().replace(airfoil=LINEAR, rotor={"polar_inertia_slugft2": 300.0})
    always = cfg.replace(criteria={"flap_limit_deg": 3.0, "flap_check": "always"})
    cases = [CaseInputs(-1.0, 0.0, 10.0, 200.0), CaseInputs(3.0, 0.0, 10.0, 400.0)]
    runs = _both(cases, cfg, np.arange(1.0, 8.0))
    (c, om_c), (n, om_n) = runs["c"], runs["numpy"]
    assert c.status == ["steady", "overspeed"]
    _same_verdicts(c, n)
    np.testing.assert_allclose(om_c, om_n, rtol=1e-9, atol=0)
    runs = _both([CaseInputs(4.0, 0.0, 10.0, 250.0)], always, [1.0])
    assert runs["c"][0].status == ["flap_divergence"]
    _same_verdicts(runs["c"][0], runs["numpy"][0])


@pytest.mark.parametrize("model", ["none", "uniform", "pitt-peters-dynamic"])
def test_c_equals_numpy_for_every_inflow_model(model):
    cfg = load_config().replace(inflow={"model": model}, criteria=LOOSE)
    runs = _both([CaseInputs(0.0, -4.0, 6.0, 400.0)], cfg, [0.5, 1.0], continuous=True)
    (c, om_c), (n, om_n) = runs["c"], runs["numpy"]
    np.testing.assert_allclose(om_c, om_n, rtol=1e-10, atol=0)
    for k in (tsm.S_LAM0, tsm.S_LAMS, tsm.S_LAMC, tsm.S_THRUST, tsm.S_FX, tsm.S_MY):
        assert c.state[0, k] == pytest.approx(n.state[0, k], rel=1e-8, abs=1e-12)


def test_c_equals_numpy_on_a_moving_hub_with_the_step_means():
    """The moving-hub form with the hub rates changed at every communication step (as a coupled
    airframe does), on the table at mu ~ 0.45, and the loads averaged over each step: C and numpy
    through the same 50 steps of 0.02 s. The rates (up to 0.5 rad/s) move the flapping by far more
    than the tolerance (checked against a fixed hub), so a term missing in one kernel fails here."""
    cfg = load_config().replace(criteria=LOOSE)
    case = CaseInputs(theta0_deg=-2.0, b1_deg=-4.0, alpha_s_deg=6.0, v_fts=400.0)
    sims = {k: Simulation([case], cfg, continuous=True, kernel=k, hub_motion=True) for k in ("c", "numpy")}
    fixed = Simulation([case], cfg, continuous=True, kernel="c")
    means = {"c": [], "numpy": []}
    for k in range(1, 51):
        p_hub, q_hub = 0.3 * np.sin(0.2 * k), -0.4 * np.cos(0.15 * k)
        for name, sim in sims.items():
            sim.set_case(0, case)  # zeroes the rates: set them after it
            sim.set_hub_rates(0, p_hub, q_hub)
            sim.advance(0.02 * k)
            means[name].append(list(sim.step_means(0).values()))
        fixed.advance(0.02 * k)
    c, n = sims["c"], sims["numpy"]
    assert c.state[0, tsm.S_STEPS] == n.state[0, tsm.S_STEPS] == 1000
    assert c.state[0, tsm.S_OMEGA] == pytest.approx(n.state[0, tsm.S_OMEGA], rel=1e-10)
    np.testing.assert_allclose(c.beta, n.beta, rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.beta_dot, n.beta_dot, rtol=0, atol=1e-7)
    m_c, m_n = np.array(means["c"]), np.array(means["numpy"])
    scale = np.abs(m_n).max(axis=0) + 1e-300  # per load: its largest step mean
    assert np.all(np.abs(m_c - m_n) <= 1e-8 * scale)
    assert m_c[:, -1].tolist() == [0.0] * 50  # hub_mz: a free-wheeling rotor passes no torque
    # the moving hub is felt: flapping and hub moments differ from the fixed hub's by far more
    assert np.max(np.abs(c.beta - fixed.beta)) > 1e-4
    assert abs(c.step_means(0)["hub_my_step_lbft"] - fixed.step_means(0)["hub_my_step_lbft"]) > 10.0


# ---------------------------------------------------------------- the committed results


def _reproduce():
    spec = importlib.util.spec_from_file_location(
        "reproduce_results", REPO / "tools" / "reproduce_results.py"
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


def test_c_reproduces_the_committed_verdicts_of_the_b1_zero_grid():
    """Every 97th case of docs/data/seed_b1_0.csv (29 cases of every verdict the file has), with
    the rotor of its metadata and the table file of its recorded sha256: the same verdict at the
    same time step. The whole grid: tools/reproduce_results.py docs/data/seed_b1_0.csv."""
    rep = _reproduce()
    rows, meta, cfg, section = rep.load_results(REPO / "docs" / "data" / "seed_b1_0.csv")
    assert section.sha256 == meta["airfoil_table_sha256"]
    subset = rows[::97]
    assert {r["status"] for r in subset} >= {"steady", "flap_divergence", "timeout"}
    res = rep.compare(subset, cfg, section, kernel="c", parallel=True)
    assert res.differ == [] and res.same == len(subset)


# ---------------------------------------------------------------- builds and set-up

BITS = """
import hashlib, json
import numpy as np
from rotor_fmu.rotor import load_config
from rotor_fmu.simulation import CaseInputs, Simulation
cases = [CaseInputs(-6.0, -8.0, 4.0, 600.0), CaseInputs(2.0, 0.0, 10.0, 200.0),
         CaseInputs(-20.0, 0.0, 0.0, 620.0)]
out = {}
for parallel in (False, True):
    sim = Simulation(cases, load_config(), parallel=parallel)
    sim.advance(2.0)
    arrays = sim.state.tobytes() + sim.beta.tobytes() + sim.ring.tobytes()
    out[str(parallel)] = hashlib.sha256(arrays).hexdigest()
print(json.dumps(out))
"""


def _bits(env_extra):
    env = dict(os.environ, **env_extra)
    out = subprocess.run(
        [sys.executable, "-c", BITS], env=env, capture_output=True, text=True, timeout=300, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_the_package_build_gives_the_bits_of_a_plain_build_of_the_same_sources(tmp_path):
    """The package's flags (-O3, vectorising flags, instruction-set clones, OpenMP) against
    `cc -O0 -std=c99` of the same sources with no other flag, serial: the same bits, batched or
    not (so the flags change no result, and a standalone build of the sources, e.g. the FMU's,
    computes what the engine computes)."""
    so = tmp_path / "plain_tsm_kernel.so"
    src = [str(kernel.HERE / name) for name in kernel.SOURCES]
    subprocess.run(
        ["cc", "-O0", "-std=c99", "-DTSM_NO_CLONES", "-shared", "-fPIC", "-o", str(so), *src, "-lm"],
        check=True,
    )
    plain = _bits({"ROTOR_FMU_KERNEL_LIBRARY": str(so)})
    package = _bits({})
    assert plain["False"] == plain["True"] == package["False"] == package["True"]


SEED_FORM_BITS = """
import hashlib
from rotor_fmu.rotor import load_config
from rotor_fmu.simulation import CaseInputs, Simulation
cases = [CaseInputs(-6.0, -8.0, 4.0, 600.0), CaseInputs(2.0, 0.0, 10.0, 200.0),
         CaseInputs(-20.0, 0.0, 0.0, 620.0), CaseInputs(-1.0, 0.0, 10.0, 200.0, a1_deg=1.0)]
for continuous in (False, True):
    for case in cases:
        sim = Simulation([case], load_config(), continuous=continuous)
        for t in (0.5, 1.0, 2.0):
            sim.advance(t)
        n = {n_state}  # the slots the kernel before the moving hub had
        arrays = sim.state[:, :n].tobytes() + sim.beta.tobytes() + sim.beta_dot.tobytes() + sim.ring.tobytes()
        print(hashlib.sha256(arrays).hexdigest())
"""
BEFORE_HUB_MOTION = "d9e3e46"  # main before the moving hub and the step accumulators entered the kernel


@pytest.mark.skipif(shutil.which("cc") is None or shutil.which("git") is None, reason="no C compiler or git")
def test_the_seed_form_gives_the_bits_of_the_kernel_before_the_moving_hub(tmp_path):
    """P_HUB_MOTION = 0 (the seed's eq. 1, every sweep's form): the kernel's sources of commit
    BEFORE_HUB_MOTION (from the repository's history) and today's, built alike, march single cases
    of every kind (table, Mach clamp, lateral cyclic, a divergence) to the same bits. One case per
    simulation: the old kernel's state rows were shorter, the slots they had are compared."""
    old = tmp_path / "old"
    old.mkdir()
    names = (*kernel.SOURCES, *kernel.HEADERS)
    for name in names:
        show = subprocess.run(
            ["git", "-C", str(REPO), "show", f"{BEFORE_HUB_MOTION}:rotor_fmu/kernel/{name}"],
            capture_output=True,
        )
        if show.returncode != 0:
            pytest.skip(f"the repository's history lacks {BEFORE_HUB_MOTION} (a shallow clone?)")
        (old / name).write_bytes(show.stdout)
    libs = {}
    for tag, folder in (("old", old), ("new", kernel.HERE)):
        libs[tag] = tmp_path / f"{tag}.so"
        src = [str(folder / name) for name in kernel.SOURCES]
        cmd = [
            "cc",
            "-O0",
            "-std=c99",
            "-DTSM_NO_CLONES",
            "-shared",
            "-fPIC",
            "-o",
            str(libs[tag]),
            *src,
            "-lm",
        ]
        subprocess.run(cmd, check=True)
    n_state = int(re.search(rb"#define TSM_N_STATE (\d+)", (old / "tsm_layout.h").read_bytes()).group(1))
    script = SEED_FORM_BITS.replace("{n_state}", str(n_state))
    out = {}
    for tag, lib in libs.items():
        env = dict(os.environ, ROTOR_FMU_KERNEL_LIBRARY=str(lib))
        run = subprocess.run(
            [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=300
        )
        assert run.returncode == 0, run.stderr
        out[tag] = run.stdout.split()
    assert len(out["new"]) == 8 and out["old"] == out["new"]


def test_c_set_up_from_scalars_is_the_simulations():
    """What a standalone user (the native FMU) builds from the rotor config's scalars with the C
    set-up functions equals Simulation's arrays: elements, weights, profiles, parameters, inputs
    and the reset state."""
    import ctypes

    from rotor_fmu.units import G_FTS2

    lib = kernel.lib()
    cfg = load_config().replace(
        rotor={"chord_ft": ((0.2, 1.0), (0.6, 0.9), (1.0, 0.7)), "twist_deg": -8.0},
        inflow={"relaxation_time_s": 0.05},
        criteria={"flap_check": "amplitude"},
    )
    case = CaseInputs(theta0_deg=1.5, b1_deg=-2.0, alpha_s_deg=6.0, v_fts=300.0, a1_deg=0.5)
    sim = Simulation([case], cfg, continuous=True)
    r, c = cfg.rotor, cfg.criteria
    n = cfg.numerics.elements
    x, wl, wd, chord, twist = (np.empty(n) for _ in range(5))
    lib.tsm_elements(n, r.cutout_ft / r.radius_ft, r.tip_loss, x.ctypes.data, wl.ctypes.data, wd.ctypes.data)
    nodes = np.array(r.chord_ft)
    xn, vn = np.ascontiguousarray(nodes[:, 0]), np.ascontiguousarray(nodes[:, 1])
    lib.tsm_profile(
        n, x.ctypes.data, len(nodes), xn.ctypes.data, vn.ctypes.data, 0.0, 0.0, 1.0, chord.ctypes.data
    )
    lib.tsm_profile(n, x.ctypes.data, 0, None, None, 0.0, r.twist_deg, np.pi / 180.0, twist.ctypes.data)
    for mine, theirs in ((x, sim.x), (wl, sim.w_lift), (wd, sim.w_drag), (chord, sim.chord)):
        np.testing.assert_array_equal(mine, theirs)
    np.testing.assert_allclose(twist, sim.twist, rtol=1e-15)

    class Config(ctypes.Structure):
        _fields_ = [
            (
                name,
                ctypes.c_int
                if name in ("inflow_model", "flap_check", "continuous", "hub_motion")
                else ctypes.c_double,
            )
            for name in (
                "radius_ft cutout_ft tip_loss hinge_offset_ft flap_inertia_slugft2 blade_weight_moment_lbft "
                "polar_inertia_slugft2 g_fts2 dt_s inflow_model relaxation_time_s flap_limit_deg "
                "flap_hard_limit_deg steady_rpm_band steady_window_s t_max_s min_rpm max_rpm flap_check "
                "continuous hub_motion"
            ).split()
        ]

    conf = Config(
        r.radius_ft,
        r.cutout_ft,
        r.tip_loss,
        r.hinge_offset_ft,
        r.flap_inertia_slugft2,
        r.blade_weight_moment_lbft,
        r.polar_inertia_slugft2,
        G_FTS2,
        c.dt_s,
        layout.INFLOW_CODES[cfg.inflow.model],
        cfg.inflow.relaxation_time_s,
        c.flap_limit_deg,
        c.flap_hard_limit_deg,
        c.steady_rpm_band,
        c.steady_window_s,
        c.t_max_s,
        c.min_rpm,
        c.max_rpm,
        layout.FLAP_CHECK_CODES[c.flap_check],
        1,
        0,
    )
    p = np.empty(layout.N_PARAMS)
    lib.tsm_params(ctypes.byref(conf), p.ctypes.data)
    np.testing.assert_array_equal(p, sim.params)
    u = np.empty(layout.N_INPUTS)
    air = cfg.air
    lib.tsm_inputs(1.5, 0.5, -2.0, 6.0, 300.0, air.density_slugft3, air.speed_of_sound_fts, u.ctypes.data)
    np.testing.assert_array_equal(u, sim.inputs[0])
    s, beta, beta_dot = np.ones(layout.N_STATE), np.ones(r.blades), np.ones(r.blades)
    ring = np.ones((layout.N_RING, layout.N_RING_FIELDS))
    lib.tsm_reset(
        c.initial_rpm, r.blades, s.ctypes.data, beta.ctypes.data, beta_dot.ctypes.data, ring.ctypes.data
    )
    np.testing.assert_array_equal(s, sim.state[0])  # NaN where Simulation.reset puts NaN
    assert not beta.any() and not beta_dot.any() and not ring.any()


def test_arrays_of_the_wrong_shape_are_refused_before_the_kernel_sees_them():
    sim = Simulation([CaseInputs(2.0, 0.0, 10.0, 200.0)], load_config())
    sim.advance(0.01)
    bound = tsm.bound(sim.blades, *sim.kernel_args())
    with pytest.raises(ValueError, match="beta"):
        kernel.march(
            sim.params,
            sim.inputs,
            sim.state,
            sim.beta[:, :2].copy(),
            sim.beta_dot,
            sim.ring,
            np.ones(1),
            bound,
        )
    with pytest.raises(ValueError, match="state"):
        kernel.march(
            sim.params,
            sim.inputs,
            sim.state.astype(np.float32),
            sim.beta,
            sim.beta_dot,
            sim.ring,
            np.ones(1),
            bound,
        )
    sim.advance(0.02)  # nothing was marched by the refused calls
    assert sim.state[0, tsm.S_T] == pytest.approx(0.02)


def test_marching_other_arrays_after_kept_ones_checks_them_afresh():
    """march keeps the checked pointers of the arrays it was last given (Bound.checked): a call
    with any other array must be checked again, and refused if wrong, after a kept call."""
    sim = Simulation([CaseInputs(2.0, 0.0, 10.0, 200.0)], load_config())
    bound = tsm.bound(sim.blades, *sim.kernel_args())
    t_stop = np.full(1, 0.01)
    arrays = [sim.params, sim.inputs, sim.state, sim.beta, sim.beta_dot, sim.ring, t_stop]
    kernel.march(*arrays, bound)
    kernel.march(*arrays, bound)  # the kept pointers: t_stop reached, nothing more marched
    assert sim.state[0, tsm.S_STEPS] == 10
    with pytest.raises(ValueError, match="beta_dot"):
        kernel.march(*arrays[:4], sim.beta_dot[:, ::2], *arrays[5:], bound)
    other = sim.state.copy()  # a new state array is marched, not the kept one
    t_stop[0] = 0.02
    kernel.march(*arrays[:2], other, *arrays[3:], bound)
    assert other[0, tsm.S_STEPS] == 20 and sim.state[0, tsm.S_STEPS] == 10


def test_c_equals_numpy_with_more_elements_than_one_lookup_pass():
    """The uniform-grid lookup reads elements in passes of 128: 300 elements take three."""
    cfg = load_config().replace(numerics={"elements": 300}, criteria=LOOSE)
    runs = _both([CaseInputs(-6.0, -8.0, 4.0, 600.0)], cfg, [0.2], continuous=True)
    (c, om_c), (n, om_n) = runs["c"], runs["numpy"]
    np.testing.assert_allclose(om_c, om_n, rtol=1e-12, atol=0)
    np.testing.assert_allclose(c.beta, n.beta, rtol=0, atol=1e-12)
    assert c.state[0, tsm.S_N_CLAMPED] == n.state[0, tsm.S_N_CLAMPED] > 0


def test_c_state_save_and_restore_reproduce_the_trajectory():
    """tsm_state_save / tsm_state_restore (what a standalone FMU serialises): back to the saved
    state, the same steps give the same bits."""
    lib = kernel.lib()
    sim = Simulation([CaseInputs(0.0, -6.0, 10.0, 400.0)], load_config(), continuous=True)
    sim.advance(1.0)
    b = sim.blades
    buf = np.empty(lib.tsm_state_size(b))
    assert buf.size == layout.N_STATE + 2 * b + layout.N_RING * layout.N_RING_FIELDS
    rows = (sim.state, sim.beta, sim.beta_dot, sim.ring)
    lib.tsm_state_save(b, *(a.ctypes.data for a in rows), buf.ctypes.data)
    sim.advance(2.0)
    first = [a.copy() for a in rows]
    lib.tsm_state_restore(b, buf.ctypes.data, *(a.ctypes.data for a in rows))
    assert sim.state[0, tsm.S_T] == pytest.approx(1.0)
    sim.advance(2.0)
    for a, f in zip(rows, first):
        assert a.tobytes() == f.tobytes()
