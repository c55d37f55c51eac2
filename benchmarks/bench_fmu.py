"""Speed of the AutorotatingRotor FMU: real-time factor and instantiation time.

    .venv/bin/python benchmarks/bench_fmu.py [--seconds 100] [--rotor FILE.toml] [--linear]

Runs the default case (theta0 = 0, B1 = 0, alpha_s = 10 deg, V = 200 ft/s) of the seed rotor
(Table 1, the NACA 0012 table; --linear: the linear section) with the engine's dt = 1e-3 s
and a 10 ms communication step, and reports in the same run:

* the engine alone (Simulation.advance every 10 ms): its real-time factor;
* an fmpy FMU2Slave loop (doStep, then getReal of every Real output; and of the design card's
  five: Omega, thrust, lift, drag, torque): the real-time factor;
* fmpy.simulate_fmu (output every 10 ms, every output recorded; and the five): the real-time factor;
* the same through a pythonfmu FMU with the same variables and no physics (do_step returns at
  once): what fmpy and pythonfmu cost by themselves, the floor under any pythonfmu FMU;
* instantiation (fmi2Instantiate to the end of fmi2ExitInitializationMode): a second instance in
  the same process; the first instance in a fresh process (the FMU's code cache filled); and the
  first instance in a fresh process with an empty FMU code cache (its rotor_fmu copied out first);

and for the native FMU (AutorotatingRotorNative, C, no Python; --native: only these rows):

* the C host of the tests (tests/fmu_host.c: dlopen, doStep, getReal of the design card's five
  every 10 ms) in an empty environment: the real-time factor, and its first instance in a fresh
  process (dlopen + instantiate + initialise + first step);
* an fmpy FMU2Slave loop on the native FMU (doStep + getReal of the five) and its first instance
  in a fresh Python process.

Real-time factor = simulated seconds / elapsed seconds, on the wall clock and on this process's CPU
time (time.process_time: what an idle core would give when other jobs share the machine).
Prints a Markdown table.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DESIGN_CARD = ("Omega", "thrust", "lift", "drag", "torque")  # the outputs the design card names

FRESH_PROCESS = r"""
import json, sys, time
import fmpy
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
path, unzipdir = sys.argv[1], sys.argv[2]
md = read_model_description(path)
t0 = time.perf_counter()
fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName="bench")
fmu.instantiate()
fmu.setupExperiment(startTime=0.0)
fmu.enterInitializationMode()
fmu.exitInitializationMode()
t1 = time.perf_counter()
fmu.doStep(0.0, 0.01)
t2 = time.perf_counter()
print(json.dumps({"instantiate_s": t1 - t0, "first_step_s": t2 - t1}))
"""


# A pythonfmu slave with the AutorotatingRotor's inputs and outputs (names, types, causality) and
# no physics: it measures fmpy's and pythonfmu's own cost per communication step.
NULL_SLAVE = """
from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real

SPEC = {spec!r}


