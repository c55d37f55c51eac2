"""The native FMU AutorotatingRotorNative (C, no Python inside) in four hosts:

* a small C host (tests/fmu_host.c: dlopen with RTLD_NOW | RTLD_LOCAL, the FMI 2.0 calls) in an
  empty environment: the numbers of fmpy on the same FMU, bit for bit; 100 load / instantiate /
  step / free / unload cycles in one process with flat memory; FMU state get/set and
  serialisation that reproduce the trajectory exactly;
* fmpy: validate clean; the engine's numbers; bad input answered with fmi2Discard and a message
  naming the variable and value; fmpy compiles the FMU from its sources/ and gets the same bits;
* OSP libcosim (libcosimpy) imports and runs it;
* the fmpy batch runner (rotor_fmu.fmu.batch) with stop_at_verdict gives the engine's verdicts.

Rotors: the seed rotor with the NACA 0012 table (read in C: the kernel's arrays bit for bit those
of the Python engine), and the linear-section test rotor of tests/test_fmu_hosts.py.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

fmpy = pytest.importorskip("fmpy")

from rotor_fmu.fmu import native as fmu_native  # noqa: E402
from rotor_fmu.fmu.batch import capturing_callbacks, run_fmu_cases  # noqa: E402
from rotor_fmu.fmu.variables import BY_NAME, NATIVE_MODEL_NAME, VERDICT_CODES, native_guid  # noqa: E402
from rotor_fmu.rotor import load_config  # noqa: E402
from rotor_fmu.simulation import CaseInputs, Simulation, run_case  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
HOST_C = Path(__file__).resolve().parent / "fmu_host.c"
LINEAR_ROTOR = {
    'table = "tables/naca0012.c81"': "linear = { lift_slope_per_rad = 5.73, drag = 0.012 }",
    "polar_inertia_slugft2 = 2070.0": "polar_inertia_slugft2 = 300.0",
    "steady_window_s = 3.0": "steady_window_s = 1.0",
    "t_max_s = 120.0": "t_max_s = 20.0",
}
OUT = ["rpm", "thrust", "thrust_avg", "lift", "drag", "beta_1", "a1", "hub_Fx", "hub_My", "CT", "mu"]


def vr(name: str) -> int:
    return BY_NAME[name].value_reference


@pytest.fixture(scope="module")
def seed_fmu(tmp_path_factory) -> Path:
    return fmu_native.build_native_fmu(tmp_path_factory.mktemp("native"), cfg=load_config())


@pytest.fixture(scope="module")
def linear_rotor(tmp_path_factory) -> Path:
    text = (REPO / "rotor_fmu" / "data" / "seed_rotor.toml").read_text()
    for old, new in LINEAR_ROTOR.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path_factory.mktemp("rotor") / "linear_rotor.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def linear_fmu(linear_rotor, tmp_path_factory) -> Path:
    return fmu_native.build_native_fmu(tmp_path_factory.mktemp("native_linear"), rotor_file=linear_rotor)


@pytest.fixture(scope="module")
def unpacked(seed_fmu, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("unpacked")
    with zipfile.ZipFile(seed_fmu) as z:
        z.extractall(d)
    return d


@pytest.fixture(scope="module")
def host(unpacked, tmp_path_factory) -> Path:
    """tests/fmu_host.c compiled against the FMI headers the FMU ships."""
    exe = tmp_path_factory.mktemp("host") / "fmu_host"
    cc = os.environ.get("CC", "cc")
    cmd = [
        cc,
        "-std=c99",
        "-O2",
        "-Wall",
        "-Wextra",
        f"-I{unpacked / 'sources'}",
        str(HOST_C),
        "-ldl",
        "-o",
        str(exe),
    ]
    run = subprocess.run(cmd, capture_output=True, text=True)
    assert run.returncode == 0 and not run.stderr, run.stderr
    return exe


def run_host(host: Path, unpacked: Path, *args: str, timeout: float = 300) -> dict:
    """The C host in an empty environment (no PYTHON*, no LD_PRELOAD, no PATH): its outputs by
    value reference, its log lines, step statuses, other key/value lines."""
    lib = unpacked / "binaries" / "linux64" / f"{NATIVE_MODEL_NAME}.so"
    cmd = [str(host), "-l", str(lib), "-r", (unpacked / "resources").as_uri(), "-g", native_guid(), *args]
    run = subprocess.run(cmd, capture_output=True, text=True, env={}, timeout=timeout)
    got = {"rc": run.returncode, "stderr": run.stderr, "log": [], "status": [], "rss": [], "out": {}}
    for line in run.stdout.splitlines():
        key, _, rest = line.partition(" ")
        if key == "log":
            got["log"].append(rest)
        elif key == "status":
            got["status"].append(rest)
        elif key == "rss":
            got["rss"].append(int(rest.split()[1]))
        elif key in ("out", "a", "b", "c"):
            ref, value = rest.split()
            got.setdefault(key if key != "out" else "out", {})[int(ref)] = float(value)
        else:
            got[key] = float(rest) if rest else None
    return got


def outputs_args(names=OUT) -> list[str]:
    args = []
    for n in names:
        args += ["-o", str(vr(n))]
    return args + ["-b", str(vr("steady")), "-b", str(vr("diverged")), "-i", str(vr("verdict"))]


def fmpy_run(fmu: Path, stop: float, step: float = 0.01, start: dict | None = None, names=OUT):
    res = fmpy.simulate_fmu(
        str(fmu), stop_time=stop, step_size=step, output_interval=step, start_values=start or {}, output=names
    )
    return {n: float(res[n][-1]) for n in names}


# ---------------------------------------------------------------- the FMU itself
def test_fmpy_validate_is_clean(seed_fmu, linear_fmu):
    from fmpy.validation import validate_fmu

    for path in (seed_fmu, linear_fmu):
        assert validate_fmu(str(path)) == []


def test_model_description_lists_every_source_and_the_table_variables(seed_fmu):
    md = fmpy.read_model_description(str(seed_fmu))
    assert md.coSimulation.modelIdentifier == NATIVE_MODEL_NAME and md.guid == native_guid()
    listed = set(md.buildConfigurations[0].sourceFileSets[0].sourceFiles)
    with zipfile.ZipFile(seed_fmu) as z:
        names = z.namelist()
    shipped_c = {n.split("/", 1)[1] for n in names if n.startswith("sources/") and n.endswith(".c")}
    assert listed == shipped_c and "tsm_kernel.c" in listed
    assert {"resources/parameters.txt", "resources/tables/naca0012.c81"} <= set(names)
    assert "sources/c81_section.c" in names  # the C81 table is read in C
    assert [(v.name, v.valueReference, v.causality) for v in md.modelVariables] == [
        (v.name, v.value_reference, v.causality) for v in BY_NAME.values()
    ]
    units = {v.name: v.unit for v in md.modelVariables if v.type == "Real"}
    assert units["rpm"] == "rpm" and units["thrust"] == "lbf" and units["rho"] == "slug/ft3"
    assert md.defaultExperiment.stopTime == "100.0" and md.defaultExperiment.stepSize == "0.01"
    # no Python in the binary: it needs only the C library and libm
    lib = next(n for n in names if n.endswith(".so"))
    with zipfile.ZipFile(seed_fmu) as z:
        data = z.read(lib)
    assert b"libpython" not in data and b"Py_" not in data


# ---------------------------------------------------------------- the C host
def test_c_host_in_an_empty_environment_gets_the_numbers_of_fmpy_and_the_engine(host, unpacked, seed_fmu):
    args = ["-t", "3", "-h", "0.01", "-s", f"{vr('theta0')}=1.5", "-s", f"{vr('V')}=230"]
    got = run_host(host, unpacked, *args, *outputs_args())
    assert got["rc"] == 0 and got["failures"] == 0, got
    ref = fmpy_run(seed_fmu, 3.0, start={"theta0": 1.5, "V": 230.0})
    for n in OUT:
        assert got["out"][vr(n)] == ref[n], n  # the same binary, the same bits
    pairs = (("rpm", "rpm"), ("thrust", "thrust_lbf"), ("thrust_avg", "thrust_avg_lbf"), ("a1", "a1_deg"))
    pairs += (("hub_My", "hub_my_lbft"), ("lift", "lift_lbf"))
    for kernel in ("c", "numpy"):
        sim = Simulation([CaseInputs(1.5, 0.0, 10.0, 230.0)], load_config(), continuous=True, kernel=kernel)
        for k in range(1, 301):
            sim.advance(k * 0.01)
        inst = sim.instantaneous(0)
        # the engine's C kernel: the same code and flags, the same bits; its numpy oracle: to rounding
        rel = 0.0 if kernel == "c" else 1e-9
        for n, key in pairs:
            assert got["out"][vr(n)] == pytest.approx(inst[key], rel=rel, abs=0.0), (kernel, n)
        assert got["out"][vr("beta_1")] == pytest.approx(inst["beta_deg"][0], rel=rel, abs=0.0), kernel


def test_100_load_instantiate_step_free_unload_cycles_with_flat_memory(host, unpacked):
    got = run_host(host, unpacked, "-m", "cycles", "-n", "100", "-t", "0.2", "-h", "0.01", *outputs_args())
    assert got["rc"] == 0 and got["failures"] == 0 and got["stderr"] == "", got
    rss = got["rss"]
    assert len(rss) == 100
    # after the first ten cycles (allocator and loader warm), memory does not grow: a leak of one
    # instance's engine (~300 kB with the table) per cycle would add tens of MB
    assert max(rss[10:]) - rss[10] < 1024, rss
    one = run_host(host, unpacked, "-t", "0.2", "-h", "0.01", *outputs_args())
    assert got["out"] == one["out"]


def test_fmu_state_get_set_and_serialisation_reproduce_the_trajectory(host, unpacked):
    got = run_host(host, unpacked, "-m", "state", "-k", "1.0", "-t", "2.0", "-h", "0.01", *outputs_args())
    assert got["rc"] == 0 and got["failures"] == 0, got
    assert got["a"] == got["b"] == got["c"]  # the same instance, and a second fresh one
    assert got["a"][vr("rpm")] != pytest.approx(470.0, abs=1e-3)  # it did march


def test_bad_input_is_a_discard_naming_the_variable_and_value(host, unpacked):
    got = run_host(host, unpacked, "-t", "0.05", "-h", "0.01", "-s", f"{vr('V')}=-1", *outputs_args())
    assert got["rc"] == 0 and got["failures"] == 0  # discard is an answer, not a failure
    assert len(got["status"]) == 5 and all(s.endswith(" 2") for s in got["status"])  # fmi2Discard
    assert any("input V = -1 ft/s: allowed V >= 0 ft/s" in line for line in got["log"]), got["log"]
    assert got["out"][vr("rpm")] == pytest.approx(470.0, abs=1e-9)  # nothing marched


HUB = {"p_hub": 0.2, "q_hub": -0.3}  # rad/s: a rolling and pitching airframe
STEP_OUT = [f"{n}_step" for n in ("thrust", "hub_Fx", "hub_Fy", "hub_Fz", "hub_Mx", "hub_My", "hub_Mz")]


def _engine_on_a_moving_hub(kernel: str, stop_s: float = 1.0, step_s: float = 0.01) -> dict:
    """The engine (hub_motion) through the host's communication steps: its instantaneous and
    step-averaged outputs at the end, by FMU name."""
    sim = Simulation(
        [CaseInputs(1.5, 0.0, 10.0, 230.0)], load_config(), continuous=True, kernel=kernel, hub_motion=True
    )
    sim.set_hub_rates(0, HUB["p_hub"], HUB["q_hub"])
    for k in range(1, round(stop_s / step_s) + 1):
        sim.advance(k * step_s)
    inst = sim.instantaneous(0)
    out = {n: inst[key] for n, key in (("rpm", "rpm"), ("thrust", "thrust_lbf"), ("hub_My", "hub_my_lbft"))}
    out["beta_1"] = inst["beta_deg"][0]
    means = sim.step_means(0)
    out.update({n: means[BY_NAME[n].key] for n in STEP_OUT})
    return out


def test_c_host_moving_hub_and_step_means_are_the_engines(host, unpacked):
    """hub_motion = true with hub rates p_hub, q_hub: the engine's flapping and its loads averaged
    over the last communication step -- the C kernel's bits, the numpy oracle's to 1e-9 -- and not
    the fixed hub's nor the last instantaneous values."""
    names = ["rpm", "thrust", "hub_My", "beta_1", *STEP_OUT]
    rates = ["-s", f"{vr('p_hub')}={HUB['p_hub']}", "-s", f"{vr('q_hub')}={HUB['q_hub']}"]
    common = ["-t", "1", "-h", "0.01", "-s", f"{vr('theta0')}=1.5", "-s", f"{vr('V')}=230"]
    got = run_host(host, unpacked, *common, *rates, "-B", f"{vr('hub_motion')}=1", *outputs_args(names))
    assert got["rc"] == 0 and got["failures"] == 0 and got["status"] == [], got
    out = {n: got["out"][vr(n)] for n in names}
    for kernel in ("c", "numpy"):
        ref = _engine_on_a_moving_hub(kernel)
        scale = max(abs(ref[n]) for n in STEP_OUT)
        for n in names:
            if kernel == "c":
                assert out[n] == ref[n], (kernel, n)
            else:
                assert out[n] == pytest.approx(ref[n], rel=1e-9, abs=1e-9 * scale), (kernel, n)
    assert out["hub_Mz_step"] == 0.0
    assert abs(out["thrust_step"] - out["thrust"]) > 1.0  # a mean over the step, not the last value
    fixed = run_host(host, unpacked, *common, *outputs_args(names))
    assert abs(fixed["out"][vr("hub_My_step")] - out["hub_My_step"]) > 10.0  # the hub's motion is felt
    # the FMU state holds the rates and the step accumulators: a restored run repeats the bits
    state = run_host(
        host,
        unpacked,
        "-m",
        "state",
        "-k",
        "0.5",
        *common,
        *rates,
        "-B",
        f"{vr('hub_motion')}=1",
        *outputs_args(names),
    )
    assert state["rc"] == 0 and state["failures"] == 0, state
    assert state["a"] == state["b"] and state["a"][vr("hub_My_step")] == out["hub_My_step"]


def test_c_host_hub_rates_without_hub_motion_are_a_discard_naming_them(host, unpacked):
    """The seed's eq. 1 (hub_motion = false, the default) has no shaft rates: a nonzero p_hub or
    q_hub discards the step with the pythonfmu FMU's message, and nothing marches."""
    got = run_host(host, unpacked, "-t", "0.03", "-h", "0.01", "-s", f"{vr('q_hub')}=0.1", *outputs_args())
    assert got["rc"] == 0 and got["failures"] == 0
    assert len(got["status"]) == 3 and all(s.endswith(" 2") for s in got["status"])  # fmi2Discard
    message = "p_hub, q_hub = 0, 0.1 rad/s need the parameter hub_motion = true"
    assert any(message in line for line in got["log"]), got["log"]
    assert got["out"][vr("rpm")] == pytest.approx(470.0, abs=1e-9)


# ---------------------------------------------------------------- fmpy
def status(call, *args) -> int:
    """The fmi2Status of a call through fmpy (which raises on a status above warning)."""
    from fmpy.fmi1 import FMICallException

    try:
        call(*args)
    except FMICallException as exc:
        return int(re.search(r"status (\d)", str(exc)).group(1))
    return 0


def _slave(fmu: Path, messages: list):
    from fmpy.fmi2 import FMU2Slave

    md = fmpy.read_model_description(str(fmu))
    unzip = fmpy.extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=NATIVE_MODEL_NAME, instanceName="s")
    slave.instantiate(callbacks=capturing_callbacks(messages))
    return slave, unzip