class NullRotor(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, kind, causality in SPEC:
            cls = {{"Real": Real, "Integer": Integer, "Boolean": Boolean}}[kind]
            attr = "v_" + name.replace(".", "_")
            setattr(self, attr, {{"Real": 0.0, "Integer": 0, "Boolean": False}}[kind])
            if causality == "input":
                var = cls(attr, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous)
            else:
                variability = Fmi2Variability.continuous if kind == "Real" else Fmi2Variability.discrete
                var = cls(attr, causality=Fmi2Causality.output, initial=Fmi2Initial.calculated,
                          variability=variability)
            self.register_variable(var)

    def do_step(self, current_time, step_size):
        return True
"""


def _null_fmu(tmp: Path) -> Path:
    from pythonfmu import FmuBuilder

    from rotor_fmu.fmu.variables import INPUTS, OUTPUTS

    spec = [(v.name, v.type, v.causality) for v in INPUTS + OUTPUTS]
    tmp.mkdir(parents=True, exist_ok=True)
    src = tmp / "NullRotor.py"
    src.write_text(NULL_SLAVE.format(spec=spec))
    return Path(FmuBuilder.build_FMU(src, dest=tmp))


def _instance(md, unzipdir, name):
    """An FMU2Slave instantiated and initialised, and the time that took."""
    from fmpy.fmi2 import FMU2Slave

    t0 = time.perf_counter()
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, time.perf_counter() - t0


def _fmu2slave_loop(md, unzipdir, name, n, h, outs):
    fmu, _ = _instance(md, unzipdir, name)
    t0, c0 = time.perf_counter(), time.process_time()
    for k in range(n):
        fmu.doStep(k * h, h)
        fmu.getReal(outs)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    fmu.terminate()
    fmu.fmi2FreeInstance(fmu.component)
    return wall, cpu


def _print_rows(rows, T):
    print("| run | real-time factor (wall clock) | real-time factor (CPU time) | wall time |")
    print("| --- | ---: | ---: | ---: |")
    for label, wall, cpu in rows:
        print(f"| {label} | {T / wall:.0f} | {T / cpu:.0f} | {wall:.2f} s |")


def _fresh(path, unzipdir, env_extra) -> dict:
    env = dict(os.environ, **env_extra)
    res = subprocess.run(
        [sys.executable, "-c", FRESH_PROCESS, str(path), str(unzipdir)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tempfile.gettempdir(),
        timeout=900,
    )
    if res.returncode != 0:
        raise SystemExit(f"fresh-process instantiation failed:\n{res.stderr[-2000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def _native_rows(cfg, T, h, tmp: Path, runs: int) -> tuple[list, list]:
    """The native FMU's rows: (label, wall, cpu) and (label, seconds) of instantiation."""
    import fmpy
    from fmpy import read_model_description

    from rotor_fmu.fmu.native import build_native_fmu
    from rotor_fmu.fmu.variables import BY_NAME, NATIVE_MODEL_NAME, native_guid

    print("building the native FMU ...", file=sys.stderr)
    path = build_native_fmu(tmp / "native", cfg=cfg)
    unz = Path(fmpy.extract(str(path), unzipdir=str(tmp / "native-unzipped")))
    host = tmp / "fmu_host"
    subprocess.run(
        [
            os.environ.get("CC", "cc"),
            "-std=c99",
            "-O2",
            f"-I{unz / 'sources'}",
            str(REPO / "tests" / "fmu_host.c"),
            "-ldl",
            "-o",
            str(host),
        ],
        check=True,
    )
    lib = unz / "binaries" / "linux64" / f"{NATIVE_MODEL_NAME}.so"
    outs = [a for n in DESIGN_CARD for a in ("-o", str(BY_NAME[n].value_reference))]
    cmd = [
        str(host),
        "-l",
        str(lib),
        "-r",
        (unz / "resources").as_uri(),
        "-g",
        native_guid(),
        "-m",
        "bench",
        "-t",
        repr(T),
        "-h",
        repr(h),
        *outs,
    ]
    rows, inst = [], []
    for k in range(runs):
        c0 = os.times()
        res = subprocess.run(cmd, capture_output=True, text=True, env={}, check=True)
        c1 = os.times()
        got = dict(
            line.split(" ", 1) for line in res.stdout.splitlines() if line.startswith(("realtime", "first"))
        )
        wall = T / float(got["realtime"])
        cpu = (c1.children_user + c1.children_system) - (c0.children_user + c0.children_system)
        rows.append((f"native FMU, C host (doStep + getReal of the five), run {k + 1}", wall, cpu))
        inst.append(
            (
                f"native FMU, first instance in a fresh C host process, run {k + 1}",
                float(got["first_instance_s"]),
            )
        )
        print(f"{rows[-1][0]}: RTF {T / wall:.1f}", file=sys.stderr)
    md = read_model_description(str(path))
    five = [v.valueReference for v in md.modelVariables if v.name in DESIGN_CARD]
    wall, cpu = _fmu2slave_loop(md, str(unz), "native-loop", int(round(T / h)), h, five)
    rows.append(("native FMU, fmpy FMU2Slave loop (doStep + getReal of the five)", wall, cpu))
    print(f"{rows[-1][0]}: RTF {T / wall:.1f}", file=sys.stderr)
    fresh = _fresh(path, unz, {})
    inst.append(("native FMU, first instance in a fresh Python process (fmpy)", fresh["instantiate_s"]))
    return rows, inst


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--seconds",
        type=float,
        default=100.0,
        help="simulated time per run (default 100 s: the FMU's DefaultExperiment)",
    )
    ap.add_argument("--rotor", help="rotor file (default: the seed's Table 1)")
    ap.add_argument("--linear", action="store_true", help="the linear section instead of the airfoil table")
    ap.add_argument("--native", action="store_true", help="only the native FMU's rows")
    ap.add_argument("--runs", type=int, default=3, help="runs of the native FMU in the C host (default 3)")
    args = ap.parse_args(argv)

    import fmpy
    from fmpy import read_model_description

    from rotor_fmu.fmu.build import build_fmu
    from rotor_fmu.rotor import load_config
    from rotor_fmu.simulation import CaseInputs, Simulation

    cfg = load_config(args.rotor)
    if args.linear:
        cfg = cfg.replace(airfoil={"table": None, "lift_slope_per_rad": 5.73, "drag": 0.012})
    section = "linear section" if cfg.airfoil.is_linear else f"table {cfg.airfoil.table}"
    T, h = args.seconds, 0.01
    n = int(round(T / h))
    rows = []
    load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    if args.native:
        with tempfile.TemporaryDirectory(prefix="bench-fmu-") as tmp:
            rows, inst = _native_rows(cfg, T, h, Path(tmp), args.runs)
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(
            f"\nAutorotatingRotorNative FMU, {section}, dt = {cfg.criteria.dt_s:g} s, 10 ms steps, "
            f"{T:g} s simulated; {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
            f"load average {load0:.1f} at the start, {load:.1f} at the end\n"
        )
        _print_rows(rows, T)
        print("\n| instantiation | time |\n| --- | ---: |")
        for label, sec in inst:
            print(f"| {label} | {sec * 1e3:.1f} ms |")
        return 0
    with tempfile.TemporaryDirectory(prefix="bench-fmu-") as tmp:
        print(f"building the FMU ({section}) ...", file=sys.stderr)
        path = build_fmu(Path(tmp) / "fmu", cfg=cfg)
        md = read_model_description(str(path))
        unzipdir = fmpy.extract(str(path), unzipdir=str(Path(tmp) / "unzipped"))

        # the engine alone (also compiles it, or loads numba's cache, before anything is timed)
        sim = Simulation([CaseInputs(0.0, 0.0, 10.0, 200.0)], cfg, continuous=True)
        sim.advance(h)
        t0, c0 = time.perf_counter(), time.process_time()
        for k in range(2, n + 2):
            sim.advance(k * h)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        rows.append(("engine alone (Simulation.advance every 10 ms)", wall, cpu))
        print(f"engine: RTF {T / wall:.1f}", file=sys.stderr)

        # instantiation in this process
        first, t_first = _instance(md, unzipdir, "first")
        second, t_second = _instance(md, unzipdir, "second")
        for fmu in (first, second):
            fmu.terminate()
            fmu.fmi2FreeInstance(fmu.component)

        null_path = _null_fmu(Path(tmp) / "null")
        null_md = read_model_description(str(null_path))
        null_unzipdir = fmpy.extract(str(null_path), unzipdir=str(Path(tmp) / "null-unzipped"))
        for label, m, unz in (("", md, unzipdir), ("no-physics pythonfmu FMU, ", null_md, null_unzipdir)):
            reals = [v for v in m.modelVariables if v.causality == "output" and v.type == "Real"]
            five = [v.name for v in reals if v.name.removeprefix("v_") in DESIGN_CARD]
            for outs in (
                [v.valueReference for v in reals],
                [v.valueReference for v in reals if v.name in five],
            ):
                wall, cpu = _fmu2slave_loop(m, unz, "loop", n, h, outs)
                what = f"{label}fmpy FMU2Slave loop (doStep + getReal of {len(outs)} outputs)"
                rows.append((what, wall, cpu))
                print(f"{rows[-1][0]}: RTF {T / wall:.1f}", file=sys.stderr)
            for output, what in ((None, "every output"), (five, "the five")):
                t0, c0 = time.perf_counter(), time.process_time()
                fmpy.simulate_fmu(unz, stop_time=T, output_interval=h, output=output)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                rows.append((f"{label}fmpy.simulate_fmu ({what} recorded every 10 ms)", wall, cpu))
                print(f"{rows[-1][0]}: RTF {T / wall:.1f}", file=sys.stderr)

        print("instantiation in fresh processes ...", file=sys.stderr)
        warm = _fresh(path, unzipdir, {"ROTOR_FMU_CACHE_DIR": str(Path(tmp) / "cache")})  # fills the cache
        warm = _fresh(path, unzipdir, {"ROTOR_FMU_CACHE_DIR": str(Path(tmp) / "cache")})
        cold = _fresh(path, unzipdir, {"ROTOR_FMU_CACHE_DIR": str(Path(tmp) / "cache-empty")})
        native_rows, native_inst = _native_rows(cfg, T, h, Path(tmp), args.runs)
        rows += native_rows

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"\nAutorotatingRotor FMU, {section}, dt = {cfg.criteria.dt_s:g} s, communication step 10 ms, "
        f"{T:g} s simulated; {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, load average {load:.1f} at the end\n"
    )
    _print_rows(rows, T)
    print("\n| instantiation (instantiate + initialise) | time |")
    print("| --- | ---: |")
    print(f"| second instance, same process | {t_second * 1e3:.0f} ms |")
    print(f"| first instance, same process (this process already runs the engine) | {t_first * 1e3:.0f} ms |")
    print(f"| first instance, fresh process, FMU code cache filled | {warm['instantiate_s'] * 1e3:.0f} ms |")
    print(
        "| first instance, fresh process, empty FMU code cache (the FMU's rotor_fmu copied out) | "
        f"{cold['instantiate_s'] * 1e3:.0f} ms |"
    )
    for label, sec in native_inst:
        print(f"| {label} | {sec * 1e3:.1f} ms |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