@pytest.mark.parametrize(
    "name, value, message",
    [
        ("V", float("nan"), "input V = nan ft/s: expected a finite number"),
        ("theta0", float("inf"), "input theta0 = inf deg: expected a finite number"),
        ("rho", 0.0, "input rho = 0 slug/ft3: allowed rho > 0 slug/ft3"),
        ("alpha_s", 120.0, "input alpha_s = 120 deg: allowed -90 .. 90 deg"),
    ],
)
def test_fmpy_bad_inputs_are_discarded_with_the_pythonfmu_fmus_message(linear_fmu, name, value, message):
    from fmpy.fmi2 import fmi2Discard, fmi2OK

    messages = []
    slave, unzip = _slave(linear_fmu, messages)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.doStep(0.0, 0.01)
        rpm = slave.getReal([vr("rpm")])[0]
        slave.setReal([vr(name)], [value])
        assert status(slave.doStep, 0.01, 0.01) == fmi2Discard
        assert any(
            m == (fmi2Discard, "logStatusDiscard", f"step at t = 0.01 s discarded: {message}")
            for m in messages
        )
        assert slave.getReal([vr("rpm")])[0] == rpm  # the state is as before
        good = {"V": 200.0, "theta0": 0.0, "rho": 0.00232, "alpha_s": 10.0}[name]
        slave.setReal([vr(name)], [good])
        assert status(slave.doStep, 0.01, 0.01) == fmi2OK
    finally:
        slave.terminate()
        slave.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)


def test_fmpy_bad_parameter_is_an_error_at_initialisation_naming_it(linear_fmu):
    from fmpy.fmi2 import fmi2Error

    messages = []
    slave, unzip = _slave(linear_fmu, messages)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        # an output cannot be set; an unknown value reference is an error, not a crash
        assert status(slave.setReal, [vr("rpm")], [1.0]) == fmi2Error
        assert any("variable rpm is an output: it cannot be set" in m[2] for m in messages)
        assert status(slave.getReal, [9999]) == fmi2Error
        assert any("no variable with value reference 9999" in m[2] for m in messages)
        slave.setReal([vr("criteria.dt_s")], [0.5])
        assert status(slave.exitInitializationMode) == fmi2Error
        assert any("criteria.dt_s = 0.5: allowed 0 < dt_s <= 0.01 s" in m[2] for m in messages), messages
        assert status(slave.doStep, 0.0, 0.01) == fmi2Error  # the error state, until a reset
        slave.reset()  # back to the start values: initialises and steps
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.doStep(0.0, 0.01)
        assert slave.getReal([vr("criteria.dt_s")]) == [0.001]
    finally:
        slave.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)


def test_mach_beyond_the_table_discards_unless_clamped(seed_fmu):
    """Speed of sound 500 ft/s: the advancing tip is near Mach 2, beyond the table's last Mach."""
    from fmpy.fmi2 import fmi2Discard, fmi2OK

    for clamp in (False, True):
        messages = []
        slave, unzip = _slave(seed_fmu, messages)
        try:
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.setBoolean([vr("clamp_mach")], [clamp])
            slave.exitInitializationMode()
            slave.setReal([vr("speed_of_sound")], [500.0])
            st = status(slave.doStep, 0.0, 0.01)
            clamped = slave.getInteger([vr("mach_clamped")])[0]
            if clamp:
                assert st == fmi2OK and clamped > 0
            else:
                assert st == fmi2Discard and clamped == 0
                assert any("Mach number beyond the airfoil table" in m[2] for m in messages)
        finally:
            slave.terminate()
            slave.freeInstance()
            shutil.rmtree(unzip, ignore_errors=True)


def test_fmpy_compiles_the_fmu_from_its_sources_and_gets_the_same_numbers(seed_fmu, tmp_path):
    from fmpy.build import build_platform_binary
    from fmpy.util import create_zip_archive

    if shutil.which("cmake") is None and not (Path(os.sys.executable).parent / "cmake").exists():
        pytest.fail("cmake (a dependency of fmpy) is not installed")
    unzip = tmp_path / "unzipped"
    fmpy.extract(str(seed_fmu), unzipdir=str(unzip))
    (unzip / "binaries" / "linux64" / f"{NATIVE_MODEL_NAME}.so").unlink()
    env_path = os.environ.get("PATH", "")
    os.environ["PATH"] = str(Path(os.sys.executable).parent) + os.pathsep + env_path
    try:
        (tmp_path / "build").mkdir()
        build_platform_binary(str(unzip), build_dir=str(tmp_path / "build"))
    finally:
        os.environ["PATH"] = env_path
    rebuilt = tmp_path / "rebuilt.fmu"
    create_zip_archive(str(rebuilt), str(unzip))
    start = {"theta0": 1.5, "V": 230.0}
    assert fmpy_run(rebuilt, 1.0, start=start) == fmpy_run(seed_fmu, 1.0, start=start)


def test_fmpy_moving_hub_and_step_means_are_the_engines(seed_fmu):
    """fmpy on the native FMU with hub_motion and the hub rates as start values: the C kernel's
    bits for the flapping and the step-averaged loads."""
    names = ["rpm", "beta_1", *STEP_OUT]
    got = fmpy_run(seed_fmu, 1.0, start={"theta0": 1.5, "V": 230.0, "hub_motion": True, **HUB}, names=names)
    ref = _engine_on_a_moving_hub("c")
    for n in names:
        assert got[n] == ref[n], n


# ---------------------------------------------------------------- other hosts
def test_libcosim_imports_and_runs_the_native_fmu(seed_fmu):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_step_size(step_size=10_000_000)  # 10 ms, in ns
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(seed_fmu), instance_name="rotor"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.real_initial_value(index, refs["theta0"], 1.5)
    assert execution.real_initial_value(index, refs["V"], 230.0)
    assert execution.simulate_until(target_time=1_000_000_000)  # 1 s
    names = ["rpm", "thrust", "thrust_avg", "beta_1"]
    got = dict(zip(names, observer.last_real_values(index, [refs[n] for n in names]), strict=True))
    ref = fmpy_run(seed_fmu, 1.0, start={"theta0": 1.5, "V": 230.0}, names=names)
    for n in names:
        assert got[n] == ref[n], n


def test_batch_runner_with_stop_at_verdict_gives_the_engines_verdicts(linear_fmu, linear_rotor):
    """fmu_batch on the native FMU: flap divergence, steady and rotor stall at the engine's times."""
    cfg = load_config(linear_rotor)
    cases = [CaseInputs(t, 0.0, 10.0, 200.0) for t in (6.0, 2.0, -6.0)]
    rows = run_fmu_cases(linear_fmu, cases, scheduler="synchronous")
    for case, row in zip(cases, rows, strict=True):
        ref = run_case(case, cfg)
        assert row["status"] == ref.status, (case, row["status"], ref.status)
        assert VERDICT_CODES[row["status"]] in (1, 2, 3)
        # the verdict shows at the first communication point at or after the engine's verdict
        assert ref.t_verdict_s <= row["t_verdict_s"] < ref.t_verdict_s + 0.01 + 1e-9, (row, ref)
        if ref.status == "steady":
            assert row["rpm"] == pytest.approx(ref.omega_rpm, rel=1e-9)
        assert math.isfinite(row["rpm"])


def test_flight_harness_fmu_backend_flies_the_native_fmu_as_the_native_engine(seed_fmu):
    """integration.harness.FmuRotor on the native FMU: 2 s of the same inputs give the outputs of
    the engine backend (NativeRotor) to rounding, with the Mach clamp both use."""
    from integration.harness import FmuRotor, NativeRotor, RotorInputs

    u = RotorInputs(1.0, -2.0, 0.0, 8.0, 250.0, 0.00232, 1116.4)
    backends = [FmuRotor(seed_fmu), NativeRotor(load_config())]
    last = []
    for b in backends:
        b.start(u)
        for _ in range(200):
            out = b.step(u, 0.01)
        b.close()
        last.append(out)
    fmu_out, engine_out = last
    for field in ("rpm", "thrust_lbf", "hub_fx_lbf", "hub_my_lbft", "beta_1_deg"):
        assert getattr(fmu_out, field) == pytest.approx(getattr(engine_out, field), rel=1e-9, abs=1e-9), field
    assert fmu_out.steady == engine_out.steady and not fmu_out.diverged


def test_flight_harness_fmu_backend_on_a_moving_hub_is_the_native_engine(seed_fmu):
    """FmuRotor on the native FMU with hub rates that change every step (hub_motion, as the flight
    flies it): the step-averaged loads the harness applies equal the engine backend's to rounding."""
    from integration.harness import FmuRotor, NativeRotor, RotorInputs

    backends = [FmuRotor(seed_fmu), NativeRotor(load_config())]
    fields = ("rpm", "beta_1_deg", "thrust_step_lbf", "hub_fx_step_lbf", "hub_fz_step_lbf")
    fields += ("hub_mx_step_lbft", "hub_my_step_lbft")
    last = []
    for b in backends:
        assert b.hub_motion
        u = RotorInputs(1.0, -2.0, 0.0, 8.0, 250.0, 0.00232, 1116.4)
        b.start(u)
        for k in range(100):
            u = RotorInputs(1.0, -2.0, 0.0, 8.0, 250.0, 0.00232, 1116.4, 0.2 * math.sin(0.1 * k), -0.1)
            out = b.step(u, 0.01)
        b.close()
        last.append(out)
    fmu_out, engine_out = last
    for field in fields:
        assert getattr(fmu_out, field) == pytest.approx(getattr(engine_out, field), rel=1e-9, abs=1e-6), field


def test_win64_binary_exports_what_the_linux64_one_does(seed_fmu, tmp_path):
    """Built with Debian's mingw-w64 when installed (make win64-toolchain); not run on Windows."""
    if not fmu_native.have_mingw():
        pytest.skip("the mingw-w64 cross-compiler is not installed (make win64-toolchain)")
    objdump, nm = "x86_64-w64-mingw32-objdump", shutil.which("nm")
    with zipfile.ZipFile(seed_fmu) as z:
        z.extractall(tmp_path)
    dll = tmp_path / "binaries" / "win64" / f"{NATIVE_MODEL_NAME}.dll"
    so = tmp_path / "binaries" / "linux64" / f"{NATIVE_MODEL_NAME}.so"
    assert dll.is_file()
    table = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    win = set(re.findall(r"\]\s+(fmi2\w+)", table))
    imports = set(re.findall(r"DLL Name: (\S+)", table))
    lin = {
        line.split()[-1]
        for line in subprocess.run(
            [nm, "-D", "--defined-only", str(so)], capture_output=True, text=True
        ).stdout.splitlines()
    }
    assert win == {s for s in lin if s.startswith("fmi2")} and len(win) == 34
    assert imports <= {"KERNEL32.dll", "msvcrt.dll"}, imports


# ---------------------------------------------------------------- the C81 table read in C
def _irregular_c81(path: Path) -> Path:
    """A 0..180 deg table (mirrored when read) on grids with no uniform grid of <= 4000 points, its
    CD and CM blocks on other grids than CL: the reader's general path."""
    import numpy as np

    from rotor_fmu.c81 import C81Airfoil, C81Block, write_c81

    alpha = np.array([0.0, 0.00123, 2.7, 7.25, 12.0, 15.5, 21.0, 45.0, 90.0, 135.0, 180.0])
    mach = np.array([0.0, 0.33, 0.57, 0.8, 1.15])
    cl = np.array([[np.sin(2 * np.radians(a)) * (1 + 0.1 * m) for m in mach] for a in alpha]).round(4)
    cd = np.array([[0.008 + 1.2 * np.sin(np.radians(a)) ** 2 + 0.01 * m for m in mach] for a in alpha])
    cd_block = C81Block(alpha[::2].copy(), mach[1:].copy(), cd[::2, 1:].round(4))
    cm_block = C81Block(np.array([0.0, 10.0, 90.0, 180.0]), np.array([0.2, 0.9]), np.zeros((4, 2)))
    write_c81(path, C81Airfoil(name="irregular test", cl=C81Block(alpha, mach, cl), cd=cd_block, cm=cm_block))
    return path


@pytest.fixture(scope="module")
def c81_dump(unpacked, tmp_path_factory) -> Path:
    exe = tmp_path_factory.mktemp("dump") / "c81_dump"
    src = unpacked / "sources"
    cmd = [os.environ.get("CC", "cc"), "-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", f"-I{src}"]
    cmd += [str(HOST_C.parent / "c81_dump.c"), str(src / "c81_section.c"), "-lm", "-o", str(exe)]
    run = subprocess.run(cmd, capture_output=True, text=True)
    assert run.returncode == 0 and not run.stderr, run.stderr
    return exe


@pytest.mark.parametrize("table", ["tables/naca0012.c81", "tables/naca0012_v1.c81", "irregular"])
def test_c81_read_in_c_gives_the_engines_kernel_arrays_bit_for_bit(c81_dump, table, tmp_path):
    import numpy as np

    from rotor_fmu.airfoil import load_table

    path = _irregular_c81(tmp_path / "irregular.c81") if table == "irregular" else REPO / table
    out = subprocess.run(
        [str(c81_dump), str(path)], capture_output=True, text=True, check=True
    ).stdout.split()
    kind, n_alpha, n_mach = (int(x) for x in out[:3])
    got = np.array([float(x) for x in out[3:]])
    ref = load_table(path).kernel_args()
    assert (kind, n_alpha, n_mach) == (ref[0], len(ref[3]), len(ref[4]))
    assert kind == (0 if table == "irregular" else 2)  # general and uniform-grid paths
    want = np.concatenate(ref[3:7])
    assert got.shape == want.shape and np.array_equal(got.view(np.int64), want.view(np.int64))


def test_a_table_swapped_by_the_airfoil_table_parameter_gives_the_engines_numbers(seed_fmu, tmp_path):
    """airfoil.table set to another C81 file (an absolute path): the native FMU runs on it as the
    engine does with that table; a malformed one is an error at initialisation naming its line."""
    import dataclasses

    table = _irregular_c81(tmp_path / "irregular.c81")
    start = {"airfoil.table": str(table), "clamp_mach": True}
    got = fmpy_run(seed_fmu, 1.0, start=start)
    cfg = load_config()
    cfg = dataclasses.replace(cfg, airfoil=dataclasses.replace(cfg.airfoil, table=str(table)))
    sim = Simulation([CaseInputs(0.0, 0.0, 10.0, 200.0)], cfg, continuous=True)
    for k in range(1, 101):
        sim.advance(k * 0.01)
    inst = sim.instantaneous(0)
    assert got["rpm"] == inst["rpm"] and got["thrust"] == inst["thrust_lbf"]
    assert got["rpm"] != fmpy_run(seed_fmu, 1.0)["rpm"]  # another table, another rotor

    bad = tmp_path / "bad.c81"
    lines = table.read_text().splitlines()
    lines[3] = lines[3][:14] + "  x.yz" + lines[3][20:]
    bad.write_text("\n".join(lines) + "\n")
    messages = []
    slave, unzip = _slave(seed_fmu, messages)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setString([vr("airfoil.table")], [str(bad)])
        assert status(slave.exitInitializationMode) == 3  # fmi2Error
        assert any(
            f"{bad}, line 4: cannot read a finite number from columns 15-21" in m[2] for m in messages
        ), messages
    finally:
        slave.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)


def test_build_fmu_only_native_writes_the_native_fmu_alone(tmp_path, capsys):
    """`rotor-fmu build-fmu --only native`: the native FMU only (it needs no pythonfmu), valid."""
    import fmpy
    from fmpy.validation import validate_fmu

    import rotor_fmu.cli

    assert rotor_fmu.cli.main(["build-fmu", "--out", str(tmp_path), "--only", "native"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["AutorotatingRotorNative.fmu"]
    assert validate_fmu(str(tmp_path / "AutorotatingRotorNative.fmu")) == []
    assert fmpy.read_model_description(str(tmp_path / "AutorotatingRotorNative.fmu")).modelName
